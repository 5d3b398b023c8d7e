//! Helpers shared by the fuzz targets: the readers under test take paths,
//! not bytes, so each input is written to a scratch file first.
//!
//! Owns nothing of wetbed itself; never touches files outside its own
//! scratch directory under the system temp dir.

use std::path::PathBuf;
use std::sync::OnceLock;

/// This process's scratch directory (one per process, so parallel fuzz
/// jobs never read each other's inputs).
fn scratch_dir() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("wetbed-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("cannot create the fuzz scratch directory");
        dir
    })
}

/// Writes `bytes` to the scratch file `name` (overwriting the last input)
/// and returns its path. The name matters to some readers (file extension,
/// SPHERIC archive labels), so the caller picks it.
pub fn scratch_file(name: &str, bytes: &[u8]) -> PathBuf {
    let path = scratch_dir().join(name);
    std::fs::write(&path, bytes).expect("cannot write the fuzz scratch file");
    path
}
