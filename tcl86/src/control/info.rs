//! Introspection: `info`.

use super::*;

pub(super) fn filter(names: impl Iterator<Item = String>, pat: Option<&Value>) -> Value {
    let mut v: Vec<Value> = names
        .filter(|n| {
            pat.map(|p| glob_match(p.as_str(), n, false))
                .unwrap_or(true)
        })
        .map(Value::from)
        .collect();
    v.dedup();
    crate::tcl_list(v)
}

/// Implements Tcl's `info` subcommands (exists, level, script, commands, procs, vars,
/// locals, globals, body, args, default, tclversion, patchlevel, complete).
pub fn cmd_info(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("info subcommand ?arg ...?");
    }
    let sub = argv[1].as_str();
    let proc_def = |name: &Value| -> Result<Rc<ProcDef>, Exception> {
        let n = proc_key(interp, name.as_str());
        match STATE.with(|s| s.borrow().procs.get(&n).cloned()) {
            Some(d) => Ok(d),
            None => err(&format!("\"{}\" isn't a procedure", name.as_str())),
        }
    };
    match sub {
        "exists" => {
            if argv.len() != 3 {
                return wrong_args("info exists varName");
            }
            let exists = crate::with_qualified(interp, &argv[2], |i, n| i.var_exists(n));
            Ok(Value::from(if exists { "1" } else { "0" }))
        }
        "level" => {
            if argv.len() == 2 {
                return Ok(Value::from(logical_level().to_string()));
            }
            let cur = logical_level() as i128;
            let n = match parse_int(argv[2].as_str()) {
                Some(n) => n,
                None => return err(&format!("expected integer but got \"{}\"", argv[2].as_str())),
            };
            let l = if n <= 0 { cur + n } else { n };
            if l <= 0 || l > cur {
                return err(&format!("bad level \"{}\"", argv[2].as_str()));
            }
            STATE.with(|s| {
                s.borrow()
                    .frames
                    .iter()
                    .rev()
                    .find(|f| f.logical == l as usize && !f.call.is_empty())
                    .map(|f| Ok(crate::tcl_list(&f.call[..])))
                    .unwrap_or_else(|| err(&format!("bad level \"{}\"", argv[2].as_str())))
            })
        }
        "script" => Ok(Value::from(current_script())),
        "coroutine" => {
            if argv.len() != 2 {
                return wrong_args("info coroutine");
            }
            Ok(Value::from(current_coroutine()))
        }
        "commands" => Ok(info_commands(interp, argv.get(2), false)),
        "procs" => Ok(info_commands(interp, argv.get(2), true)),
        "vars" | "locals" => {
            if sub == "vars" {
                if let Some(v) = info_vars_qualified(interp, argv.get(2)) {
                    return Ok(v);
                }
            }
            if sub == "locals" {
                return Ok(filter(local_names(interp).into_iter(), argv.get(2)));
            }
            Ok(filter(visible_var_names(interp).into_iter(), argv.get(2)))
        }
        "globals" => {
            let names = interp.vars_in_global_scope();
            let names = names.iter().map(|v| v.as_str().to_string()).filter(|n| !n.contains("::"));
            Ok(filter(names, argv.get(2)))
        }
        "body" => {
            if argv.len() != 3 {
                return wrong_args("info body procname");
            }
            // The body as written: the `$::name` rewriting undone.
            let text = proc_def(&argv[2])?.text.clone();
            Ok(Value::from(errorinfo::unrewrite(text.as_str())))
        }
        "args" => {
            if argv.len() != 3 {
                return wrong_args("info args procname");
            }
            let d = proc_def(&argv[2])?;
            let names: Vec<Value> = d.params.iter().map(|(n, _)| Value::from(n.as_str())).collect();
            Ok(crate::tcl_list(names))
        }
        "default" => {
            if argv.len() != 5 {
                return wrong_args("info default procname arg varname");
            }
            let d = proc_def(&argv[2])?;
            match d.params.iter().find(|(n, _)| n == argv[3].as_str()) {
                Some((_, Some(v))) => {
                    interp.set_var(&argv[4], v.clone())?;
                    Ok(Value::from("1"))
                }
                Some((_, None)) => {
                    interp.set_var(&argv[4], Value::empty())?;
                    Ok(Value::from("0"))
                }
                None => err(&format!(
                    "procedure \"{}\" doesn't have an argument \"{}\"",
                    argv[2].as_str(),
                    argv[3].as_str()
                )),
            }
        }
        "tclversion" => Ok(Value::from("8.6")),
        "patchlevel" => Ok(Value::from("8.6.13")),
        "complete" => {
            if argv.len() != 3 {
                return wrong_args("info complete command");
            }
            Ok(Value::from(if interp.complete(argv[2].as_str()) { "1" } else { "0" }))
        }
        "nameofexecutable" => Ok(Value::from(
            std::env::current_exe().map(|p| p.display().to_string()).unwrap_or_default(),
        )),
        "hostname" => Ok(Value::from(std::env::var("HOSTNAME").unwrap_or_default())),
        "cmdcount" => Ok(Value::from("0")),
        _ => err(&format!(
            "unknown or ambiguous subcommand \"{}\": must be args, body, class, cmdcount, commands, complete, coroutine, default, errorstack, exists, frame, functions, globals, hostname, level, library, loaded, locals, nameofexecutable, object, patchlevel, procs, script, sharedlibextension, tclversion, or vars",
            sub
        )),
    }
}
