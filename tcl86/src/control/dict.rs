//! `dict`: the subcommands molt lacks or gets wrong; the rest go to molt's own `dict`.

use super::*;

/// Implements the `dict` subcommands molt lacks (`for`, `incr`, `append`, `lappend`,
/// `merge`, `replace`, `with`-free basics) and forwards the rest to molt's `dict`.
pub fn cmd_dict(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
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
            let mut kv = Vec::new();
            for d in &argv[2..] {
                for (k, v) in pairs(d)? {
                    put(&mut kv, &k, v);
                }
            }
            Ok(build(&kv))
        }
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
