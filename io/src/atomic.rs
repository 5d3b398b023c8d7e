//! The one way wetbed writes a result file, so that a reader, a killed
//! process and a machine that loses power all see either the old file or
//! the new one, whole.
//!
//! [`write_atomically`] fills a uniquely named temporary file in the
//! target's directory (named [`TEMPORARY_PREFIX`]`...`, with the mode a
//! plain `File::create` gives), flushes it and syncs it to the disk, renames
//! it over the target and then syncs the directory, so the rename itself is
//! on the disk when the call returns. [`Pending`] is the same for writers
//! that open a file by its name (an image encoder). On any error the
//! temporary file is removed and the target is left as it was.

use std::fmt;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// How the temporary files of an atomic write are named: a run resumed
/// after a kill recognises its leftovers by it and removes them.
pub const TEMPORARY_PREFIX: &str = ".tmp";

/// Why an atomic write failed: the file system, or the caller's own
/// content (the error its fill function returned).
#[derive(Debug)]
pub enum WriteError<E> {
    /// Creating, syncing or renaming the file, or syncing its directory.
    Io(io::Error),
    /// The fill function failed.
    Content(E),
}

impl<E> WriteError<E> {
    /// The caller's error type: its content error as it is, a file-system
    /// error turned into it by `io`.
    pub fn into_error(self, io: impl FnOnce(io::Error) -> E) -> E {
        match self {
            WriteError::Io(e) => io(e),
            WriteError::Content(e) => e,
        }
    }
}

impl<E: fmt::Display> fmt::Display for WriteError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WriteError::Io(e) => e.fmt(f),
            WriteError::Content(e) => e.fmt(f),
        }
    }
}

impl<E: fmt::Debug + fmt::Display> std::error::Error for WriteError<E> {}

impl From<WriteError<io::Error>> for io::Error {
    fn from(err: WriteError<io::Error>) -> io::Error {
        err.into_error(|e| e)
    }
}

/// Writes `target` atomically and durably: `fill` writes into a buffered
/// temporary file beside it, which is then flushed, synced, renamed over
/// `target`, and the directory synced.
pub fn write_atomically<E>(
    target: &Path,
    fill: impl FnOnce(&mut BufWriter<File>) -> Result<(), E>,
) -> Result<(), WriteError<E>> {
    let mut pending = Pending::beside(target, "").map_err(WriteError::Io)?;
    fill(&mut pending.writer).map_err(WriteError::Content)?;
    pending.commit().map_err(WriteError::Io)
}

/// A temporary file beside its target, not yet in place: write it through
/// [`Pending::writer`] or by its [`Pending::path`], then [`Pending::commit`].
/// Dropped uncommitted, it is removed.
pub struct Pending {
    writer: BufWriter<File>,
    path: tempfile::TempPath,
    target: PathBuf,
}

impl Pending {
    /// A new empty temporary file in `target`'s directory whose name ends
    /// in `suffix` (an encoder that picks its format from the extension
    /// needs the target's).
    pub fn beside(target: &Path, suffix: &str) -> io::Result<Pending> {
        let mut builder = tempfile::Builder::new();
        builder.prefix(TEMPORARY_PREFIX).suffix(suffix);
        // 0o666 less the umask, as File::create gives: tempfile's own 0o600
        // would hide the results from the rest of a group.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let (file, path) = builder.tempfile_in(directory_of(target))?.into_parts();
        Ok(Pending {
            writer: BufWriter::new(file),
            path,
            target: target.to_path_buf(),
        })
    }

    /// The temporary file's path, for a writer that opens it by name.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A buffered writer into the temporary file.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.writer
    }

    /// Puts the file in place: flush, sync the file (whoever wrote it: a
    /// sync covers the file, not only this handle's writes), rename it
    /// over the target, sync the directory.
    pub fn commit(self) -> io::Result<()> {
        let Pending {
            writer,
            path,
            target,
        } = self;
        let file = writer
            .into_inner()
            .map_err(io::IntoInnerError::into_error)?;
        file.sync_all()?;
        drop(file);
        path.persist(&target).map_err(|e| e.error)?;
        sync_directory(directory_of(&target))
    }
}

/// Syncs a directory, so that the renames and new names in it are on the
/// disk (a file's own sync does not cover its name). A no-op where the
/// platform cannot open a directory as a file.
pub fn sync_directory(dir: &Path) -> io::Result<()> {
    #[cfg(unix)]
    File::open(dir)?.sync_all()?;
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}

/// The directory a file is written in (`.` for a bare file name).
fn directory_of(path: &Path) -> &Path {
    path.parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Writes `bytes` to `target` atomically and durably.
pub fn write_bytes_atomically(target: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomically(target, |out| out.write_all(bytes)).map_err(io::Error::from)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    fn names_in(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.json");
        write_bytes_atomically(&path, b"one").unwrap();
        write_bytes_atomically(&path, b"two").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"two");
        assert_eq!(names_in(dir.path()), ["a.json"]);
    }

    #[test]
    fn a_failing_fill_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        write_bytes_atomically(&path, b"old").unwrap();
        let err = write_atomically(&path, |out| {
            out.write_all(b"half")?;
            out.flush()?; // the half file reaches the temporary, not the target
            Err(io::Error::other("stop"))
        })
        .unwrap_err();
        assert!(matches!(&err, WriteError::Content(e) if e.to_string() == "stop"));
        assert_eq!(fs::read(&path).unwrap(), b"old");
        assert_eq!(names_in(dir.path()), ["a.txt"]);
    }

    #[test]
    fn a_write_into_a_missing_directory_is_a_file_system_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing").join("a.txt");
        let err = write_atomically(&path, |_| Ok::<(), String>(())).unwrap_err();
        assert!(matches!(err, WriteError::Io(ref e) if e.kind() == io::ErrorKind::NotFound));
        assert_eq!(
            err.into_error(|e| format!("io: {}", e.kind())),
            "io: entity not found"
        );
    }

    /// A writer that opens the file by name (as an image encoder does):
    /// nothing at the target until the commit, then exactly what it wrote;
    /// dropped uncommitted, nothing is left.
    #[test]
    fn a_file_written_by_name_appears_only_when_committed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("figure.png");
        let pending = Pending::beside(&path, ".png").unwrap();
        assert!(pending.path().to_string_lossy().ends_with(".png"));
        fs::write(pending.path(), b"image").unwrap();
        assert!(!path.exists());
        pending.commit().unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"image");
        let abandoned = Pending::beside(&path, ".png").unwrap();
        fs::write(abandoned.path(), b"other").unwrap();
        drop(abandoned);
        assert_eq!(names_in(dir.path()), ["figure.png"]);
        assert_eq!(fs::read(&path).unwrap(), b"image");
    }

    /// The temporary file is named with the prefix a resumed run removes.
    #[test]
    fn the_temporary_carries_the_prefix() {
        let dir = tempfile::tempdir().unwrap();
        let pending = Pending::beside(&dir.path().join("x"), "").unwrap();
        let name = pending.path().file_name().unwrap().to_string_lossy();
        assert!(name.starts_with(TEMPORARY_PREFIX), "{name}");
    }

    /// A result gets the permissions of an ordinary new file (umask
    /// applied), not tempfile's owner-only 0o600.
    #[cfg(unix)]
    #[test]
    fn results_are_readable_like_ordinary_files() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let ordinary = dir.path().join("ordinary");
        fs::write(&ordinary, b"x").unwrap();
        let atomic = dir.path().join("atomic");
        write_bytes_atomically(&atomic, b"x").unwrap();
        let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&atomic), mode(&ordinary));
    }
}
