//! Variable scopes: `global`, `upvar`, `uplevel`, and the emulated `upvar` aliases with
//! differing names (copied in, written back).

use super::*;

/// The renamed `upvar` aliases of the frame at the interpreter's current scope (none if the
/// current scope is not a proc frame of ours).
pub(super) fn current_links(interp: &Interp) -> Vec<(String, usize, String)> {
    STATE.with(|s| {
        s.borrow()
            .frames
            .last()
            .filter(|f| f.real == interp.scope_level())
            .map(|f| f.links.clone())
            .unwrap_or_default()
    })
}

/// Writes the current frame's renamed `upvar` aliases back to their targets (so that a
/// direct access to a target sees the alias's latest value).
pub fn flush_links(interp: &mut Interp) {
    adopt_namespace_locals(interp);
    let links = current_links(interp);
    if !links.is_empty() {
        copy_out_links(interp, &links);
    }
}

/// Writes `upvar` aliases with differing names back to their targets.
pub(super) fn copy_out_links(interp: &mut Interp, links: &[(String, usize, String)]) {
    for (local, level, target) in links {
        let s = snap(interp, local);
        target_write(interp, *level, target, s);
    }
}

/// Splits `name(index)` into its parts.
pub(super) fn split_elem(target: &str) -> Option<(&str, &str)> {
    let p = target.find('(')?;
    if !target.ends_with(')') {
        return None;
    }
    Some((&target[..p], &target[p + 1..target.len() - 1]))
}

/// Reads an alias target (a variable or an array element) at molt level `level`.
pub(super) fn target_snap(interp: &mut Interp, level: usize, target: &str) -> Snap {
    match split_elem(target) {
        Some((base, idx)) => with_var_at(interp, level, base, |interp| {
            match interp.element(base, idx) {
                Ok(v) => Snap::Scalar(v),
                Err(_) => Snap::Missing,
            }
        }),
        None => with_var_at(interp, level, target, |interp| snap(interp, target)),
    }
}

/// Writes an alias target (a variable or an array element) at molt level `level`.
pub(super) fn target_write(interp: &mut Interp, level: usize, target: &str, s: Snap) {
    match split_elem(target) {
        Some((base, idx)) => with_var_at(interp, level, base, |interp| match s {
            Snap::Scalar(v) => {
                let _ = interp.set_element(base, idx, v);
            }
            Snap::Missing => interp.unset_element(base, idx),
            Snap::Array(_) => {}
        }),
        None => with_var_at(interp, level, target, |interp| {
            restore(interp, target, s, Some(level))
        }),
    }
}

/// Implements Tcl's `global ?varName ...?`.
pub fn cmd_global(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if interp.scope_level() == 0 || in_namespace_eval_frame(interp) {
        return Ok(Value::empty());
    }
    flush_links(interp);
    for name in &argv[1..] {
        let n = name.as_str().trim_start_matches("::");
        interp.upvar(0, n);
    }
    Ok(Value::empty())
}

/// Implements Tcl's `upvar ?level? otherVar myVar ?otherVar myVar ...?`.
pub fn cmd_upvar(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let usage = "upvar ?level? otherVar localVar ?otherVar localVar ...?";
    if argv.len() < 3 {
        return wrong_args(usage);
    }
    let looks = looks_like_level(argv[1].as_str());
    let (target, mut i) = match parse_level(argv[1].as_str()) {
        Some(t) if argv.len() % 2 == 0 => (t, 2),
        None if looks && argv.len() % 2 == 0 => {
            return err(&format!("bad level \"{}\"", argv[1].as_str()))
        }
        _ => (logical_level().saturating_sub(1), 1),
    };
    if (argv.len() - i) % 2 != 0 {
        return wrong_args(usage);
    }
    let cur = logical_level();
    if cur == 0 && target == 0 && argv.len() - i == 2 && argv[i].as_str() == argv[i + 1].as_str() {
        return Ok(Value::empty());
    }
    let real = real_of_logical(target);
    while i + 1 < argv.len() {
        let other = var_key(argv[i].as_str());
        let local = argv[i + 1].as_str().to_string();
        i += 2;
        if other == local && real < interp.scope_level() && !other.contains('(') {
            interp.upvar(real, &local);
            continue;
        }
        // Differing names: molt can only alias same-named variables, so copy the value in
        // now and write it back when this frame ends.
        let (oname, oidx) = match other.find('(') {
            Some(p) if other.ends_with(')') => (
                other[..p].to_string(),
                Some(other[p + 1..other.len() - 1].to_string()),
            ),
            _ => (other.clone(), None),
        };
        let target = match &oidx {
            Some(idx) => format!("{}({})", oname, idx),
            None => oname.clone(),
        };
        let s = target_snap(interp, real, &target);
        restore(interp, &local, s, None);
        STATE.with(|st| {
            if let Some(f) = st.borrow_mut().frames.last_mut() {
                f.links.push((local.clone(), real, target.clone()));
            }
        });
    }
    Ok(Value::empty())
}

/// Implements Tcl's `uplevel ?level? arg ?arg ...?`.
pub fn cmd_uplevel(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("uplevel ?level? command ?arg ...?");
    }
    let looks = looks_like_level(argv[1].as_str());
    let (target, first) = match parse_level(argv[1].as_str()) {
        Some(t) if argv.len() > 2 => (t, 2),
        None if looks && argv.len() > 2 => {
            return err(&format!("bad level \"{}\"", argv[1].as_str()))
        }
        _ => (logical_level().saturating_sub(1), 1),
    };
    let script = if argv.len() - first == 1 {
        argv[first].clone()
    } else {
        crate::lists::concat_values(&argv[first..])
    };
    let script = runtime_script(&script);
    let cur = logical_level();
    let what = "\"uplevel\" body";
    if target == cur {
        let r = interp.eval_value(&script);
        return errorinfo::annotate(r, script.as_str(), what, Some(argv));
    }
    flush_links(interp);
    let real = real_of_logical(target);
    let names: Vec<String> = if real == 0 {
        interp
            .vars_in_global_scope()
            .iter()
            .map(|v| v.as_str().to_string())
            .collect()
    } else {
        STATE.with(|s| {
            s.borrow()
                .frames
                .iter()
                .find(|f| f.real == real + 1 || f.real > real)
                .map(|f| f.caller_vars.clone())
                .unwrap_or_default()
        })
    };
    interp.push_scope();
    for n in &names {
        interp.upvar(real, n);
    }
    let rl = interp.scope_level();
    STATE.with(|s| {
        s.borrow_mut().frames.push(Frame {
            real: rl,
            logical: target,
            call: Vec::new(),
            links: Vec::new(),
            caller_vars: Vec::new(),
        })
    });
    let ns = namespace_at_level(target);
    let result = in_namespace(interp, &ns, target, |interp| interp.eval_value(&script));
    let result = errorinfo::annotate(result, script.as_str(), what, Some(argv));
    let frame = STATE.with(|s| s.borrow_mut().frames.pop());
    if let Some(frame) = frame {
        copy_out_links(interp, &frame.links);
    }
    // Variables the script created belong to the target level.
    let created: Vec<String> = interp
        .vars_in_local_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .collect();
    for n in &created {
        let s = snap(interp, n);
        interp.unset(n);
        interp.upvar(real, n);
        restore(interp, n, s, Some(real));
    }
    if real > 0 {
        STATE.with(|s| {
            if let Some(f) = s
                .borrow_mut()
                .frames
                .iter_mut()
                .find(|f| f.real == real + 1)
            {
                f.caller_vars.extend(created.iter().cloned());
            }
        });
    }
    interp.pop_scope();
    // Pick up changes the script made to targets of this frame's renamed aliases.
    let links = current_links(interp);
    for (local, level, target) in &links {
        let sn = target_snap(interp, *level, target);
        restore(interp, local, sn, None);
    }
    result
}
