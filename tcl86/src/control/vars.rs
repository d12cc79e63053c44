//! Variables and arrays: `set`, `unset`, `array`, and the hash-table order of array keys.

use super::*;

/// Implements Tcl's `array exists|get|names|size|set|unset arrayName ?arg ...?`.
pub fn cmd_array(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    match argv.get(2) {
        Some(name) if name.as_str().contains("::") => {
            crate::with_qualified(interp, name, |interp, key| {
                let mut a = argv.to_vec();
                a[2] = key.clone();
                array_cmd(interp, &a)
            })
        }
        _ => array_cmd(interp, argv),
    }
}

/// `array`, its array name resolved.
fn array_cmd(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    if argv.len() < 3 {
        let usage = match argv.get(1).map(|v| v.as_str()) {
            Some("get") | Some("names") | Some("unset") => {
                format!("array {} arrayName ?pattern?", argv[1].as_str())
            }
            Some("set") => "array set arrayName list".to_string(),
            Some("exists") | Some("size") => format!("array {} arrayName", argv[1].as_str()),
            _ => "array subcommand ?arg ...?".to_string(),
        };
        return wrong_args(&usage);
    }
    let sub = argv[1].as_str();
    let name = argv[2].as_str();
    let pat = argv.get(3).map(|v| v.as_str());
    let matches = |k: &str| pat.map(|p| glob_match(p, k, false)).unwrap_or(true);
    match sub {
        "exists" => Ok(Value::from(if interp.array_exists(name) { "1" } else { "0" })),
        "size" => Ok(Value::from(interp.array_size(name) as i64)),
        "names" => {
            let present: Vec<String> = interp.array_names(name).iter().map(|k| k.as_str().to_string()).collect();
            let names: Vec<Value> = tcl_key_order(name, present)
                .into_iter()
                .filter(|k| matches(k))
                .map(Value::from)
                .collect();
            Ok(crate::tcl_list(names))
        }
        "get" => {
            let present: Vec<String> = interp.array_names(name).iter().map(|k| k.as_str().to_string()).collect();
            let mut out = Vec::new();
            for k in tcl_key_order(name, present) {
                if matches(&k) {
                    if let Ok(v) = interp.element(name, &k) {
                        out.push(Value::from(k.as_str()));
                        out.push(v);
                    }
                }
            }
            Ok(crate::tcl_list(out))
        }
        "set" => {
            if argv.len() != 4 {
                return wrong_args("array set arrayName list");
            }
            let kv = argv[3].to_list()?;
            if kv.len() % 2 != 0 {
                return err("list must have an even number of elements");
            }
            if !interp.array_exists(name) && interp.var_exists(&argv[2]) {
                let key = kv.first().map(|k| k.as_str().to_string()).unwrap_or_default();
                return err(&format!("can't set \"{}({})\": variable isn't array", name, key));
            }
            interp.array_set(name, &kv)?;
            for pair in kv.chunks(2) {
                note_array_key(name, pair[0].as_str());
            }
            Ok(Value::empty())
        }
        "unset" => {
            match pat {
                None => {
                    if interp.array_exists(name) {
                        interp.unset(name);
                    }
                }
                Some(_) => {
                    for k in interp.array_names(name) {
                        if matches(k.as_str()) {
                            interp.unset_element(name, k.as_str());
                        }
                    }
                }
            }
            Ok(Value::empty())
        }
        _ => err(&format!(
            "unknown or ambiguous subcommand \"{}\": must be anymore, donesearch, exists, get, names, nextelement, set, size, startsearch, statistics, or unset",
            sub
        )),
    }
}

/// Implements Tcl's `unset ?-nocomplain? ?--? ?varName ...?`.
pub fn cmd_unset(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let mut i = 1;
    let mut complain = true;
    while i < argv.len() {
        match argv[i].as_str() {
            "-nocomplain" => complain = false,
            "--" => {
                i += 1;
                break;
            }
            _ => break,
        }
        i += 1;
    }
    for name in &argv[i..] {
        if name.as_str().contains("::") {
            forget_ns_var(&var_key(name.as_str()));
            let gone = crate::with_qualified(interp, name, |interp, n| {
                let exists = interp.var_exists(n);
                interp.unset_var(n);
                exists
            });
            if !gone && complain {
                return err(&format!(
                    "can't unset \"{}\": no such variable",
                    name.as_str()
                ));
            }
            continue;
        }
        if !interp.var_exists(name) {
            if complain {
                let n = name.as_str();
                let what = match n.find('(') {
                    Some(p) if n.ends_with(')') && interp.array_exists(&n[..p]) => {
                        "no such element in array"
                    }
                    _ => "no such variable",
                };
                return err(&format!("can't unset \"{}\": {}", n, what));
            }
            continue;
        }
        interp.unset_var(name);
    }
    Ok(Value::empty())
}

/// Implements Tcl's `set varName ?newValue?` (accepting `::name` for globals).
pub fn cmd_set(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    match argv.len() {
        2 => with_qualified_named(interp, &argv[1], |i, n| i.var(n)),
        3 => {
            check_var_namespace(argv[1].as_str())?;
            let s = argv[1].as_str().trim_start_matches("::");
            if let Some(p) = s.find('(') {
                if s.ends_with(')') {
                    note_array_key(&s[..p], &s[p + 1..s.len() - 1]);
                }
            }
            let v = argv[2].clone();
            if argv[1].as_str().contains("::") {
                note_ns_var(&var_key(argv[1].as_str()));
            }
            with_qualified_named(interp, &argv[1], |i, n| i.set_var_return(n, v))
        }
        _ => wrong_args("set varName ?newValue?"),
    }
}

/// Records the element named by a variable name of the form `name(key)`, if it is one.
pub fn note_var(var: &str) {
    let s = var.trim_start_matches("::");
    if let Some(p) = s.find('(') {
        if s.ends_with(')') {
            note_array_key(&s[..p], &s[p + 1..s.len() - 1]);
        }
    }
}

/// Records that element `key` of array `name` was (possibly) created.
pub fn note_array_key(name: &str, key: &str) {
    STATE.with(|s| {
        let mut st = s.borrow_mut();
        let v = st.array_keys.entry(name.to_string()).or_default();
        if !v.iter().any(|k| k == key) {
            v.push(key.to_string());
        }
    })
}

/// Tcl's string hash for hash-table keys.
pub(super) fn tcl_hash(key: &str) -> u32 {
    let mut r: u32 = 0;
    for b in key.bytes() {
        r = r.wrapping_add(r << 3).wrapping_add(b as u32);
    }
    r
}

/// Orders the present keys of array `name` as Tcl 8.6's hash table iterates them, given
/// the creation order we recorded (unrecorded keys count as created last, in sorted order).
pub(super) fn tcl_key_order(name: &str, present: Vec<String>) -> Vec<String> {
    let mut known = STATE.with(|s| s.borrow().array_keys.get(name).cloned().unwrap_or_default());
    known.retain(|k| present.contains(k));
    let mut extra: Vec<String> = present
        .iter()
        .filter(|k| !known.contains(k))
        .cloned()
        .collect();
    extra.sort();
    for k in &extra {
        note_array_key(name, k);
    }
    known.extend(extra);
    // Simulate insertion into a Tcl hash table: new entries go to the head of their bucket;
    // the table grows x4 when it holds 3 entries per bucket.
    let mut buckets: Vec<Vec<String>> = vec![Vec::new(); 4];
    let mut count = 0;
    for k in known {
        let n = buckets.len();
        buckets[(tcl_hash(&k) as usize) & (n - 1)].insert(0, k);
        count += 1;
        if count >= buckets.len() * 3 {
            let mut nb: Vec<Vec<String>> = vec![Vec::new(); buckets.len() * 4];
            let m = nb.len() - 1;
            for chain in &buckets {
                for k in chain {
                    nb[(tcl_hash(k) as usize) & m].insert(0, k.clone());
                }
            }
            buckets = nb;
        }
    }
    buckets.into_iter().flatten().collect()
}

/// Implements Tcl's `parray arrayName ?pattern?`: prints the elements of an array (those
/// whose names match the glob `pattern`), sorted by name, one `name(key) = value` line
/// each on stdout, the names padded to one width.
pub fn cmd_parray(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    if !(2..=3).contains(&argv.len()) {
        return wrong_args("parray a ?pattern?");
    }
    let name = argv[1].as_str();
    let entries = crate::with_qualified(interp, &argv[1], |interp, n| {
        let n = n.as_str();
        if !interp.array_exists(n) {
            return None;
        }
        let mut keys: Vec<String> = interp
            .array_names(n)
            .iter()
            .map(|k| k.as_str().to_string())
            .filter(|k| argv.get(2).is_none_or(|p| glob_match(p.as_str(), k, false)))
            .collect();
        keys.sort();
        let entries: Vec<(String, Value)> = keys
            .into_iter()
            .filter_map(|k| interp.element(n, &k).ok().map(|v| (k, v)))
            .collect();
        Some(entries)
    });
    let Some(entries) = entries else {
        return err(&format!("\"{name}\" isn't an array"));
    };
    let labels: Vec<String> = entries
        .iter()
        .map(|(k, _)| format!("{name}({k})"))
        .collect();
    let width = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    for (label, (_, value)) in labels.iter().zip(&entries) {
        let line = format!("{label:<width$} = {}", value.as_str());
        crate::io::cmd_puts(
            interp,
            ctx,
            &[
                Value::from("puts"),
                Value::from("stdout"),
                Value::from(line),
            ],
        )?;
    }
    Ok(Value::empty())
}
