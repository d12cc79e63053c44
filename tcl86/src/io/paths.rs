//! Path strings: splitting, joining, `dirname`/`tail`/`extension`/`rootname`,
//! normalisation, and `~` as the home directory.

/// Splits a path into Tcl `file split` components.
pub fn split_path(p: &str) -> Vec<String> {
    let mut out = Vec::new();
    if p.starts_with('/') {
        out.push("/".to_string());
    }
    for part in p.split('/') {
        if !part.is_empty() {
            out.push(part.to_string());
        }
    }
    out
}

/// Joins path components as `file join` does.
pub fn join_paths(parts: &[&str]) -> String {
    let mut out = String::new();
    for p in parts {
        for comp in split_path(p) {
            if comp == "/" {
                out = "/".into();
            } else {
                if !out.is_empty() && !out.ends_with('/') {
                    out.push('/');
                }
                out.push_str(&comp);
            }
        }
    }
    out
}

pub(super) fn dirname(p: &str) -> String {
    let parts = split_path(p);
    if parts.len() <= 1 {
        return if p.starts_with('/') {
            "/".into()
        } else {
            ".".into()
        };
    }
    let refs: Vec<&str> = parts[..parts.len() - 1]
        .iter()
        .map(|s| s.as_str())
        .collect();
    join_paths(&refs)
}

pub(super) fn tail(p: &str) -> String {
    let parts = split_path(p);
    match parts.last() {
        Some(l) if l != "/" => l.clone(),
        _ => String::new(),
    }
}

pub(super) fn extension(p: &str) -> String {
    let t = tail(p);
    match t.rfind('.') {
        Some(i) if i > 0 || t.len() > 1 => {
            if i == 0 {
                return String::new();
            }
            t[i..].to_string()
        }
        _ => String::new(),
    }
}

pub(super) fn rootname(p: &str) -> String {
    let e = extension(p);
    p[..p.len() - e.len()].to_string()
}

pub(super) fn normalize(p: &str) -> String {
    let abs = if p.starts_with('/') {
        p.to_string()
    } else {
        let cwd = std::env::current_dir()
            .map(|d| d.display().to_string())
            .unwrap_or_default();
        format!("{}/{}", cwd, p)
    };
    let mut stack: Vec<String> = Vec::new();
    for c in abs.split('/') {
        match c {
            "" | "." => {}
            ".." => {
                stack.pop();
            }
            x => stack.push(x.to_string()),
        }
    }
    format!("/{}", stack.join("/"))
}

/// A file name with a leading `~` or `~/` replaced by `$HOME`, as tclsh 8.6 reads file
/// names (`~user` forms are left as they are).
pub fn home_path(word: &str) -> String {
    expand_tilde(word, std::env::var("HOME").ok().as_deref())
}

/// [`home_path`] with the home directory given.
pub fn expand_tilde(word: &str, home: Option<&str>) -> String {
    match (word.strip_prefix('~'), home) {
        (Some(rest), Some(home)) if rest.is_empty() || rest.starts_with('/') => {
            format!("{}{rest}", home.trim_end_matches('/'))
        }
        _ => word.to_string(),
    }
}

#[cfg(test)]
mod path_tests {
    fn run(script: &str) -> String {
        crate::run_for_test(script)
    }

    /// `file pathtype` and `glob -tails`, as tclsh 8.6.13 answers them.
    #[test]
    fn pathtype_and_glob_tails_match_tclsh() {
        let types = run("lmap p {/ a/b ~ ~u/x {} //s/x C:/x} {file pathtype $p}");
        assert_eq!(
            types,
            "absolute relative absolute absolute relative absolute relative"
        );
        assert_eq!(
            run("file pathtype"),
            "ERR wrong # args: should be \"file pathtype name\""
        );
        assert_eq!(
            run("glob -tails *.txt"),
            "ERR \"-tails\" must be used with either \"-directory\" or \"-path\""
        );
        let dir = std::env::temp_dir().join(format!("tcl86-glob-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        for f in ["a.txt", "b.dat", "sub/c.txt"] {
            std::fs::write(dir.join(f), "").unwrap();
        }
        let d = dir.display();
        assert_eq!(
            run(&format!("lsort [glob -tails -directory {d} *]")),
            "a.txt b.dat sub"
        );
        assert_eq!(
            run(&format!("glob -tails -directory {d} sub/*")),
            "sub/c.txt"
        );
        assert_eq!(run(&format!("glob -tails -path {d}/a *")), "a.txt");
        assert_eq!(run(&format!("glob -path {d}/a *")), format!("{d}/a.txt"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[cfg(test)]
mod home_tests {
    use super::expand_tilde;

    #[test]
    fn a_leading_tilde_is_the_home_directory() {
        let h = Some("/home/u");
        assert_eq!(expand_tilde("~/v.h5", h), "/home/u/v.h5");
        assert_eq!(expand_tilde("~", h), "/home/u");
        assert_eq!(expand_tilde("~/a", Some("/home/u/")), "/home/u/a");
        assert_eq!(expand_tilde("~other/a", h), "~other/a");
        assert_eq!(expand_tilde("a/~/b", h), "a/~/b");
        assert_eq!(expand_tilde("~/a", None), "~/a");
    }
}
