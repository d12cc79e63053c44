//! Namespace variables: the molt key of a qualified variable name, `variable` and the
//! links it makes, `namespace which -variable`, the variables of a `namespace eval`
//! body, `info vars`/`locals` and the listing order of namespace variables.

use super::*;

/// The molt key of the variable a name refers to: `::a::x` → `a::x`, `::x` → `x`, a
/// relative qualified name first in the current namespace, then in the global one; an
/// unqualified name is returned as it is. The array index, if any, is kept.
pub fn var_key(name: &str) -> String {
    let (base, idx) = match name.find('(') {
        Some(p) if name.ends_with(')') => (&name[..p], &name[p..]),
        _ => (name, ""),
    };
    if !base.contains("::") {
        return name.to_string();
    }
    // The common `::name` of a global.
    if let Some(rest) = name.strip_prefix("::") {
        if !rest.is_empty() && !rest.split('(').next().unwrap_or(rest).contains(':') {
            return rest.to_string();
        }
    }
    let key = if base.starts_with("::") {
        let n = normalize_var(base);
        n[2..].to_string()
    } else {
        let cur = current_namespace();
        let local = normalize_var(&format!(
            "{}::{}",
            if cur == "::" { "" } else { &cur },
            base
        ));
        let ns = normalize(&tcl_qualifiers(&local));
        if cur != "::" && ns_exists(&ns) {
            local[2..].to_string()
        } else {
            normalize_var(&format!("::{base}"))[2..].to_string()
        }
    };
    format!("{key}{idx}")
}

/// [`normalize`] for a variable name, keeping an empty tail (`::a::` stays `::a::`).
fn normalize_var(name: &str) -> String {
    let q = normalize(&tcl_qualifiers(name));
    let t = tcl_tail(name);
    if q == "::" {
        format!("::{t}")
    } else {
        format!("{q}::{t}")
    }
}

/// The variables of namespace `ns` (tails), existing or declared.
pub(super) fn ns_var_tails(interp: &Interp, ns: &str) -> Vec<String> {
    let prefix = member_prefix(ns);
    let mut out: Vec<String> = interp
        .vars_in_global_scope()
        .iter()
        .filter_map(|v| v.as_str().strip_prefix(&prefix).map(str::to_string))
        .filter(|t| !t.contains("::"))
        .collect();
    with_ns_state(|s| {
        for d in &s.declared {
            if let Some(t) = d.strip_prefix(&prefix) {
                if !t.contains("::") && !out.iter().any(|o| o == t) {
                    out.push(t.to_string());
                }
            }
        }
    });
    out.sort();
    out
}

/// Links local `local` of the current frame to the global variable `key` (a copy link
/// when the names differ, see the module documentation).
pub(super) fn link_local(interp: &mut Interp, local: &str, key: &str) {
    if interp.scope_level() == 0 {
        return;
    }
    if local == key {
        interp.upvar(0, local);
        return;
    }
    let linked_elsewhere = interp.vars_in_scope().iter().any(|v| v.as_str() == local)
        && !interp
            .vars_in_local_scope()
            .iter()
            .any(|v| v.as_str() == local);
    if linked_elsewhere {
        // An `upvar`/`global` alias that molt cannot unlink: left as it is.
        return;
    }
    let s = target_snap(interp, 0, key);
    restore(interp, local, s, None);
    let level = interp.scope_level();
    STATE.with(|st| {
        if let Some(f) = st.borrow_mut().frames.last_mut() {
            if f.real == level {
                f.links.retain(|(l, _, _)| l != local);
                f.links.push((local.to_string(), 0, key.to_string()));
            }
        }
    });
}

/// Implements Tcl's `variable ?name value ...? name ?value?`.
pub fn cmd_variable(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let cur = current_namespace();
    let mut i = 1;
    while i < argv.len() {
        let name = argv[i].as_str();
        if name.contains('(') && name.ends_with(')') {
            return err(&format!(
                "can't define \"{name}\": name refers to an element in an array"
            ));
        }
        let key = if name.contains("::") {
            var_key(name)
        } else {
            format!("{}{}", member_prefix(&cur), name)
        };
        note_ns_var(&key);
        if let Some(v) = argv.get(i + 1) {
            flush_links(interp);
            let v = v.clone();
            with_var_at(interp, 0, &key, |interp| interp.set_scalar(&key, v))?;
        } else {
            with_ns_state(|s| s.declared.insert(key.clone()));
        }
        link_local(interp, &tcl_tail(name), &key);
        i += 2;
    }
    Ok(Value::empty())
}

/// `info vars ::ns::pattern` (a qualified pattern): the matching variables of that
/// namespace, fully qualified. `None` for an unqualified pattern.
pub(in crate::control) fn info_vars_qualified(
    interp: &Interp,
    pattern: Option<&Value>,
) -> Option<Value> {
    let p = pattern?.as_str();
    if !p.contains("::") {
        return None;
    }
    let (ns, tail) = pattern_namespace(p);
    let mut out = Vec::new();
    if let Some(ns) = ns {
        let names = if ns == "::" {
            let mut v: Vec<String> = interp
                .vars_in_global_scope()
                .iter()
                .map(|v| v.as_str().to_string())
                .filter(|n| !n.contains("::"))
                .collect();
            v.sort();
            v
        } else {
            let tails = ns_var_tails(interp, &ns);
            let prefix = member_prefix(&ns);
            with_ns_state(|s| hash_order(&s.var_table, &prefix, tails))
        };
        for t in names {
            if glob_match(&tail, &t, false) {
                out.push(Value::from(format!(
                    "{}::{}",
                    if ns == "::" { "" } else { &ns },
                    t
                )));
            }
        }
    }
    Some(crate::tcl_list(out))
}

/// `namespace which -variable name`: the fully qualified name of the namespace or global
/// variable `name` refers to, or empty.
pub(super) fn which_variable(interp: &mut Interp, name: &str) -> String {
    let exists = |interp: &mut Interp, key: &str| {
        with_ns_state(|s| s.declared.contains(key))
            || with_var_at(interp, 0, key, |i| i.var_exists(&Value::from(key)))
    };
    if name.contains("::") {
        let key = var_key(name);
        return if exists(interp, &key) {
            qualify_key(&key)
        } else {
            String::new()
        };
    }
    flush_links(interp);
    let cur = current_namespace();
    let key = format!("{}{}", member_prefix(&cur), name);
    if exists(interp, &key) {
        return qualify_key(&key);
    }
    if exists(interp, name) {
        return qualify_key(name);
    }
    String::new()
}

/// The error of setting a qualified variable whose namespace does not exist (Tcl's
/// `can't set "a::x": parent namespace doesn't exist`), if it is one.
pub fn check_var_namespace(name: &str) -> Result<(), Exception> {
    let base = name.split('(').next().unwrap_or(name);
    if !base.contains("::") {
        return Ok(());
    }
    let key = var_key(base);
    let ns = ns_of_key(&key);
    if ns_exists(&ns) {
        return Ok(());
    }
    err(&format!(
        "can't set \"{name}\": parent namespace doesn't exist"
    ))
}

/// Runs [`crate::with_qualified`] for a variable access that may fail, so that the error
/// message names the variable as written (`can't read "::a::x": ...`), not its molt key.
pub fn with_qualified_named(
    interp: &mut Interp,
    name: &Value,
    f: impl FnOnce(&mut Interp, &Value) -> MoltResult,
) -> MoltResult {
    crate::with_qualified(interp, name, f).map_err(|e| {
        let written = name.as_str();
        let key = var_key(written);
        let msg = e.value().as_str().to_string();
        let from = format!("\"{key}\"");
        if key == written || e.code() != ResultCode::Error || !msg.contains(&from) {
            return e;
        }
        let msg = msg.replacen(&from, &format!("\"{written}\""), 1);
        Exception::molt_err2(
            e.error_data()
                .map(|d| d.error_code())
                .unwrap_or_else(|| Value::from("NONE")),
            Value::from(msg),
        )
    })
}

/// Whether the current scope is the frame of a `namespace eval` body (where `global` does
/// nothing and there are no local variables, as in Tcl).
pub fn in_namespace_eval_frame(interp: &Interp) -> bool {
    let level = interp.scope_level();
    with_ns_state(|s| s.eval_levels.last() == Some(&level))
}

/// `info locals`: the local variables of the current frame, less those linked to other
/// variables (`variable`, `upvar` with another name); none in a `namespace eval` body.
pub(in crate::control) fn local_names(interp: &Interp) -> Vec<String> {
    if in_namespace_eval_frame(interp) {
        return Vec::new();
    }
    let linked: Vec<String> = current_links(interp)
        .into_iter()
        .map(|(l, _, _)| l)
        .collect();
    interp
        .vars_in_local_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !n.contains("::") && !linked.contains(n))
        .collect()
}

/// `info vars`: the names visible in the current frame — in a `namespace eval` body those
/// of the namespace's variables too (declared ones included), as in Tcl.
pub(in crate::control) fn visible_var_names(interp: &Interp) -> Vec<String> {
    let mut names: Vec<String> = interp
        .vars_in_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !n.contains("::"))
        .collect();
    if in_namespace_eval_frame(interp) {
        for t in ns_var_tails(interp, &current_namespace()) {
            if !names.contains(&t) {
                names.push(t);
            }
        }
    }
    names
}

/// Records that the namespace variable `key` (a molt key, array index dropped) exists now,
/// for the order `info vars` lists a namespace's variables in.
pub fn note_ns_var(key: &str) {
    let base = key.split('(').next().unwrap_or(key);
    if !base.contains("::") {
        return;
    }
    with_ns_state(|s| s.var_table.created(base));
}

/// Records that the namespace variable `key` was unset.
pub fn forget_ns_var(key: &str) {
    if !key.contains("::") || key.contains('(') {
        return;
    }
    with_ns_state(|s| {
        s.var_table.deleted(key);
        s.declared.remove(key);
    });
}

/// In a `namespace eval` body, the variables created since the body began (neither
/// globals nor known namespace variables) are namespace variables: links to them are
/// added so that the namespace variable is up to date before a procedure call or a
/// qualified access (see [`flush_links`]).
pub fn adopt_namespace_locals(interp: &mut Interp) {
    if !in_namespace_eval_frame(interp) {
        return;
    }
    let ns = current_namespace();
    let linked: Vec<String> = current_links(interp)
        .into_iter()
        .map(|(l, _, _)| l)
        .collect();
    let created: Vec<String> = interp
        .vars_in_local_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !linked.contains(n))
        .collect();
    if created.is_empty() {
        return;
    }
    let level = interp.scope_level();
    let mut created = created;
    created.sort();
    for n in &created {
        note_ns_var(&format!("{}{}", member_prefix(&ns), n));
    }
    STATE.with(|st| {
        if let Some(f) = st.borrow_mut().frames.last_mut() {
            if f.real == level {
                for n in created {
                    let key = format!("{}{}", member_prefix(&ns), n);
                    f.links.push((n, 0, key));
                }
            }
        }
    });
}
