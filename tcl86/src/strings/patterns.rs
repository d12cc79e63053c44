//! Patterns: Tcl glob matching, the translation of Tcl regular expressions to Rust's
//! `regex`, and the `regexp` and `regsub` commands.

use crate::{err, wrong_args};
use molt::{ContextID, Exception, Interp, MoltResult, Value};

/// Tcl `string match` glob matching (`*`, `?`, `[chars]`, `\x`).
pub fn glob_match(pat: &str, s: &str, nocase: bool) -> bool {
    let (p, t): (Vec<char>, Vec<char>) = if nocase {
        (
            pat.to_lowercase().chars().collect(),
            s.to_lowercase().chars().collect(),
        )
    } else {
        (pat.chars().collect(), s.chars().collect())
    };
    glob_at(&p, &t)
}

fn glob_at(p: &[char], t: &[char]) -> bool {
    let (mut pi, mut ti) = (0, 0);
    while pi < p.len() {
        match p[pi] {
            '*' => {
                while pi < p.len() && p[pi] == '*' {
                    pi += 1;
                }
                if pi == p.len() {
                    return true;
                }
                for k in ti..=t.len() {
                    if glob_at(&p[pi..], &t[k..]) {
                        return true;
                    }
                }
                return false;
            }
            '?' => {
                if ti >= t.len() {
                    return false;
                }
                pi += 1;
                ti += 1;
            }
            '[' => {
                if ti >= t.len() {
                    return false;
                }
                let c = t[ti];
                pi += 1;
                let mut ok = false;
                while pi < p.len() && p[pi] != ']' {
                    let lo = p[pi];
                    if pi + 2 < p.len() && p[pi + 1] == '-' && p[pi + 2] != ']' {
                        let hi = p[pi + 2];
                        if (lo <= c && c <= hi) || (hi <= c && c <= lo) {
                            ok = true;
                        }
                        pi += 3;
                    } else {
                        if lo == c {
                            ok = true;
                        }
                        pi += 1;
                    }
                }
                if !ok {
                    return false;
                }
                pi += 1;
                ti += 1;
            }
            '\\' if pi + 1 < p.len() => {
                if ti >= t.len() || t[ti] != p[pi + 1] {
                    return false;
                }
                pi += 2;
                ti += 1;
            }
            c => {
                if ti >= t.len() || t[ti] != c {
                    return false;
                }
                pi += 1;
                ti += 1;
            }
        }
    }
    ti == t.len()
}

/// Compiles a Tcl ARE into a Rust regex (the syntaxes mostly agree).
pub fn build_regex(pat: &str, nocase: bool) -> Result<regex::Regex, Exception> {
    let p = pat
        .replace("\\m", "\\b")
        .replace("\\M", "\\b")
        .replace("\\y", "\\b");
    regex::RegexBuilder::new(&p)
        .case_insensitive(nocase)
        .build()
        .map_err(|e| {
            let text = e.to_string();
            let why = if text.contains("repetition operator missing expression") {
                "quantifier operand invalid"
            } else if text.contains("unclosed group") || text.contains("unopened group") {
                "parentheses () not balanced"
            } else if text.contains("unclosed character class") {
                "brackets [] not balanced"
            } else if text.contains("unclosed counted repetition") {
                "braces {} not balanced"
            } else if text.contains("incomplete escape") {
                "invalid escape \\ sequence"
            } else {
                "invalid argument to regex routine"
            };
            Exception::molt_err(Value::from(format!(
                "couldn't compile regular expression pattern: {}",
                why
            )))
        })
}

/// Implements Tcl's `regexp ?-nocase? ?-all? ?-inline? ?-indices? ?--? exp string ?matchVar? ?subMatchVar ...?`.
pub fn cmd_regexp(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let usage = "regexp ?-option ...? exp string ?matchVar? ?subMatchVar ...?";
    let (mut nocase, mut all, mut inline, mut indices) = (false, false, false, false);
    let mut start: Option<Value> = None;
    let mut i = 1;
    while i < argv.len() && argv[i].as_str().starts_with('-') {
        match argv[i].as_str() {
            "-nocase" => nocase = true,
            "-start" => {
                i += 1;
                match argv.get(i) {
                    Some(v) => start = Some(v.clone()),
                    None => return wrong_args(usage),
                }
            }
            "-all" => all = true,
            "-inline" => inline = true,
            "-indices" => indices = true,
            "-expanded" | "-line" | "-linestop" | "-lineanchor" | "-about" => {}
            "--" => {
                i += 1;
                break;
            }
            o => return err(&format!("bad option \"{}\": must be -all, -about, -indices, -inline, -expanded, -line, -linestop, -lineanchor, -nocase, -start, or --", o)),
        }
        i += 1;
    }
    if argv.len() - i < 2 {
        return wrong_args(usage);
    }
    let re = build_regex(argv[i].as_str(), nocase)?;
    let s = argv[i + 1].as_str();
    let vars = &argv[i + 2..];
    // `-start`: a character index (negative: 0, past the end: the end); `^` does not match
    // there (the text before it still counts as text).
    let from = match &start {
        Some(v) => {
            let len = s.chars().count();
            // As in Tcl 8.6, `end` here is the length, not the last index.
            let k = crate::num::parse_index(v.as_str(), len + 1).ok_or_else(|| {
                Exception::molt_err(Value::from(format!(
                    "bad index \"{}\": must be integer?[+-]integer? or end?[+-]integer?",
                    v.as_str()
                )))
            })?;
            let k = k.clamp(0, len as i64) as usize;
            s.char_indices().nth(k).map(|(b, _)| b).unwrap_or(s.len())
        }
        None => 0,
    };
    let matches = captures_from(&re, s, from, all);
    let cvt = |m: Option<regex::Match>| -> Value {
        match m {
            Some(m) => {
                if indices {
                    let st = s[..m.start()].chars().count() as i64;
                    let en = st + m.as_str().chars().count() as i64 - 1;
                    crate::tcl_list(vec![Value::from(st), Value::from(en)])
                } else {
                    Value::from(m.as_str())
                }
            }
            None => {
                if indices {
                    Value::from("-1 -1")
                } else {
                    Value::empty()
                }
            }
        }
    };
    if inline {
        let mut out = Vec::new();
        for caps in &matches {
            for k in 0..caps.len() {
                out.push(cvt(caps.get(k)));
            }
        }
        return Ok(crate::tcl_list(out));
    }
    let count = matches.len() as i64;
    if let Some(caps) = matches.last() {
        for (k, v) in vars.iter().enumerate() {
            interp.set_var(v, cvt(caps.get(k)))?;
        }
    }
    Ok(Value::from(count))
}

/// The matches of `re` in `s` from byte offset `from` on (all of them, or the first).
fn captures_from<'h>(
    re: &regex::Regex,
    s: &'h str,
    from: usize,
    all: bool,
) -> Vec<regex::Captures<'h>> {
    let limit = if all { usize::MAX } else { 1 };
    if from == 0 {
        return re.captures_iter(s).take(limit).collect();
    }
    let mut out = Vec::new();
    let mut pos = from;
    while out.len() < limit && pos <= s.len() {
        let Some(caps) = re.captures_at(s, pos) else {
            break;
        };
        let m = caps.get(0).expect("group 0");
        pos = if m.end() > m.start() {
            m.end()
        } else {
            // An empty match: go on from the next character.
            m.end() + s[m.end()..].chars().next().map_or(1, char::len_utf8)
        };
        out.push(caps);
    }
    out
}

/// Implements Tcl's `regsub ?-all? ?-nocase? ?--? exp string subSpec ?varName?`.
pub fn cmd_regsub(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let (mut nocase, mut all) = (false, false);
    let mut i = 1;
    while i < argv.len() && argv[i].as_str().starts_with('-') {
        match argv[i].as_str() {
            "-nocase" => nocase = true,
            "-all" => all = true,
            "-expanded" | "-line" | "-linestop" | "-lineanchor" => {}
            "--" => {
                i += 1;
                break;
            }
            o => return err(&format!("bad option \"{}\": must be -all, -command, -expanded, -line, -linestop, -lineanchor, -nocase, -start, or --", o)),
        }
        i += 1;
    }
    if argv.len() - i < 3 || argv.len() - i > 4 {
        return wrong_args("regsub ?-option ...? exp string subSpec ?varName?");
    }
    let re = build_regex(argv[i].as_str(), nocase)?;
    let s = argv[i + 1].as_str();
    let spec: Vec<char> = argv[i + 2].as_str().chars().collect();
    let mut out = String::new();
    let mut last = 0;
    let mut count = 0i64;
    for caps in re.captures_iter(s) {
        let m = caps.get(0).unwrap();
        out.push_str(&s[last..m.start()]);
        let mut k = 0;
        while k < spec.len() {
            let c = spec[k];
            if c == '&' {
                out.push_str(m.as_str());
            } else if c == '\\' && k + 1 < spec.len() {
                let d = spec[k + 1];
                if let Some(n) = d.to_digit(10) {
                    out.push_str(caps.get(n as usize).map(|x| x.as_str()).unwrap_or(""));
                    k += 1;
                } else if d == '&' || d == '\\' {
                    out.push(d);
                    k += 1;
                } else {
                    out.push('\\');
                }
            } else {
                out.push(c);
            }
            k += 1;
        }
        last = m.end();
        count += 1;
        if !all {
            break;
        }
    }
    out.push_str(&s[last..]);
    if argv.len() - i == 4 {
        interp.set_var(&argv[i + 3], Value::from(out))?;
        Ok(Value::from(count))
    } else {
        Ok(Value::from(out))
    }
}
