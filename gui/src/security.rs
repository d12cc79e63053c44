//! The GUI's three guards: the access token, the same-origin rule, and paths confined to
//! the `--root` folder.

use std::path::{Component, Path, PathBuf};

/// Why a request was refused.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum Refusal {
    /// No token, or the wrong one (HTTP 403).
    #[error("forbidden: missing or wrong token")]
    Token,
    /// The request came from another origin (HTTP 403).
    #[error("forbidden: cross-origin request")]
    CrossOrigin,
    /// A path outside the root, or one that cannot be used (HTTP 400).
    #[error("{0}")]
    Path(String),
}

/// A fresh access token: 128 random bits from the operating system, as 32 hex digits.
pub fn new_token() -> std::io::Result<String> {
    let mut bytes = [0u8; 16];
    getrandom::fill(&mut bytes).map_err(|e| std::io::Error::other(e.to_string()))?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

/// Compares two tokens in time independent of where they differ.
pub fn token_matches(given: &str, token: &str) -> bool {
    given.len() == token.len()
        && given
            .bytes()
            .zip(token.bytes())
            .fold(0u8, |acc, (a, b)| acc | (a ^ b))
            == 0
}

/// The token of a request: the `token` query parameter, else the `X-VFleet-Token`
/// header.
pub fn request_token<'a>(query: &'a str, header: Option<&'a str>) -> Option<&'a str> {
    query
        .split('&')
        .find_map(|kv| kv.strip_prefix("token="))
        .or(header)
}

/// The same-origin rule. A browser names the page a request comes from in `Origin`
/// (every cross-origin request, and same-origin POSTs) and, in current browsers,
/// `Sec-Fetch-Site`. A request is refused when `Origin` is present and is not
/// `http://HOST` for the `Host` it was sent to, or when `Sec-Fetch-Site` says
/// `cross-site` or `same-site`. Requests with neither header (curl, scripts holding the
/// token) pass: the token guards them.
pub fn same_origin(
    host: Option<&str>,
    origin: Option<&str>,
    fetch_site: Option<&str>,
) -> Result<(), Refusal> {
    if matches!(fetch_site, Some("cross-site") | Some("same-site")) {
        return Err(Refusal::CrossOrigin);
    }
    if let Some(origin) = origin {
        let own = host.map(|h| format!("http://{h}"));
        if own.as_deref() != Some(origin) {
            return Err(Refusal::CrossOrigin);
        }
    }
    Ok(())
}

/// The `--root` folder, canonical, and the check that keeps every path inside it.
#[derive(Clone, Debug)]
pub struct Root {
    canonical: PathBuf,
}

impl Root {
    /// The root at `dir` (must be an existing folder).
    pub fn new(dir: &Path) -> std::io::Result<Self> {
        let canonical = dir.canonicalize()?;
        if !canonical.is_dir() {
            return Err(std::io::Error::other(format!(
                "{} is not a folder",
                dir.display()
            )));
        }
        Ok(Root { canonical })
    }

    /// The root's absolute, canonical path.
    pub fn path(&self) -> &Path {
        &self.canonical
    }

    /// The absolute path of `rel`, a path relative to the root as the page sends it
    /// (`/` separated; `.` or empty is the root itself). Refused: absolute paths, `..`,
    /// and anything whose canonical form lies outside the root — for a path that does not
    /// exist yet (a file to write), its folder must exist and lie inside, and the name
    /// must not be a dangling symbolic link.
    pub fn resolve(&self, rel: &str) -> Result<PathBuf, Refusal> {
        let refuse = |why: &str| Refusal::Path(format!("path \"{rel}\" refused: {why}"));
        if rel.contains('\0') {
            return Err(refuse("it contains a NUL byte"));
        }
        let p = Path::new(rel);
        let mut joined = self.canonical.clone();
        for c in p.components() {
            match c {
                Component::Normal(n) => joined.push(n),
                Component::CurDir => {}
                Component::ParentDir => return Err(refuse("\"..\" is not allowed")),
                Component::RootDir | Component::Prefix(_) => {
                    return Err(refuse(
                        "absolute paths are not allowed; give it relative to the root",
                    ))
                }
            }
        }
        let inside = |q: &Path| q.starts_with(&self.canonical);
        match joined.canonicalize() {
            Ok(c) if inside(&c) => Ok(c),
            Ok(_) => Err(refuse("it leads outside the root")),
            Err(_) => {
                if joined.symlink_metadata().is_ok() {
                    return Err(refuse("it is a dangling symbolic link"));
                }
                let (Some(parent), Some(name)) = (joined.parent(), joined.file_name()) else {
                    return Err(refuse("no such file or folder"));
                };
                match parent.canonicalize() {
                    Ok(c) if inside(&c) => Ok(c.join(name)),
                    Ok(_) => Err(refuse("it leads outside the root")),
                    Err(_) => Err(refuse("its folder does not exist")),
                }
            }
        }
    }

    /// The path of `abs` relative to the root, `/` separated (`.` for the root).
    pub fn relative(&self, abs: &Path) -> Option<String> {
        let rel = abs.strip_prefix(&self.canonical).ok()?;
        let s = rel.to_string_lossy().replace('\\', "/");
        Some(if s.is_empty() { ".".into() } else { s })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_are_random_hex_and_compared_whole() {
        let a = new_token().unwrap();
        let b = new_token().unwrap();
        assert_eq!(a.len(), 32);
        assert!(a.bytes().all(|c| c.is_ascii_hexdigit()));
        assert_ne!(a, b);
        assert!(token_matches(&a, &a.clone()));
        assert!(!token_matches(&a, &b));
        assert!(!token_matches(&a[..31], &a));
        assert_eq!(request_token("x=1&token=abc", None), Some("abc"));
        assert_eq!(request_token("", Some("h")), Some("h"));
        assert_eq!(request_token("", None), None);
    }

    #[test]
    fn origins() {
        let host = Some("127.0.0.1:8642");
        assert!(same_origin(host, None, None).is_ok());
        assert!(same_origin(host, Some("http://127.0.0.1:8642"), Some("same-origin")).is_ok());
        assert!(same_origin(host, None, Some("none")).is_ok());
        assert_eq!(
            same_origin(host, Some("http://evil.example"), None),
            Err(Refusal::CrossOrigin)
        );
        assert_eq!(
            same_origin(host, None, Some("cross-site")),
            Err(Refusal::CrossOrigin)
        );
        assert_eq!(
            same_origin(None, Some("http://127.0.0.1:8642"), None),
            Err(Refusal::CrossOrigin)
        );
    }

    #[test]
    fn paths_stay_inside_the_root() {
        let dir = tempfile::tempdir().unwrap();
        let root_dir = dir.path().join("root");
        std::fs::create_dir_all(root_dir.join("sub")).unwrap();
        std::fs::write(root_dir.join("sub/a.hdf"), b"x").unwrap();
        std::fs::write(dir.path().join("secret"), b"s").unwrap();
        std::os::unix::fs::symlink(dir.path().join("secret"), root_dir.join("escape")).unwrap();
        std::os::unix::fs::symlink(root_dir.join("sub/a.hdf"), root_dir.join("inner")).unwrap();
        std::os::unix::fs::symlink(dir.path().join("nothing"), root_dir.join("dangling")).unwrap();
        let root = Root::new(&root_dir).unwrap();
        let canon = root.path().to_path_buf();
        assert_eq!(root.resolve("sub/a.hdf").unwrap(), canon.join("sub/a.hdf"));
        assert_eq!(root.resolve(".").unwrap(), canon);
        assert_eq!(root.resolve("").unwrap(), canon);
        assert_eq!(root.resolve("inner").unwrap(), canon.join("sub/a.hdf"));
        assert_eq!(
            root.resolve("sub/new.tiff").unwrap(),
            canon.join("sub/new.tiff")
        );
        for bad in [
            "../secret",
            "sub/../../secret",
            "/etc/passwd",
            "escape",
            "dangling",
            "nodir/x.tiff",
            "a\0b",
        ] {
            assert!(
                matches!(root.resolve(bad), Err(Refusal::Path(_))),
                "{bad} was accepted"
            );
        }
        assert_eq!(
            root.relative(&canon.join("sub/a.hdf")).unwrap(),
            "sub/a.hdf"
        );
        assert_eq!(root.relative(&canon).unwrap(), ".");
    }
}
