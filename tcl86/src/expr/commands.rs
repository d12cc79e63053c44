//! The commands that evaluate expressions: `expr`, `if`, `while`, `for`, and `incr`
//! (which shares the integer rules).

use super::*;

/// Implements Tcl's `expr arg ?arg ...?`.
pub fn cmd_expr(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("expr arg ?arg ...?");
    }
    let text = argv[1..]
        .iter()
        .map(|v| v.as_str())
        .collect::<Vec<_>>()
        .join(" ");
    expr_value(interp, &text)
}

/// Implements Tcl's `if expr1 ?then? body1 elseif expr2 ?then? body2 ... ?else? ?bodyN?`.
pub fn cmd_if(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let mut i = 1;
    loop {
        if i >= argv.len() {
            return err(&format!(
                "wrong # args: no expression after \"{}\" argument",
                argv[i - 1].as_str()
            ));
        }
        let cond = expr_bool(interp, argv[i].as_str())?;
        i += 1;
        if i < argv.len() && argv[i].as_str() == "then" {
            i += 1;
        }
        if i >= argv.len() {
            return err(&format!(
                "wrong # args: no script following \"{}\" argument",
                argv[i - 1].as_str()
            ));
        }
        if cond {
            return interp.eval_value(&argv[i]);
        }
        i += 1;
        if i >= argv.len() {
            return Ok(Value::empty());
        }
        match argv[i].as_str() {
            "elseif" => {
                i += 1;
                continue;
            }
            "else" => {
                i += 1;
                if i >= argv.len() {
                    return err("wrong # args: no script following \"else\" argument");
                }
                return interp.eval_value(&argv[i]);
            }
            _ => {
                if i + 1 == argv.len() {
                    return interp.eval_value(&argv[i]);
                }
                return err(&format!("invalid command name \"{}\"", argv[i].as_str()));
            }
        }
    }
}

/// Runs a loop body, mapping break/continue; `Ok(true)` means break.
pub fn loop_body(interp: &mut Interp, body: &Value) -> Result<bool, Exception> {
    // Every turn, so that even an empty body (`while 1 {}`) stops on Ctrl-C.
    crate::check_interrupt()?;
    match interp.eval_value(body) {
        Ok(_) => Ok(false),
        Err(e) => match e.code() {
            ResultCode::Break => Ok(true),
            ResultCode::Continue => Ok(false),
            _ => Err(e),
        },
    }
}

/// Implements Tcl's `while test command`.
pub fn cmd_while(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 3 {
        return wrong_args("while test command");
    }
    while expr_bool(interp, argv[1].as_str())? {
        if loop_body(interp, &argv[2])? {
            break;
        }
    }
    Ok(Value::empty())
}

/// Implements Tcl's `for start test next command`.
pub fn cmd_for(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 5 {
        return wrong_args("for start test next command");
    }
    interp.eval_value(&argv[1])?;
    while expr_bool(interp, argv[2].as_str())? {
        if loop_body(interp, &argv[4])? {
            break;
        }
        interp.eval_value(&argv[3])?;
    }
    Ok(Value::empty())
}

/// Implements Tcl's `incr varName ?increment?`.
pub fn cmd_incr(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 || argv.len() > 3 {
        return wrong_args("incr varName ?increment?");
    }
    crate::control::note_var(argv[1].as_str());
    let by = if argv.len() == 3 {
        match parse_int(argv[2].as_str()) {
            Some(i) => i,
            None if bignum::parse_big(argv[2].as_str()).is_some() => {
                let name = argv[1].clone();
                let by = bignum::parse_big(argv[2].as_str()).unwrap_or_default();
                return crate::with_qualified(interp, &name, |interp, name| {
                    let cur = match interp.var(name) {
                        Ok(v) => match bignum::parse_big(v.as_str()) {
                            Some(b) => b,
                            None => {
                                return err(&format!("expected integer but got \"{}\"", v.as_str()))
                            }
                        },
                        Err(_) => Big::from(0),
                    };
                    interp.set_var_return(name, Value::from((cur + by).to_string()))
                });
            }
            None => {
                return err(&format!(
                    "expected integer but got \"{}\"",
                    argv[2].as_str()
                ))
            }
        }
    } else {
        1
    };
    let name = argv[1].clone();
    crate::with_qualified(interp, &name, |interp, name| incr_var(interp, name, by))
}

fn incr_var(interp: &mut Interp, name: &Value, by: i128) -> MoltResult {
    let cur = match interp.var(name) {
        Ok(v) => match parse_int(v.as_str()) {
            Some(i) => i,
            None => match bignum::parse_big(v.as_str()) {
                Some(b) => return interp.set_var_return(name, Value::from((b + by).to_string())),
                None => return err(&format!("expected integer but got \"{}\"", v.as_str())),
            },
        },
        Err(e) => {
            if interp.var_exists(name) {
                return Err(e);
            }
            0
        }
    };
    let sum = match cur.checked_add(by) {
        Some(v) => v.to_string(),
        None => (Big::from(cur) + by).to_string(),
    };
    interp.set_var_return(name, Value::from(sum))
}
