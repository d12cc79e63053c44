//! Writing whole files atomically: the bytes go to a fresh temporary file in the target's
//! directory, which is synced and then renamed over the target. A reader (or a later run)
//! sees either the old file or the complete new one, never a half-written file, and a
//! failure at any step leaves the target untouched and removes the temporary file.
//!
//! What the name points at is respected ([`write_atomically`]):
//!
//! * a **symbolic link** is followed (through any chain of links, a dangling one
//!   included): its target is written, with the temporary file beside the *target*, and
//!   the link stays a link;
//! * an existing **regular file** keeps its mode (permission bits, setuid/setgid/sticky
//!   included) and, where the process may set them, its owner and group;
//! * a file with other **hard links**: the rename gives this name a new file and the other
//!   names keep the old contents. An atomic rename cannot do otherwise (writing the shared
//!   file in place could leave it half-written), and here atomicity wins;
//! * a **FIFO** or a **character device** (a pipe, `/dev/stdout`, `/dev/null`) is opened
//!   and written directly, as a stream: there is nothing to rename over. So is a regular
//!   file reached through `/dev/` or `/proc/` (such as `/dev/stdout` redirected to a
//!   file): that name stands for an open file, and a rename would replace some other name;
//! * anything else that is not a regular file (a directory, a block device, a socket) is
//!   refused with an error saying what it is.
//!
//! Used by every writer of the project (images, slices, `.tfn` files, camera lists).

use std::io::Write as _;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Attempts at finding an unused temporary name before giving up.
const TEMP_ATTEMPTS: u32 = 100;

/// The longest chain of symbolic links followed (Linux's own limit).
const MAX_LINKS: usize = 40;

/// Distinguishes the temporary files of concurrent writes from one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// What a write to a path goes to.
enum Target {
    /// Nothing exists there yet: a new file at this path (the end of any links).
    New(PathBuf),
    /// An existing regular file, at this path (links resolved), with its metadata.
    Regular(PathBuf, std::fs::Metadata),
    /// A FIFO, a character device, or a file named through `/dev/` or `/proc/`: written
    /// directly through the path given; `truncate` for a regular file.
    Stream {
        /// Whether to truncate when opening (a regular file behind the name).
        truncate: bool,
    },
}

/// Writes `bytes` to `path` atomically, following links and respecting what is there
/// (see the module doc).
///
/// The temporary file is `.<name>.<pid>.<n>.tmp` beside the target, created exclusively
/// (an existing file of that name is never reused or followed through a link). Errors are
/// the underlying I/O error, or one saying why the target cannot be written (`is a
/// directory`, `is a block device`, `is a socket`); callers add the file name.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    match target_of(path)? {
        Target::New(p) => replace(&p, bytes, None),
        Target::Regular(p, meta) => replace(&p, bytes, Some(&meta)),
        Target::Stream { truncate } => {
            let mut f = std::fs::OpenOptions::new()
                .write(true)
                .truncate(truncate)
                .open(path)?;
            f.write_all(bytes)?;
            f.flush()
        }
    }
}

/// An error of kind `kind` whose message is `msg`.
fn refusal(kind: std::io::ErrorKind, msg: &str) -> std::io::Error {
    std::io::Error::new(kind, msg.to_string())
}

/// Whether `path` names an open file or a device rather than a place in a file tree.
fn names_a_descriptor(path: &Path) -> bool {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    abs.starts_with("/dev") || abs.starts_with("/proc")
}

/// Decides what writing to `path` means (see [`Target`]).
fn target_of(path: &Path) -> std::io::Result<Target> {
    use std::io::ErrorKind;
    match std::fs::metadata(path) {
        Ok(m) => {
            let t = m.file_type();
            if t.is_file() {
                if names_a_descriptor(path) {
                    Ok(Target::Stream { truncate: true })
                } else {
                    Ok(Target::Regular(std::fs::canonicalize(path)?, m))
                }
            } else if t.is_fifo() || t.is_char_device() {
                Ok(Target::Stream { truncate: false })
            } else if t.is_dir() {
                Err(refusal(ErrorKind::IsADirectory, "is a directory"))
            } else if t.is_block_device() {
                Err(refusal(
                    ErrorKind::InvalidInput,
                    "is a block device, not a file to write to",
                ))
            } else if t.is_socket() {
                Err(refusal(
                    ErrorKind::InvalidInput,
                    "is a socket, not a file to write to",
                ))
            } else {
                Err(refusal(ErrorKind::InvalidInput, "is not a regular file"))
            }
        }
        Err(e) if e.kind() == ErrorKind::NotFound => Ok(Target::New(dangling_end(path)?)),
        Err(e) => Err(e),
    }
}

/// Where a path that does not resolve to anything points: itself, or, for a dangling
/// symbolic link, the missing name at the end of its chain of links.
fn dangling_end(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(refusal(
        std::io::ErrorKind::InvalidInput,
        "too many levels of symbolic links",
    ))
}

/// Writes `bytes` to a temporary file beside `path` (given the mode and owner of `old`,
/// the file it replaces, if any) and renames it over `path`.
fn replace(path: &Path, bytes: &[u8], old: Option<&std::fs::Metadata>) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"))?;
    let (tmp, mut file) = create_temp(&dir, &name.to_string_lossy())?;
    let result = (|| {
        if let Some(m) = old {
            // The owner first: changing it may clear setuid/setgid bits, which the mode
            // then restores. Only root (or the owner, for a group it is in) may change
            // them; otherwise the new file is the writer's, as with any rewrite.
            let _ = std::os::unix::fs::fchown(&file, Some(m.uid()), Some(m.gid()));
            file.set_permissions(std::fs::Permissions::from_mode(m.mode() & 0o7777))?;
        }
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    drop(file);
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
        let e = write_atomically(&dir.path().join("none/.."), b"x").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
        let e = write_atomically(Path::new("/"), b"x").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::IsADirectory);
        assert_eq!(e.to_string(), "is a directory");
    }

    #[test]
    fn a_symbolic_link_is_followed_and_stays_a_link() {
        use std::os::unix::fs::symlink;
        let dir = tempfile::tempdir().unwrap();
        let (here, there) = (dir.path().join("here"), dir.path().join("there"));
        std::fs::create_dir(&here).unwrap();
        std::fs::create_dir(&there).unwrap();
        std::fs::write(there.join("real.tif"), b"old").unwrap();
        // here/link -> ../there/real.tif (relative), and here/chain -> link.
        symlink("../there/real.tif", here.join("link")).unwrap();
        symlink("link", here.join("chain")).unwrap();
        write_atomically(&here.join("link"), b"new").unwrap();
        assert_eq!(std::fs::read(there.join("real.tif")).unwrap(), b"new");
        write_atomically(&here.join("chain"), b"newer").unwrap();
        assert_eq!(std::fs::read(there.join("real.tif")).unwrap(), b"newer");
        for l in ["link", "chain"] {
            let m = std::fs::symlink_metadata(here.join(l)).unwrap();
            assert!(m.file_type().is_symlink(), "{l} was replaced");
        }
        assert_eq!(names_in(&there), vec![std::ffi::OsString::from("real.tif")]);
        assert_eq!(names_in(&here).len(), 2);
        // A dangling link: its target is created.
        symlink("../there/new.tif", here.join("dangling")).unwrap();
        write_atomically(&here.join("dangling"), b"made").unwrap();
        assert_eq!(std::fs::read(there.join("new.tif")).unwrap(), b"made");
        assert!(std::fs::symlink_metadata(here.join("dangling"))
            .unwrap()
            .file_type()
            .is_symlink());
    }

    #[test]
    fn the_temporary_file_lies_beside_the_links_target() {
        use std::os::unix::fs::symlink;
        let dir = tempfile::tempdir().unwrap();
        let (here, there) = (dir.path().join("here"), dir.path().join("there"));
        std::fs::create_dir(&here).unwrap();
        std::fs::create_dir(&there).unwrap();
        std::fs::write(there.join("real.tif"), b"old").unwrap();
        symlink(there.join("real.tif"), here.join("link")).unwrap();
        // The link's own folder cannot take a file of that name: a folder squats on
        // every temporary name there would be, so a write needing one there fails.
        let n = COUNTER.load(Ordering::Relaxed);
        for k in n..n + TEMP_ATTEMPTS as u64 + 10 {
            let squat = format!(".link.{}.{k}.tmp", std::process::id());
            std::fs::create_dir(here.join(squat)).unwrap();
        }
        write_atomically(&here.join("link"), b"new").unwrap();
        assert_eq!(std::fs::read(there.join("real.tif")).unwrap(), b"new");
    }

    #[test]
    fn an_existing_file_keeps_its_mode() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.tfn");
        std::fs::write(&p, b"old").unwrap();
        for mode in [0o640, 0o600, 0o755, 0o2750] {
            std::fs::set_permissions(&p, std::fs::Permissions::from_mode(mode)).unwrap();
            write_atomically(&p, b"new").unwrap();
            let m = std::fs::metadata(&p).unwrap();
            assert_eq!(m.mode() & 0o7777, mode, "{mode:o} became {:o}", m.mode());
            assert_eq!(std::fs::read(&p).unwrap(), b"new");
        }
    }

    #[test]
    fn hard_links_keep_the_old_contents_under_the_other_names() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        std::fs::write(&a, b"old").unwrap();
        std::fs::hard_link(&a, &b).unwrap();
        write_atomically(&a, b"new").unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"new");
        assert_eq!(std::fs::read(&b).unwrap(), b"old");
        assert_eq!(std::fs::metadata(&b).unwrap().nlink(), 1);
    }

    #[test]
    fn fifos_and_devices_are_written_directly() {
        use std::io::Read as _;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
        // SAFETY: mkfifo(3) on a NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || {
                let mut got = Vec::new();
                std::fs::File::open(&fifo)
                    .unwrap()
                    .read_to_end(&mut got)
                    .unwrap();
                got
            })
        };
        let data: Vec<u8> = (0..200_000u32).map(|i| i as u8).collect();
        write_atomically(&fifo, &data).unwrap();
        assert_eq!(reader.join().unwrap(), data);
        assert!(std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo());
        assert_eq!(names_in(dir.path()), vec![std::ffi::OsString::from("pipe")]);
        // A character device, also through a link.
        write_atomically(Path::new("/dev/null"), b"x").unwrap();
        std::os::unix::fs::symlink("/dev/null", dir.path().join("null")).unwrap();
        write_atomically(&dir.path().join("null"), b"x").unwrap();
        assert!(std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device());
        // A full device fails, and is still a device.
        if Path::new("/dev/full").exists() {
            assert!(write_atomically(Path::new("/dev/full"), b"x").is_err());
            assert!(std::fs::metadata("/dev/full")
                .unwrap()
                .file_type()
                .is_char_device());
        }
    }

    #[test]
    fn other_special_files_are_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let sock = dir.path().join("sock");
        let _listener = std::os::unix::net::UnixListener::bind(&sock).unwrap();
        let e = write_atomically(&sock, b"x").unwrap_err();
        assert_eq!(e.to_string(), "is a socket, not a file to write to");
        assert!(std::fs::symlink_metadata(&sock)
            .unwrap()
            .file_type()
            .is_socket());
        let e = write_atomically(dir.path(), b"x").unwrap_err();
        assert_eq!(e.to_string(), "is a directory");
        assert_eq!(names_in(dir.path()), vec![std::ffi::OsString::from("sock")]);
    }
}
