//! File output that never leaves a half-written file behind: write to a temporary sibling, then
//! rename over the target.

use anyhow::{Context, Result};
use std::path::Path;

/// Writes `bytes` to `path` atomically (temporary file in the same directory, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .with_context(|| format!("{} is not a file path", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow::anyhow!("cannot write {}: {e}", path.display())
    })
}

/// Reads a file, or standard input when `path` is `None`.
pub fn read_input(path: Option<&Path>) -> Result<String> {
    match path {
        Some(p) => {
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))
        }
        None => {
            let mut s = String::new();
            std::io::Read::read_to_string(&mut std::io::stdin(), &mut s)
                .context("cannot read standard input")?;
            Ok(s)
        }
    }
}

/// Prints a line to standard output; a closed pipe (`| head`) ends quietly instead of panicking.
pub fn print_stdout(text: &str) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => r.context("cannot write to standard output"),
    }
}

/// Refuses an output file (`flag`: the option that names it) whose directory does not exist,
/// before anything is run or written.
pub fn check_target(flag: &str, path: &Path) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if path.file_name().is_none() || !dir.is_dir() {
        anyhow::bail!(
            "{flag} {}: allowed: a file in an existing directory",
            path.display()
        );
    }
    Ok(())
}

/// Refuses an input `dir` that does not exist or is not a directory: "DIR does not exist;
/// allowed: `allowed`".
pub fn check_input_dir(dir: &Path, allowed: &str) -> Result<()> {
    if !dir.is_dir() {
        let what = match dir.exists() {
            true => "is not a directory",
            false => "does not exist",
        };
        anyhow::bail!("{} {what}; allowed: {allowed}", dir.display());
    }
    Ok(())
}

/// A file written under a temporary sibling name, renamed onto its target by
/// [`Partial::commit`]; dropped uncommitted, the temporary file is removed.
pub struct Partial {
    target: std::path::PathBuf,
    tmp: std::path::PathBuf,
}

impl Partial {
    /// The temporary sibling of `target`.
    pub fn new(target: &Path) -> Result<Self> {
        let name = target
            .file_name()
            .with_context(|| format!("{} is not a file path", target.display()))?;
        let dir = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let tmp = dir.join(format!(
            ".{}.tmp-{}",
            name.to_string_lossy(),
            std::process::id()
        ));
        Ok(Self {
            target: target.to_path_buf(),
            tmp,
        })
    }

    /// Where to write.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// Moves the written file onto its target.
    pub fn commit(self) -> Result<std::path::PathBuf> {
        std::fs::rename(&self.tmp, &self.target)
            .with_context(|| format!("cannot write {}", self.target.display()))?;
        Ok(self.target.clone())
    }
}

impl Drop for Partial {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.tmp);
    }
}
