//! Channel options and positions: `fconfigure`, `tell` and `seek`.

use super::channels::{no_channel, Chan, CHANS};
use super::encoding::posix_msg;
use crate::{err, wrong_args};
use molt::{ContextID, Interp, MoltResult, Value};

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
    let off = match crate::num::parse_int(argv[2].as_str()) {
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
