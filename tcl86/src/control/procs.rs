//! Procedures: `proc`, `apply`, `rename`, and the call of a procedure body (argument
//! binding, frames, `errorInfo` lines).

use super::*;

/// The parameter specs of an argument list: names with optional defaults.
pub(super) fn parse_params(arglist: &Value) -> Result<Vec<(String, Option<Value>)>, Exception> {
    let mut params = Vec::new();
    for spec in crate::lists::as_list(arglist)?.iter() {
        let v = crate::lists::as_list(spec)?;
        match v.len() {
            1 => params.push((v[0].as_str().to_string(), None)),
            2 => params.push((v[0].as_str().to_string(), Some(v[1].clone()))),
            0 => return Err(Exception::molt_err(Value::from("argument with no name"))),
            _ => {
                return Err(Exception::molt_err(Value::from(format!(
                    "too many fields in argument specifier \"{}\"",
                    spec.as_str()
                ))))
            }
        }
    }
    Ok(params)
}

/// Implements Tcl's `proc name args body`.
pub fn cmd_proc(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 4 {
        return wrong_args("proc name args body");
    }
    let name = proc_definition_key(argv[1].as_str())?;
    let params = parse_params(&argv[2])?;
    let def = ProcDef {
        params,
        arglist: argv[2].clone(),
        body: Value::from(crate::rewrite_globals(argv[3].as_str())),
        text: argv[3].clone(),
    };
    STATE.with(|s| s.borrow_mut().procs.insert(name.clone(), Rc::new(def)));
    add_command_key(interp, &name, call_proc);
    Ok(Value::empty())
}

pub(super) fn proc_usage(name: &str, def: &ProcDef) -> String {
    let mut msg = format!("wrong # args: should be \"{}", name);
    let n = def.params.len();
    for (i, (p, d)) in def.params.iter().enumerate() {
        msg.push(' ');
        if p == "args" && i == n - 1 {
            msg.push_str("?arg ...?");
        } else if d.is_some() {
            msg.push_str(&format!("?{}?", p));
        } else {
            msg.push_str(p);
        }
    }
    msg.push('"');
    msg
}

/// Invokes a procedure defined by our `proc` (the command function of every proc).
pub fn call_proc(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let name = proc_key(interp, argv[0].as_str());
    let def = match STATE.with(|s| s.borrow().procs.get(&name).cloned()) {
        Some(d) => d,
        None => return err(&format!("invalid command name \"{}\"", argv[0].as_str())),
    };
    let usage_name = argv[0].as_str().to_string();
    let what = format!("procedure \"{}\"", argv[0].as_str());
    let ns = ns_of_key(&name);
    let level = logical_level() + 1;
    in_namespace(interp, &ns, level, |interp| {
        run_body(interp, &def, argv, 1, &usage_name, &what)
    })
}

/// Implements Tcl's `apply lambdaExpr ?arg ...?`: calls an anonymous procedure
/// `{args body ?namespace?}` (the body runs in the namespace, global by default).
pub fn cmd_apply(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("apply lambdaExpr ?arg ...?");
    }
    let lambda = crate::lists::as_list(&argv[1])?;
    if !(2..=3).contains(&lambda.len()) {
        return err(&format!(
            "can't interpret \"{}\" as a lambda expression",
            argv[1].as_str()
        ));
    }
    let def = ProcDef {
        params: parse_params(&lambda[0])?,
        arglist: lambda[0].clone(),
        body: Value::from(crate::rewrite_globals(lambda[1].as_str())),
        text: lambda[1].clone(),
    };
    let what = format!("lambda term \"{}\"", argv[1].as_str());
    let ns = lambda_namespace(lambda.get(2).map(|v| v.as_str()))?;
    let level = logical_level() + 1;
    in_namespace(interp, &ns, level, |interp| {
        run_body(interp, &def, argv, 2, "apply lambdaExpr", &what)
    })
}

/// Binds `argv[first..]` to the parameters of `def`, runs its body in a new frame and
/// turns `return`/`break`/`continue` and errors into what a procedure call gives.
/// `usage_name` starts the `wrong # args` message; `what` names the body in `errorInfo`.
/// A `tailcall` in the body replaces the frame: its command runs after the frame is gone
/// (a procedure of ours in a loop here, so tail recursion does not nest).
pub(super) fn run_body(
    interp: &mut Interp,
    def: &ProcDef,
    argv: &[Value],
    first: usize,
    usage_name: &str,
    what: &str,
) -> MoltResult {
    let (mut result, mut tail) = run_body_once(interp, def, argv, first, usage_name, what);
    while let Some(words) = tail.take() {
        match super::coroutine::tailcall_proc(interp, &words) {
            Some(def) => {
                let name = words[0].as_str().trim_start_matches("::").to_string();
                (result, tail) = run_body_once(
                    interp,
                    &def,
                    &words,
                    1,
                    words[0].as_str(),
                    &format!("procedure \"{}\"", name),
                );
            }
            None if words.is_empty() => return Ok(Value::empty()),
            None => return interp.eval_value(&crate::tcl_list(&words)),
        }
    }
    result
}

/// One call of a body (see [`run_body`]); also returns the words of a `tailcall` it made.
fn run_body_once(
    interp: &mut Interp,
    def: &ProcDef,
    argv: &[Value],
    first: usize,
    usage_name: &str,
    what: &str,
) -> (MoltResult, Option<Vec<Value>>) {
    // Bind the arguments before pushing anything.
    let mut bindings: Vec<(String, Value)> = Vec::new();
    let mut argi = first;
    let n = def.params.len();
    for (i, (p, d)) in def.params.iter().enumerate() {
        if p == "args" && i == n - 1 {
            let rest = if argi < argv.len() {
                &argv[argi..]
            } else {
                &[]
            };
            bindings.push((p.clone(), crate::tcl_list(rest)));
            argi = argv.len();
            break;
        }
        if argi < argv.len() {
            bindings.push((p.clone(), argv[argi].clone()));
            argi += 1;
        } else if let Some(d) = d {
            bindings.push((p.clone(), d.clone()));
        } else {
            return (err(&proc_usage(usage_name, def)), None);
        }
    }
    if argi < argv.len() {
        return (err(&proc_usage(usage_name, def)), None);
    }
    // Make the caller's renamed `upvar` aliases visible to the callee.
    adopt_namespace_locals(interp);
    let caller_links = STATE.with(|s| {
        s.borrow()
            .frames
            .last()
            .map(|f| f.links.clone())
            .unwrap_or_default()
    });
    copy_out_links(interp, &caller_links);
    let written: Vec<String> = caller_links
        .iter()
        .map(|(local, _, _)| snap_repr(&snap(interp, local)))
        .collect();
    let caller_vars: Vec<String> = interp
        .vars_in_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .collect();
    let logical = logical_level() + 1;
    interp.push_scope();
    let real = interp.scope_level();
    STATE.with(|s| {
        s.borrow_mut().frames.push(Frame {
            real,
            logical,
            call: argv.to_vec(),
            links: Vec::new(),
            caller_vars,
        })
    });
    for (p, v) in bindings {
        let _ = interp.set_scalar(&p, v);
    }
    let result = interp.eval_value(&def.body);
    let tail = super::coroutine::take_tailcall();
    // An error (or break, continue) ending the body wins over a tailcall made before it.
    let tail = tail.filter(|_| match &result {
        Ok(_) => true,
        Err(e) => e.code() == ResultCode::Return && e.next_code() == ResultCode::Okay,
    });
    let frame = STATE.with(|s| s.borrow_mut().frames.pop());
    if let Some(frame) = frame {
        copy_out_links(interp, &frame.links);
    }
    interp.pop_scope();
    // And pick up whatever the callee changed through them.
    for ((local, level, target), w) in caller_links.iter().zip(&written) {
        let sn = target_snap(interp, *level, target);
        if snap_repr(&sn) != *w {
            restore(interp, local, sn, None);
        }
    }
    if tail.is_some() {
        return (Ok(Value::empty()), tail);
    }
    let result = match result {
        Ok(v) => Ok(v),
        Err(e) => match e.code() {
            ResultCode::Return => finish_return(e).map_err(|mut e| {
                // `return -code error -errorinfo ...`: Tcl logs the call after it.
                if e.code() == ResultCode::Error && e.error_info().as_str() != e.value().as_str() {
                    e.add_error_info("    invoked from within");
                    e.add_error_info(&format!("\"{}\"", crate::tcl_list(argv).as_str()));
                }
                e
            }),
            ResultCode::Break => err("invoked \"break\" outside of a loop"),
            ResultCode::Continue => err("invoked \"continue\" outside of a loop"),
            ResultCode::Error
                if e.value()
                    .as_str()
                    .starts_with("too many nested calls to Interp::eval") =>
            {
                err("too many nested evaluations (infinite loop?)")
            }
            ResultCode::Error => {
                let (mut e, line) = errorinfo::locate(e, def.text.as_str());
                e.add_error_info(&format!("    ({what} line {line})"));
                e.add_error_info("    invoked from within");
                e.add_error_info(&format!("\"{}\"", crate::tcl_list(argv).as_str()));
                Err(e)
            }
            _ => Err(e),
        },
    };
    (result, None)
}

/// Implements Tcl's `rename oldName newName`.
pub fn cmd_rename(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 3 {
        return wrong_args("rename oldName newName");
    }
    let old_key = resolve_command(interp, argv[1].as_str());
    let old = old_key.as_deref().unwrap_or(argv[1].as_str());
    let new_key = if argv[2].as_str().is_empty() {
        String::new()
    } else {
        rename_target_key(argv[2].as_str())
    };
    let new = new_key.as_str();
    if old_key.is_none() {
        let what = if new.is_empty() { "delete" } else { "rename" };
        return err(&format!(
            "can't {} \"{}\": command doesn't exist",
            what, old
        ));
    }
    if !new.is_empty() && interp.has_command(new) {
        return err(&format!(
            "can't rename to \"{}\": command already exists",
            new
        ));
    }
    super::coroutine::command_deleted(interp, old, (!new.is_empty()).then_some(new));
    let def = STATE.with(|s| s.borrow_mut().procs.remove(old));
    if new.is_empty() {
        remove_command_key(interp, old);
    } else {
        let is_proc = def.is_some();
        with_plain_commands(interp, |interp| {
            interp.rename_command(old, new);
            // A procedure's `::name` goes with it (it gets a new one below); a builtin's
            // is renamed too, but `::set` stays (the rewritten `$::name` references call it).
            let q = format!("::{old}");
            if is_proc && interp.has_command(&q) {
                interp.remove_command(&q);
            } else if old != "set" && interp.has_command(&q) {
                interp.rename_command(&q, &format!("::{new}"));
            }
        });
        command_gone(old);
        if let Some(d) = def {
            STATE.with(|s| s.borrow_mut().procs.insert(new.to_string(), d));
            add_command_key(interp, new, call_proc);
        }
    }
    Ok(Value::empty())
}

/// The original argument list of a procedure (for introspection by other modules).
pub fn proc_arglist(name: &str) -> Option<Value> {
    STATE.with(|s| s.borrow().procs.get(name).map(|d| d.arglist.clone()))
}
