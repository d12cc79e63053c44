//! I/O and OS commands: `puts open close gets read eof flush file glob pwd cd`.

use super::{err, wrong_args};
use molt::{ContextID, Interp, MoltResult, Value};
use std::cell::RefCell;
use std::collections::HashMap;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;

enum Chan {
    Reader {
        /// The file's characters (decoded from `raw`), read from `pos` on.
        data: Vec<char>,
        pos: usize,
        eof: bool,
        /// The file's bytes (for `tell`, `seek` and binary translation).
        raw: Vec<u8>,
    },
    Writer(std::io::BufWriter<std::fs::File>),
}

#[derive(Default)]
struct Chans {
    map: HashMap<String, Chan>,
    next: usize,
    /// Channels configured `-translation binary` (or `-encoding binary`).
    binary: std::collections::HashSet<String>,
    /// Writers opened for reading too (`r+`, `w+`, `a+`, `RDWR`).
    readable: std::collections::HashSet<String>,
    /// Read-write channels whose last read reached the end of the file.
    at_eof: std::collections::HashSet<String>,
}

thread_local! {
    static CHANS: RefCell<Chans> = RefCell::new(Chans { map: HashMap::new(), next: 3, ..Default::default() });
}

/// Decodes a script's bytes as tclsh 8.6 does in a UTF-8 system encoding: valid UTF-8 as
/// such, and each byte that is not part of a valid sequence as the Latin-1 character of
/// that byte. A legacy Latin-1 file (`360°` written as the byte `0xB0`) so reads as
/// Latin-1, and a UTF-8 file as UTF-8.
pub fn decode_system(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len());
    let mut rest = bytes;
    loop {
        match std::str::from_utf8(rest) {
            Ok(s) => {
                out.push_str(s);
                return out;
            }
            Err(e) => {
                let (good, bad) = rest.split_at(e.valid_up_to());
                // The bytes before `valid_up_to` are valid UTF-8.
                out.push_str(std::str::from_utf8(good).unwrap_or_default());
                // The offending bytes (all that is left, for a sequence cut short at the
                // end), one Latin-1 character each.
                let n = e.error_len().unwrap_or(bad.len());
                out.extend(bad[..n].iter().map(|&b| char::from(b)));
                rest = &bad[n..];
            }
        }
    }
}

/// Decodes `bytes` in the Tcl encoding `name` (`utf-8`, as [`decode_system`], or
/// `iso8859-1`); `None` for another name.
pub fn decode_in(name: &str, bytes: &[u8]) -> Option<String> {
    match name {
        "utf-8" => Some(decode_system(bytes)),
        "iso8859-1" => Some(bytes.iter().map(|&b| char::from(b)).collect()),
        _ => None,
    }
}

/// Reads a script file as tclsh does ([`decode_system`]): a file that is not valid UTF-8
/// is read, not refused.
pub fn read_script_file(path: impl AsRef<Path>) -> std::io::Result<String> {
    Ok(decode_system(&std::fs::read(path)?))
}

/// The POSIX-style message Tcl uses for an I/O error.
pub fn posix_msg(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file or directory".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        std::io::ErrorKind::AlreadyExists => "file already exists".into(),
        _ => {
            let s = e.to_string();
            let s = s.split(" (os error").next().unwrap_or("").to_string();
            s.to_lowercase()
        }
    }
}

/// Flushes stdout, stderr and every open file channel.
pub fn flush_all() {
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    CHANS.with(|c| {
        for ch in c.borrow_mut().map.values_mut() {
            if let Chan::Writer(w) = ch {
                let _ = w.flush();
            }
        }
    });
}

fn no_channel(name: &str) -> MoltResult {
    err(&format!("can not find channel named \"{}\"", name))
}

/// Implements Tcl's `puts ?-nonewline? ?channelId? string`.
pub fn cmd_puts(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let mut args = &argv[1..];
    let mut newline = true;
    if !args.is_empty() && args[0].as_str() == "-nonewline" && args.len() > 1 {
        newline = false;
        args = &args[1..];
    }
    let (chan, text) = match args.len() {
        1 => ("stdout", args[0].as_str()),
        2 => (args[0].as_str(), args[1].as_str()),
        _ => return wrong_args("puts ?-nonewline? ?channelId? string"),
    };
    let mut s = text.to_string();
    if newline {
        s.push('\n');
    }
    match chan {
        "stdout" if CHANS.with(|c| c.borrow().binary.contains("stdout")) => {
            let bytes: Vec<u8> = s.chars().map(|ch| ch as u32 as u8).collect();
            let _ = std::io::stdout().lock().write_all(&bytes);
        }
        "stdout" => {
            let mut o = std::io::stdout().lock();
            let _ = o.write_all(s.as_bytes());
        }
        "stderr" => {
            let _ = std::io::stdout().flush();
            let _ = std::io::stderr().write_all(s.as_bytes());
        }
        name => {
            let r = CHANS.with(|c| {
                let mut c = c.borrow_mut();
                let bin = c.binary.contains(name);
                match c.map.get_mut(name) {
                    Some(Chan::Writer(w)) if bin => {
                        // A binary channel writes each character's low byte.
                        let bytes: Vec<u8> = s.chars().map(|ch| ch as u32 as u8).collect();
                        Some(w.write_all(&bytes).is_ok())
                    }
                    Some(Chan::Writer(w)) => Some(w.write_all(s.as_bytes()).is_ok()),
                    Some(Chan::Reader { .. }) => Some(false),
                    None => None,
                }
            });
            match r {
                None => return no_channel(name),
                Some(false) => {
                    return err(&format!("channel \"{}\" wasn't opened for writing", name))
                }
                Some(true) => {}
            }
        }
    }
    Ok(Value::empty())
}

/// An `open` access mode.
#[derive(Default)]
struct Access {
    read: bool,
    write: bool,
    append: bool,
    create: bool,
    truncate: bool,
    excl: bool,
    binary: bool,
}

/// Parses `r w a r+ w+ a+` (each with an optional `b`) or a list of POSIX flags.
fn parse_access(mode: &str) -> Result<Access, String> {
    let mut m = Access::default();
    let simple: String = mode.chars().filter(|&c| c != 'b').collect();
    if mode.len() <= 3 && mode.chars().filter(|&c| c == 'b').count() <= 1 {
        let (base, plus) = match simple.as_str() {
            "r" => ('r', false),
            "r+" => ('r', true),
            "w" => ('w', false),
            "w+" => ('w', true),
            "a" => ('a', false),
            "a+" => ('a', true),
            _ => return Err(format!("illegal access mode \"{}\"", mode)),
        };
        m.binary = mode.contains('b');
        match base {
            'r' => {
                m.read = true;
                m.write = plus;
            }
            'w' => {
                m.write = true;
                m.read = plus;
                m.create = true;
                m.truncate = true;
            }
            _ => {
                m.write = true;
                m.read = plus;
                m.create = true;
                m.append = true;
            }
        }
        return Ok(m);
    }
    let mut base = false;
    for flag in mode.split_whitespace() {
        match flag {
            "RDONLY" => {
                m.read = true;
                base = true;
            }
            "WRONLY" => {
                m.write = true;
                base = true;
            }
            "RDWR" => {
                m.read = true;
                m.write = true;
                base = true;
            }
            "APPEND" => m.append = true,
            "BINARY" => m.binary = true,
            "CREAT" => m.create = true,
            "EXCL" => m.excl = true,
            "TRUNC" => m.truncate = true,
            "NOCTTY" | "NONBLOCK" => {}
            o => {
                return Err(format!(
                    "invalid access mode \"{}\": must be RDONLY, WRONLY, RDWR, APPEND, BINARY, CREAT, EXCL, NOCTTY, NONBLOCK, or TRUNC",
                    o
                ))
            }
        }
    }
    if !base {
        return Err("access mode must include either RDONLY, WRONLY, or RDWR".into());
    }
    if m.append {
        m.write = true;
    }
    Ok(m)
}

/// Reads from a read-write channel (a writer opened for reading too): a line without its
/// newline when `line`, else up to `n` characters (all when `None`). Returns the text and
/// whether the end of the file was reached; `None` if `name` is no such channel.
fn rw_read(name: &str, line: bool, n: Option<usize>) -> Option<(String, bool)> {
    CHANS.with(|c| {
        let mut c = c.borrow_mut();
        if !c.readable.contains(name) {
            return None;
        }
        let bin = c.binary.contains(name);
        let Some(Chan::Writer(w)) = c.map.get_mut(name) else {
            return None;
        };
        let _ = w.flush();
        let f = w.get_mut();
        let mut bytes = Vec::new();
        let mut eof = false;
        let mut chars = 0;
        let mut b = [0u8; 1];
        let mut next = |f: &mut std::fs::File| -> Option<u8> {
            match f.read(&mut b) {
                Ok(1) => Some(b[0]),
                _ => None,
            }
        };
        while n.is_none_or(|n| chars < n) {
            let Some(byte) = next(f) else {
                eof = true;
                break;
            };
            if line && byte == b'\n' {
                break;
            }
            bytes.push(byte);
            chars += 1;
            if !bin && byte >= 0xC0 {
                // The rest of a UTF-8 sequence belongs to the same character.
                let more = if byte >= 0xF0 {
                    3
                } else if byte >= 0xE0 {
                    2
                } else {
                    1
                };
                for _ in 0..more {
                    match next(f) {
                        Some(x) => bytes.push(x),
                        None => break,
                    }
                }
            }
        }
        if eof {
            c.at_eof.insert(name.to_string());
        } else {
            c.at_eof.remove(name);
        }
        let text = if bin {
            bytes.iter().map(|&b| b as char).collect()
        } else {
            String::from_utf8_lossy(&bytes).into_owned()
        };
        Some((text, eof))
    })
}

/// Implements Tcl's `open fileName ?access? ?permissions?`: modes `r w a r+ w+ a+` with
/// an optional `b` (binary), or a list of POSIX flags (`RDWR CREAT TRUNC BINARY` ...).
pub fn cmd_open(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 || argv.len() > 4 {
        return wrong_args("open fileName ?access? ?permissions?");
    }
    let path = argv[1].as_str();
    let mode = argv.get(2).map(|v| v.as_str()).unwrap_or("r");
    let m = match parse_access(mode) {
        Ok(m) => m,
        Err(e) => return err(&e),
    };
    let mut o = std::fs::OpenOptions::new();
    o.read(m.read)
        .write(m.write && !m.append)
        .append(m.append)
        .create(m.create)
        .truncate(m.truncate);
    if m.excl {
        o.create_new(true);
    }
    let reading = m.read && !m.write;
    let f = match o.open(path) {
        Ok(f) => f,
        Err(e) => return err(&format!("couldn't open \"{}\": {}", path, posix_msg(&e))),
    };
    let name = CHANS.with(|c| {
        let mut c = c.borrow_mut();
        // Tcl names a file channel after its descriptor: the lowest one free (from 3).
        let mut n = 3;
        while c.map.contains_key(&format!("file{}", n)) {
            n += 1;
        }
        let name = format!("file{}", n);
        c.next = n + 1;
        let ch = if reading {
            let mut bytes = Vec::new();
            let _ = BufReader::new(f).read_to_end(&mut bytes);
            let text = String::from_utf8_lossy(&bytes);
            Chan::Reader {
                data: text.chars().collect(),
                pos: 0,
                eof: false,
                raw: bytes,
            }
        } else {
            Chan::Writer(std::io::BufWriter::new(f))
        };
        if m.read && m.write {
            c.readable.insert(name.clone());
        }
        if m.binary {
            c.binary.insert(name.clone());
        }
        c.map.insert(name.clone(), ch);
        name
    });
    Ok(Value::from(name))
}

/// Implements Tcl's `close channelId`.
pub fn cmd_close(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 2 {
        return wrong_args("close channelId ?direction?");
    }
    let name = argv[1].as_str();
    match CHANS.with(|c| c.borrow_mut().map.remove(name)) {
        Some(Chan::Writer(mut w)) => {
            CHANS.with(|c| {
                let mut c = c.borrow_mut();
                c.binary.remove(name);
                c.readable.remove(name);
                c.at_eof.remove(name);
            });
            let _ = w.flush();
            Ok(Value::empty())
        }
        Some(_) => {
            CHANS.with(|c| {
                let mut c = c.borrow_mut();
                c.binary.remove(name);
                c.readable.remove(name);
                c.at_eof.remove(name);
            });
            Ok(Value::empty())
        }
        None if name == "stdout" || name == "stderr" || name == "stdin" => Ok(Value::empty()),
        None => no_channel(name),
    }
}

fn read_line(name: &str) -> Result<Option<String>, molt::Exception> {
    if name == "stdin" {
        let mut s = String::new();
        let n = std::io::stdin().lock().read_line(&mut s).unwrap_or(0);
        if n == 0 {
            STDIN_EOF.with(|e| e.set(true));
            return Ok(None);
        }
        if s.ends_with('\n') {
            s.pop();
        }
        return Ok(Some(s));
    }
    if let Some((text, eof)) = rw_read(name, true, None) {
        return Ok(if eof && text.is_empty() {
            None
        } else {
            Some(text)
        });
    }
    let r = CHANS.with(|c| match c.borrow_mut().map.get_mut(name) {
        Some(Chan::Reader { data, pos, eof, .. }) => {
            if *pos >= data.len() {
                *eof = true;
                return Some(Ok(None));
            }
            let rest = &data[*pos..];
            match rest.iter().position(|&ch| ch == '\n') {
                Some(k) => {
                    let line: String = rest[..k].iter().collect();
                    *pos += k + 1;
                    Some(Ok(Some(line)))
                }
                None => {
                    let line: String = rest.iter().collect();
                    *pos = data.len();
                    *eof = true;
                    Some(Ok(Some(line)))
                }
            }
        }
        Some(Chan::Writer(_)) => Some(Err(())),
        _ => None,
    });
    match r {
        Some(Ok(v)) => Ok(v),
        Some(Err(())) => err(&format!("channel \"{}\" wasn't opened for reading", name)),
        None => err(&format!("can not find channel named \"{}\"", name)),
    }
}

thread_local! {
    static STDIN_EOF: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Implements Tcl's `gets channelId ?varName?`.
pub fn cmd_gets(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 || argv.len() > 3 {
        return wrong_args("gets channelId ?varName?");
    }
    let line = read_line(argv[1].as_str())?;
    if argv.len() == 3 {
        let n = line
            .as_ref()
            .map(|l| l.chars().count() as i64)
            .unwrap_or(-1);
        interp.set_var(&argv[2], Value::from(line.unwrap_or_default()))?;
        Ok(Value::from(n))
    } else {
        Ok(Value::from(line.unwrap_or_default()))
    }
}

/// Implements Tcl's `read ?-nonewline? channelId ?numChars?`.
pub fn cmd_read(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let mut args = &argv[1..];
    let mut nonl = false;
    if !args.is_empty() && args[0].as_str() == "-nonewline" {
        nonl = true;
        args = &args[1..];
    }
    if args.is_empty() || args.len() > 2 {
        return err("wrong # args: should be \"read channelId ?numChars?\" or \"read ?-nonewline? channelId\"");
    }
    let name = args[0].as_str();
    let limit = args
        .get(1)
        .and_then(|v| super::num::parse_int(v.as_str()))
        .map(|n| n as usize);
    let mut s = String::new();
    if name == "stdin" {
        let _ = std::io::stdin().lock().read_to_string(&mut s);
        STDIN_EOF.with(|e| e.set(true));
    } else if let Some((text, _)) = rw_read(name, false, limit) {
        s = text;
    } else {
        let ok = CHANS.with(|c| match c.borrow_mut().map.get_mut(name) {
            Some(Chan::Reader { data, pos, eof, .. }) => {
                let avail = data.len() - *pos;
                let n = limit.unwrap_or(avail).min(avail);
                s = data[*pos..*pos + n].iter().collect();
                *pos += n;
                if limit.is_none()
                    || n < limit.unwrap_or(0)
                    || *pos >= data.len() && limit.is_none()
                {
                    *eof = true;
                }
                true
            }
            _ => false,
        });
        if !ok {
            return no_channel(name);
        }
    }
    if nonl && s.ends_with('\n') {
        s.pop();
    }
    Ok(Value::from(s))
}

/// Implements Tcl's `eof channelId`.
pub fn cmd_eof(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 2 {
        return wrong_args("eof channelId");
    }
    let name = argv[1].as_str();
    if name == "stdin" {
        return Ok(Value::from(if STDIN_EOF.with(|e| e.get()) {
            "1"
        } else {
            "0"
        }));
    }
    let r = CHANS.with(|c| match c.borrow().map.get(name) {
        Some(Chan::Reader { eof, .. }) => Some(*eof),
        Some(_) => Some(c.borrow().at_eof.contains(name)),
        None => None,
    });
    match r {
        Some(e) => Ok(Value::from(if e { "1" } else { "0" })),
        None => no_channel(name),
    }
}

/// Implements Tcl's `flush channelId`.
pub fn cmd_flush(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 2 {
        return wrong_args("flush channelId");
    }
    match argv[1].as_str() {
        "stdout" => {
            let _ = std::io::stdout().flush();
        }
        "stderr" => {}
        name => {
            let found = CHANS.with(|c| match c.borrow_mut().map.get_mut(name) {
                Some(Chan::Writer(w)) => {
                    let _ = w.flush();
                    true
                }
                Some(_) => true,
                None => false,
            });
            if !found {
                return no_channel(name);
            }
        }
    }
    Ok(Value::empty())
}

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

fn dirname(p: &str) -> String {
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

fn tail(p: &str) -> String {
    let parts = split_path(p);
    match parts.last() {
        Some(l) if l != "/" => l.clone(),
        _ => String::new(),
    }
}

fn extension(p: &str) -> String {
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

fn rootname(p: &str) -> String {
    let e = extension(p);
    p[..p.len() - e.len()].to_string()
}

fn normalize(p: &str) -> String {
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
            Ok(super::tcl_list(split_path(a).into_iter().map(Value::from).collect::<Vec<_>>()))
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
                        if super::strings::glob_match(&comp, &n, false) {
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
    Ok(super::tcl_list(out))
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

/// Implements Tcl's `fconfigure channelId ?option value ...?`: `-translation binary` and
/// `-encoding binary` make a file channel read and write bytes as characters U+0000-U+00FF
/// (other values turn that off); other options are accepted and ignored, and a query
/// returns an empty list.
pub fn cmd_fconfigure(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("fconfigure channelId ?-option value ...?");
    }
    let name = argv[1].as_str();
    if argv.len() == 3 {
        // A query: `-translation` and `-encoding` as Tcl reports them.
        let (kind, bin) = CHANS.with(|c| {
            let c = c.borrow();
            let kind = match c.map.get(name) {
                Some(Chan::Reader { .. }) => Some((true, false)),
                Some(Chan::Writer(_)) => Some((c.readable.contains(name), true)),
                None => match name {
                    "stdin" => Some((true, false)),
                    "stdout" | "stderr" => Some((false, true)),
                    _ => None,
                },
            };
            (kind, c.binary.contains(name))
        });
        let Some((read, write)) = kind else {
            return no_channel(name);
        };
        let one = |r: &str, w: &str| match (read, write) {
            (true, true) => format!("{r} {w}"),
            (true, false) => r.to_string(),
            _ => w.to_string(),
        };
        return match argv[2].as_str() {
            "-translation" if bin => Ok(Value::from(one("lf", "lf"))),
            "-translation" => Ok(Value::from(one("auto", "lf"))),
            "-encoding" => Ok(Value::from(if bin { "binary" } else { "utf-8" })),
            _ => Ok(Value::empty()),
        };
    }
    for pair in argv[2..].chunks(2) {
        if pair.len() != 2 {
            break;
        }
        let (opt, val) = (pair[0].as_str(), pair[1].as_str());
        if opt != "-translation" && opt != "-encoding" {
            continue;
        }
        let binary = val == "binary";
        CHANS.with(|c| {
            let mut c = c.borrow_mut();
            let was = c.binary.contains(name);
            if binary {
                c.binary.insert(name.to_string());
            } else if opt == "-encoding" {
                // `-translation lf` and the like leave a binary encoding as it is.
                c.binary.remove(name);
            }
            let now = c.binary.contains(name);
            if was != now {
                if let Some(Chan::Reader { data, pos, raw, .. }) = c.map.get_mut(name) {
                    // Re-read the rest of the file the new way.
                    let at = byte_offset(data, *pos, was);
                    let rest = &raw[at.min(raw.len())..];
                    let mut v: Vec<char> = if now {
                        raw[..at.min(raw.len())]
                            .iter()
                            .map(|&b| b as char)
                            .collect()
                    } else {
                        String::from_utf8_lossy(&raw[..at.min(raw.len())])
                            .chars()
                            .collect()
                    };
                    *pos = v.len();
                    if now {
                        v.extend(rest.iter().map(|&b| b as char));
                    } else {
                        v.extend(String::from_utf8_lossy(rest).chars());
                    }
                    *data = v;
                }
            }
        });
    }
    Ok(Value::empty())
}

/// The byte offset of character `pos` of a reader's characters.
fn byte_offset(data: &[char], pos: usize, binary: bool) -> usize {
    let pos = pos.min(data.len());
    if binary {
        pos
    } else {
        data[..pos].iter().map(|c| c.len_utf8()).sum()
    }
}

/// Implements Tcl's `tell channelId`.
pub fn cmd_tell(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 2 {
        return wrong_args("tell channelId");
    }
    let name = argv[1].as_str();
    if matches!(name, "stdin" | "stdout" | "stderr") {
        return Ok(Value::from(-1));
    }
    let r = CHANS.with(|c| {
        let mut c = c.borrow_mut();
        let bin = c.binary.contains(name);
        match c.map.get_mut(name) {
            Some(Chan::Reader { data, pos, .. }) => Some(byte_offset(data, *pos, bin) as i64),
            Some(Chan::Writer(w)) => {
                use std::io::Seek;
                Some(w.stream_position().map(|p| p as i64).unwrap_or(-1))
            }
            None => None,
        }
    });
    match r {
        Some(p) => Ok(Value::from(p)),
        None => no_channel(name),
    }
}

/// Implements Tcl's `seek channelId offset ?origin?`.
pub fn cmd_seek(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 3 || argv.len() > 4 {
        return wrong_args("seek channelId offset ?origin?");
    }
    let name = argv[1].as_str();
    let off = match super::num::parse_int(argv[2].as_str()) {
        Some(n) => n as i64,
        None => {
            return err(&format!(
                "expected integer but got \"{}\"",
                argv[2].as_str()
            ))
        }
    };
    let origin = argv.get(3).map(|v| v.as_str()).unwrap_or("start");
    if !matches!(origin, "start" | "current" | "end") {
        return err(&format!(
            "bad origin \"{}\": must be start, current, or end",
            origin
        ));
    }
    if matches!(name, "stdin" | "stdout" | "stderr") {
        return err(&format!("error during seek on \"{}\": illegal seek", name));
    }
    let r: Option<Result<(), String>> =
        CHANS.with(|c| {
            let mut c = c.borrow_mut();
            let bin = c.binary.contains(name);
            c.at_eof.remove(name);
            match c.map.get_mut(name) {
                Some(Chan::Reader {
                    data,
                    pos,
                    eof,
                    raw,
                }) => {
                    let cur = byte_offset(data, *pos, bin) as i64;
                    let target = match origin {
                        "start" => off,
                        "current" => cur + off,
                        _ => raw.len() as i64 + off,
                    };
                    if target < 0 {
                        return Some(Err(format!(
                            "error during seek on \"{}\": invalid argument",
                            name
                        )));
                    }
                    let target = target as usize;
                    *pos = if bin {
                        target.min(data.len())
                    } else {
                        let mut bytes = 0;
                        let mut i = 0;
                        while i < data.len() && bytes < target {
                            bytes += data[i].len_utf8();
                            i += 1;
                        }
                        i
                    };
                    *eof = false;
                    Some(Ok(()))
                }
                Some(Chan::Writer(w)) => {
                    use std::io::{Seek, SeekFrom};
                    let from = match origin {
                        "start" if off < 0 => {
                            return Some(Err(format!(
                                "error during seek on \"{}\": invalid argument",
                                name
                            )))
                        }
                        "start" => SeekFrom::Start(off as u64),
                        "current" => SeekFrom::Current(off),
                        _ => SeekFrom::End(off),
                    };
                    Some(w.seek(from).map(|_| ()).map_err(|e| {
                        format!("error during seek on \"{}\": {}", name, posix_msg(&e))
                    }))
                }
                None => None,
            }
        });
    match r {
        Some(Ok(())) => Ok(Value::empty()),
        Some(Err(m)) => err(&m),
        None => no_channel(name),
    }
}

/// Implements Tcl's `pid`.
pub fn cmd_pid(_: &mut Interp, _: ContextID, _argv: &[Value]) -> MoltResult {
    Ok(Value::from(std::process::id() as i64))
}

/// Implements a basic Tcl `exec ?-ignorestderr? ?--? arg ?arg ...?`: runs the program,
/// returns its standard output without the final newline; `<`/`>`/`>>` redirections and a
/// trailing `&` are honoured, pipelines are not.
pub fn cmd_exec(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let mut i = 1;
    let mut ignore_stderr = false;
    while i < argv.len() && argv[i].as_str().starts_with('-') {
        match argv[i].as_str() {
            "-ignorestderr" => ignore_stderr = true,
            "-keepnewline" => {}
            "--" => {
                i += 1;
                break;
            }
            _ => break,
        }
        i += 1;
    }
    if i >= argv.len() {
        return wrong_args("exec ?-option ...? arg ?arg ...?");
    }
    let mut words: Vec<String> = argv[i..].iter().map(|v| v.as_str().to_string()).collect();
    let background = words.last().map(|w| w == "&").unwrap_or(false);
    if background {
        words.pop();
    }
    let mut cmd = std::process::Command::new(&words[0]);
    let mut k = 1;
    let mut out_file: Option<(String, bool)> = None;
    while k < words.len() {
        let w = &words[k];
        if let Some(f) = w.strip_prefix(">>").filter(|_| w.len() > 2) {
            out_file = Some((f.to_string(), true));
        } else if w == ">>" && k + 1 < words.len() {
            out_file = Some((words[k + 1].clone(), true));
            k += 1;
        } else if let Some(f) = w
            .strip_prefix('>')
            .filter(|_| w.len() > 1 && !w.starts_with(">@"))
        {
            out_file = Some((f.to_string(), false));
        } else if w == ">" && k + 1 < words.len() {
            out_file = Some((words[k + 1].clone(), false));
            k += 1;
        } else if w == "<" && k + 1 < words.len() {
            match std::fs::File::open(&words[k + 1]) {
                Ok(f) => {
                    cmd.stdin(f);
                }
                Err(e) => {
                    return err(&format!(
                        "couldn't read file \"{}\": {}",
                        words[k + 1],
                        posix_msg(&e)
                    ))
                }
            }
            k += 1;
        } else if w == "2>@1" || w == "2>@stdout" {
            // Merged below.
        } else {
            cmd.arg(w);
        }
        k += 1;
    }
    if background {
        return match cmd.spawn() {
            Ok(c) => Ok(Value::from(c.id() as i64)),
            Err(e) => err(&format!(
                "couldn't execute \"{}\": {}",
                words[0],
                posix_msg(&e)
            )),
        };
    }
    let out = match cmd.output() {
        Ok(o) => o,
        Err(e) => {
            return err(&format!(
                "couldn't execute \"{}\": {}",
                words[0],
                posix_msg(&e)
            ))
        }
    };
    let mut text = String::from_utf8_lossy(&out.stdout).to_string();
    if let Some((f, append)) = out_file {
        let mut o = std::fs::OpenOptions::new();
        o.write(true).create(true);
        if append {
            o.append(true);
        } else {
            o.truncate(true);
        }
        if let Ok(mut fh) = o.open(&f) {
            let _ = fh.write_all(text.as_bytes());
        }
        text.clear();
    }
    if text.ends_with('\n') {
        text.pop();
    }
    let errtext = String::from_utf8_lossy(&out.stderr).to_string();
    if !out.status.success() {
        let mut msg = text.clone();
        if !errtext.is_empty() {
            if !msg.is_empty() {
                msg.push('\n');
            }
            msg.push_str(errtext.trim_end_matches('\n'));
        }
        if msg.is_empty() {
            msg = "child process exited abnormally".into();
        }
        return err(&msg);
    }
    if !errtext.is_empty() && !ignore_stderr {
        let mut msg = text;
        if !msg.is_empty() {
            msg.push('\n');
        }
        msg.push_str(errtext.trim_end_matches('\n'));
        return err(&msg);
    }
    Ok(Value::from(text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripts_decode_as_utf8_with_latin1_for_bad_bytes() {
        assert_eq!(decode_system("360° é".as_bytes()), "360° é");
        assert_eq!(decode_system(b"# 360\xb0\nputs ok\n"), "# 360°\nputs ok\n");
        // Mixed: valid UTF-8 kept, a stray byte as Latin-1, a cut sequence at the end too.
        assert_eq!(decode_system(b"\xc3\xa9 \xe9 \xc3"), "\u{e9} \u{e9} \u{c3}");
        assert_eq!(
            decode_in("iso8859-1", "é".as_bytes()).unwrap(),
            "\u{c3}\u{a9}"
        );
        assert_eq!(decode_in("utf-8", "é".as_bytes()).unwrap(), "é");
        assert_eq!(decode_in("koi8-r", b"x"), None);
    }

    #[test]
    fn paths_and_clock() {
        // Verified with tclsh 8.6.13.
        assert_eq!(join_paths(&["a", "/b", "c"]), "/b/c");
        assert_eq!(dirname("vol.hdf"), ".");
        assert_eq!(rootname("archive.tar.gz"), "archive.tar");
        assert_eq!(extension("noext"), "");
        assert_eq!(
            clock_format(1_700_000_000, "%Y/%m/%d %H:%M"),
            "2023/11/14 22:13"
        );
    }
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
