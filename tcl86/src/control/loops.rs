//! Loops and branches over lists: `foreach`, `lmap`, `switch`.

use super::*;

/// The `varList list` pairs of `foreach`/`lmap` (`argv[1..len-1]`) with the number of
/// iterations they make; `cmd` names the command in errors.
pub(super) fn var_groups(
    argv: &[Value],
    cmd: &str,
) -> Result<(Vec<(MoltList, MoltList)>, usize), Exception> {
    if argv.len() < 4 || argv.len() % 2 != 0 {
        return wrong_args(&format!("{cmd} varList list ?varList list ...? command"));
    }
    let mut groups = Vec::new();
    let mut iters = 0;
    for pair in argv[1..argv.len() - 1].chunks(2) {
        let vars = pair[0].to_list()?;
        if vars.is_empty() {
            return err(&format!("{cmd} varlist is empty"));
        }
        let vals = pair[1].to_list()?;
        iters = iters.max(vals.len().div_ceil(vars.len()));
        groups.push((vars, vals));
    }
    Ok((groups, iters))
}

/// Sets the loop variables of iteration `k` of [`var_groups`] (missing values: empty).
pub(super) fn set_iteration(
    interp: &mut Interp,
    groups: &[(MoltList, MoltList)],
    k: usize,
) -> Result<(), Exception> {
    for (vars, vals) in groups {
        for (j, v) in vars.iter().enumerate() {
            let val = vals
                .get(k * vars.len() + j)
                .cloned()
                .unwrap_or_else(Value::empty);
            crate::set_var_q(interp, v, val)?;
        }
    }
    Ok(())
}

/// Implements Tcl's `foreach varList list ?varList list ...? command`.
pub fn cmd_foreach(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let (groups, iters) = var_groups(argv, "foreach")?;
    let body = &argv[argv.len() - 1];
    for k in 0..iters {
        set_iteration(interp, &groups, k)?;
        if loop_body(interp, body)? {
            break;
        }
    }
    Ok(Value::empty())
}

/// Implements Tcl's `switch ?options? string pattern body ?pattern body ...?`.
pub fn cmd_switch(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let usage = "switch ?-option ...? string ?pattern body ...? ?default body?";
    let mut mode = "exact";
    let mut nocase = false;
    let mut i = 1;
    while i < argv.len() {
        let a = argv[i].as_str();
        if !a.starts_with('-') || i == argv.len() - 1 {
            break;
        }
        match a {
            "-exact" => mode = "exact",
            "-glob" => mode = "glob",
            "-regexp" => mode = "regexp",
            "-nocase" => nocase = true,
            "--" => {
                i += 1;
                break;
            }
            _ => {
                if argv.len() - i > 2
                    || (argv.len() - i == 2
                        && crate::lists::as_list(&argv[i + 1])
                            .map(|l| l.len() > 1)
                            .unwrap_or(false))
                {
                    return err(&format!(
                        "bad option \"{}\": must be -exact, -glob, -indexvar, -matchvar, -nocase, -regexp, or --",
                        a
                    ));
                }
                break;
            }
        }
        i += 1;
    }
    if i >= argv.len() {
        return wrong_args(usage);
    }
    let subject = argv[i].as_str().to_string();
    i += 1;
    let pairs: Vec<Value> = if argv.len() - i == 1 {
        argv[i].to_list()?
    } else {
        argv[i..].to_vec()
    };
    if pairs.is_empty() {
        return wrong_args(usage);
    }
    if pairs.len() % 2 != 0 {
        return err("extra switch pattern with no body");
    }
    let n = pairs.len() / 2;
    for k in 0..n {
        let pat = pairs[2 * k].as_str();
        let matched = if k == n - 1 && pat == "default" {
            true
        } else {
            match mode {
                "glob" => glob_match(pat, &subject, nocase),
                "regexp" => {
                    let re = crate::strings::build_regex(pat, nocase)?;
                    re.is_match(&subject)
                }
                _ => {
                    if nocase {
                        pat.to_lowercase() == subject.to_lowercase()
                    } else {
                        pat == subject
                    }
                }
            }
        };
        if matched {
            let mut b = 2 * k + 1;
            while b < pairs.len() && pairs[b].as_str() == "-" {
                b += 2;
            }
            if b >= pairs.len() {
                return err(&format!(
                    "no body specified for pattern \"{}\"",
                    pairs[2 * k].as_str()
                ));
            }
            return interp.eval_value(&pairs[b]);
        }
    }
    Ok(Value::empty())
}

/// Implements Tcl's `lmap varList list ?varList list ...? command`.
pub fn cmd_lmap(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let (groups, iters) = var_groups(argv, "lmap")?;
    let body = &argv[argv.len() - 1];
    let mut out = Vec::new();
    for k in 0..iters {
        set_iteration(interp, &groups, k)?;
        match interp.eval_value(body) {
            Ok(v) => out.push(v),
            Err(e) => match e.code() {
                ResultCode::Break => break,
                ResultCode::Continue => {}
                _ => return Err(e),
            },
        }
    }
    Ok(crate::tcl_list(out))
}
