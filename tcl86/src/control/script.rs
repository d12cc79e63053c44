//! Evaluating scripts: `eval`, `subst`, `source`, `time`, `exit`.

use super::*;

/// Implements Tcl's `eval arg ?arg ...?`.
pub fn cmd_eval(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("eval arg ?arg ...?");
    }
    let script = if argv.len() == 2 {
        argv[1].clone()
    } else {
        crate::lists::concat_values(&argv[1..])
    };
    let r = interp.eval_value(&runtime_script(&script));
    errorinfo::annotate(r, script.as_str(), "\"eval\" body", Some(argv))
}

/// A script built at run time, prepared as script files are ([`crate::rewrite_globals`]:
/// continuations joined, `$ns::name` references rewritten); the value itself (and molt's
/// parse of it) when there is nothing to change.
pub(super) fn runtime_script(script: &Value) -> Value {
    let s = script.as_str();
    let qualified = s.contains('$') && s.contains("::");
    if !qualified && !s.contains("\\\n") {
        return script.clone();
    }
    let r = crate::rewrite_globals(s);
    if r == s {
        script.clone()
    } else {
        Value::from(r)
    }
}

/// Implements Tcl's `time command ?count?`: evaluates `command` `count` times (once by
/// default) and returns the mean wall-clock time as `N microseconds per iteration`, as
/// Tcl 8.6 does: a whole number for a count of one (zero for a count of zero or less), a
/// real for more. An error (or `break`, `continue`, `return`) in the command ends the
/// timing and is the result.
pub fn cmd_time(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let count = match argv.len() {
        2 => 1,
        3 => match parse_int(argv[2].as_str()) {
            Some(n) if i32::try_from(n).is_ok() => n as i64,
            _ => {
                return err(&format!(
                    "expected integer but got \"{}\"",
                    argv[2].as_str()
                ))
            }
        },
        _ => return wrong_args("time command ?count?"),
    };
    let start = std::time::Instant::now();
    for _ in 0..count.max(0) {
        interp.eval_value(&argv[1])?;
    }
    let micros = start.elapsed().as_secs_f64() * 1e6;
    let per = if count <= 1 {
        ((count > 0) as i64 * micros as i64).to_string()
    } else {
        crate::format::tcl_double(micros / count as f64)
    };
    Ok(Value::from(format!("{per} microseconds per iteration")))
}

/// Implements Tcl's `source ?-encoding name? fileName`.
///
/// The file is read as tclsh reads it: UTF-8, with every byte that is not part of a valid
/// sequence read as Latin-1 ([`crate::io::decode_system`]); `-encoding iso8859-1` reads
/// it all as Latin-1, `-encoding utf-8` as the default does.
pub fn cmd_source(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let (encoding, path) = match argv {
        [_, path] => ("utf-8", path.as_str()),
        [_, opt, name, path] if opt.as_str() == "-encoding" => (name.as_str(), path.as_str()),
        _ => return wrong_args("source ?-encoding name? fileName"),
    };
    if crate::io::decode_in(encoding, b"").is_none() {
        return err(&format!("unknown encoding \"{encoding}\""));
    }
    let path = &crate::io::home_path(path);
    let read = std::fs::read(path)
        .map(|bytes| crate::io::decode_in(encoding, &bytes).expect("a known encoding"));
    let text = match read {
        Ok(t) => t,
        Err(e) => {
            return err(&format!(
                "couldn't read file \"{}\": {}",
                path,
                crate::io::posix_msg(&e)
            ))
        }
    };
    push_script(path);
    let r = crate::eval_file_text(interp, &text);
    let r = errorinfo::annotate(r, &text, &format!("file \"{path}\""), Some(argv));
    STATE.with(|s| s.borrow_mut().scripts.pop());
    match r {
        Err(e) if e.code() == ResultCode::Return => finish_return(e),
        r => r,
    }
}

/// Implements Tcl's `exit ?returnCode?`.
pub fn cmd_exit(_interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() > 2 {
        return wrong_args("exit ?returnCode?");
    }
    let code = match argv.get(1) {
        Some(v) => match parse_int(v.as_str()) {
            Some(i) => i as i32,
            None => return err(&format!("expected integer but got \"{}\"", v.as_str())),
        },
        None => 0,
    };
    crate::io::flush_all();
    std::process::exit(code);
}

/// Implements Tcl's `subst ?-nobackslashes? ?-nocommands? ?-novariables? string`.
pub fn cmd_subst(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("subst ?-nobackslashes? ?-nocommands? ?-novariables? string");
    }
    let (mut bs, mut vars, mut cmds) = (true, true, true);
    for a in &argv[1..argv.len() - 1] {
        match a.as_str() {
            "-nobackslashes" => bs = false,
            "-novariables" => vars = false,
            "-nocommands" => cmds = false,
            o => {
                return err(&format!(
                    "bad option \"{}\": must be -nobackslashes, -nocommands, or -novariables",
                    o
                ))
            }
        }
    }
    Ok(Value::from(crate::subst_command(
        interp,
        argv[argv.len() - 1].as_str(),
        bs,
        vars,
        cmds,
    )?))
}
