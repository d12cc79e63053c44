//! String commands: `string` (common subcommands), `append`, `regexp`, `regsub`, `scan`,
//! plus the glob matcher and regex translation they share.

mod patterns;
#[cfg(test)]
mod tests;

pub use patterns::{build_regex, cmd_regexp, cmd_regsub, glob_match};

use super::lists::index_of;
use super::num::{parse_bool, parse_double, parse_int};
use super::{err, wrong_args};
use molt::{ContextID, Exception, Interp, MoltResult, Value};

fn chars_of(s: &str) -> Vec<char> {
    s.chars().collect()
}

fn is_class(class: &str, s: &str, strict: bool) -> Result<bool, Exception> {
    if s.is_empty() {
        return Ok(!strict);
    }
    let all = |f: fn(char) -> bool| s.chars().all(f);
    Ok(match class {
        // Tcl 8.6: `integer` fits 32 bits and `wide` 64 (either signed or unsigned).
        "integer" => parse_int(s).is_some_and(|v| v.unsigned_abs() < 1 << 32),
        "wide" => parse_int(s).is_some_and(|v| v.unsigned_abs() < 1 << 64),
        "entier" => crate::bignum::parse_big(s).is_some(),
        "double" => crate::bignum::parse_big(s).is_some() || parse_double(s).is_some(),
        "boolean" => parse_bool(s).is_some() && parse_int(s).is_none() && parse_double(s).is_none() || matches!(s, "0" | "1"),
        "true" => (parse_int(s).is_none() && parse_double(s).is_none() && parse_bool(s) == Some(true)) || s == "1",
        "false" => (parse_int(s).is_none() && parse_double(s).is_none() && parse_bool(s) == Some(false)) || s == "0",
        "digit" => all(|c| c.is_ascii_digit()),
        "alpha" => all(|c| c.is_alphabetic()),
        "alnum" => all(|c| c.is_alphanumeric()),
        "space" => all(|c| c.is_whitespace()),
        "upper" => all(|c| c.is_uppercase()),
        "lower" => all(|c| c.is_lowercase()),
        "xdigit" => all(|c| c.is_ascii_hexdigit()),
        "punct" => all(|c| c.is_ascii_punctuation()),
        "wordchar" => all(|c| c.is_alphanumeric() || c == '_'),
        "ascii" => all(|c| c.is_ascii()),
        "control" => all(|c| c.is_control()),
        "print" => all(|c| !c.is_control()),
        "graph" => all(|c| !c.is_control() && !c.is_whitespace()),
        "list" => super::lists::as_list(&Value::from(s)).is_ok(),
        _ => {
            return err(&format!(
                "bad class \"{}\": must be alnum, alpha, ascii, control, boolean, digit, double, entier, false, graph, integer, list, lower, print, punct, space, true, upper, wideinteger, wordchar, or xdigit",
                class
            ))
        }
    })
}

fn trim_set(argv: &[Value]) -> Vec<char> {
    argv.get(3)
        .map(|v| chars_of(v.as_str()))
        .unwrap_or_else(|| vec![' ', '\t', '\n', '\r', '\x0b', '\x0c', '\0'])
}

/// Implements Tcl's `string subcommand ?arg ...?`.
pub fn cmd_string(_interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("string subcommand ?arg ...?");
    }
    let sub = argv[1].as_str();
    let a = |i: usize| argv.get(i).map(|v| v.as_str()).unwrap_or("");
    let n = argv.len();
    let ok_s = |s: String| Ok(Value::from(s));
    match sub {
        "length" => {
            if n != 3 {
                return wrong_args("string length string");
            }
            Ok(Value::from(a(2).chars().count() as i64))
        }
        "index" => {
            if n != 4 {
                return wrong_args("string index string charIndex");
            }
            let c = chars_of(a(2));
            let i = index_of(a(3), c.len())?;
            ok_s(if i >= 0 && (i as usize) < c.len() { c[i as usize].to_string() } else { String::new() })
        }
        "range" => {
            if n != 5 {
                return wrong_args("string range string first last");
            }
            let c = chars_of(a(2));
            let f = index_of(a(3), c.len())?.max(0);
            let l = index_of(a(4), c.len())?.min(c.len() as i64 - 1);
            ok_s(if f > l { String::new() } else { c[f as usize..=l as usize].iter().collect() })
        }
        "first" | "last" => {
            if !(4..=5).contains(&n) {
                return wrong_args(&format!("string {} needleString haystackString ?startIndex?", sub));
            }
            let needle = chars_of(a(2));
            let hay = chars_of(a(3));
            if needle.is_empty() || needle.len() > hay.len() {
                return Ok(Value::from(-1i64));
            }
            let positions: Vec<usize> = (0..=hay.len() - needle.len()).filter(|&k| hay[k..k + needle.len()] == needle[..]).collect();
            let r = if sub == "first" {
                let st = if n == 5 { index_of(a(4), hay.len())?.max(0) as usize } else { 0 };
                positions.into_iter().find(|&p| p >= st)
            } else {
                let st = if n == 5 { index_of(a(4), hay.len())? } else { hay.len() as i64 };
                positions.into_iter().rev().find(|&p| (p as i64) + needle.len() as i64 - 1 <= st)
            };
            Ok(Value::from(r.map(|p| p as i64).unwrap_or(-1)))
        }
        "compare" | "equal" => {
            let mut nocase = false;
            let mut len: Option<usize> = None;
            let mut i = 2;
            while i + 2 < n {
                match a(i) {
                    "-nocase" => nocase = true,
                    "-length" => {
                        i += 1;
                        len = parse_int(a(i)).map(|l| l.max(0) as usize);
                    }
                    o => return err(&format!("bad option \"{}\": must be -nocase or -length", o)),
                }
                i += 1;
            }
            if n - i != 2 {
                return wrong_args(&format!("string {} ?-nocase? ?-length int? string1 string2", sub));
            }
            let (mut x, mut y) = (a(i).to_string(), a(i + 1).to_string());
            if nocase {
                x = x.to_lowercase();
                y = y.to_lowercase();
            }
            if let Some(l) = len {
                x = x.chars().take(l).collect();
                y = y.chars().take(l).collect();
            }
            let o = x.cmp(&y);
            if sub == "equal" {
                Ok(Value::from(if o.is_eq() { "1" } else { "0" }))
            } else {
                Ok(Value::from(o as i64))
            }
        }
        "match" => {
            let (nocase, i) = if a(2) == "-nocase" { (true, 3) } else { (false, 2) };
            if n - i != 2 {
                return wrong_args("string match ?-nocase? pattern string");
            }
            Ok(Value::from(if glob_match(a(i), a(i + 1), nocase) { "1" } else { "0" }))
        }
        "map" => {
            let (nocase, i) = if a(2) == "-nocase" { (true, 3) } else { (false, 2) };
            if n - i != 2 {
                return wrong_args("string map ?-nocase? charMap string");
            }
            let map = argv[i].to_list()?;
            if map.len() % 2 != 0 {
                return err("char map list unbalanced");
            }
            let s = chars_of(a(i + 1));
            let pairs: Vec<(Vec<char>, String)> = map
                .chunks(2)
                .map(|p| {
                    let k = if nocase { p[0].as_str().to_lowercase() } else { p[0].as_str().to_string() };
                    (chars_of(&k), p[1].as_str().to_string())
                })
                .collect();
            let cmp: Vec<char> = if nocase { chars_of(&a(i + 1).to_lowercase()) } else { s.clone() };
            let mut out = String::new();
            let mut k = 0;
            'outer: while k < s.len() {
                for (key, val) in &pairs {
                    if !key.is_empty() && k + key.len() <= cmp.len() && cmp[k..k + key.len()] == key[..] {
                        out.push_str(val);
                        k += key.len();
                        continue 'outer;
                    }
                }
                out.push(s[k]);
                k += 1;
            }
            ok_s(out)
        }
        "toupper" | "tolower" | "totitle" => {
            if !(3..=5).contains(&n) {
                return wrong_args(&format!("string {} string ?first? ?last?", sub));
            }
            let c = chars_of(a(2));
            let f = if n > 3 { index_of(a(3), c.len())?.max(0) as usize } else { 0 };
            let l = if n > 4 { index_of(a(4), c.len())? } else if n > 3 { f as i64 } else { c.len() as i64 - 1 };
            if c.is_empty() || f >= c.len() || l < f as i64 {
                return Ok(argv[2].clone());
            }
            let l = (l as usize).min(c.len() - 1);
            let mid: String = c[f..=l].iter().collect();
            let conv = match sub {
                "toupper" => mid.to_uppercase(),
                "tolower" => mid.to_lowercase(),
                _ => {
                    let mut it = mid.chars();
                    match it.next() {
                        Some(x) => x.to_uppercase().collect::<String>() + &it.as_str().to_lowercase(),
                        None => String::new(),
                    }
                }
            };
            let mut out: String = c[..f].iter().collect();
            out.push_str(&conv);
            out.extend(c[l + 1..].iter());
            ok_s(out)
        }
        "trim" | "trimleft" | "trimright" => {
            if !(3..=4).contains(&n) {
                return wrong_args(&format!("string {} string ?chars?", sub));
            }
            let set = trim_set(argv);
            let s = a(2);
            ok_s(match sub {
                "trim" => s.trim_matches(|c| set.contains(&c)).to_string(),
                "trimleft" => s.trim_start_matches(|c| set.contains(&c)).to_string(),
                _ => s.trim_end_matches(|c| set.contains(&c)).to_string(),
            })
        }
        "repeat" => {
            if n != 4 {
                return wrong_args("string repeat string count");
            }
            let c = parse_int(a(3)).ok_or_else(|| Exception::molt_err(Value::from(format!("expected integer but got \"{}\"", a(3)))))?;
            ok_s(a(2).repeat(c.max(0) as usize))
        }
        "reverse" => {
            if n != 3 {
                return wrong_args("string reverse string");
            }
            ok_s(a(2).chars().rev().collect())
        }
        "replace" => {
            if !(5..=6).contains(&n) {
                return wrong_args("string replace string first last ?string?");
            }
            let c = chars_of(a(2));
            let f = index_of(a(3), c.len())?;
            let l = index_of(a(4), c.len())?;
            if l < f || l < 0 || f >= c.len() as i64 {
                return Ok(argv[2].clone());
            }
            if c.is_empty() {
                return ok_s(a(5).to_string());
            }
            let f = f.max(0) as usize;
            let l = (l as usize).min(c.len() - 1);
            let mut out: String = c[..f].iter().collect();
            out.push_str(a(5));
            out.extend(c[l + 1..].iter());
            ok_s(out)
        }
        "bytelength" => {
            if n != 3 {
                return wrong_args("string bytelength string");
            }
            Ok(Value::from(a(2).len() as i64))
        }
        "cat" => ok_s(argv[2..].iter().map(|v| v.as_str()).collect()),
        "is" => {
            if n < 4 {
                return wrong_args("string is class ?-strict? ?-failindex var? str");
            }
            let strict = argv[3..n - 1].iter().any(|v| v.as_str() == "-strict");
            Ok(Value::from(if is_class(a(2), a(n - 1), strict)? { "1" } else { "0" }))
        }
        "wordend" | "wordstart" => {
            let c = chars_of(a(2));
            let i = index_of(a(3), c.len())?.clamp(0, c.len() as i64) as usize;
            let w = |ch: char| ch.is_alphanumeric() || ch == '_';
            if sub == "wordend" {
                let mut k = i;
                if k < c.len() && w(c[k]) {
                    while k < c.len() && w(c[k]) {
                        k += 1;
                    }
                } else {
                    k += 1;
                }
                Ok(Value::from(k.min(c.len()) as i64))
            } else {
                let mut k = i.min(c.len().saturating_sub(1));
                if k < c.len() && w(c[k]) {
                    while k > 0 && w(c[k - 1]) {
                        k -= 1;
                    }
                }
                Ok(Value::from(k as i64))
            }
        }
        _ => err(&format!(
            "unknown or ambiguous subcommand \"{}\": must be bytelength, cat, compare, equal, first, index, is, last, length, map, match, range, repeat, replace, reverse, tolower, totitle, toupper, trim, trimleft, trimright, wordend, or wordstart",
            sub
        )),
    }
}

/// Implements Tcl's `append varName ?value ...?`.
pub fn cmd_append(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("append varName ?value ...?");
    }
    super::control::note_var(argv[1].as_str());
    super::with_qualified(interp, &argv[1], |interp, name| {
        let mut s = if interp.var_exists(name) {
            interp.var(name)?.as_str().to_string()
        } else {
            String::new()
        };
        for v in &argv[2..] {
            s.push_str(v.as_str());
        }
        interp.set_var_return(name, Value::from(s))
    })
}

/// The number of conversions in a `scan` format that store a value: every `%` specifier
/// but `%%` and the suppressed `%*...` ones (`%n` included).
fn count_conversions(f: &[char]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < f.len() {
        if f[i] == '%' {
            match f.get(i + 1) {
                Some('%') => i += 1,
                Some('*') | None => {}
                Some(_) => n += 1,
            }
        }
        i += 1;
    }
    n
}

/// Implements Tcl's `scan string format ?varName ...?`.
pub fn cmd_scan(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 3 {
        return wrong_args("scan string format ?varName ...?");
    }
    let s: Vec<char> = argv[1].as_str().chars().collect();
    let f: Vec<char> = argv[2].as_str().chars().collect();
    let conversions = count_conversions(&f);
    if argv.len() > 3 && argv.len() - 3 != conversions {
        return err("different numbers of variable names and field specifiers");
    }
    let mut results: Vec<Option<Value>> = Vec::new();
    let (mut si, mut fi) = (0, 0);
    let mut failed_input = false;
    while fi < f.len() {
        let c = f[fi];
        if c.is_whitespace() {
            while si < s.len() && s[si].is_whitespace() {
                si += 1;
            }
            fi += 1;
            continue;
        }
        if c != '%' {
            if si < s.len() && s[si] == c {
                si += 1;
                fi += 1;
                continue;
            }
            break;
        }
        fi += 1;
        if fi < f.len() && f[fi] == '%' {
            if si < s.len() && s[si] == '%' {
                si += 1;
                fi += 1;
                continue;
            }
            break;
        }
        let suppress = fi < f.len() && f[fi] == '*';
        if suppress {
            fi += 1;
        }
        let mut width = 0usize;
        while fi < f.len() && f[fi].is_ascii_digit() {
            width = (width * 10 + f[fi].to_digit(10).unwrap() as usize).min(1 << 20);
            fi += 1;
        }
        while fi < f.len() && matches!(f[fi], 'l' | 'h' | 'L') {
            fi += 1;
        }
        if fi >= f.len() {
            return err("unmatched [ in format string");
        }
        let conv = f[fi];
        fi += 1;
        if conv == 'n' {
            // `%n`: the number of characters read so far; reads nothing, counts as a
            // conversion.
            if !suppress {
                results.push(Some(Value::from(si as i64)));
            }
            continue;
        }
        if conv != 'c' {
            while si < s.len() && s[si].is_whitespace() {
                si += 1;
            }
        }
        if si >= s.len() {
            failed_input = results.is_empty();
            break;
        }
        let maxw = if width == 0 { usize::MAX } else { width };
        let start = si;
        let take = |si: &mut usize, pred: &dyn Fn(char, usize) -> bool| {
            while *si < s.len() && *si - start < maxw && pred(s[*si], *si - start) {
                *si += 1;
            }
        };
        let val: Option<Value> = match conv {
            'd' | 'i' | 'u' => {
                take(&mut si, &|ch, k| {
                    ch.is_ascii_digit() || (k == 0 && (ch == '-' || ch == '+'))
                });
                let t: String = s[start..si].iter().collect();
                t.parse::<i64>().ok().map(|v| {
                    if conv == 'u' && v < 0 {
                        Value::from((v as u64).to_string())
                    } else {
                        Value::from(v)
                    }
                })
            }
            'x' | 'X' => {
                take(&mut si, &|ch, k| {
                    ch.is_ascii_hexdigit()
                        || (k == 0 && (ch == '-' || ch == '+'))
                        || (k == 1 && (ch == 'x' || ch == 'X'))
                });
                let t: String = s[start..si].iter().collect();
                let (neg, body) = match t.strip_prefix('-') {
                    Some(b) => (true, b.to_string()),
                    None => (false, t.trim_start_matches('+').to_string()),
                };
                let body = body
                    .trim_start_matches("0x")
                    .trim_start_matches("0X")
                    .to_string();
                let body = if body.is_empty() && t.contains('0') {
                    "0".to_string()
                } else {
                    body
                };
                i64::from_str_radix(&body, 16)
                    .ok()
                    .map(|v| Value::from(if neg { -v } else { v }))
            }
            'o' => {
                take(&mut si, &|ch, _| ('0'..='7').contains(&ch));
                let t: String = s[start..si].iter().collect();
                i64::from_str_radix(&t, 8).ok().map(Value::from)
            }
            'f' | 'e' | 'g' | 'E' | 'G' => {
                let mut best = start;
                let mut k = start;
                while k < s.len() && k - start < maxw {
                    k += 1;
                    let t: String = s[start..k].iter().collect();
                    if t.parse::<f64>().is_ok()
                        && !t.ends_with(['e', 'E', '+', '-'])
                        && !t.to_lowercase().contains("inf")
                        && !t.to_lowercase().contains("nan")
                    {
                        best = k;
                    } else if !s[k - 1].is_ascii_digit()
                        && !matches!(s[k - 1], '.' | 'e' | 'E' | '+' | '-')
                    {
                        break;
                    }
                }
                si = best;
                let t: String = s[start..si].iter().collect();
                t.parse::<f64>()
                    .ok()
                    .map(|d| Value::from(super::format::tcl_double(d)))
            }
            's' => {
                take(&mut si, &|ch, _| !ch.is_whitespace());
                Some(Value::from(s[start..si].iter().collect::<String>()))
            }
            'c' => {
                si += 1;
                Some(Value::from(s[start] as u32 as i64))
            }
            '[' => {
                let mut set = Vec::new();
                let neg = fi < f.len() && f[fi] == '^';
                if neg {
                    fi += 1;
                }
                if fi < f.len() && f[fi] == ']' {
                    set.push(']');
                    fi += 1;
                }
                while fi < f.len() && f[fi] != ']' {
                    set.push(f[fi]);
                    fi += 1;
                }
                fi += 1;
                let mut ranges: Vec<(char, char)> = Vec::new();
                let mut k = 0;
                while k < set.len() {
                    if k + 2 < set.len() && set[k + 1] == '-' {
                        ranges.push((set[k], set[k + 2]));
                        k += 3;
                    } else {
                        ranges.push((set[k], set[k]));
                        k += 1;
                    }
                }
                take(&mut si, &|ch, _| {
                    ranges.iter().any(|(lo, hi)| *lo <= ch && ch <= *hi) != neg
                });
                Some(Value::from(s[start..si].iter().collect::<String>()))
            }
            other => return err(&format!("bad scan conversion character \"{}\"", other)),
        };
        match val {
            Some(v) if si > start || conv == 's' => {
                if !suppress {
                    results.push(Some(v));
                }
            }
            _ => break,
        }
    }
    if argv.len() == 3 {
        let mut out: Vec<Value> = results
            .into_iter()
            .map(|v| v.unwrap_or_else(Value::empty))
            .collect();
        // Missing conversions are empty strings in inline mode.
        while out.len() < conversions {
            out.push(Value::empty());
        }
        if failed_input && out.iter().all(|v| v.as_str().is_empty()) {
            return Ok(Value::empty());
        }
        return Ok(super::tcl_list(out));
    }
    if failed_input {
        return Ok(Value::from(-1i64));
    }
    let n = results.len();
    for (k, v) in results.into_iter().enumerate() {
        if let (Some(name), Some(v)) = (argv.get(3 + k), v) {
            interp.set_var(name, v)?;
        }
    }
    Ok(Value::from(n as i64))
}
