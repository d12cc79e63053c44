//! The file system commands: `file` and its subcommands, `glob`, `pwd` and `cd`.

use super::encoding::posix_msg;
use super::paths::{dirname, extension, join_paths, normalize, rootname, split_path, tail};
use crate::{err, wrong_args};
use molt::{ContextID, Interp, MoltResult, Value};
use std::path::Path;

/// Implements Tcl's `file` (join tail dirname rootname extension exists isfile isdirectory
/// split normalize size delete mkdir readable writable executable mtime type).
pub fn cmd_file(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 3 {
        let usage = match argv.get(1).map(|v| v.as_str()) {
            Some("join") => "file join name ?name ...?".to_string(),
            Some(
                s @ ("tail" | "dirname" | "rootname" | "extension" | "split" | "normalize"
                | "exists" | "isfile" | "isdirectory" | "readable" | "writable" | "executable"
                | "size" | "mtime" | "type" | "pathtype"),
            ) => {
                format!("file {} name", s)
            }
            _ => "file subcommand ?arg ...?".to_string(),
        };
        return wrong_args(&usage);
    }
    let sub = argv[1].as_str();
    let a = argv[2].as_str();
    let b = |x: bool| Ok(Value::from(if x { "1" } else { "0" }));
    let one = |name: &str| -> Result<(), molt::Exception> {
        if argv.len() != 3 {
            return wrong_args(&format!("file {} name", name));
        }
        Ok(())
    };
    match sub {
        "join" => {
            let parts: Vec<&str> = argv[2..].iter().map(|v| v.as_str()).collect();
            Ok(Value::from(join_paths(&parts)))
        }
        "tail" => {
            one(sub)?;
            Ok(Value::from(tail(a)))
        }
        "dirname" => {
            one(sub)?;
            Ok(Value::from(dirname(a)))
        }
        "rootname" => {
            one(sub)?;
            Ok(Value::from(rootname(a)))
        }
        "extension" => {
            one(sub)?;
            Ok(Value::from(extension(a)))
        }
        "split" => {
            one(sub)?;
            Ok(crate::tcl_list(split_path(a).into_iter().map(Value::from).collect::<Vec<_>>()))
        }
        "normalize" => {
            one(sub)?;
            Ok(Value::from(normalize(a)))
        }
        "pathtype" => {
            // On Unix a name is absolute when it starts with `/` or with `~` (a home
            // directory); there are no volume-relative names.
            one(sub)?;
            let absolute = a.starts_with('/') || a.starts_with('~');
            Ok(Value::from(if absolute { "absolute" } else { "relative" }))
        }
        "exists" => b(Path::new(a).exists()),
        "isfile" => b(Path::new(a).is_file()),
        "isdirectory" => b(Path::new(a).is_dir()),
        "readable" => b(std::fs::File::open(a).is_ok()),
        "writable" => b(std::fs::metadata(a).map(|m| !m.permissions().readonly()).unwrap_or(false)),
        "executable" => {
            use std::os::unix::fs::PermissionsExt;
            b(std::fs::metadata(a).map(|m| m.permissions().mode() & 0o111 != 0).unwrap_or(false))
        }
        "size" => match std::fs::metadata(a) {
            Ok(m) => Ok(Value::from(m.len() as i64)),
            Err(e) => err(&format!("could not read \"{}\": {}", a, posix_msg(&e))),
        },
        "mtime" => match std::fs::metadata(a).and_then(|m| m.modified()) {
            Ok(t) => Ok(Value::from(
                t.duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs() as i64).unwrap_or(0),
            )),
            Err(e) => err(&format!("could not read \"{}\": {}", a, posix_msg(&e))),
        },
        "type" => match std::fs::symlink_metadata(a) {
            Ok(m) => Ok(Value::from(if m.is_dir() {
                "directory"
            } else if m.file_type().is_symlink() {
                "link"
            } else {
                "file"
            })),
            Err(e) => err(&format!("could not read \"{}\": {}", a, posix_msg(&e))),
        },
        "mkdir" => {
            for d in &argv[2..] {
                if let Err(e) = std::fs::create_dir_all(d.as_str()) {
                    return err(&format!("can't create directory \"{}\": {}", d.as_str(), posix_msg(&e)));
                }
            }
            Ok(Value::empty())
        }
        "delete" => {
            for d in argv[2..].iter().filter(|v| !v.as_str().starts_with('-')) {
                let p = Path::new(d.as_str());
                let _ = if p.is_dir() { std::fs::remove_dir_all(p) } else { std::fs::remove_file(p) };
            }
            Ok(Value::empty())
        }
        _ => err(&format!(
            "unknown or ambiguous subcommand \"{}\": must be atime, attributes, channels, copy, delete, dirname, executable, exists, extension, isdirectory, isfile, join, link, lstat, mkdir, mtime, nativename, normalize, owned, pathtype, readable, readlink, rename, rootname, separator, size, split, stat, system, tail, tempfile, type, volumes, or writable",
            sub
        )),
    }
}

/// Implements Tcl's `glob ?-nocomplain? ?-directory dir? ?-path pathPrefix? ?-tails?
/// ?-types t? ?--? pattern ?pattern ...?`.
///
/// `-path p` searches for names that start with `p` (its characters taken literally) and
/// go on as the pattern says; `-tails` returns the names relative to the `-directory`, or
/// to the folder of the `-path` prefix.
pub fn cmd_glob(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let mut i = 1;
    let mut nocomplain = false;
    let mut tails = false;
    let mut path_prefix: Option<String> = None;
    let mut dir: Option<String> = None;
    let mut types_d = false;
    let mut types_f = false;
    while i < argv.len() && argv[i].as_str().starts_with('-') {
        match argv[i].as_str() {
            "-nocomplain" => nocomplain = true,
            "-tails" => tails = true,
            "-path" => {
                i += 1;
                path_prefix = argv.get(i).map(|v| v.as_str().to_string());
            }
            "-directory" => {
                i += 1;
                dir = argv.get(i).map(|v| v.as_str().to_string());
            }
            "-types" => {
                i += 1;
                let t = argv.get(i).map(|v| v.as_str()).unwrap_or("");
                types_d = t.contains('d');
                types_f = t.contains('f');
            }
            "--" => {
                i += 1;
                break;
            }
            _ => {}
        }
        i += 1;
    }
    if dir.is_some() && path_prefix.is_some() {
        // (Tcl 8.6's own wording.)
        return err("\"-path\" cannot be used with \"-dictionary\"");
    }
    if tails && dir.is_none() && path_prefix.is_none() {
        return err("\"-tails\" must be used with either \"-directory\" or \"-path\"");
    }
    // `-path`: the folder of the prefix is searched, for names starting with the rest of
    // it (escaped: its characters are no wildcards).
    let mut literal = String::new();
    if let Some(p) = &path_prefix {
        if p.ends_with('/') {
            dir = Some(p.clone());
        } else {
            let d = dirname(p);
            for c in tail(p).chars() {
                if matches!(c, '*' | '?' | '[' | ']' | '\\') {
                    literal.push('\\');
                }
                literal.push(c);
            }
            dir = Some(d);
        }
    }
    // What `-tails` takes off the front of each name: the folder and a separator.
    let strip = dir.as_ref().map(|d| {
        let joined = join_paths(&[d, "x"]);
        joined[..joined.len() - 1].to_string()
    });
    let mut out = Vec::new();
    for pat in &argv[i..] {
        let pattern = format!("{literal}{}", pat.as_str());
        let full = match &dir {
            Some(d) => join_paths(&[d, &pattern]),
            None => pattern.clone(),
        };
        let comps = split_path(&full);
        let mut cur: Vec<String> = vec![String::new()];
        for comp in comps {
            let mut next = Vec::new();
            for base in &cur {
                if comp == "/" {
                    next.push("/".to_string());
                    continue;
                }
                if !comp.contains(['*', '?', '[']) {
                    next.push(if base.is_empty() {
                        comp.clone()
                    } else {
                        join_paths(&[base, &comp])
                    });
                    continue;
                }
                let d = if base.is_empty() {
                    ".".to_string()
                } else {
                    base.clone()
                };
                if let Ok(rd) = std::fs::read_dir(&d) {
                    let mut names: Vec<String> = rd
                        .filter_map(|e| e.ok())
                        .map(|e| e.file_name().to_string_lossy().to_string())
                        .collect();
                    names.sort();
                    for n in names {
                        if n.starts_with('.') && !comp.starts_with('.') {
                            continue;
                        }
                        if crate::strings::glob_match(&comp, &n, false) {
                            next.push(if base.is_empty() {
                                n
                            } else {
                                join_paths(&[base, &n])
                            });
                        }
                    }
                }
            }
            cur = next;
        }
        for p in cur {
            let path = Path::new(&p);
            if !path.exists() {
                continue;
            }
            if (types_d && !path.is_dir()) || (types_f && !path.is_file()) {
                continue;
            }
            let name = match (&strip, tails) {
                (Some(s), true) => p.strip_prefix(s.as_str()).unwrap_or(&p).to_string(),
                _ => p,
            };
            out.push(Value::from(name));
        }
    }
    if out.is_empty() && !nocomplain {
        let pats: Vec<&str> = argv[i..].iter().map(|v| v.as_str()).collect();
        return err(&format!(
            "no files matched glob pattern{} \"{}\"",
            if pats.len() == 1 { "" } else { "s" },
            pats.join(" ")
        ));
    }
    Ok(crate::tcl_list(out))
}

/// Formats epoch seconds in UTC with `clock format` codes (see [`crate::clock`]).
pub fn clock_format(secs: i64, fmt: &str) -> String {
    crate::clock::format_time(secs, fmt, &crate::clock::Zone::Fixed(0, "UTC".into()))
}

/// Implements Tcl's `pwd`.
pub fn cmd_pwd(_: &mut Interp, _: ContextID, _argv: &[Value]) -> MoltResult {
    Ok(Value::from(
        std::env::current_dir()
            .map(|d| d.display().to_string())
            .unwrap_or_default(),
    ))
}

/// Implements Tcl's `cd ?dirName?`.
pub fn cmd_cd(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let d = argv
        .get(1)
        .map(|v| v.as_str().to_string())
        .unwrap_or_else(|| std::env::var("HOME").unwrap_or_default());
    match std::env::set_current_dir(&d) {
        Ok(_) => Ok(Value::empty()),
        Err(e) => err(&format!(
            "couldn't change working directory to \"{}\": {}",
            d,
            posix_msg(&e)
        )),
    }
}
