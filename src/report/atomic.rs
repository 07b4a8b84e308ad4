//! Atomic file writes: a temporary file beside the target, then a rename.

use std::io::Write;
use std::path::Path;
use tempfile::NamedTempFile;

/// A temporary file in the directory of `path` (so that the final rename stays on one file
/// system), named `.cableloop-*<suffix>`.
pub fn temp_beside(path: &Path, suffix: &str) -> std::io::Result<NamedTempFile> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    tempfile::Builder::new()
        .prefix(".cableloop-")
        .suffix(suffix)
        .tempfile_in(dir)
}

/// Syncs the finished temporary file, gives it the usual permissions (0644 on Unix, where
/// temporary files start as 0600) and renames it over `path`.
///
/// A file replaced at `path` is freed off the caller's thread: on Unix, a rename over a file
/// frees the old file's blocks inside the rename (0.5–0.9 ms for a 400 KB recording on this
/// project's machine, a tenth of what `recording.rrd` costs), unless the old file is still
/// open. So the old file is opened just before the rename and closed by a thread of its own,
/// which frees it then. Nothing of it stays visible: the rename has already removed its name,
/// and a process that exits first has its files closed (and freed) by the system.
pub fn publish(tmp: NamedTempFile, path: &Path) -> std::io::Result<()> {
    tmp.as_file().sync_all()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    // A regular file only: a symbolic link is replaced, not what it points to, and opening a
    // FIFO would wait for a writer.
    #[cfg(unix)]
    let replaced = std::fs::symlink_metadata(path)
        .is_ok_and(|m| m.is_file())
        .then(|| std::fs::File::open(path).ok())
        .flatten();
    tmp.persist(path).map_err(|e| e.error)?;
    #[cfg(unix)]
    if let Some(old) = replaced {
        // If the thread cannot start, the file is closed (and freed) here.
        std::thread::Builder::new()
            .name("cableloop_free_replaced".into())
            .spawn(move || drop(old))
            .ok();
    }
    Ok(())
}

/// Writes `bytes` to `path` so that readers see either the old file or the whole new one,
/// never a truncated one: the bytes go to a temporary file in the same directory, which is
/// synced and then renamed over `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut tmp = temp_beside(path, ".tmp")?;
    tmp.write_all(bytes)?;
    publish(tmp, path)
}

/// Creates the output directory `dir` (and its parents).
pub fn make_dir(dir: &Path) -> Result<(), super::ReportError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| super::ReportError::new(dir.display(), format!("cannot create: {e}")))
}

/// Writes `dir/name` atomically ([`write_atomic`]); returns its path.
pub fn write_file(
    dir: &Path,
    name: &str,
    bytes: &[u8],
) -> Result<std::path::PathBuf, super::ReportError> {
    let path = dir.join(name);
    write_atomic(&path, bytes).map_err(|e| super::ReportError::new(path.display(), e))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file written over an older one: the path holds the new bytes, the directory nothing
    /// else (the old file's name is gone with the rename, no temporary file is left), and on
    /// Linux the old file, which `publish` keeps open across the rename and closes on a thread
    /// of its own, is closed soon after: a `publish` that leaked it (never closed, never freed)
    /// fails the last check, which looks for it among this process's open files.
    #[test]
    fn a_replaced_file_is_gone_and_freed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.bin");
        write_atomic(&path, &[7u8; 300_000]).unwrap();
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["out.bin"]);
        #[cfg(target_os = "linux")]
        {
            let deleted = format!("{} (deleted)", path.display());
            let still_open = || {
                std::fs::read_dir("/proc/self/fd").unwrap().any(|fd| {
                    std::fs::read_link(fd.unwrap().path())
                        .is_ok_and(|target| target.to_string_lossy() == deleted)
                })
            };
            let start = std::time::Instant::now();
            while still_open() {
                assert!(
                    start.elapsed().as_secs() < 10,
                    "the replaced file is still open after 10 s"
                );
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
        }
    }
}
