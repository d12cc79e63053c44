//! Exceptions: `return`, `error`, `catch`, `try`.

use super::*;

/// Implements Tcl's `return ?-code code? ?-level level? ?-errorinfo i? ?-errorcode c? ?value?`.
pub fn cmd_return(_interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let mut code = ResultCode::Okay;
    let mut level: usize = 1;
    let mut einfo = None;
    let mut ecode = None;
    let mut i = 1;
    let mut opts: Vec<(String, Value)> = Vec::new();
    while i + 1 < argv.len() {
        opts.push((argv[i].as_str().to_string(), argv[i + 1].clone()));
        i += 2;
    }
    let value = if i < argv.len() {
        argv[i].clone()
    } else {
        Value::empty()
    };
    let mut expanded = Vec::new();
    for (k, v) in opts {
        if k == "-options" {
            let l = crate::lists::as_list(&v)?;
            for pair in l.chunks(2) {
                if pair.len() == 2 {
                    expanded.push((pair[0].as_str().to_string(), pair[1].clone()));
                }
            }
        } else {
            expanded.push((k, v));
        }
    }
    for (k, v) in expanded {
        match k.as_str() {
            "-code" => {
                code = match code_of(v.as_str()) {
                    Some(c) => c,
                    None => {
                        return err(&format!(
                            "bad completion code \"{}\": must be ok, error, return, break, continue, or an integer",
                            v.as_str()
                        ))
                    }
                }
            }
            "-level" => {
                level = match parse_int(v.as_str()) {
                    Some(l) if l >= 0 => l as usize,
                    _ => {
                        return err(&format!(
                            "bad -level value: expected non-negative integer but got \"{}\"",
                            v.as_str()
                        ))
                    }
                }
            }
            "-errorinfo" => einfo = Some(v),
            "-errorcode" => ecode = Some(v),
            _ => {}
        }
    }
    if code == ResultCode::Return {
        code = ResultCode::Okay;
        level += 1;
    }
    if code == ResultCode::Error {
        return Err(Exception::molt_return_err(value, level, ecode, einfo));
    }
    if level == 0 {
        return match code {
            ResultCode::Okay => Ok(value),
            c => Err(Exception::molt_return_ext(value, 0, c)),
        };
    }
    Err(Exception::molt_return_ext(value, level, code))
}

/// Implements Tcl's `error message ?info? ?code?`.
pub fn cmd_error(_interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 || argv.len() > 4 {
        return wrong_args("error message ?errorInfo? ?errorCode?");
    }
    let code = argv.get(3).cloned().unwrap_or_else(|| Value::from("NONE"));
    match argv.get(2) {
        Some(info) if !info.as_str().is_empty() => Err(Exception::molt_return_err(
            argv[1].clone(),
            0,
            Some(code),
            Some(info.clone()),
        )),
        _ => Err(Exception::molt_err2(code, argv[1].clone())),
    }
}

/// Implements Tcl's `catch script ?resultVarName? ?optionsVarName?`.
pub fn cmd_catch(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 || argv.len() > 4 {
        return wrong_args("catch script ?resultVarName? ?optionVarName?");
    }
    let depth = STATE.with(|s| s.borrow().frames.len());
    let mut error_line = 1;
    let result = interp.eval_value(&argv[1]);
    if super::coroutine::unwinding() {
        return result;
    }
    let result = match result {
        Err(e) if e.code() == ResultCode::Error => {
            let (e, line) = errorinfo::locate(e, argv[1].as_str());
            error_line = line;
            Err(e)
        }
        r => r,
    };
    // Defensive: drop frames a failed command left behind.
    STATE.with(|s| s.borrow_mut().frames.truncate(depth));
    let (code, value, level, edata): (i64, Value, usize, Option<(Value, Value)>) = match &result {
        Ok(v) => (0, v.clone(), 0, None),
        Err(e) => {
            let ed = e.error_data().map(|d| (d.error_code(), d.error_info()));
            let c = code_number(e.code());
            (c, e.value(), e.level(), ed)
        }
    };
    if code == 1 {
        if let Some((c, i)) = &edata {
            set_global(interp, "errorCode", c.clone());
            set_global(interp, "errorInfo", i.clone());
        }
    }
    if argv.len() >= 3 {
        crate::with_qualified(interp, &argv[2], |i, n| i.set_var(n, value))?;
    }
    if argv.len() == 4 {
        let mut opts = vec![Value::from("-code"), Value::from(code.to_string())];
        if code == 2 {
            let nc = match &result {
                Err(e) => code_number(e.next_code()),
                _ => 0,
            };
            opts[1] = Value::from(nc.to_string());
        }
        opts.push(Value::from("-level"));
        opts.push(Value::from(level.to_string()));
        if let Some((c, i)) = edata {
            opts.push(Value::from("-errorcode"));
            opts.push(c);
            opts.push(Value::from("-errorinfo"));
            opts.push(i);
            if code == 1 {
                opts.push(Value::from("-errorline"));
                opts.push(Value::from(error_line.to_string()));
            }
        }
        let opts = crate::tcl_list(opts);
        crate::with_qualified(interp, &argv[3], |i, n| i.set_var(n, opts))?;
    }
    Ok(Value::from(code.to_string()))
}

/// Implements Tcl 8.6's `try body ?on code varList script ...? ?trap pattern varList script ...? ?finally script?`.
pub fn cmd_try(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("try body ?handler ...? ?finally script?");
    }
    let mut error_line = 1;
    let result = interp.eval_value(&argv[1]);
    if super::coroutine::unwinding() {
        return result;
    }
    let result = match result {
        Err(e) if e.code() == ResultCode::Error => {
            let (mut e, line) = errorinfo::locate(e, argv[1].as_str());
            // Tcl logs the body's line when the `try` has handlers.
            if argv[2..]
                .iter()
                .any(|a| matches!(a.as_str(), "on" | "trap"))
            {
                e.add_error_info(&format!("    (\"try\" body line {line})"));
            }
            error_line = line;
            if let Some(d) = e.error_data() {
                set_global(interp, "errorCode", d.error_code());
                set_global(interp, "errorInfo", d.error_info());
            }
            Err(e)
        }
        r => r,
    };
    let code = match &result {
        Ok(_) => 0,
        Err(e) => code_number(e.code()),
    };
    let value = match &result {
        Ok(v) => v.clone(),
        Err(e) => e.value(),
    };
    let ecode = result
        .as_ref()
        .err()
        .and_then(|e| e.error_data().map(|d| d.error_code()))
        .unwrap_or_else(|| Value::from("NONE"));
    let mut i = 2;
    let mut outcome: Option<MoltResult> = None;
    let mut finally: Option<Value> = None;
    while i < argv.len() {
        match argv[i].as_str() {
            "on" | "trap" if i + 3 < argv.len() => {
                let matched = outcome.is_none()
                    && if argv[i].as_str() == "on" {
                        code_of(argv[i + 1].as_str()).map(|c| {
                            let n = code_number(c);
                            n == code
                        }) == Some(true)
                    } else {
                        let pat = argv[i + 1].to_list()?;
                        let ec = ecode.to_list()?;
                        code == 1
                            && pat.len() <= ec.len()
                            && pat
                                .iter()
                                .zip(ec.iter())
                                .all(|(a, b)| a.as_str() == b.as_str())
                    };
                if matched {
                    let mut body = i + 3;
                    while body < argv.len() && argv[body].as_str() == "-" {
                        body += 4;
                    }
                    let vars = argv[i + 2].to_list()?;
                    if let Some(v) = vars.first() {
                        interp.set_var(v, value.clone())?;
                    }
                    if let Some(v) = vars.get(1) {
                        let mut opts = vec![
                            Value::from("-code"),
                            Value::from(code.to_string()),
                            Value::from("-level"),
                            Value::from("0"),
                        ];
                        if code == 1 {
                            let info = result
                                .as_ref()
                                .err()
                                .map(|e| e.error_info())
                                .unwrap_or_else(Value::empty);
                            opts.extend([
                                Value::from("-errorcode"),
                                ecode.clone(),
                                Value::from("-errorinfo"),
                                info,
                                Value::from("-errorline"),
                                Value::from(error_line.to_string()),
                            ]);
                        }
                        interp.set_var(v, crate::tcl_list(opts))?;
                    }
                    outcome = Some(match argv.get(body) {
                        Some(b) => interp.eval_value(b),
                        None => Ok(Value::empty()),
                    });
                }
                i += 4;
            }
            "finally" if i + 1 < argv.len() => {
                finally = Some(argv[i + 1].clone());
                i += 2;
            }
            _ => return wrong_args("try body ?handler ...? ?finally script?"),
        }
    }
    let r = outcome.unwrap_or(result);
    if let Some(f) = finally {
        interp.eval_value(&f)?;
    }
    r
}

/// The number Tcl gives a completion code (`catch`'s result, `-code` in options): ok 0,
/// error 1, return 2, break 3, continue 4, others as they are.
fn code_number(c: ResultCode) -> i64 {
    match c {
        ResultCode::Okay => 0,
        ResultCode::Error => 1,
        ResultCode::Return => 2,
        ResultCode::Break => 3,
        ResultCode::Continue => 4,
        ResultCode::Other(n) => n,
    }
}
