//! The commands of namespaces: the resolution of a command name from the current
//! namespace (following imports), the aliases that activate a namespace's commands,
//! the creation, renaming and removal of commands under their molt keys, and the
//! listings of `info commands`/`procs`.

use super::*;

/// The molt key of the command a name resolves to from the current namespace, if any.
pub fn resolve_command(interp: &Interp, name: &str) -> Option<String> {
    if let Some(rest) = name.strip_prefix("::") {
        let key = normalize(&format!("::{rest}"))[2..].to_string();
        return interp.has_command(&key).then_some(key);
    }
    let cur = current_namespace();
    if cur != "::" {
        let key = format!("{}{}", member_prefix(&cur), name);
        if interp.has_command(&key) {
            return Some(key);
        }
        let path = with_ns_state(|s| s.paths.get(&cur).cloned().unwrap_or_default());
        for p in path {
            let key = format!("{}{}", member_prefix(&p), name);
            if interp.has_command(&key) {
                return Some(key);
            }
        }
    }
    if name.starts_with(STASH) || !interp.has_command(name) {
        return None;
    }
    // An active alias: its target.
    let target = with_ns_state(|s| {
        s.active.as_ref().and_then(|(ns, aliases)| {
            aliases
                .iter()
                .any(|(a, _)| a == name)
                .then(|| format!("{}{}", member_prefix(ns), name))
        })
    });
    match target {
        Some(t) if interp.has_command(&t) => Some(t),
        _ => Some(name.to_string()),
    }
}

/// The key of the procedure definition a call of `name` runs (following imports).
pub(in crate::control) fn proc_key(interp: &Interp, name: &str) -> String {
    let key =
        resolve_command(interp, name).unwrap_or_else(|| name.trim_start_matches("::").to_string());
    original_key(&key)
}

/// Follows imports to the original command's key.
pub(super) fn original_key(key: &str) -> String {
    let mut key = key.to_string();
    for _ in 0..16 {
        match with_ns_state(|s| s.imports.get(&key).cloned()) {
            Some(k) => key = k,
            None => break,
        }
    }
    key
}

/// The namespace of a command key (`a::b::c` → `::a::b`).
pub(in crate::control) fn ns_of_key(key: &str) -> String {
    normalize(&tcl_qualifiers(&qualify_key(key)))
}

/// The command function of a command key we can alias (procedures, imports, ensembles).
pub(super) fn alias_fn(key: &str) -> Option<molt::CommandFunc> {
    let k = original_key(key);
    if STATE.with(|s| s.borrow().procs.contains_key(&k)) {
        return Some(call_proc);
    }
    if with_ns_state(|s| s.ensembles.contains_key(&k)) {
        return Some(call_ensemble);
    }
    None
}

/// Removes the aliases of the active namespace, restoring what they shadowed.
fn deactivate(interp: &mut Interp) {
    let active = with_ns_state(|s| s.active.take());
    if let Some((_, aliases)) = active {
        for (alias, stashed) in aliases.into_iter().rev() {
            if interp.has_command(&alias) {
                interp.remove_command(&alias);
            }
            if stashed {
                interp.rename_command(&format!("{STASH}{alias}"), &alias);
            }
        }
    }
}

/// Registers the aliases of namespace `ns` (see the module documentation).
fn activate(interp: &mut Interp, ns: &str) {
    if with_ns_state(|s| {
        s.active
            .as_ref()
            .map(|(n, _)| n == ns)
            .unwrap_or(ns == "::")
    }) {
        return;
    }
    deactivate(interp);
    if ns == "::" {
        return;
    }
    let wanted = aliases_of(interp, ns);
    let mut aliases = Vec::new();
    for (rel, f) in wanted {
        let stashed = interp.has_command(&rel);
        if stashed {
            interp.rename_command(&rel, &format!("{STASH}{rel}"));
        }
        interp.add_command(&rel, f);
        aliases.push((rel, stashed));
    }
    with_ns_state(|s| s.active = Some((ns.to_string(), aliases)));
}

/// The aliases namespace `ns` needs (cached until commands change).
fn aliases_of(interp: &Interp, ns: &str) -> Vec<(String, molt::CommandFunc)> {
    let cached = with_ns_state(|s| {
        s.alias_cache
            .get(ns)
            .filter(|(g, _)| *g == s.generation)
            .map(|(_, v)| v.clone())
    });
    if let Some(v) = cached {
        return v;
    }
    let names: Vec<String> = interp
        .command_names()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !n.starts_with("::") && n.contains("::"))
        .collect();
    let mut wanted: Vec<(String, String)> = Vec::new();
    let prefix = member_prefix(ns);
    for n in &names {
        if let Some(rel) = n.strip_prefix(&prefix) {
            wanted.push((rel.to_string(), n.clone()));
        }
    }
    let path = with_ns_state(|s| s.paths.get(ns).cloned().unwrap_or_default());
    for p in path {
        let pp = member_prefix(&p);
        for n in &names {
            if let Some(rel) = n.strip_prefix(&pp) {
                if !rel.contains("::") && !wanted.iter().any(|(r, _)| r == rel) {
                    wanted.push((rel.to_string(), n.clone()));
                }
            }
        }
    }
    let v: Vec<(String, molt::CommandFunc)> = wanted
        .into_iter()
        .filter_map(|(rel, key)| alias_fn(&key).map(|f| (rel, f)))
        .collect();
    with_ns_state(|s| {
        let g = s.generation;
        s.alias_cache.insert(ns.to_string(), (g, v.clone()))
    });
    v
}

/// Notes that commands were created, renamed or deleted (the alias cache is stale).
fn commands_changed() {
    with_ns_state(|s| s.generation += 1);
}

/// Re-registers the aliases after commands were created, renamed or deleted.
pub(in crate::control) fn refresh(interp: &mut Interp) {
    commands_changed();
    deactivate(interp);
    let cur = current_namespace();
    activate(interp, &cur);
}

/// Runs `f` with the command table as it is without namespace aliases (to create, rename
/// or delete commands), then re-activates the current namespace.
pub(in crate::control) fn with_plain_commands<T>(
    interp: &mut Interp,
    f: impl FnOnce(&mut Interp) -> T,
) -> T {
    deactivate(interp);
    let r = f(interp);
    commands_changed();
    let cur = current_namespace();
    activate(interp, &cur);
    r
}

/// Runs `f` with `ns` as the current namespace (at Tcl level `level`).
pub(in crate::control) fn in_namespace<T>(
    interp: &mut Interp,
    ns: &str,
    level: usize,
    f: impl FnOnce(&mut Interp) -> T,
) -> T {
    let same = current_namespace() == ns;
    with_ns_state(|s| s.stack.push((ns.to_string(), level)));
    if !same {
        activate(interp, ns);
    }
    let r = f(interp);
    with_ns_state(|s| s.stack.pop());
    if !same {
        let cur = current_namespace();
        activate(interp, &cur);
    }
    r
}

/// The namespace that was current at Tcl level `level` (for `uplevel`).
pub(in crate::control) fn namespace_at_level(level: usize) -> String {
    with_ns_state(|s| {
        s.stack
            .iter()
            .rev()
            .find(|(_, l)| *l <= level)
            .map(|(n, _)| n.clone())
            .unwrap_or_else(|| "::".into())
    })
}

/// The molt key of the procedure a `proc` command defines, or its error.
pub(in crate::control) fn proc_definition_key(name: &str) -> Result<String, Exception> {
    let full = target_ns(name);
    let key = if full == "::" {
        String::new()
    } else {
        full[2..].to_string()
    };
    let ns = normalize(&tcl_qualifiers(&full));
    if !ns_exists(&ns) || key.is_empty() {
        return err(&format!(
            "can't create procedure \"{name}\": unknown namespace"
        ));
    }
    // The new command replaces an imported one of that name.
    with_ns_state(|s| s.imports.remove(&key));
    Ok(key)
}

/// The molt key a command renamed to `name` gets; its namespace is created if need be
/// (as Tcl's `rename` does).
pub(in crate::control) fn rename_target_key(name: &str) -> String {
    let full = target_ns(name);
    create_ns(&normalize(&tcl_qualifiers(&full)));
    with_ns_state(|s| s.imports.remove(full.trim_start_matches("::")));
    full.trim_start_matches("::").to_string()
}

/// Registers a command under its molt key and its `::`-qualified name.
pub(in crate::control) fn add_command_key(interp: &mut Interp, key: &str, f: molt::CommandFunc) {
    with_ns_state(|s| s.cmd_table.created(key));
    with_plain_commands(interp, |interp| {
        interp.add_command(key, f);
        interp.add_command(&qualify_key(key), f);
    });
}

/// Notes that the command `key` went away by a rename (for the listing order).
pub(in crate::control) fn command_gone(key: &str) {
    with_ns_state(|s| s.cmd_table.deleted(key));
}

/// Removes a command registered with [`add_command_key`] (and its `::` name).
pub(in crate::control) fn remove_command_key(interp: &mut Interp, key: &str) {
    with_plain_commands(interp, |interp| {
        if interp.has_command(key) {
            interp.remove_command(key);
        }
        let q = qualify_key(key);
        if interp.has_command(&q) {
            interp.remove_command(&q);
        }
    });
    with_ns_state(|s| {
        s.imports.remove(key);
        s.ensembles.remove(key);
        s.cmd_table.deleted(key);
        s.generation += 1;
    });
}

/// Whether a molt command name is one of this module's helper names (a `::`-qualified
/// duplicate, a shadowed command or an active alias of a nested command), which
/// `info commands` does not list.
fn hidden_command(name: &str) -> bool {
    name.starts_with("::") || name.starts_with(STASH)
}

/// The commands of `ns` that match its export patterns (tails, sorted).
pub(super) fn exported_commands(interp: &Interp, ns: &str) -> Vec<String> {
    let pats = with_ns_state(|s| s.exports.get(ns).cloned().unwrap_or_default());
    let mut v: Vec<String> = direct_commands(interp, ns)
        .into_iter()
        .filter(|t| pats.iter().any(|p| glob_match(p, t, false)))
        .collect();
    v.sort();
    v
}

/// [`direct_commands`] in the order Tcl's hash table of the namespace lists them (for a
/// namespace other than the global one, whose builtins' order is unknown: name order).
fn ordered_direct_commands(interp: &Interp, ns: &str) -> Vec<String> {
    let present = direct_commands(interp, ns);
    if ns == "::" {
        return present;
    }
    let prefix = member_prefix(ns);
    with_ns_state(|s| hash_order(&s.cmd_table, &prefix, present))
}

/// The commands directly in `ns` (tails).
pub(super) fn direct_commands(interp: &Interp, ns: &str) -> Vec<String> {
    let prefix = member_prefix(ns);
    let mut v: Vec<String> = interp
        .command_names()
        .iter()
        .map(|n| n.as_str().to_string())
        .filter(|n| !hidden_command(n))
        .filter_map(|n| {
            if prefix.is_empty() {
                (!n.contains("::")).then_some(n)
            } else {
                n.strip_prefix(&prefix).map(str::to_string)
            }
        })
        .filter(|t| !t.contains("::"))
        .collect();
    if ns == "::" {
        // Shadowed globals and the aliases registered for the current namespace.
        let active = with_ns_state(|s| s.active.clone());
        if let Some((_, aliases)) = active {
            v.retain(|n| !aliases.iter().any(|(a, stashed)| a == n && !stashed));
        }
        for n in interp.command_names() {
            if let Some(t) = n.as_str().strip_prefix(STASH) {
                v.push(t.to_string());
            }
        }
    }
    v.sort();
    v.dedup();
    v
}

/// `info commands ?pattern?` with namespaces: a qualified pattern lists the matching
/// commands of that namespace, fully qualified; an unqualified one those of the current
/// namespace and the global ones.
pub(in crate::control) fn info_commands(
    interp: &Interp,
    pattern: Option<&Value>,
    procs_only: bool,
) -> Value {
    let is_proc = |key: &str| STATE.with(|s| s.borrow().procs.contains_key(&original_key(key)));
    let pat = pattern.map(|p| p.as_str().to_string());
    let mut out: Vec<String> = Vec::new();
    match &pat {
        Some(p) if p.contains("::") => {
            let (ns, tail) = pattern_namespace(p);
            if let Some(ns) = ns {
                let prefix = member_prefix(&ns);
                for t in ordered_direct_commands(interp, &ns) {
                    if glob_match(&tail, &t, false)
                        && (!procs_only || is_proc(&format!("{prefix}{t}")))
                    {
                        out.push(format!("{}::{}", if ns == "::" { "" } else { &ns }, t));
                    }
                }
            }
        }
        _ => {
            let cur = current_namespace();
            let mut names = Vec::new();
            if cur != "::" {
                let prefix = member_prefix(&cur);
                for t in ordered_direct_commands(interp, &cur) {
                    if !procs_only || is_proc(&format!("{prefix}{t}")) {
                        names.push(t);
                    }
                }
            }
            // `info procs` lists the current namespace's procedures only.
            if cur == "::" || !procs_only {
                for t in direct_commands(interp, "::") {
                    if !procs_only || is_proc(&t) {
                        names.push(t);
                    }
                }
            }
            for t in names {
                if pat
                    .as_deref()
                    .map(|p| glob_match(p, &t, false))
                    .unwrap_or(true)
                    && !out.contains(&t)
                {
                    out.push(t);
                }
            }
        }
    }
    crate::tcl_list(out.into_iter().map(Value::from).collect::<Vec<_>>())
}

/// Registers `::dict`, `::break`, `::continue` and `::throw`, the global commands that
/// [`crate::install`] does not register itself under their `::` names (molt's own
/// `break`, `continue` and `throw` are private to molt, so these are equivalents).
pub fn install_qualified_builtins(interp: &mut Interp) {
    fn brk(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
        if argv.len() != 1 {
            return wrong_args("break");
        }
        Err(Exception::molt_break())
    }
    fn cont(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
        if argv.len() != 1 {
            return wrong_args("continue");
        }
        Err(Exception::molt_continue())
    }
    fn throw(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
        if argv.len() != 3 {
            return wrong_args("throw type message");
        }
        Err(Exception::molt_err2(argv[1].clone(), argv[2].clone()))
    }
    interp.add_command("::break", brk);
    interp.add_command("::continue", cont);
    interp.add_command("::throw", throw);
    if interp.has_command("dict") {
        interp.add_command("::dict", cmd_dict);
    }
}
