//! List commands: `list llength lindex lrange lappend linsert lreplace lsort lsearch lassign
//! lrepeat lreverse lset concat join split`.

use super::num::{parse_double, parse_index, parse_int};
use super::strings::{build_regex, glob_match};
use super::{err, wrong_args};
use molt::{ContextID, Exception, Interp, MoltResult, Value};
use std::cmp::Ordering;

fn bad_index(s: &str) -> Exception {
    Exception::molt_err(Value::from(format!(
        "bad index \"{}\": must be integer?[+-]integer? or end?[+-]integer?",
        s
    )))
}

/// Resolves a list index against a length (may be out of range).
pub fn index_of(s: &str, len: usize) -> Result<i64, Exception> {
    parse_index(s, len).ok_or_else(|| bad_index(s))
}

thread_local! {
    /// Set while [`as_list`] parses, so that the panic hook stays quiet about molt's
    /// list parser (see there).
    static PARSING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// `v` as a Tcl list, as [`Value::as_list`] gives it, except that a list with an
/// unterminated quoted element (`"abc`, `a "b`), on which molt 0.3.1's parser panics, is
/// Tcl's error `unmatched open quote in list`. Every list argument is read through this.
pub fn as_list(v: &Value) -> Result<std::rc::Rc<molt::types::MoltList>, Exception> {
    static QUIET: std::sync::Once = std::sync::Once::new();
    QUIET.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !PARSING.with(|p| p.get()) {
                previous(info)
            }
        }));
    });
    PARSING.with(|p| p.set(true));
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| v.as_list()));
    PARSING.with(|p| p.set(false));
    r.unwrap_or_else(|_| {
        Err(Exception::molt_err(Value::from(
            "unmatched open quote in list",
        )))
    })
}

/// Concatenates values as `concat` does.
pub fn concat_values(args: &[Value]) -> Value {
    let parts: Vec<&str> = args
        .iter()
        .map(|v| v.as_str().trim_matches(|c: char| c.is_ascii_whitespace()))
        .filter(|s| !s.is_empty())
        .collect();
    Value::from(parts.join(" "))
}

/// Implements Tcl's `list ?arg ...?`.
pub fn cmd_list(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    Ok(super::tcl_list(&argv[1..]))
}

/// Implements Tcl's `llength list`.
pub fn cmd_llength(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 2 {
        return wrong_args("llength list");
    }
    Ok(Value::from(as_list(&argv[1])?.len() as i64))
}

fn lindex_path(list: &Value, indices: &[Value]) -> MoltResult {
    let mut cur = list.clone();
    for idx in indices {
        let l = as_list(&cur)?;
        let i = index_of(idx.as_str(), l.len())?;
        if i < 0 || i as usize >= l.len() {
            return Ok(Value::empty());
        }
        cur = l[i as usize].clone();
    }
    Ok(cur)
}

/// Implements Tcl's `lindex list ?index ...?`.
pub fn cmd_lindex(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("lindex list ?index ...?");
    }
    if argv.len() == 2 {
        return Ok(argv[1].clone());
    }
    if argv.len() == 3 {
        // A single argument may be a list of indices.
        if parse_index(argv[2].as_str(), 0).is_none() {
            let path = argv[2].to_list()?;
            return lindex_path(&argv[1], &path);
        }
    }
    lindex_path(&argv[1], &argv[2..])
}

/// Implements Tcl's `lrange list first last`.
pub fn cmd_lrange(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 4 {
        return wrong_args("lrange list first last");
    }
    let l = as_list(&argv[1])?;
    let first = index_of(argv[2].as_str(), l.len())?.max(0);
    let last = index_of(argv[3].as_str(), l.len())?.min(l.len() as i64 - 1);
    if first > last {
        return Ok(Value::empty());
    }
    Ok(super::tcl_list(&l[first as usize..=last as usize]))
}

/// Implements Tcl's `lappend varName ?value ...?`.
pub fn cmd_lappend(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("lappend varName ?value ...?");
    }
    super::control::note_var(argv[1].as_str());
    super::with_qualified(interp, &argv[1], |interp, name| {
        let mut l = if interp.var_exists(name) {
            interp.var(name)?.to_list()?
        } else {
            Vec::new()
        };
        l.extend_from_slice(&argv[2..]);
        interp.set_var_return(name, super::tcl_list(l))
    })
}

/// Implements Tcl's `linsert list index ?element ...?`.
pub fn cmd_linsert(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 3 {
        return wrong_args("linsert list index ?element ...?");
    }
    let mut l = argv[1].to_list()?;
    let i = index_of(argv[2].as_str(), l.len() + 1)?.clamp(0, l.len() as i64) as usize;
    for (k, v) in argv[3..].iter().enumerate() {
        l.insert(i + k, v.clone());
    }
    Ok(super::tcl_list(l))
}

/// Implements Tcl's `lreplace list first last ?element ...?`.
pub fn cmd_lreplace(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 4 {
        return wrong_args("lreplace list first last ?element ...?");
    }
    let mut l = argv[1].to_list()?;
    let len = l.len() as i64;
    let first = index_of(argv[2].as_str(), l.len())?.max(0);
    let last = index_of(argv[3].as_str(), l.len())?;
    let first = first.min(len);
    let last = last.min(len - 1);
    let count = if last >= first {
        (last - first + 1) as usize
    } else {
        0
    };
    let f = first as usize;
    l.splice(f..f + count, argv[4..].iter().cloned());
    Ok(super::tcl_list(l))
}

/// Tcl's `-dictionary` comparison.
pub fn dict_cmp(a: &str, b: &str) -> Ordering {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let (mut i, mut j) = (0, 0);
    let mut tie = Ordering::Equal;
    while i < a.len() && j < b.len() {
        if a[i].is_ascii_digit() && b[j].is_ascii_digit() {
            let si = i;
            while i < a.len() && a[i].is_ascii_digit() {
                i += 1;
            }
            let sj = j;
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            let na: String = a[si..i].iter().collect::<String>();
            let nb: String = b[sj..j].iter().collect::<String>();
            let ta = na.trim_start_matches('0');
            let tb = nb.trim_start_matches('0');
            let o = ta.len().cmp(&tb.len()).then_with(|| ta.cmp(tb));
            if o != Ordering::Equal {
                return o;
            }
            if tie == Ordering::Equal {
                tie = na.len().cmp(&nb.len());
            }
            continue;
        }
        let (ca, cb) = (a[i], b[j]);
        let (la, lb) = (
            ca.to_lowercase().next().unwrap(),
            cb.to_lowercase().next().unwrap(),
        );
        if la != lb {
            return la.cmp(&lb);
        }
        if tie == Ordering::Equal && ca != cb {
            tie = if ca.is_uppercase() {
                Ordering::Less
            } else {
                Ordering::Greater
            };
        }
        i += 1;
        j += 1;
    }
    (a.len() - i).cmp(&(b.len() - j)).then(tie)
}

/// Implements Tcl's `lsort ?options? list`.
pub fn cmd_lsort(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("lsort ?-option value ...? list");
    }
    let mut mode = "ascii";
    let mut decreasing = false;
    let mut unique = false;
    let mut indices = false;
    let mut nocase = false;
    let mut index: Option<Value> = None;
    let mut command: Option<Value> = None;
    let mut stride = 1usize;
    let mut i = 1;
    while i < argv.len() - 1 {
        match argv[i].as_str() {
            "-ascii" => mode = "ascii",
            "-dictionary" => mode = "dictionary",
            "-integer" => mode = "integer",
            "-real" => mode = "real",
            "-increasing" => decreasing = false,
            "-decreasing" => decreasing = true,
            "-unique" => unique = true,
            "-indices" => indices = true,
            "-nocase" => nocase = true,
            "-index" => {
                i += 1;
                if i >= argv.len() - 1 {
                    return err("\"-index\" option must be followed by list index");
                }
                index = Some(argv[i].clone());
            }
            "-stride" => {
                i += 1;
                stride = parse_int(argv[i].as_str()).unwrap_or(1).max(1) as usize;
            }
            "-command" => {
                i += 1;
                if i >= argv.len() - 1 {
                    return err("\"-command\" option must be followed by comparison command");
                }
                command = Some(argv[i].clone());
                mode = "command";
            }
            o => {
                return err(&format!(
                    "bad option \"{}\": must be -ascii, -command, -decreasing, -dictionary, -increasing, -index, -indices, -integer, -nocase, -real, -stride, or -unique",
                    o
                ))
            }
        }
        i += 1;
    }
    let flat = argv[argv.len() - 1].to_list()?;
    let items: Vec<Value> = if stride > 1 {
        if flat.len() % stride != 0 {
            return err("list size must be a multiple of the stride length");
        }
        flat.chunks(stride).map(super::tcl_list).collect()
    } else {
        flat
    };
    if stride > 1 && index.is_none() {
        index = Some(Value::from("0"));
    }
    let mut keyed: Vec<(Value, Value, usize)> = Vec::new();
    // `-index` takes a list of indices, a path into nested elements.
    let path: Vec<Value> = match &index {
        Some(ix) => ix.to_list()?,
        None => Vec::new(),
    };
    for (pos, it) in items.into_iter().enumerate() {
        let mut key = it.clone();
        for ix in &path {
            let sub = as_list(&key)?;
            let k = index_of(ix.as_str(), sub.len())?;
            if k < 0 || k as usize >= sub.len() {
                return err(&format!(
                    "element {} missing from sublist \"{}\"",
                    k,
                    key.as_str()
                ));
            }
            key = sub[k as usize].clone();
        }
        keyed.push((key, it, pos));
    }
    // Validate numeric keys up front.
    for (k, _, _) in &keyed {
        match mode {
            "integer" if parse_int(k.as_str()).is_none() => {
                return err(&format!("expected integer but got \"{}\"", k.as_str()))
            }
            "real" if parse_double(k.as_str()).is_none() && parse_int(k.as_str()).is_none() => {
                return err(&format!(
                    "expected floating-point number but got \"{}\"",
                    k.as_str()
                ))
            }
            _ => {}
        }
    }
    let real = |s: &str| {
        parse_int(s)
            .map(|i| i as f64)
            .or_else(|| parse_double(s))
            .unwrap_or(0.0)
    };
    let mut error: Option<Exception> = None;
    let mut cmp = |a: &Value, b: &Value| -> Ordering {
        match mode {
            "integer" => parse_int(a.as_str()).cmp(&parse_int(b.as_str())),
            "real" => real(a.as_str())
                .partial_cmp(&real(b.as_str()))
                .unwrap_or(Ordering::Equal),
            "dictionary" => dict_cmp(a.as_str(), b.as_str()),
            "command" => {
                if error.is_some() {
                    return Ordering::Equal;
                }
                let mut words = command.as_ref().unwrap().to_list().unwrap_or_default();
                words.push(a.clone());
                words.push(b.clone());
                match interp.eval_value(&super::tcl_list(words)) {
                    Ok(v) => match parse_int(v.as_str()) {
                        Some(n) => n.cmp(&0),
                        None => {
                            error = Some(Exception::molt_err(Value::from(
                                "-compare command returned non-integer result",
                            )));
                            Ordering::Equal
                        }
                    },
                    Err(e) => {
                        error = Some(e);
                        Ordering::Equal
                    }
                }
            }
            _ => {
                if nocase {
                    a.as_str().to_lowercase().cmp(&b.as_str().to_lowercase())
                } else {
                    a.as_str().cmp(b.as_str())
                }
            }
        }
    };
    keyed.sort_by(|x, y| {
        let o = cmp(&x.0, &y.0);
        if decreasing {
            o.reverse()
        } else {
            o
        }
    });
    if unique {
        let mut out: Vec<(Value, Value, usize)> = Vec::new();
        for kv in keyed {
            if let Some(last) = out.last() {
                if cmp(&last.0, &kv.0) == Ordering::Equal {
                    // Tcl keeps the last of a run of equal elements.
                    *out.last_mut().unwrap() = kv;
                    continue;
                }
            }
            out.push(kv);
        }
        keyed = out;
    }
    if let Some(e) = error {
        return Err(e);
    }
    if indices {
        // The positions in the original list, of every element of each group.
        let positions: Vec<Value> = keyed
            .iter()
            .flat_map(|(_, _, pos)| {
                (pos * stride..(pos + 1) * stride).map(|p| Value::from(p as i64))
            })
            .collect();
        return Ok(super::tcl_list(positions));
    }
    let sorted: Vec<Value> = keyed.into_iter().map(|(_, v, _)| v).collect();
    if stride > 1 {
        let mut flat = Vec::new();
        for group in sorted {
            flat.extend(group.to_list()?);
        }
        return Ok(super::tcl_list(flat));
    }
    Ok(super::tcl_list(sorted))
}

/// Implements Tcl's `lsearch ?options? list pattern`.
pub fn cmd_lsearch(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 3 {
        return wrong_args("lsearch ?-option value ...? list pattern");
    }
    let mut mode = "glob";
    let (mut all, mut inline, mut not, mut nocase) = (false, false, false, false);
    let mut subindices = false;
    let (mut bisect, mut decreasing, mut dictionary) = (false, false, false);
    let mut start = 0i64;
    let mut numeric = "";
    let mut index: Option<Value> = None;
    let mut i = 1;
    while i < argv.len() - 2 {
        match argv[i].as_str() {
            "-exact" => mode = "exact",
            "-glob" => mode = "glob",
            "-regexp" => mode = "regexp",
            "-all" => all = true,
            "-inline" => inline = true,
            "-not" => not = true,
            "-nocase" => nocase = true,
            "-subindices" => subindices = true,
            "-integer" => numeric = "integer",
            "-real" => numeric = "real",
            "-bisect" => bisect = true,
            "-dictionary" => dictionary = true,
            "-decreasing" => decreasing = true,
            "-increasing" => decreasing = false,
            "-ascii" | "-sorted" => {}
            "-index" => {
                i += 1;
                index = argv.get(i).cloned();
            }
            "-start" => {
                i += 1;
                start = index_of(argv[i].as_str(), as_list(&argv[argv.len() - 2])?.len())?.max(0);
            }
            o => {
                return err(&format!(
                    "bad option \"{}\": must be -all, -ascii, -bisect, -decreasing, -dictionary, -exact, -glob, -increasing, -index, -inline, -integer, -nocase, -not, -real, -regexp, -sorted, -start, or -subindices",
                    o
                ))
            }
        }
        i += 1;
    }
    if subindices && index.is_none() {
        return err("-subindices cannot be used without -index option");
    }
    // `-index` takes a list of indices, a path into nested elements.
    let path: Vec<Value> = match &index {
        Some(ix) => ix.to_list()?,
        None => Vec::new(),
    };
    let list = as_list(&argv[argv.len() - 2])?;
    // With `-subindices`, the index path as Tcl 8.6 reports it: `end` counts from the
    // length of the searched list, not of the sublist.
    let resolved: Vec<Value> = path
        .iter()
        .map(|ix| {
            parse_index(ix.as_str(), list.len() + 1)
                .map(Value::from)
                .ok_or_else(|| bad_index(ix.as_str()))
        })
        .collect::<Result<_, _>>()?;
    let with_path = |k: i64| {
        let mut v = vec![Value::from(k)];
        v.extend(resolved.iter().cloned());
        super::tcl_list(v)
    };
    let pat = argv[argv.len() - 1].as_str();
    let re = if mode == "regexp" {
        Some(build_regex(pat, nocase)?)
    } else {
        None
    };
    if bisect {
        // The last element not after the pattern in the list's (sorted) order, -1 if
        // the pattern comes before them all.
        let order = |x: &str| -> Result<Ordering, Exception> {
            Ok(match numeric {
                "integer" => {
                    let n = |s: &str| {
                        parse_int(s).ok_or_else(|| {
                            Exception::molt_err(Value::from(format!(
                                "expected integer but got \"{s}\""
                            )))
                        })
                    };
                    n(x)?.cmp(&n(pat)?)
                }
                "real" => {
                    let n = |s: &str| {
                        parse_double(s).ok_or_else(|| {
                            Exception::molt_err(Value::from(format!(
                                "expected floating-point number but got \"{s}\""
                            )))
                        })
                    };
                    n(x)?.partial_cmp(&n(pat)?).unwrap_or(Ordering::Equal)
                }
                _ if dictionary => dict_cmp(x, pat),
                _ if nocase => x.to_lowercase().cmp(&pat.to_lowercase()),
                _ => x.cmp(pat),
            })
        };
        let mut at = -1i64;
        for (k, item) in list.iter().enumerate() {
            let keyv = if path.is_empty() {
                item.clone()
            } else {
                lindex_path(item, &path)?
            };
            let o = order(keyv.as_str())?;
            let before = if decreasing {
                o != Ordering::Less
            } else {
                o != Ordering::Greater
            };
            if !before {
                break;
            }
            at = k as i64;
        }
        return Ok(if inline {
            list.get(at.max(0) as usize)
                .filter(|_| at >= 0)
                .cloned()
                .unwrap_or_else(Value::empty)
        } else {
            Value::from(at)
        });
    }
    let mut hits = Vec::new();
    for (k, item) in list.iter().enumerate().skip(start as usize) {
        let keyv = if path.is_empty() {
            item.clone()
        } else {
            lindex_path(item, &path)?
        };
        let s = keyv.as_str();
        let m = match mode {
            "exact" => {
                if numeric == "integer" {
                    parse_int(s).is_some() && parse_int(s) == parse_int(pat)
                } else if numeric == "real" {
                    parse_double(s).is_some() && parse_double(s) == parse_double(pat)
                } else if nocase {
                    s.to_lowercase() == pat.to_lowercase()
                } else {
                    s == pat
                }
            }
            "regexp" => re.as_ref().unwrap().is_match(s),
            _ => glob_match(pat, s, nocase),
        };
        if m != not {
            hits.push(match (inline, subindices) {
                (true, true) if all => keyv.clone(),
                (true, _) => item.clone(),
                (false, true) => with_path(k as i64),
                (false, false) => Value::from(k as i64),
            });
            if !all {
                break;
            }
        }
    }
    if all {
        Ok(super::tcl_list(hits))
    } else if let Some(h) = hits.pop() {
        Ok(h)
    } else if inline {
        Ok(Value::empty())
    } else if subindices {
        Ok(with_path(-1))
    } else {
        Ok(Value::from(-1i64))
    }
}

/// Implements Tcl's `lassign list ?varName ...?`.
pub fn cmd_lassign(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("lassign list ?varName ...?");
    }
    let l = argv[1].to_list()?;
    for (k, name) in argv[2..].iter().enumerate() {
        super::set_var_q(interp, name, l.get(k).cloned().unwrap_or_else(Value::empty))?;
    }
    let n = argv.len() - 2;
    Ok(Value::from(if n < l.len() { &l[n..] } else { &[] }))
}

/// Implements Tcl's `lrepeat count ?element ...?`.
pub fn cmd_lrepeat(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("lrepeat count ?value ...?");
    }
    let n = match parse_int(argv[1].as_str()) {
        Some(n) if n >= 0 => n as usize,
        Some(_) => {
            return err(&format!(
                "bad count \"{}\": must be integer >= 0",
                argv[1].as_str()
            ))
        }
        None => {
            return err(&format!(
                "expected integer but got \"{}\"",
                argv[1].as_str()
            ))
        }
    };
    let mut out = Vec::new();
    for _ in 0..n {
        out.extend_from_slice(&argv[2..]);
    }
    Ok(super::tcl_list(out))
}

/// Implements Tcl's `lreverse list`.
pub fn cmd_lreverse(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 2 {
        return wrong_args("lreverse list");
    }
    let mut l = argv[1].to_list()?;
    l.reverse();
    Ok(super::tcl_list(l))
}

fn lset_in(list: &Value, path: &[Value], val: &Value) -> MoltResult {
    if path.is_empty() {
        return Ok(val.clone());
    }
    let mut l = list.to_list()?;
    let i = index_of(path[0].as_str(), l.len())?;
    if i < 0 || i as usize > l.len() {
        return err("list index out of range");
    }
    let i = i as usize;
    if i == l.len() {
        l.push(lset_in(&Value::empty(), &path[1..], val)?);
    } else {
        l[i] = lset_in(&l[i], &path[1..], val)?;
    }
    Ok(super::tcl_list(l))
}

/// Implements Tcl's `lset varName ?index ...? newValue`.
pub fn cmd_lset(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 3 {
        return wrong_args("lset listVar ?index? ?index ...? value");
    }
    let cur = interp.var(&argv[1])?;
    let mut path: Vec<Value> = argv[2..argv.len() - 1].to_vec();
    if path.len() == 1 && parse_index(path[0].as_str(), 0).is_none() {
        path = path[0].to_list()?;
    }
    let new = lset_in(&cur, &path, &argv[argv.len() - 1])?;
    interp.set_var_return(&argv[1], new)
}

/// Implements Tcl's `concat ?arg ...?`.
pub fn cmd_concat(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    Ok(concat_values(&argv[1..]))
}

/// Implements Tcl's `join list ?joinString?`.
pub fn cmd_join(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 || argv.len() > 3 {
        return wrong_args("join list ?joinString?");
    }
    let sep = argv.get(2).map(|v| v.as_str()).unwrap_or(" ");
    let l = as_list(&argv[1])?;
    Ok(Value::from(
        l.iter().map(|v| v.as_str()).collect::<Vec<_>>().join(sep),
    ))
}

/// Implements Tcl's `split string ?splitChars?`.
pub fn cmd_split(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 || argv.len() > 3 {
        return wrong_args("split string ?splitChars?");
    }
    let s = argv[1].as_str();
    let chars: Vec<char> = argv
        .get(2)
        .map(|v| v.as_str())
        .unwrap_or(" \t\n\r")
        .chars()
        .collect();
    if s.is_empty() {
        return Ok(Value::empty());
    }
    let out: Vec<Value> = if chars.is_empty() {
        s.chars().map(|c| Value::from(c.to_string())).collect()
    } else {
        s.split(|c| chars.contains(&c)).map(Value::from).collect()
    };
    Ok(super::tcl_list(out))
}

#[cfg(test)]
mod tests {
    fn run(script: &str) -> String {
        crate::run_for_test(script)
    }

    #[test]
    fn an_unterminated_quote_is_an_error_not_a_panic() {
        // molt's parser panicked on these (found by tests/e2e_fuzz_commands.rs); tclsh 8.6
        // says "unmatched open quote in list".
        for list in [r#"{"abc}"#, r#"{a "b}"#, r#"{"a\"b}"#] {
            assert_eq!(
                run(&format!("list [catch {{llength {list}}} m] $m")),
                "1 {unmatched open quote in list}",
                "{list}"
            );
        }
        assert_eq!(run(r#"llength {"a b" c}"#), "2");
        assert_eq!(
            super::as_list(&molt::Value::from("x \"y"))
                .unwrap_err()
                .value()
                .as_str(),
            "unmatched open quote in list"
        );
    }

    #[test]
    fn dictionary_order() {
        // Verified with tclsh 8.6.13.
        assert_eq!(
            run("lsort -dictionary {frame10 frame9 Frame2 frame1}"),
            "frame1 Frame2 frame9 frame10"
        );
        assert_eq!(
            run("lsort -dictionary {a10 a9 A1 b2 a01}"),
            "A1 a01 a9 a10 b2"
        );
    }

    #[test]
    fn list_commands_match_tclsh() {
        // Verified with tclsh 8.6.13.
        assert_eq!(run("lrange {a b c d e} end-1 end"), "d e");
        assert_eq!(run("lreplace {a b c d e} 1 2 X Y Z"), "a X Y Z d e");
        assert_eq!(run("linsert {a b c} end last"), "a b c last");
        assert_eq!(run("lsearch -all {a b a c a} a"), "0 2 4");
        assert_eq!(run("lindex {{a b} {c d}} {1 1}"), "d");
        assert_eq!(
            run("lsort -index 1 -integer -decreasing {{a 3} {b 10} {c 2}}"),
            "{b 10} {a 3} {c 2}"
        );
        assert_eq!(run("lsort -unique {b a b c a}"), "a b c");
        assert_eq!(run("split a,b,,c ,"), "a b {} c");
        assert_eq!(
            run("list {d\\}} a\\{ {{a}} a\\\"b {}"),
            "{d\\}} a\\{ {{a}} a\\\"b {}"
        );
        assert_eq!(
            run("lrange"),
            "ERR wrong # args: should be \"lrange list first last\""
        );
    }

    /// `lsort -indices` and `lsearch -subindices`, as tclsh 8.6.13 answers them.
    #[test]
    fn sort_indices_and_search_subindices_match_tclsh() {
        assert_eq!(run("lsort -indices {c a b}"), "1 2 0");
        assert_eq!(run("lsort -indices -unique {b a b c a}"), "4 2 3");
        assert_eq!(run("lsort -indices -stride 2 {b 1 a 2 c 3}"), "2 3 0 1 4 5");
        let l = "{{a 1} {b 2} {c 3} {b 4}}";
        assert_eq!(run(&format!("lsearch -index 0 -subindices {l} b")), "1 0");
        assert_eq!(
            run(&format!("lsearch -index 0 -subindices -all {l} b")),
            "{1 0} {3 0}"
        );
        assert_eq!(
            run(&format!(
                "lsearch -index 1 -subindices -all -inline {l} {{[24]}}"
            )),
            "2 4"
        );
        assert_eq!(run(&format!("lsearch -index end -subindices {l} 3")), "2 4");
        assert_eq!(run(&format!("lsearch -index 0 -subindices {l} z")), "-1 0");
        assert_eq!(
            run(&format!("lsearch -subindices {l} b")),
            "ERR -subindices cannot be used without -index option"
        );
    }
}
