//! The run's machine-readable outputs: `steps.jsonl`, `summary.json`, `trajectory.csv`, and the
//! staging directory that makes a run's files appear all at once or not at all.

pub mod files;
pub mod fleet_run;
pub mod live;
pub mod recorder;
pub mod summary;
pub mod warnings;
pub mod writer;

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// Every file a run may write (`agents`: the directory of the agent processes' records).
const OUTPUT_FILES: [&str; 20] = [
    "agents",
    "runs",
    "scenario.toml",
    "replay.html",
    "steps.jsonl",
    "positions.csv",
    "summary.json",
    "trajectory.csv",
    "fig3.svg",
    "fig3.png",
    "fig4.svg",
    "fig4.png",
    "coverage.svg",
    "coverage.png",
    "sweep.csv",
    "sweep.parquet",
    "sweep_summary.json",
    "margins.svg",
    "margins.png",
    "shard.json",
];

/// A directory whose files are written under temporary names and renamed into place by
/// [`Staging::commit`]; dropped uncommitted, it removes what it wrote.
pub struct Staging {
    dir: PathBuf,
    tmp: PathBuf,
    files: Vec<String>,
    committed: bool,
}

/// The staging directories an interrupted run left in `dir` (Ctrl-C, `timeout`, a kill): those
/// of a process that no longer runs, removed (Linux: no `/proc/PID`; elsewhere none are, a live
/// run's must not be). Failures are ignored: the leftovers are not this run's.
fn remove_abandoned(dir: &Path) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let pid = (name.to_str())
            .and_then(|n| n.strip_prefix(".gvdeploy-partial-"))
            .and_then(|p| p.parse::<u32>().ok());
        let alive = |pid: u32| Path::new("/proc").join(pid.to_string()).exists();
        if pid.is_some_and(|p| p != std::process::id() && !alive(p)) {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

impl Staging {
    /// Stages a run's files in `dir` (created if missing), removing the staging directories of
    /// earlier runs that were interrupted.
    pub fn new(dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the output directory {}", dir.display()))?;
        remove_abandoned(dir);
        let tmp = dir.join(format!(".gvdeploy-partial-{}", std::process::id()));
        std::fs::create_dir_all(&tmp)
            .with_context(|| format!("cannot write into {}", dir.display()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            tmp,
            files: Vec::new(),
            committed: false,
        })
    }

    /// The temporary path of output file `name`.
    pub fn path(&mut self, name: &str) -> PathBuf {
        if !self.files.iter().any(|f| f == name) {
            self.files.push(name.into());
        }
        self.tmp.join(name)
    }

    /// The directory the files are written in until [`Staging::commit`].
    pub fn tmp_dir(&self) -> &Path {
        &self.tmp
    }

    /// The temporary path of output file `name`, not yet counted as written ([`register`]
    /// it once it is).
    ///
    /// [`register`]: Staging::register
    pub fn tmp_path(&self, name: &str) -> PathBuf {
        self.tmp.join(name)
    }

    /// Counts `name` as written (moved into place by [`Staging::commit`]).
    pub fn register(&mut self, name: &str) {
        let _ = self.path(name);
    }

    /// Writes a whole file.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        let p = self.path(name);
        std::fs::write(&p, bytes).with_context(|| format!("cannot write {}", p.display()))
    }

    /// Moves every file into the output directory, and removes the outputs of an earlier run
    /// that this run did not write (so that the directory never mixes two runs).
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        for stale in OUTPUT_FILES
            .iter()
            .filter(|f| !self.files.iter().any(|w| w == *f))
        {
            let p = self.dir.join(stale);
            if p.is_dir() {
                std::fs::remove_dir_all(&p)
                    .with_context(|| format!("cannot remove the stale {}", p.display()))?;
            } else if p.exists() {
                std::fs::remove_file(&p)
                    .with_context(|| format!("cannot remove the stale {}", p.display()))?;
            }
        }
        let mut out = Vec::new();
        for f in &self.files {
            let target = self.dir.join(f);
            if target.is_dir() {
                // a directory is replaced whole (rename cannot replace a non-empty one)
                std::fs::remove_dir_all(&target)
                    .with_context(|| format!("cannot replace {}", target.display()))?;
            }
            std::fs::rename(self.tmp.join(f), &target)
                .with_context(|| format!("cannot write {}", target.display()))?;
            out.push(target);
        }
        let _ = std::fs::remove_dir(&self.tmp);
        self.committed = true;
        Ok(out)
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}
