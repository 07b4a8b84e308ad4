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
pub fn publish(tmp: NamedTempFile, path: &Path) -> std::io::Result<()> {
    tmp.as_file().sync_all()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    tmp.persist(path).map_err(|e| e.error)?;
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

    /// A file written over an older one: the path holds the new bytes, readable by others
    /// (0644), and the directory nothing else (no temporary file is left).
    #[test]
    fn a_replaced_file_holds_the_new_bytes_alone() {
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
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&path).unwrap().permissions().mode();
            assert_eq!(mode & 0o777, 0o644);
        }
    }
}
