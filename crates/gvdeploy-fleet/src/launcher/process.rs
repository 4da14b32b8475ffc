//! The launcher's processes: each killed if the launcher returns early, signalled to pause, and
//! its record's lines counted as it writes them.

use crate::fleet_error::{FleetError, Result};
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;
use std::process::{Child, Command, Stdio};

/// A process of the run, killed if the launcher returns early.
pub(super) struct Process {
    pub(super) child: Child,
    pub(super) done: Option<std::process::ExitStatus>,
}

impl Drop for Process {
    fn drop(&mut self) {
        if self.done.is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

impl Process {
    /// Starts `bin` as `name` (`agent-3`, `vehicle-3`) with its `options` as one document,
    /// `DIR/NAME.options.json` (`--options`), its standard error into `DIR/NAME.log`.
    pub(super) fn start<T: serde::Serialize>(
        bin: &Path,
        name: &str,
        options: &T,
        dir: &Path,
    ) -> Result<Self> {
        let log = std::fs::File::create(dir.join(format!("{name}.log")))
            .map_err(FleetError::io(format!("cannot write {name}'s log")))?;
        let path = dir.join(format!("{name}.options.json"));
        crate::options::write_options(options, &path)
            .map_err(FleetError::io(format!("cannot write {name}'s options")))?;
        let child = (Command::new(bin).arg("--options").arg(&path))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(log)
            .spawn()
            .map_err(FleetError::io(format!("cannot start {}", bin.display())))?;
        Ok(Self { child, done: None })
    }
}

/// Lines logged so far in an agent's record, read incrementally.
#[derive(Default)]
pub(super) struct Tail {
    offset: u64,
    pub(super) lines: usize,
}

impl Tail {
    pub(super) fn update(&mut self, path: &Path) {
        let Ok(mut f) = std::fs::File::open(path) else {
            return;
        };
        if f.seek(SeekFrom::Start(self.offset)).is_err() {
            return;
        }
        let mut buf = Vec::new();
        if let Ok(n) = f.read_to_end(&mut buf) {
            self.offset += n as u64;
            self.lines += buf.iter().filter(|&&b| b == b'\n').count();
        }
    }
}

/// Sends a signal to a process (`STOP`, `CONT`) with the system's `kill`.
pub(super) fn signal(child: &Child, name: &str) -> Result<()> {
    let status = Command::new("kill")
        .args([&format!("-{name}"), &child.id().to_string()])
        .status()
        .map_err(FleetError::io("cannot run kill (procps) to pause an agent"))?;
    if !status.success() {
        let what = format!("kill -{name} {} failed", child.id());
        return Err(FleetError::Process(what));
    }
    Ok(())
}
