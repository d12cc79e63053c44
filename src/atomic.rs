//! Writing whole files atomically: the bytes go to a fresh temporary file in the target's
//! directory, which is synced and then renamed over the target. A reader (or a later run)
//! sees either the old file or the complete new one, never a half-written file, and a
//! failure at any step leaves the target untouched and removes the temporary file.
//!
//! Used by every writer of the project (images, slices, `.tfn` files, camera lists).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Attempts at finding an unused temporary name before giving up.
const TEMP_ATTEMPTS: u32 = 100;

/// Distinguishes the temporary files of concurrent writes from one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically (see the module doc).
///
/// The temporary file is `.<name>.<pid>.<n>.tmp` beside the target, created exclusively
/// (an existing file of that name is never reused or followed through a link). If `path`
/// is a symbolic link, the link itself is replaced by the new file. Errors are the
/// underlying I/O error; callers add the file name.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"))?;
    let (tmp, mut file) = create_temp(&dir, &name.to_string_lossy())?;
    let result = file
        .write_all(bytes)
        .and_then(|_| file.sync_all())
        .and_then(|_| {
            drop(file);
            std::fs::rename(&tmp, path)
        });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Creates a new, unused temporary file in `dir` for a target named `name`.
fn create_temp(dir: &Path, name: &str) -> std::io::Result<(PathBuf, std::fs::File)> {
    for _ in 0..TEMP_ATTEMPTS {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let cand = dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&cand)
        {
            Ok(f) => return Ok((cand, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::new(
        std::io::ErrorKind::AlreadyExists,
        "no free temporary file name",
    ))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The names of the entries of `dir`.
    pub(crate) fn names_in(dir: &Path) -> Vec<std::ffi::OsString> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect()
    }

    #[test]
    fn replaces_the_target_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.bin");
        write_atomically(&p, b"one").unwrap();
        write_atomically(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(
            names_in(dir.path()),
            vec![std::ffi::OsString::from("a.bin")]
        );
    }

    #[test]
    fn failures_leave_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        // Missing directory: the temporary file cannot be created.
        assert!(write_atomically(&dir.path().join("no/such/a.bin"), b"x").is_err());
        // The target is a directory: the rename fails after the write.
        let sub = dir.path().join("sub");
        std::fs::create_dir(&sub).unwrap();
        std::fs::write(sub.join("keep"), b"k").unwrap();
        assert!(write_atomically(&sub, b"x").is_err());
        assert_eq!(names_in(dir.path()), vec![std::ffi::OsString::from("sub")]);
        // No file name at all.
        let e = write_atomically(Path::new("/"), b"x").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
    }
}
