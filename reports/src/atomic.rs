//! Atomic file writes: a temporary file in the same directory, then a rename,
//! so a killed process never leaves a half-written table, figure or page.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::ReportError;

/// A uniquely named temporary file beside `path` (same directory, so the
/// rename is atomic), ending in `suffix`; removed when dropped unpersisted.
pub(crate) fn temporary_beside(
    path: &Path,
    suffix: &str,
) -> Result<tempfile::NamedTempFile, ReportError> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut builder = tempfile::Builder::new();
    // 0o666 less the umask, as File::create gives (tempfile's own 0o600
    // would hide the report from the rest of a group).
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    builder
        .prefix(".wetbed-")
        .suffix(suffix)
        .tempfile_in(dir)
        .map_err(|e| ReportError::io(path, e))
}

/// Writes `path` atomically: `fill` writes into a buffered temporary file,
/// which is flushed, synced and renamed over `path`. On any error the
/// temporary file is removed and `path` is left as it was.
pub(crate) fn write_atomically<F>(path: &Path, fill: F) -> Result<(), ReportError>
where
    F: FnOnce(&mut BufWriter<File>) -> Result<(), ReportError>,
{
    let (file, tmp_path) = temporary_beside(path, ".tmp")?.into_parts();
    let mut writer = BufWriter::new(file);
    fill(&mut writer)?;
    writer.flush().map_err(|e| ReportError::io(path, e))?;
    let file = writer
        .into_inner()
        .map_err(|e| ReportError::io(path, e.into_error()))?;
    file.sync_all().map_err(|e| ReportError::io(path, e))?;
    tmp_path
        .persist(path)
        .map_err(|e| ReportError::io(path, e.error))
}

/// Writes `bytes` to `path` atomically.
pub(crate) fn write_bytes_atomically(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    write_atomically(path, |w| {
        w.write_all(bytes).map_err(|e| ReportError::io(path, e))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    #[test]
    fn failed_fill_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        write_bytes_atomically(&path, b"old").unwrap();
        let err = write_atomically(&path, |w| {
            w.write_all(b"half").unwrap();
            Err(ReportError::content(&path, "stop"))
        });
        assert!(err.is_err());
        assert_eq!(fs::read(&path).unwrap(), b"old");
        let names: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "the temporary file must be removed");
    }
}
