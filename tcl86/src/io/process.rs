//! Processes: `pid` and `exec`.

use super::encoding::posix_msg;
use crate::{err, wrong_args};
use molt::{ContextID, Interp, MoltResult, Value};
use std::io::Write;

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
