//! The `namespace` command: its subcommands (`eval`, `inscope`, `current`,
//! `qualifiers`, `tail`, `exists`, `parent`, `children`, `delete`, `which`, `origin`,
//! `export`, `import`, `forget`, `code`, `upvar`, `path`; `ensemble` is in
//! [`ensembles`](super::ensembles)), the evaluation of a `namespace eval` body and
//! the deletion of a namespace.

use super::*;

/// Runs `script` as the body of `namespace eval` (or `namespace inscope`) in `ns`.
fn eval_in_namespace(interp: &mut Interp, ns: &str, script: &Value, argv: &[Value]) -> MoltResult {
    let what = if argv.get(1).map(|v| v.as_str()) == Some("inscope") {
        "inscope"
    } else {
        "eval"
    };
    create_ns(ns);
    flush_links(interp);
    let caller_links = current_links(interp);
    let caller_vars: Vec<String> = interp
        .vars_in_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .collect();
    let logical = logical_level() + 1;
    // Globals are visible, except those that a namespace variable shadows or will
    // shadow (declared by a `variable` command of the script itself).
    let mut shadowed: Vec<String> = if ns == "::" {
        Vec::new()
    } else {
        ns_var_tails(interp, ns)
    };
    if ns != "::" {
        for words in errorinfo::top_level_commands(script.as_str()) {
            if words.first().map(String::as_str) == Some("variable") {
                for (k, w) in words.iter().enumerate().skip(1) {
                    if k % 2 == 1 && !w.contains(['$', '[', '\\', '"', '{']) {
                        shadowed.push(tcl_tail(w));
                    }
                }
            }
        }
    }
    interp.push_scope();
    let real = interp.scope_level();
    for g in interp.vars_in_global_scope() {
        let g = g.as_str();
        if !g.contains("::") && !shadowed.iter().any(|s| s == g) {
            interp.upvar(0, g);
        }
    }
    let mut links = Vec::new();
    if ns != "::" {
        for t in ns_var_tails(interp, ns) {
            let key = format!("{}{}", member_prefix(ns), t);
            let s = target_snap(interp, 0, &key);
            restore(interp, &t, s, None);
            links.push((t, 0usize, key));
        }
    }
    STATE.with(|s| {
        s.borrow_mut().frames.push(Frame {
            real,
            logical,
            call: argv.to_vec(),
            links,
            caller_vars,
        })
    });
    with_ns_state(|s| s.eval_levels.push(real));
    let prepared = runtime_script(script);
    let result = in_namespace(interp, ns, logical, |interp| interp.eval_value(&prepared));
    with_ns_state(|s| s.eval_levels.pop());
    let frame = STATE.with(|s| s.borrow_mut().frames.pop());
    let mut linked = Vec::new();
    if let Some(frame) = frame {
        copy_out_links(interp, &frame.links);
        linked = frame.links.into_iter().map(|(l, _, _)| l).collect();
    }
    // Variables the script created are namespace variables.
    let created: Vec<String> = interp
        .vars_in_local_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !linked.contains(n))
        .collect();
    let mut created = created;
    created.sort();
    for n in &created {
        let key = format!("{}{}", member_prefix(ns), n);
        note_ns_var(&key);
        let s = snap(interp, n);
        with_var_at(interp, 0, &key, |interp| restore(interp, &key, s, None));
    }
    interp.pop_scope();
    for (local, level, target) in &caller_links {
        let sn = target_snap(interp, *level, target);
        restore(interp, local, sn, None);
    }
    match result {
        Err(e) if e.code() == ResultCode::Error => {
            let (mut e, line) = crate::control::errorinfo::locate(e, script.as_str());
            e.add_error_info(&format!(
                "    (in namespace {what} \"{ns}\" script line {line})"
            ));
            e.add_error_info("    invoked from within");
            e.add_error_info(&format!("\"{}\"", crate::tcl_list(argv).as_str()));
            Err(e)
        }
        r => r,
    }
}

/// Deletes namespace `ns`, its children, commands and variables.
fn delete_ns(interp: &mut Interp, ns: &str) {
    let prefix = member_prefix(ns);
    let children: Vec<String> = with_ns_state(|s| {
        s.spaces
            .iter()
            .filter(|n| n.as_str() == ns || n.starts_with(&format!("{ns}::")))
            .cloned()
            .collect()
    });
    let dangling: Vec<String> = with_ns_state(|s| {
        s.imports
            .iter()
            .filter(|(_, v)| v.starts_with(&prefix))
            .map(|(k, _)| k.clone())
            .collect()
    });
    let mut cmds: Vec<String> = interp
        .command_names()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| n.starts_with(&prefix) || n.starts_with(&format!("::{prefix}")))
        .collect();
    for d in dangling {
        cmds.push(format!("::{d}"));
        cmds.push(d);
    }
    with_plain_commands(interp, |interp| {
        for c in &cmds {
            if interp.has_command(c) {
                interp.remove_command(c);
            }
        }
    });
    STATE.with(|s| s.borrow_mut().procs.retain(|k, _| !k.starts_with(&prefix)));
    let vars: Vec<String> = interp
        .vars_in_global_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| n.starts_with(&prefix))
        .collect();
    for v in vars {
        with_var_at(interp, 0, &v, |interp| interp.unset(&v));
    }
    with_ns_state(|s| {
        s.spaces.retain(|n| !children.contains(n));
        s.declared.retain(|k| !k.starts_with(&prefix));
        s.imports
            .retain(|k, v| !k.starts_with(&prefix) && !v.starts_with(&prefix));
        s.ensembles.retain(|k, _| !k.starts_with(&prefix));
        let gone: Vec<String> = s
            .cmd_table
            .alive
            .iter()
            .filter(|k| k.starts_with(&prefix))
            .cloned()
            .collect();
        for k in gone {
            s.cmd_table.deleted(&k);
        }
        let gone: Vec<String> = s
            .var_table
            .alive
            .iter()
            .filter(|k| k.starts_with(&prefix))
            .cloned()
            .collect();
        for k in gone {
            s.var_table.deleted(&k);
        }
        for c in &children {
            s.ns_table.deleted(c);
        }
        for c in &children {
            s.exports.remove(c);
            s.paths.remove(c);
        }
        s.generation += 1;
    });
    refresh(interp);
}

/// `namespace import ?-force? ?pattern ...?`.
pub(super) fn import(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    let mut i = 2;
    let mut force = false;
    if argv.get(i).map(|v| v.as_str()) == Some("-force") {
        force = true;
        i += 1;
    }
    let cur = current_namespace();
    if i == argv.len() {
        let prefix = member_prefix(&cur);
        let mut v: Vec<Value> = with_ns_state(|s| {
            s.imports
                .keys()
                .filter_map(|k| k.strip_prefix(&prefix).map(str::to_string))
                .filter(|t| !t.contains("::"))
                .map(Value::from)
                .collect()
        });
        v.sort_by(|a, b| a.as_str().cmp(b.as_str()));
        return Ok(crate::tcl_list(v));
    }
    for pat in &argv[i..] {
        let p = pat.as_str();
        let q = tcl_qualifiers(p);
        if q.is_empty() && !p.starts_with("::") {
            return err(&format!("no namespace specified in import pattern \"{p}\""));
        }
        let Some(ns) = (if q.is_empty() {
            Some("::".to_string())
        } else {
            find_ns(&q)
        }) else {
            return err(&format!("unknown namespace in import pattern \"{p}\""));
        };
        let tail = tcl_tail(p);
        let exported = exported_commands(interp, &ns);
        for t in direct_commands(interp, &ns) {
            if !glob_match(&tail, &t, false) || !exported.contains(&t) {
                continue;
            }
            let orig = format!("{}{}", member_prefix(&ns), t);
            let key = format!("{}{}", member_prefix(&cur), t);
            if key == orig {
                continue;
            }
            let exists = with_plain_commands(interp, |interp| interp.has_command(&key));
            let is_import = with_ns_state(|s| s.imports.contains_key(&key));
            if exists && !force && !is_import {
                return err(&format!("can't import command \"{t}\": already exists"));
            }
            let Some(f) = alias_fn(&orig) else { continue };
            with_ns_state(|s| s.imports.insert(key.clone(), orig.clone()));
            add_command_key(interp, &key, f);
        }
    }
    Ok(Value::empty())
}

/// Implements Tcl's `namespace subcommand ?arg ...?`.
pub fn cmd_namespace(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("namespace subcommand ?arg ...?");
    }
    let arg = |i: usize| argv.get(i).map(|v| v.as_str()).unwrap_or("");
    let n = argv.len();
    match argv[1].as_str() {
        "eval" => {
            if n < 4 {
                return wrong_args("namespace eval name arg ?arg...?");
            }
            let ns = target_ns(arg(2));
            let script = if n == 4 {
                argv[3].clone()
            } else {
                crate::lists::concat_values(&argv[3..])
            };
            eval_in_namespace(interp, &ns, &script, argv)
        }
        "inscope" => {
            if n < 4 {
                return wrong_args("namespace inscope name arg ?arg...?");
            }
            let ns = existing_ns(arg(2))?;
            let script = if n == 4 {
                argv[3].clone()
            } else {
                let mut l = crate::lists::as_list(&argv[3])?.to_vec();
                l.extend(argv[4..].iter().cloned());
                crate::tcl_list(l)
            };
            eval_in_namespace(interp, &ns, &script, argv)
        }
        "current" => {
            if n != 2 {
                return wrong_args("namespace current");
            }
            Ok(Value::from(current_namespace()))
        }
        "qualifiers" => {
            if n != 3 {
                return wrong_args("namespace qualifiers string");
            }
            Ok(Value::from(tcl_qualifiers(arg(2))))
        }
        "tail" => {
            if n != 3 {
                return wrong_args("namespace tail string");
            }
            Ok(Value::from(tcl_tail(arg(2))))
        }
        "exists" => {
            if n != 3 {
                return wrong_args("namespace exists name");
            }
            Ok(Value::from(if find_ns(arg(2)).is_some() { "1" } else { "0" }))
        }
        "parent" => {
            if n > 3 {
                return wrong_args("namespace parent ?name?");
            }
            let ns = if n == 3 {
                existing_ns(arg(2))?
            } else {
                current_namespace()
            };
            if ns == "::" {
                return Ok(Value::empty());
            }
            Ok(Value::from(normalize(&tcl_qualifiers(&ns))))
        }
        "children" => {
            if n > 4 {
                return wrong_args("namespace children ?name? ?pattern?");
            }
            let ns = if n >= 3 {
                existing_ns(arg(2))?
            } else {
                current_namespace()
            };
            let pat = (n == 4).then(|| {
                let p = arg(3);
                if p.starts_with("::") {
                    p.to_string()
                } else if ns == "::" {
                    format!("::{p}")
                } else {
                    format!("{ns}::{p}")
                }
            });
            let kids: Vec<String> = with_ns_state(|s| {
                s.spaces
                    .iter()
                    .filter(|c| normalize(&tcl_qualifiers(c)) == ns && c.as_str() != "::")
                    .cloned()
                    .collect()
            });
            let prefix = if ns == "::" { "::".to_string() } else { format!("{ns}::") };
            let kids: Vec<Value> = with_ns_state(|s| {
                let tails: Vec<String> =
                    kids.iter().map(|k| k[prefix.len()..].to_string()).collect();
                hash_order(&s.ns_table, &prefix, tails)
            })
            .into_iter()
            .map(|t| format!("{prefix}{t}"))
                .filter(|c| pat.as_ref().map(|p| glob_match(p, c, false)).unwrap_or(true))
                .map(Value::from)
                .collect();
            Ok(crate::tcl_list(kids))
        }
        "delete" => {
            for name in &argv[2..] {
                if find_ns(name.as_str()).is_none() {
                    return err(&format!(
                        "unknown namespace \"{}\" in namespace delete command",
                        name.as_str()
                    ));
                }
            }
            for name in &argv[2..] {
                if let Some(ns) = find_ns(name.as_str()) {
                    if ns != "::" {
                        delete_ns(interp, &ns);
                    }
                }
            }
            Ok(Value::empty())
        }
        "which" => {
            let (kind, name) = match n {
                3 => ("-command", arg(2)),
                4 => (arg(2), arg(3)),
                _ => return wrong_args("namespace which ?-command? ?-variable? name"),
            };
            match kind {
                "-command" => Ok(Value::from(
                    resolve_command(interp, name)
                        .map(|k| qualify_key(&k))
                        .unwrap_or_default(),
                )),
                "-variable" => Ok(Value::from(which_variable(interp, name))),
                _ => wrong_args("namespace which ?-command? ?-variable? name"),
            }
        }
        "origin" => {
            if n != 3 {
                return wrong_args("namespace origin name");
            }
            match resolve_command(interp, arg(2)) {
                Some(k) => Ok(Value::from(qualify_key(&original_key(&k)))),
                None => err(&format!(
                    "invalid command name \"{}\"",
                    arg(2)
                )),
            }
        }
        "export" => {
            let cur = current_namespace();
            let mut i = 2;
            if arg(2) == "-clear" {
                with_ns_state(|s| s.exports.remove(&cur));
                i = 3;
            }
            if n == 2 {
                let v = with_ns_state(|s| s.exports.get(&cur).cloned().unwrap_or_default());
                return Ok(crate::tcl_list(v.into_iter().map(Value::from).collect::<Vec<_>>()));
            }
            for p in &argv[i..] {
                if p.as_str().contains("::") {
                    return err(&format!(
                        "invalid export pattern \"{}\": pattern can't specify a namespace",
                        p.as_str()
                    ));
                }
                with_ns_state(|s| {
                    let e = s.exports.entry(cur.clone()).or_default();
                    if !e.iter().any(|x| x == p.as_str()) {
                        e.push(p.as_str().to_string());
                    }
                });
            }
            Ok(Value::empty())
        }
        "import" => import(interp, argv),
        "forget" => {
            let cur = current_namespace();
            for p in &argv[2..] {
                let tail = tcl_tail(p.as_str());
                let keys: Vec<String> = with_ns_state(|s| {
                    s.imports
                        .keys()
                        .filter(|k| {
                            k.strip_prefix(&member_prefix(&cur))
                                .map(|t| !t.contains("::") && glob_match(&tail, t, false))
                                .unwrap_or(false)
                        })
                        .cloned()
                        .collect()
                });
                for k in keys {
                    remove_command_key(interp, &k);
                }
            }
            Ok(Value::empty())
        }
        "ensemble" => ensemble(interp, argv),
        "code" => {
            if n != 3 {
                return wrong_args("namespace code arg");
            }
            if arg(2).starts_with("::namespace inscope ") {
                return Ok(argv[2].clone());
            }
            Ok(crate::tcl_list(vec![
                Value::from("::namespace"),
                Value::from("inscope"),
                Value::from(current_namespace()),
                argv[2].clone(),
            ]))
        }
        "upvar" => {
            if n < 3 || n % 2 == 0 {
                return wrong_args("namespace upvar ns ?otherVar myVar ...?");
            }
            let ns = existing_ns(arg(2))?;
            let mut i = 3;
            while i + 1 < n {
                let other = arg(i);
                let key = if other.starts_with("::") {
                    var_key(other)
                } else {
                    var_key(&format!("{}::{}", if ns == "::" { "" } else { &ns }, other))
                };
                flush_links(interp);
                link_local(interp, arg(i + 1), &key);
                i += 2;
            }
            Ok(Value::empty())
        }
        "path" => {
            let cur = current_namespace();
            if n == 2 {
                let v = with_ns_state(|s| s.paths.get(&cur).cloned().unwrap_or_default());
                return Ok(crate::tcl_list(v.into_iter().map(Value::from).collect::<Vec<_>>()));
            }
            if n != 3 {
                return wrong_args("namespace path ?pathList?");
            }
            let mut list = Vec::new();
            for p in crate::lists::as_list(&argv[2])?.iter() {
                list.push(existing_ns(p.as_str())?);
            }
            with_ns_state(|s| s.paths.insert(cur.clone(), list));
            refresh(interp);
            Ok(Value::empty())
        }
        other => err(&format!(
            "unknown or ambiguous subcommand \"{other}\": must be children, code, current, delete, ensemble, eval, exists, export, forget, import, inscope, origin, parent, path, qualifiers, tail, unknown, upvar, or which"
        )),
    }
}

/// The namespace `name` names (resolved from the current one), or Tcl's error for one
/// that does not exist: `namespace "x" not found in "::cur"`.
fn existing_ns(name: &str) -> Result<String, Exception> {
    find_ns(name).ok_or_else(|| {
        Exception::molt_err(Value::from(format!(
            "namespace \"{}\" not found in \"{}\"",
            name,
            current_namespace()
        )))
    })
}
