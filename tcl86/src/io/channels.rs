//! The channel table and the commands that open, close, read and write channels:
//! `open close puts gets read eof flush`, and flushing every channel at exit.

use super::encoding::posix_msg;
use crate::{err, wrong_args};
use molt::{ContextID, Interp, MoltResult, Value};
use std::cell::RefCell;
use std::collections::HashMap;
use std::io::{BufRead, BufReader, Read, Write};

pub(super) enum Chan {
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
pub(super) struct Chans {
    pub(super) map: HashMap<String, Chan>,
    pub(super) next: usize,
    /// Channels configured `-translation binary` (or `-encoding binary`).
    pub(super) binary: std::collections::HashSet<String>,
    /// Writers opened for reading too (`r+`, `w+`, `a+`, `RDWR`).
    pub(super) readable: std::collections::HashSet<String>,
    /// Read-write channels whose last read reached the end of the file.
    pub(super) at_eof: std::collections::HashSet<String>,
}

thread_local! {
    pub(super) static CHANS: RefCell<Chans> = RefCell::new(Chans { map: HashMap::new(), next: 3, ..Default::default() });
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

pub(super) fn no_channel(name: &str) -> MoltResult {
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
        .and_then(|v| crate::num::parse_int(v.as_str()))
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
