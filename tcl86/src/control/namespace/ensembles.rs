//! Ensembles: `namespace ensemble create|configure|exists`, their options, and the
//! ensemble command that dispatches a subcommand.

use super::*;

/// An ensemble's configuration (`namespace ensemble create|configure`).
#[derive(Clone)]
pub(super) struct Ensemble {
    /// Its namespace.
    ns: String,
    /// `-map`: subcommand → command prefix.
    map: Option<Vec<(String, Value)>>,
    /// `-subcommands`: the subcommands, if not the map's keys or the exports.
    subcommands: Option<Vec<String>>,
    /// `-prefixes`: whether unique prefixes are accepted.
    prefixes: bool,
    /// `-parameters` and `-unknown`, kept for `configure` only.
    parameters: Value,
    unknown: Value,
}

/// The ensemble command (created by `namespace ensemble create`).
pub fn call_ensemble(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    let key = resolve_command(interp, argv[0].as_str())
        .unwrap_or_else(|| argv[0].as_str().trim_start_matches("::").to_string());
    let key = original_key(&key);
    let Some(ens) = with_ns_state(|s| s.ensembles.get(&key).cloned()) else {
        return err(&format!("invalid command name \"{}\"", argv[0].as_str()));
    };
    let ns = ens.ns.clone();
    let map = ens.map.clone();
    if argv.len() < 2 {
        return wrong_args(&format!("{} subcommand ?arg ...?", argv[0].as_str()));
    }
    let mut subs: Vec<String> = match (&ens.subcommands, &map) {
        (Some(sc), _) => sc.clone(),
        (None, Some(m)) => m.iter().map(|(k, _)| k.clone()).collect(),
        (None, None) => exported_commands(interp, &ns),
    };
    subs.sort();
    subs.dedup();
    let sub = argv[1].as_str();
    let chosen = if subs.iter().any(|s| s == sub) {
        Some(sub.to_string())
    } else if !ens.prefixes {
        None
    } else {
        let m: Vec<&String> = subs
            .iter()
            .filter(|s| s.starts_with(sub) && !sub.is_empty())
            .collect();
        (m.len() == 1).then(|| m[0].clone())
    };
    let Some(chosen) = chosen else {
        let list = match subs.len() {
            0 => String::new(),
            1 => subs[0].clone(),
            n => format!("{}, or {}", subs[..n - 1].join(", "), subs[n - 1]),
        };
        let what = if ens.prefixes {
            "unknown or ambiguous"
        } else {
            "unknown"
        };
        return err(&format!("{what} subcommand \"{sub}\": must be {list}"));
    };
    let target = map
        .as_ref()
        .and_then(|m| m.iter().find(|(k, _)| *k == chosen).map(|(_, v)| v.clone()));
    let mut words: Vec<Value> = match target {
        Some(target) => crate::lists::as_list(&target)?.to_vec(),
        None => vec![Value::from(format!(
            "{}::{}",
            if ns == "::" { "" } else { &ns },
            chosen
        ))],
    };
    words.extend(argv[2..].iter().cloned());
    let target = words[0].as_str().to_string();
    let in_ns = |interp: &mut Interp| resolve_command(interp, &target);
    let resolved = in_namespace(interp, &ns, logical_level(), in_ns);
    match resolved {
        Some(k) if STATE.with(|s| s.borrow().procs.contains_key(&original_key(&k))) => {
            let mut w = words.clone();
            w[0] = Value::from(qualify_key(&k));
            let r = call_proc(interp, ctx, &w);
            // Tcl reports the ensemble call as it was written.
            r.map_err(|mut e| {
                let usage = format!("wrong # args: should be \"{}", w[0].as_str());
                let msg = e.value().as_str().to_string();
                if e.code() == ResultCode::Error
                    && msg.starts_with(&usage)
                    && e.error_info().as_str() == msg
                {
                    let called = format!("{} {}", argv[0].as_str(), argv[1].as_str());
                    let msg = msg.replacen(w[0].as_str(), &called, 1);
                    return Exception::molt_err2(
                        e.error_data()
                            .map(|d| d.error_code())
                            .unwrap_or_else(|| Value::from("NONE")),
                        Value::from(msg),
                    );
                }
                if e.code() == ResultCode::Error {
                    let info = e.error_info().as_str().to_string();
                    let written = crate::tcl_list(&w[..]).as_str().to_string();
                    let suffix = format!("\n\"{written}\"");
                    if let Some(head) = info.strip_suffix(&suffix) {
                        e = Exception::molt_return_err(
                            e.value(),
                            0,
                            e.error_data().map(|d| d.error_code()),
                            Some(Value::from(format!(
                                "{head}\n\"{}\"",
                                crate::tcl_list(argv).as_str()
                            ))),
                        );
                    }
                }
                e
            })
        }
        _ => {
            let list = crate::tcl_list(&words[..]);
            in_namespace(interp, &ns, logical_level(), |interp| {
                interp.eval_value(&list)
            })
        }
    }
}

/// `namespace ensemble create|exists ...`.
pub(super) fn ensemble(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    let Some(sub) = argv.get(2) else {
        return wrong_args("namespace ensemble subcommand ?arg ...?");
    };
    match sub.as_str() {
        "create" => {
            let cur = current_namespace();
            let mut name = cur.clone();
            let mut ens = Ensemble {
                ns: cur.clone(),
                map: None,
                subcommands: None,
                prefixes: true,
                parameters: Value::empty(),
                unknown: Value::empty(),
            };
            let mut i = 3;
            while i < argv.len() {
                let opt = argv[i].as_str();
                let Some(v) = argv.get(i + 1) else {
                    return wrong_args("namespace ensemble create ?option value ...?");
                };
                if opt == "-command" {
                    name = target_ns(v.as_str());
                } else {
                    ensemble_option(&mut ens, opt, v)?;
                }
                i += 2;
            }
            if name == "::" {
                return err("cannot create an ensemble for the global namespace");
            }
            let key = name[2..].to_string();
            with_ns_state(|s| s.ensembles.insert(key.clone(), ens));
            add_command_key(interp, &key, call_ensemble);
            Ok(Value::from(name))
        }
        "configure" => {
            let Some(n) = argv.get(3) else {
                return wrong_args(
                    "namespace ensemble configure cmdname ?-option value ...? ?arg ...?",
                );
            };
            let key = resolve_command(interp, n.as_str()).map(|k| original_key(&k));
            if key.is_none() {
                return err(&format!("unknown command \"{}\"", n.as_str()));
            }
            let Some((key, mut ens)) =
                key.and_then(|k| with_ns_state(|s| s.ensembles.get(&k).cloned()).map(|e| (k, e)))
            else {
                return err(&format!("\"{}\" is not an ensemble command", n.as_str()));
            };
            let list = |v: &Option<Vec<String>>| {
                crate::tcl_list(
                    v.iter()
                        .flatten()
                        .map(|s| Value::from(s.as_str()))
                        .collect::<Vec<_>>(),
                )
            };
            let map_value = |m: &Option<Vec<(String, Value)>>| {
                let mut kv = Vec::new();
                for (k, v) in m.iter().flatten() {
                    kv.push(Value::from(k.as_str()));
                    kv.push(v.clone());
                }
                crate::tcl_list(kv)
            };
            let get = |ens: &Ensemble, opt: &str| -> MoltResult {
                Ok(match opt {
                    "-map" => map_value(&ens.map),
                    "-namespace" => Value::from(ens.ns.as_str()),
                    "-parameters" => ens.parameters.clone(),
                    "-prefixes" => Value::from(if ens.prefixes { "1" } else { "0" }),
                    "-subcommands" => list(&ens.subcommands),
                    "-unknown" => ens.unknown.clone(),
                    _ => return err(&format!(
                        "bad option \"{opt}\": must be -map, -namespace, -parameters, -prefixes, -subcommands, or -unknown"
                    )),
                })
            };
            match argv.len() {
                4 => {
                    let mut out = Vec::new();
                    for o in [
                        "-map",
                        "-namespace",
                        "-parameters",
                        "-prefixes",
                        "-subcommands",
                        "-unknown",
                    ] {
                        out.push(Value::from(o));
                        out.push(get(&ens, o)?);
                    }
                    Ok(crate::tcl_list(out))
                }
                5 => get(&ens, argv[4].as_str()),
                _ => {
                    for pair in argv[4..].chunks(2) {
                        let Some(v) = pair.get(1) else {
                            return err(&format!("value for \"{}\" missing", pair[0].as_str()));
                        };
                        if pair[0].as_str() == "-namespace" {
                            return err("option -namespace is read-only");
                        }
                        ensemble_option(&mut ens, pair[0].as_str(), v)?;
                    }
                    with_ns_state(|s| s.ensembles.insert(key, ens));
                    Ok(Value::empty())
                }
            }
        }
        "exists" => {
            let Some(n) = argv.get(3) else {
                return wrong_args("namespace ensemble exists cmdname");
            };
            let k = resolve_command(interp, n.as_str());
            let yes = k
                .map(|k| original_key(&k))
                .map(|k| with_ns_state(|s| s.ensembles.contains_key(&k)))
                .unwrap_or(false);
            Ok(Value::from(if yes { "1" } else { "0" }))
        }
        other => err(&format!(
            "bad subcommand \"{other}\": must be configure, create, or exists"
        )),
    }
}

/// Sets one option of an ensemble (`-map`, `-subcommands`, `-prefixes`, `-parameters`,
/// `-unknown`).
fn ensemble_option(ens: &mut Ensemble, opt: &str, v: &Value) -> Result<(), Exception> {
    match opt {
        "-map" => {
            let l = crate::lists::as_list(v)?;
            if l.len() % 2 != 0 {
                return err("missing value to go with key");
            }
            // A target's command is qualified with the namespace current now, as Tcl does.
            let cur = current_namespace();
            let mut m: Vec<(String, Value)> = Vec::new();
            for pair in l.chunks(2) {
                let mut words = crate::lists::as_list(&pair[1])?.to_vec();
                if let Some(w) = words.first_mut() {
                    if !w.as_str().starts_with("::") {
                        *w = Value::from(join(&cur, w.as_str()));
                    }
                }
                let k = pair[0].as_str().to_string();
                let v = crate::tcl_list(words);
                match m.iter_mut().find(|(mk, _)| *mk == k) {
                    Some(e) => e.1 = v,
                    None => m.push((k, v)),
                }
            }
            ens.map = (!m.is_empty()).then_some(m);
        }
        "-subcommands" => {
            let l = crate::lists::as_list(v)?;
            ens.subcommands =
                (!l.is_empty()).then(|| l.iter().map(|s| s.as_str().to_string()).collect());
        }
        "-prefixes" => {
            ens.prefixes = match v.as_str() {
                "1" | "true" | "yes" | "on" => true,
                "0" | "false" | "no" | "off" => false,
                other => {
                    return err(&format!(
                        "expected boolean value but got \"{other}\""
                    ))
                }
            }
        }
        "-parameters" => ens.parameters = v.clone(),
        "-unknown" => ens.unknown = v.clone(),
        _ => {
            return err(&format!(
                "bad option \"{opt}\": must be -command, -map, -parameters, -prefixes, -subcommands, or -unknown"
            ))
        }
    }
    Ok(())
}
