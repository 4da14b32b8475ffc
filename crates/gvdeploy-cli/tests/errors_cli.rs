//! Every refusal is one line that begins with `gvdeploy: error:`, exits with 2, and echoes no
//! control character: argument errors, TOML errors and the library's errors alike.

mod common;

use common::{gvdeploy, scratch, stderr};

fn assert_one_clean_line(out: &std::process::Output, what: &str) -> String {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{what}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{what}: one line: {err}");
    assert!(err.starts_with("gvdeploy: error: "), "{what}: {err}");
    assert!(
        !err.trim_end().chars().any(|c| c.is_control()),
        "{what}: control characters in {err:?}"
    );
    err
}

#[test]
fn argument_errors_are_one_line() {
    let cases: &[&[&str]] = &[
        &["run", "--bogus"],
        &["nonesuch"],
        &["cells", "--tolerance", "abc"],
        &["run", "--decimation", "0"],
        &["run", "--plant", "blimp\u{1b}[31m"],
        &[],
    ];
    for args in cases {
        let err = assert_one_clean_line(&gvdeploy(args), &format!("{args:?}"));
        assert!(err.contains("gvdeploy --help"), "{args:?}: {err}");
    }
    // clap's tips are kept, in the line
    let err = assert_one_clean_line(&gvdeploy(&["rum"]), "rum");
    assert!(
        err.contains("(a similar subcommand exists: 'run')"),
        "{err}"
    );
    let err = assert_one_clean_line(&gvdeploy(&["run", "--qiet"]), "--qiet");
    assert!(err.contains("similar argument exists: '--quiet'"), "{err}");
    // a value outside a list says which values are allowed
    let err = assert_one_clean_line(&gvdeploy(&["run", "--mcap-compression", "gzip"]), "gzip");
    assert!(err.contains("allowed: zstd, lz4, none"), "{err}");
    // help and version still print in full, with success
    let help = gvdeploy(&["--help"]);
    assert!(help.status.success());
    assert!(String::from_utf8_lossy(&help.stdout).lines().count() > 3);
}

#[test]
fn toml_and_library_errors_are_one_line_without_control_characters() {
    let dir = scratch("errors");
    let cases = [
        ("controller_type", "[controller]\nhorizon = \"five\"\n"),
        ("unknown_key", "[controller]\nhorizon\u{7}n = 5\n"),
        ("bad_name", "[plant]\nkind = \"blimp\\u001b[31m\"\n"),
        ("unterminated", "duration = \"3\n"),
        ("library", "[controller]\nTs = -1.0\n"),
    ];
    for (name, text) in cases {
        let file = dir.join(format!("{name}.toml"));
        std::fs::write(&file, text).unwrap();
        for cmd in ["validate", "run"] {
            let out_dir = dir.join(format!("{name}-out"));
            let mut args = vec![cmd, file.to_str().unwrap()];
            if cmd == "run" {
                args.extend(["--out", out_dir.to_str().unwrap()]);
            }
            let out = gvdeploy(&args);
            assert!(
                !out_dir.join("summary.json").exists(),
                "{name}: no output left"
            );
            let err = assert_one_clean_line(&out, &format!("{name} ({cmd})"));
            assert!(err.contains(&format!("{name}.toml")), "{name}: {err}");
        }
    }
}

/// Inputs that used to run for minutes: a chord tolerance of 1e-12, a workspace of 100,000
/// vertices, 1,000 agents in a 10 m square. Each is refused with one line and exit 2, long
/// before the guard's limit.
#[test]
fn inputs_that_used_to_hang_are_refused() {
    let dir = scratch("hang");
    let ring: Vec<String> = (0..100_000)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 100_000.0;
            format!("[{}, {}]", 10.0 * t.cos(), 10.0 * t.sin())
        })
        .collect();
    let cases = [
        (
            "fine",
            "[controller]\nchord_tolerance = 1e-12\n".to_string(),
            "controller.chord_tolerance",
        ),
        (
            "ring",
            format!("[workspace]\nvertices = [{}]\n", ring.join(", ")),
            "at most 1024",
        ),
        (
            "crowd",
            "[workspace]\nvertices = [[0,0],[10,0],[10,10],[0,10]]\n[fleet]\ncount = 1000\n"
                .to_string(),
            "cannot fit",
        ),
    ];
    for (name, text, needle) in cases {
        let file = dir.join(format!("{name}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = common::gvdeploy_within(&["validate", file.to_str().unwrap()], 30.0);
        let err = assert_one_clean_line(&out, name);
        assert!(err.contains(needle), "{name}: {err}");
    }
    let (code, _, err) = common::gvdeploy_with_input(
        &["cells", "--tolerance", "1e-300"],
        r#"{"workspace": [[0,0],[10,0],[10,10]], "agents": [{"center": [1,1], "half_extent": [0.1, 0.1]}]}"#,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--tolerance 1e-300 is finer"), "{err}");
}

/// Issue 21: a fixed-length array with a value too many is refused, not cut.
#[test]
fn arrays_of_the_wrong_length_are_refused_not_cut() {
    let dir = scratch("arrays");
    let cases = [
        (
            "[fleet]\nhalf_extent = [0.2, 0.3, 0.9]\n",
            ":2: fleet.half_extent: invalid length 3",
        ),
        (
            "[[agents]]\ninitial = [1, 2, 99]\n",
            ":2: agents[1].initial: invalid length 3",
        ),
        (
            "[controller]\nQ = [[1.0, 0.0, 3.0], [0.0, 1.0]]\n",
            ":2: controller.Q: invalid length 3",
        ),
        (
            "[plant.quadrotor]\ninertia = [0.03, 0.03]\n",
            "plant.quadrotor.inertia: invalid length 2",
        ),
    ];
    for (k, (text, needle)) in cases.iter().enumerate() {
        let file = dir.join(format!("a{k}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = common::gvdeploy(&["validate", file.to_str().unwrap()]);
        let err = assert_one_clean_line(&out, needle);
        assert!(err.contains(needle) && err.contains("exactly"), "{err}");
    }
}

/// Issue 21: `gvdeploy` alone names the commands (one line, exit 2), and a negative duration is
/// a value the rules refuse, not an unknown flag.
#[test]
fn no_command_names_the_commands_and_negative_values_are_values() {
    let out = gvdeploy(&[]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("a command is needed, one of: cells, design, run, sweep, validate"),
        "{err}"
    );
    let out = gvdeploy(&["run", "--duration", "-5", "--quiet"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("--duration must be a number of seconds") && err.contains("-5"),
        "{err}"
    );
}

/// Issue 21: with `--json`, `run`, `validate` and `sweep` answer an error as
/// `{"error": {"file", "line", "key", "message"}}` on standard output (and the line on standard
/// error), exit 2; `sweep --json` prints its summary.
#[test]
fn json_errors_name_file_line_and_key() {
    let dir = scratch("json-errors");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "seed = 1\n[fleet]\nhalf_extent = [0.2, 0.3, 0.9]\n").unwrap();
    for cmd in ["run", "validate", "sweep"] {
        let out = gvdeploy(&[cmd, bad.to_str().unwrap(), "--json"]);
        assert_eq!(out.status.code(), Some(2), "{cmd}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout)
            .unwrap_or_else(|e| panic!("{cmd}: {e}: {}", String::from_utf8_lossy(&out.stdout)));
        let e = &v["error"];
        assert_eq!(e["key"], "fleet.half_extent", "{cmd}: {v}");
        assert_eq!(e["line"], 3, "{cmd}: {v}");
        assert!(
            e["file"].as_str().unwrap().ends_with("bad.toml"),
            "{cmd}: {v}"
        );
        assert!(
            e["message"].as_str().unwrap().contains("invalid length 3"),
            "{v}"
        );
        assert!(stderr(&out).contains("fleet.half_extent"), "{cmd}");
    }
    let missing = dir.join("missing.toml");
    let out = gvdeploy(&["validate", missing.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        v["error"]["key"].is_null()
            && v["error"]["message"]
                .as_str()
                .unwrap()
                .contains("cannot read")
    );
    let ok = dir.join("ok.toml");
    std::fs::write(&ok, "duration = 1.0\n[plant]\nkind = \"integrator\"\n").unwrap();
    let out_dir = dir.join("sweep");
    let out = gvdeploy(&[
        "sweep",
        ok.to_str().unwrap(),
        "--runs",
        "2",
        "--out",
        out_dir.to_str().unwrap(),
        "--quiet",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["runs"], 2);
}

/// Issue 21: errors at their root — a range too short for the tubes is said on the range (it
/// blamed the random start); a rectangle no gain can hold on the rectangle (or `v_max`, …) the
/// user wrote, even when rho was written too, saying that no rho works and what to change instead
/// (it sent the user from "raise rho" to "lower rho"); a trace's errors on `errors`; an unstable quadrotor loop on the gain the
/// user wrote (it named `controller.L` at the table's line).
#[test]
fn errors_name_the_key_at_their_root() {
    let dir = scratch("root");
    let cases = [
        (
            "[controller]\ncomm_range = 1.0\n[plant]\nkind = \"integrator\"\n",
            ":2: controller.comm_range: 1 m keeps agent 1's cell in a disc too small for its tube",
        ),
        (
            "[fleet]\nhalf_extent = [2, 2]\n[controller]\ngain_rho = 6\n[plant]\nkind = \"integrator\"\n",
            ":2: fleet.half_extent: agent 1: no tube gain can exist: along x the estimate error adds up to 4.0000 m per period (L (S̃ ⊕ R0)), and the inputs can undo at most v_max · Ts = 1.0000 m in a period; no value of rho or lambda works: shrink the rectangle (the error scales with it: below 25.0% of its size)",
        ),
        (
            "[controller]\nv_max = [0.1, 0.1]\ngain_rho = 6\n[plant]\nkind = \"integrator\"\n",
            ":2: controller.v_max: agent 1: no tube gain can exist",
        ),
        (
            "[[faults]]\nagent = 1\nkind = \"trace\"\nstart = 1\nerrors = [[0, 0.5, 0]]\n[plant]\nkind = \"integrator\"\n",
            ":5: faults[1].errors: [0.5, 0] exceeds agent 1's rectangle",
        ),
        (
            "[controller]\nguarantee = \"declared\"\ngain_rho = 0.9\n",
            ":3: controller.gain_rho: agent 1: the quadrotor cascade (tube law (11), observer (12), 1 ms inner loops, sampled at Ts) is unstable",
        ),
        (
            "[controller]\ngain_rho = 0.9\n",
            ":2: controller.gain_rho: agent 1: the quadrotor is not certified",
        ),
    ];
    for (k, (text, needle)) in cases.iter().enumerate() {
        let file = dir.join(format!("r{k}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = gvdeploy(&["validate", file.to_str().unwrap()]);
        let err = assert_one_clean_line(&out, needle);
        assert!(err.contains(needle), "{err}");
    }
}

/// An interrupted run leaves its staging directory behind; the next run into the same directory
/// removes those of processes that no longer run, and keeps a live one's.
#[test]
fn a_run_removes_what_interrupted_runs_left_and_keeps_a_live_runs() {
    let out = scratch("abandoned");
    // a PID above any pid_max (2^22): no such process
    let dead = out.join(".gvdeploy-partial-4294967");
    let live = out.join(format!(".gvdeploy-partial-{}", std::process::id()));
    for d in [&dead, &live] {
        std::fs::create_dir_all(d).unwrap();
        std::fs::write(d.join("steps.jsonl"), "{}\n").unwrap();
    }
    let r = gvdeploy(&[
        "run",
        "--duration",
        "0.4",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(
        !dead.exists(),
        "an interrupted run's staging directory is still there"
    );
    assert!(
        live.join("steps.jsonl").exists(),
        "a live process's staging directory was removed"
    );
    assert!(out.join("summary.json").exists());
    let _ = std::fs::remove_dir_all(&out);
}
