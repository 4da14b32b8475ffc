//! `gvdeploy-fleet-keys` into a directory that already holds a fleet's credentials: refused in
//! one line, exit 2, nothing replaced; replaced only with `--force`.

use std::process::Command;

fn fleet_keys(dir: &std::path::Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gvdeploy-fleet-keys"))
        .arg(dir)
        .args(["--agents", "2"])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn an_existing_fleets_authority_is_never_replaced_without_force() {
    let dir = std::env::temp_dir().join(format!("gvdeploy-keys-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let first = fleet_keys(&dir, &[]);
    assert!(first.status.success(), "{first:?}");
    let ca = std::fs::read(dir.join("ca.crt")).unwrap();
    let key = std::fs::read(dir.join("agent-1.key")).unwrap();
    let again = fleet_keys(&dir, &[]);
    assert_eq!(again.status.code(), Some(2));
    let err = String::from_utf8_lossy(&again.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("already holds a fleet's credentials (ca.crt)") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(
        std::fs::read(dir.join("ca.crt")).unwrap(),
        ca,
        "the authority was replaced"
    );
    assert_eq!(std::fs::read(dir.join("agent-1.key")).unwrap(), key);
    let forced = fleet_keys(&dir, &["--force"]);
    assert!(forced.status.success(), "{forced:?}");
    assert_ne!(
        std::fs::read(dir.join("ca.crt")).unwrap(),
        ca,
        "--force wrote a new authority"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
