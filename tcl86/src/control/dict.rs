//! `dict`: the subcommands molt lacks or gets wrong; the rest go to molt's own `dict`.

use super::*;

/// Implements the `dict` subcommands molt lacks or gets wrong (`create`, `for`, `incr`,
/// `append`, `lappend`, `merge`, `replace`, `keys`/`values` with a pattern, `filter`, `map`,
/// `update`, `with`) and forwards the rest to molt's `dict`.
pub fn cmd_dict(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    // The subcommands that take a variable: a qualified name reaches the namespace or
    // global variable.
    let takes_var = matches!(
        argv.get(1).map(|v| v.as_str()),
        Some("set" | "unset" | "append" | "lappend" | "incr" | "update" | "with")
    );
    match argv.get(2) {
        Some(name) if takes_var && name.as_str().contains("::") => {
            crate::with_qualified(interp, name, |interp, key| {
                let mut a = argv.to_vec();
                a[2] = key.clone();
                dict_cmd(interp, &a)
            })
        }
        _ => dict_cmd(interp, argv),
    }
}

/// `dict`, its variable name resolved.
fn dict_cmd(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("dict subcommand ?arg ...?");
    }
    let sub = argv[1].as_str();
    let pairs = |v: &Value| -> Result<Vec<(Value, Value)>, Exception> {
        let l = v.to_list()?;
        if l.len() % 2 != 0 {
            return err("missing value to go with key");
        }
        Ok(l.chunks(2).map(|c| (c[0].clone(), c[1].clone())).collect())
    };
    let build = |kv: &[(Value, Value)]| -> Value {
        let flat: Vec<Value> = kv
            .iter()
            .flat_map(|(k, v)| [k.clone(), v.clone()])
            .collect();
        crate::tcl_list(flat)
    };
    let put = |kv: &mut Vec<(Value, Value)>, k: &Value, v: Value| match kv
        .iter_mut()
        .find(|(x, _)| x.as_str() == k.as_str())
    {
        Some(e) => e.1 = v,
        None => kv.push((k.clone(), v)),
    };
    match sub {
        "for" => {
            if argv.len() != 5 {
                return wrong_args("dict for {keyVarName valueVarName} dictionary script");
            }
            let names = argv[2].to_list()?;
            if names.len() != 2 {
                return err("must have exactly two variable names");
            }
            for (k, v) in pairs(&argv[3])? {
                interp.set_var(&names[0], k)?;
                interp.set_var(&names[1], v)?;
                if loop_body(interp, &argv[4])? {
                    break;
                }
            }
            Ok(Value::empty())
        }
        "incr" | "append" | "lappend" => {
            if argv.len() < 4 {
                return wrong_args(&format!("dict {} dictVarName key ?value ...?", sub));
            }
            let cur = if interp.var_exists(&argv[2]) {
                interp.var(&argv[2])?
            } else {
                Value::empty()
            };
            let mut kv = pairs(&cur)?;
            let key = &argv[3];
            let old = kv
                .iter()
                .find(|(k, _)| k.as_str() == key.as_str())
                .map(|(_, v)| v.clone());
            let new = match sub {
                "incr" => {
                    let by = match argv.get(4) {
                        Some(b) => parse_int(b.as_str()).ok_or_else(|| {
                            Exception::molt_err(Value::from(format!(
                                "expected integer but got \"{}\"",
                                b.as_str()
                            )))
                        })?,
                        None => 1,
                    };
                    let o = match &old {
                        Some(o) => parse_int(o.as_str()).ok_or_else(|| {
                            Exception::molt_err(Value::from(format!(
                                "expected integer but got \"{}\"",
                                o.as_str()
                            )))
                        })?,
                        None => 0,
                    };
                    Value::from((o + by).to_string())
                }
                "append" => {
                    let mut s = old.map(|o| o.as_str().to_string()).unwrap_or_default();
                    for a in &argv[4..] {
                        s.push_str(a.as_str());
                    }
                    Value::from(s)
                }
                _ => {
                    let mut l = match old {
                        Some(o) => o.to_list()?,
                        None => Vec::new(),
                    };
                    l.extend_from_slice(&argv[4..]);
                    crate::tcl_list(l)
                }
            };
            put(&mut kv, key, new);
            interp.set_var_return(&argv[2], build(&kv))
        }
        "merge" => {
            if argv.len() == 3 {
                // One dictionary: validated, and returned as it is (as Tcl does).
                dict_pairs(&argv[2])?;
                return Ok(argv[2].clone());
            }
            let mut kv = Vec::new();
            for d in &argv[2..] {
                for (k, v) in dict_pairs(d)? {
                    put(&mut kv, &k, v);
                }
            }
            Ok(build(&kv))
        }
        "create" => {
            if argv.len() % 2 != 0 {
                return wrong_args("dict create ?key value ...?");
            }
            let mut kv = Vec::new();
            for c in argv[2..].chunks(2) {
                dict_put(&mut kv, &c[0], c[1].clone());
            }
            Ok(dict_value(&kv))
        }
        "keys" | "values" => dict_keys_values(sub, argv),
        "filter" => dict_filter(interp, argv),
        "map" => dict_map(interp, argv),
        "update" => dict_update(interp, argv),
        "with" => dict_with(interp, argv),
        "replace" => {
            if argv.len() < 3 || argv.len() % 2 != 1 {
                return wrong_args("dict replace dictionary ?key value ...?");
            }
            let mut kv = pairs(&argv[2])?;
            for c in argv[3..].chunks(2) {
                put(&mut kv, &c[0], c[1].clone());
            }
            Ok(build(&kv))
        }
        _ => {
            let mut words = vec![Value::from("::molt_dict")];
            words.extend_from_slice(&argv[1..]);
            interp.eval_value(&Value::from(words))
        }
    }
}

/// The entries of a dictionary value in order, a repeated key keeping its first place and
/// its last value (as Tcl reads a dictionary from a list).
fn dict_pairs(v: &Value) -> Result<Vec<(Value, Value)>, Exception> {
    let l = v.to_list()?;
    if l.len() % 2 != 0 {
        return err("missing value to go with key");
    }
    let mut kv: Vec<(Value, Value)> = Vec::with_capacity(l.len() / 2);
    for c in l.chunks(2) {
        dict_put(&mut kv, &c[0], c[1].clone());
    }
    Ok(kv)
}

/// Sets `k` to `v` in `kv`, in place if the key is there, else at the end.
fn dict_put(kv: &mut Vec<(Value, Value)>, k: &Value, v: Value) {
    match kv.iter_mut().find(|(x, _)| x.as_str() == k.as_str()) {
        Some(e) => e.1 = v,
        None => kv.push((k.clone(), v)),
    }
}

/// The dictionary value of entries `kv`.
fn dict_value(kv: &[(Value, Value)]) -> Value {
    let flat: Vec<Value> = kv
        .iter()
        .flat_map(|(k, v)| [k.clone(), v.clone()])
        .collect();
    crate::tcl_list(flat)
}

/// The value of `key` in `kv`.
fn dict_lookup<'a>(kv: &'a [(Value, Value)], key: &Value) -> Option<&'a Value> {
    kv.iter()
        .find(|(k, _)| k.as_str() == key.as_str())
        .map(|(_, v)| v)
}

/// `dict keys dictionary ?pattern?` and `dict values dictionary ?pattern?`.
fn dict_keys_values(sub: &str, argv: &[Value]) -> MoltResult {
    if !(3..=4).contains(&argv.len()) {
        return wrong_args(&format!("dict {sub} dictionary ?pattern?"));
    }
    let kv = dict_pairs(&argv[2])?;
    let pat = argv.get(3).map(|p| p.as_str());
    let out: Vec<Value> = kv
        .into_iter()
        .map(|(k, v)| if sub == "keys" { k } else { v })
        .filter(|x| pat.is_none_or(|p| glob_match(p, x.as_str(), false)))
        .collect();
    Ok(crate::tcl_list(out))
}

/// The loop variables `{keyVarName valueVarName}` of `dict filter script` and `dict map`.
fn two_names(v: &Value) -> Result<(Value, Value), Exception> {
    let names = v.to_list()?;
    if names.len() != 2 {
        return err("must have exactly two variable names");
    }
    Ok((names[0].clone(), names[1].clone()))
}

/// `dict filter dictionary key|value ?globPattern ...?` and
/// `dict filter dictionary script {keyVarName valueVarName} filterScript`.
fn dict_filter(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    if argv.len() < 4 {
        return wrong_args("dict filter dictionary filterType ?arg ...?");
    }
    let word = argv[3].as_str();
    let types = ["key", "script", "value"];
    let matching: Vec<&str> = types
        .iter()
        .copied()
        .filter(|t| !word.is_empty() && t.starts_with(word))
        .collect();
    let kind = match matching.as_slice() {
        [one] => *one,
        _ => {
            let what = if word.is_empty() { "ambiguous" } else { "bad" };
            return err(&format!(
                "{what} filterType \"{word}\": must be key, script, or value"
            ));
        }
    };
    if kind != "script" {
        let kv = dict_pairs(&argv[2])?;
        let pats = &argv[4..];
        let out: Vec<(Value, Value)> = kv
            .into_iter()
            .filter(|(k, v)| {
                let x = if kind == "key" { k } else { v };
                pats.iter()
                    .any(|p| glob_match(p.as_str(), x.as_str(), false))
            })
            .collect();
        return Ok(dict_value(&out));
    }
    if argv.len() != 6 {
        return wrong_args("dict filter dictionary script {keyVarName valueVarName} filterScript");
    }
    let (kname, vname) = two_names(&argv[4])?;
    let kv = dict_pairs(&argv[2])?;
    let mut out = Vec::new();
    for (k, v) in kv {
        interp.set_var(&kname, k.clone())?;
        interp.set_var(&vname, v.clone())?;
        match interp.eval_value(&argv[5]) {
            Ok(r) => match crate::num::parse_bool(r.as_str()) {
                Some(true) => out.push((k, v)),
                Some(false) => {}
                None => {
                    return err(&format!(
                        "expected boolean value but got \"{}\"",
                        r.as_str()
                    ))
                }
            },
            Err(e) => match e.code() {
                ResultCode::Break => break,
                ResultCode::Continue => {}
                _ => return Err(e),
            },
        }
    }
    Ok(dict_value(&out))
}

/// `dict map {keyVarName valueVarName} dictionary script`: a dictionary of each key (the
/// key variable's value after the script) and the script's result; `break` gives an empty
/// dictionary, `continue` leaves the entry out.
fn dict_map(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    if argv.len() != 5 {
        return wrong_args("dict map {keyVarName valueVarName} dictionary script");
    }
    let (kname, vname) = two_names(&argv[2])?;
    let kv = dict_pairs(&argv[3])?;
    let mut out = Vec::new();
    for (k, v) in kv {
        interp.set_var(&kname, k)?;
        interp.set_var(&vname, v)?;
        match interp.eval_value(&argv[4]) {
            Ok(r) => {
                let key = interp.var(&kname)?;
                dict_put(&mut out, &key, r);
            }
            Err(e) => match e.code() {
                ResultCode::Break => return Ok(Value::empty()),
                ResultCode::Continue => {}
                _ => return Err(e),
            },
        }
    }
    Ok(dict_value(&out))
}

/// Writes the variables named in `vars` (key, variable name) back into the dictionary in
/// variable `dict_var`, if that still exists: a variable that exists sets its key, one
/// that does not removes it. `path` leads to a nested dictionary (`dict with`); when the
/// path no longer leads to one, nothing is written.
fn write_back(
    interp: &mut Interp,
    dict_var: &Value,
    path: &[Value],
    vars: &[(Value, Value)],
) -> Result<(), Exception> {
    if !interp.var_exists(dict_var) {
        return Ok(());
    }
    let outer = interp.var(dict_var)?;
    // The dictionaries along the path, outermost first.
    let mut levels = vec![dict_pairs(&outer)?];
    for key in path {
        let inner = match dict_lookup(levels.last().expect("a level"), key) {
            Some(v) => v.clone(),
            None => return Ok(()),
        };
        match dict_pairs(&inner) {
            Ok(kv) => levels.push(kv),
            Err(_) => return Ok(()),
        }
    }
    let mut inner = levels.pop().expect("the innermost level");
    for (key, var) in vars {
        if interp.var_exists(var) {
            let v = interp.var(var)?;
            dict_put(&mut inner, key, v);
        } else {
            inner.retain(|(k, _)| k.as_str() != key.as_str());
        }
    }
    let mut value = dict_value(&inner);
    for key in path.iter().rev() {
        let mut up = levels.pop().expect("a level per key");
        dict_put(&mut up, key, value);
        value = dict_value(&up);
    }
    interp.set_var(dict_var, value)?;
    Ok(())
}

/// `dict update dictVarName key varName ?key varName ...? script`.
fn dict_update(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    if argv.len() < 6 || argv.len() % 2 != 0 {
        return wrong_args("dict update dictVarName key varName ?key varName ...? script");
    }
    let kv = dict_pairs(&interp.var(&argv[2])?)?;
    let vars: Vec<(Value, Value)> = argv[3..argv.len() - 1]
        .chunks(2)
        .map(|c| (c[0].clone(), c[1].clone()))
        .collect();
    for (key, var) in &vars {
        match dict_lookup(&kv, key) {
            Some(v) => {
                interp.set_var(var, v.clone())?;
            }
            None => {
                if interp.var_exists(var) {
                    interp.unset_var(var);
                }
            }
        }
    }
    let result = interp.eval_value(&argv[argv.len() - 1]);
    write_back(interp, &argv[2], &[], &vars)?;
    result
}

/// `dict with dictVarName ?key ...? script`: the entries of the (nested) dictionary as
/// variables around `script`, written back after it.
fn dict_with(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    if argv.len() < 4 {
        return wrong_args("dict with dictVarName ?key ...? script");
    }
    let path = &argv[3..argv.len() - 1];
    let mut kv = dict_pairs(&interp.var(&argv[2])?)?;
    for key in path {
        let inner = match dict_lookup(&kv, key) {
            Some(v) => v.clone(),
            None => return err(&format!("key \"{}\" not known in dictionary", key.as_str())),
        };
        kv = dict_pairs(&inner)?;
    }
    let mut vars = Vec::with_capacity(kv.len());
    for (k, v) in kv {
        interp.set_var(&k, v)?;
        vars.push((k.clone(), k));
    }
    let result = interp.eval_value(&argv[argv.len() - 1]);
    write_back(interp, &argv[2], path, &vars)?;
    result
}
