//! `errorInfo` as `tclsh` builds it: the source text of the failing command and its line.
//!
//! molt's trace quotes the *substituted* words of the failing command
//! (`"error {bad value 7}"`), and knows nothing of lines. Wherever a script of known text
//! fails — a procedure body, a `catch` body, `namespace eval`, `source`, `uplevel`,
//! `eval` — [`locate`] finds the command of that script that the last quoted command of
//! the trace is (splitting the script into commands, braced words included, and matching
//! each word's source pattern against the substituted words), replaces the quoted text by
//! the command's source (cut at 150 characters with `...`, as Tcl does) and returns its
//! line within the script. A quoted command that is already source text (found verbatim
//! in the script, or fixed before) is left as it is. When two commands of a script fit
//! equally, the first is taken.
//!
//! Also: errors molt raises without any trace (an unknown command, a variable that cannot
//! be read while substituting) get the `while executing` of the command that raised them;
//! errors of constant expressions are logged `invoked from within`, after `(parsing
//! expression ...)` for syntax errors, as Tcl's compiler logs them; `catch` and `try`
//! give `-errorline`; and the main script of a run ([`annotate_main`]) is traced as tclsh
//! traces its uncompiled top level (the commands around a failing bracketed one, a loop's
//! `("foreach" body line N)`).

use super::*;

/// One command of a script, as written.
struct SrcCmd {
    /// Line of its first character within the script (1-based).
    line: usize,
    /// Its text, from its first word to its terminator.
    text: String,
    /// Its words, as written.
    words: Vec<String>,
    /// How deep in braced or bracketed words of the script it is (0: a command of the
    /// script itself).
    depth: usize,
    /// Where it starts and ends in the script (characters).
    start: usize,
    end: usize,
    /// The start of the command in whose bracketed word it is, if it is in one.
    bracket_parent: Option<usize>,
}

thread_local! {
    /// The trace as last fixed (so that an outer script does not fix it again).
    static FIXED: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Splits `s[start..end]` into commands (recursing into braced and bracketed words).
fn split(
    s: &[char],
    start: usize,
    end: usize,
    lines: &[usize],
    depth: usize,
    parent: Option<usize>,
    out: &mut Vec<SrcCmd>,
) {
    let mut i = start;
    let is_space = |c: char| c == ' ' || c == '\t' || c == '\r' || c == '\x0b' || c == '\x0c';
    while i < end {
        // Between commands.
        if is_space(s[i]) || s[i] == '\n' || s[i] == ';' {
            i += 1;
            continue;
        }
        if s[i] == '\\' && i + 1 < end && s[i + 1] == '\n' {
            i += 2;
            continue;
        }
        if s[i] == '#' {
            while i < end && s[i] != '\n' {
                if s[i] == '\\' {
                    i += 1;
                }
                i += 1;
            }
            continue;
        }
        let cmd_start = i;
        let mut words = Vec::new();
        loop {
            while i < end && (is_space(s[i]) || (s[i] == '\\' && i + 1 < end && s[i + 1] == '\n')) {
                i += if s[i] == '\\' { 2 } else { 1 };
            }
            if i >= end || s[i] == '\n' || s[i] == ';' {
                break;
            }
            let ws = i;
            if s[i] == '{'
                && i + 3 < end
                && s[i + 1] == '*'
                && s[i + 2] == '}'
                && !is_space(s[i + 3])
                && s[i + 3] != '\n'
            {
                i += 3;
            }
            if i < end && s[i] == '{' {
                let close = crate::find_close_brace(&s[..end], i).unwrap_or(end - 1);
                split(s, i + 1, close, lines, depth + 1, None, out);
                i = close + 1;
            } else if i < end && s[i] == '"' {
                i += 1;
                while i < end && s[i] != '"' {
                    if s[i] == '\\' {
                        i += 1;
                    } else if s[i] == '[' {
                        let close = crate::find_close_bracket(&s[..end], i).unwrap_or(end - 1);
                        split(s, i + 1, close, lines, depth + 1, Some(cmd_start), out);
                        i = close;
                    }
                    i += 1;
                }
                i += 1;
            } else {
                while i < end && !is_space(s[i]) && s[i] != '\n' && s[i] != ';' {
                    match s[i] {
                        '\\' => i += 1,
                        '[' => {
                            let close = crate::find_close_bracket(&s[..end], i).unwrap_or(end - 1);
                            split(s, i + 1, close, lines, depth + 1, Some(cmd_start), out);
                            i = close;
                        }
                        '$' if i + 1 < end && s[i + 1] == '{' => {
                            while i < end && s[i] != '}' {
                                i += 1;
                            }
                        }
                        _ => {}
                    }
                    i += 1;
                }
            }
            let we = i.min(end);
            words.push(s[ws..we].iter().collect::<String>());
        }
        // The text runs to the terminator, trailing blanks included (as Tcl logs it).
        let te = i.min(end);
        out.push(SrcCmd {
            line: lines[cmd_start],
            text: s[cmd_start..te].iter().collect(),
            words,
            depth,
            start: cmd_start,
            end: te,
            bracket_parent: parent,
        });
    }
}

/// The commands of a script, with their lines.
fn commands(script: &str) -> Vec<SrcCmd> {
    let s: Vec<char> = script.chars().collect();
    let mut lines = Vec::with_capacity(s.len() + 1);
    let mut l = 1;
    for c in &s {
        lines.push(l);
        if *c == '\n' {
            l += 1;
        }
    }
    lines.push(l);
    let mut out = Vec::new();
    split(&s, 0, s.len(), &lines, 0, None, &mut out);
    out
}

/// The regular expression a word as written matches when substituted, and the number of
/// its literal characters; `None` for an expanded word (`{*}...`).
fn word_pattern(w: &str) -> Option<(String, usize)> {
    if w.starts_with("{*}") && w.len() > 3 {
        return None;
    }
    let c: Vec<char> = w.chars().collect();
    if c.first() == Some(&'{') && c.last() == Some(&'}') && c.len() >= 2 {
        let inner: String = c[1..c.len() - 1].iter().collect();
        let inner = inner.replace("\\\n", "\n");
        return Some((format!("(?s)^{}$", regex::escape(&inner)), inner.len()));
    }
    let body: &[char] = if c.len() >= 2 && c[0] == '"' && c[c.len() - 1] == '"' {
        &c[1..c.len() - 1]
    } else {
        &c[..]
    };
    let mut re = String::from("(?s)^");
    let mut lit = 0;
    let mut i = 0;
    while i < body.len() {
        match body[i] {
            '\\' => {
                let (t, j) = crate::backslash(body, i);
                re.push_str(&regex::escape(&t));
                lit += 1;
                i = j;
            }
            '$' => match crate::scan_var_ref(body, i) {
                Some((_, j)) => {
                    re.push_str(".*");
                    i = j;
                }
                None => {
                    re.push_str("\\$");
                    lit += 1;
                    i += 1;
                }
            },
            '[' => match crate::find_close_bracket(body, i) {
                Some(j) => {
                    re.push_str(".*");
                    i = j + 1;
                }
                None => {
                    re.push_str("\\[");
                    i += 1;
                }
            },
            ch => {
                re.push_str(&regex::escape(&ch.to_string()));
                lit += 1;
                i += 1;
            }
        }
    }
    re.push('$');
    Some((re, lit))
}

/// How well a command as written fits substituted words: `None` if it cannot have
/// produced them, else the number of literal characters that matched.
fn fit(cmd: &SrcCmd, words: &[Value]) -> Option<usize> {
    // Cheap tests first: the word count, a literal command name.
    let expanded = cmd
        .words
        .iter()
        .any(|w| w.starts_with("{*}") && w.len() > 3);
    if !expanded && cmd.words.len() != words.len() {
        return None;
    }
    let first = cmd.words.first()?;
    if !first.contains(['$', '[', '\\', '{', '"'])
        && Some(first.as_str()) != words.first().map(|w| w.as_str())
    {
        return None;
    }
    let pats: Vec<Option<(String, usize)>> = cmd.words.iter().map(|w| word_pattern(w)).collect();
    let expanded = pats.iter().any(|p| p.is_none());
    if expanded {
        // Only the words before the first expansion are compared.
        let mut score = 0;
        for (p, w) in pats.iter().zip(words) {
            let Some((re, lit)) = p.as_ref() else { break };
            if !regex::Regex::new(re).ok()?.is_match(w.as_str()) {
                return None;
            }
            score += lit;
        }
        return Some(score);
    }
    if pats.len() != words.len() {
        return None;
    }
    let mut score = 0;
    for (p, w) in pats.iter().zip(words) {
        let (re, lit) = p.as_ref()?;
        if !regex::Regex::new(re).ok()?.is_match(w.as_str()) {
            return None;
        }
        score += lit;
    }
    Some(score)
}

/// The command text as Tcl logs it: at most 150 characters, then `...`; the
/// `[::set ::name]` that [`crate::rewrite_globals`] made of `$::name` is undone.
fn logged(text: &str) -> String {
    let text = &unrewrite(text);
    if text.chars().count() > 150 {
        let cut: String = text.chars().take(150).collect();
        format!("{cut}...")
    } else {
        text.to_string()
    }
}

/// Finds the command of `script` that failed with error `e` (the last quoted command of
/// its trace); returns the error with that quote replaced by the command's source text,
/// and the command's line within `script` (1 when it is not found).
pub fn locate(e: Exception, script: &str) -> (Exception, usize) {
    if e.code() != ResultCode::Error {
        return (e, 1);
    }
    let e = relabel(e);
    let info = e.error_info().as_str().to_string();
    let Some(q) = info.rfind("\n\"") else {
        return untraced(e, script);
    };
    if !info.ends_with('"') || info.len() < q + 3 {
        return (e, 1);
    }
    let quoted = &info[q + 2..info.len() - 1];
    // `$ns::x` became `[::set ns::x]` (see `crate::rewrite_globals`): a read that failed
    // there is the failure of the command that holds the reference.
    if quoted.starts_with("::set ")
        && quoted.contains("::")
        && e.value().as_str().starts_with("can't read \"")
        && info == format!("{}\n    while executing\n\"{quoted}\"", e.value().as_str())
    {
        let bare = Exception::molt_err2(
            e.error_data()
                .map(|d| d.error_code())
                .unwrap_or_else(|| Value::from("NONE")),
            e.value(),
        );
        let (found, line) = untraced(bare, script);
        if found.error_info().as_str() != found.value().as_str() {
            return (found, line);
        }
    }
    let cmds = commands(script);
    // Already source text?
    let plain = quoted.strip_suffix("...").unwrap_or(quoted);
    if let Some(c) = cmds
        .iter()
        .find(|c| c.text == quoted || (plain.len() < quoted.len() && c.text.starts_with(plain)))
    {
        let line = c.line;
        FIXED.with(|f| *f.borrow_mut() = info.clone());
        return (e, line);
    }
    if FIXED.with(|f| *f.borrow() == info) {
        return (e, 1);
    }
    let mut words = match crate::lists::as_list(&Value::from(quoted)) {
        Ok(w) => w.to_vec(),
        Err(_) => return (e, 1),
    };
    // Our `dict` hands most subcommands to molt's, renamed.
    if words.first().map(|w| w.as_str()) == Some("::molt_dict") {
        words[0] = Value::from("dict");
    }
    let mut best: Option<(&SrcCmd, usize)> = None;
    for c in &cmds {
        if let Some(score) = fit(c, &words) {
            if best.map(|(_, s)| score > s).unwrap_or(true) {
                best = Some((c, score));
            }
        }
    }
    let Some((cmd, _)) = best else {
        return (e, 1);
    };
    let fixed = format!("{}\n\"{}\"", &info[..q], logged(&cmd.text));
    FIXED.with(|f| *f.borrow_mut() = fixed.clone());
    let code = e.error_data().map(|d| d.error_code());
    let e = Exception::molt_return_err(e.value(), 0, code, Some(Value::from(fixed)));
    (e, cmd.line)
}

/// [`locate`] and the annotation Tcl adds for a script of kind `what` (`"eval" body`,
/// `"uplevel" body`, `file "x.tcl"`): `    (WHAT line N)`. Other results pass unchanged.
/// With `argv`, the command that ran the script is logged after it
/// (`invoked from within "uplevel 1 {...}"`).
pub fn annotate(r: MoltResult, script: &str, what: &str, argv: Option<&[Value]>) -> MoltResult {
    match r {
        Err(e) if e.code() == ResultCode::Error => {
            let (mut e, line) = locate(e, script);
            e.add_error_info(&format!("    ({what} line {line})"));
            if let Some(argv) = argv {
                e.add_error_info("    invoked from within");
                e.add_error_info(&format!("\"{}\"", crate::tcl_list(argv).as_str()));
            }
            Err(e)
        }
        r => r,
    }
}

/// [`annotate`] for the main script of a run (`tclsh script.tcl`), which Tcl evaluates
/// without compiling it: a failing command in a bracketed word is followed by the commands
/// around it (`invoked from within "puts [p]"`) before the `(file "x.tcl" line N)`.
pub fn annotate_main(r: MoltResult, script: &str, file: &str) -> MoltResult {
    match r {
        Err(e) if e.code() == ResultCode::Error => {
            let (mut e, mut line) = locate(e, script);
            let info = e.error_info().as_str().to_string();
            if let Some(q) = info.rfind("\n\"") {
                let quoted = info[q + 2..].strip_suffix('"').unwrap_or(&info[q + 2..]);
                let cmds = commands(script);
                // The error reached the top level: its command is one of the script's own,
                // or in brackets of one (not in a braced body).
                let top = |c: &SrcCmd| {
                    let mut c = c;
                    loop {
                        if c.depth == 0 {
                            return true;
                        }
                        let Some(p) = c.bracket_parent else {
                            return false;
                        };
                        match cmds.iter().find(|o| o.start == p) {
                            Some(o) => c = o,
                            None => return false,
                        }
                    }
                };
                let c0 = cmds
                    .iter()
                    .find(|c| logged(&c.text) == quoted && top(c))
                    .or_else(|| {
                        cmds.iter()
                            .find(|c| logged(&c.text) == quoted && c.line == line)
                    });
                if let Some(c0) = c0 {
                    // The commands around it that the uncompiled main script evaluates.
                    let mut outer: Vec<&SrcCmd> = cmds
                        .iter()
                        .filter(|o| {
                            top(o)
                                && o.start <= c0.start
                                && o.end >= c0.end
                                && (o.start, o.end) != (c0.start, c0.end)
                        })
                        .collect();
                    outer.sort_by_key(|o| o.end - o.start);
                    line = if top(c0) {
                        c0.line
                    } else {
                        // In the body of a loop run from the main script: Tcl names it.
                        if let Some(o) = outer.first() {
                            let loops = ["foreach", "while", "for", "lmap"];
                            if let (Some(w), Some(body)) = (o.words.first(), o.words.last()) {
                                if loops.contains(&w.as_str()) && body.starts_with('{') {
                                    let at = o.text.rfind(body.as_str()).unwrap_or(0);
                                    let first = o.line + o.text[..at].matches('\n').count();
                                    e.add_error_info(&format!(
                                        "    (\"{w}\" body line {})",
                                        c0.line + 1 - first.min(c0.line)
                                    ));
                                }
                            }
                        }
                        outer.first().map(|o| o.line).unwrap_or(line)
                    };
                    for o in outer {
                        e.add_error_info("    invoked from within");
                        e.add_error_info(&format!("\"{}\"", logged(&o.text)));
                    }
                }
            }
            e.add_error_info(&format!("    (file \"{file}\" line {line})"));
            Err(e)
        }
        r => r,
    }
}

/// [`locate`] only: fixes the quoted command of an error in `script`.
pub fn fix(r: MoltResult, script: &str) -> MoltResult {
    match r {
        Err(e) if e.code() == ResultCode::Error => Err(locate(e, script).0),
        r => r,
    }
}

/// Undoes [`crate::rewrite_globals`]: `[::set a::b]` back to `$a::b`, `[::set {a::b}]`
/// back to `${a::b}`.
pub(super) fn unrewrite(text: &str) -> String {
    if !text.contains("[::set ") {
        return text.to_string();
    }
    thread_local! {
        static RE: regex::Regex = regex::Regex::new(
            r"\[::set ((?:[A-Za-z0-9_]*::)+[A-Za-z0-9_]*(?:\([^)\s]*\))?)\]"
        ).expect("a valid pattern");
        static BRACED: regex::Regex = regex::Regex::new(r"\[::set (\{[^{}\\]*\})\]")
            .expect("a valid pattern");
    }
    let t = RE.with(|re| re.replace_all(text, "$$$1").into_owned());
    BRACED.with(|re| re.replace_all(&t, "$$$1").into_owned())
}

/// The words (as written) of the commands of `script` itself, not of nested scripts.
pub(super) fn top_level_commands(script: &str) -> Vec<Vec<String>> {
    commands(script)
        .into_iter()
        .filter(|c| c.depth == 0)
        .map(|c| c.words)
        .collect()
}

/// An error that molt raised without a trace (an unknown command, a variable that could
/// not be read during substitution): the first command of `script` that can have raised
/// it is logged as `while executing`.
fn untraced(e: Exception, script: &str) -> (Exception, usize) {
    let msg = e.value().as_str().to_string();
    if e.error_info().as_str() != msg {
        return (e, 1);
    }
    let quoted_name = |prefix: &str, suffix: &str| -> Option<String> {
        msg.strip_prefix(prefix)?
            .strip_suffix(suffix)
            .map(str::to_string)
    };
    let cmds = commands(script);
    let found = if let Some(name) = quoted_name("invalid command name \"", "\"") {
        cmds.iter().find(|c| {
            c.words
                .first()
                .and_then(|w| word_pattern(w))
                .is_some_and(|(re, _)| regex::Regex::new(&re).is_ok_and(|re| re.is_match(&name)))
        })
    } else if let Some(name) = msg
        .strip_prefix("can't read \"")
        .and_then(|r| r.split_once("\": "))
        .map(|(n, _)| n.to_string())
    {
        let plain = format!("${name}");
        let braced = format!("${{{name}}}");
        let base = name.split('(').next().unwrap_or(&name).to_string();
        let elem = format!("${base}(");
        // (A braced expression parsed as a script starts with a substitution: skipped.)
        cmds.iter().find(|c| {
            !c.words.first().is_some_and(|w| w.starts_with(['[', '$']))
                && c.words.iter().any(|w| {
                    w.contains(&braced)
                        || w.contains(&elem)
                        || w.contains(&format!("[::set {name}]"))
                        || w.contains(&format!("[::set {{{name}}}]"))
                        || w.match_indices(&plain).any(|(p, _)| {
                            !w[p + plain.len()..]
                                .starts_with(|ch: char| ch.is_alphanumeric() || ch == '_')
                        })
                })
        })
    } else {
        None
    };
    let Some(cmd) = found else {
        return (e, 1);
    };
    let fixed = format!("{msg}\n    while executing\n\"{}\"", logged(&cmd.text));
    FIXED.with(|f| *f.borrow_mut() = fixed.clone());
    let code = e.error_data().map(|d| d.error_code());
    let line = cmd.line;
    (
        Exception::molt_return_err(e.value(), 0, code, Some(Value::from(fixed))),
        line,
    )
}

/// Tcl logs the command of an error that its bytecode raised with some trace already
/// there as `invoked from within`, not `while executing`: arithmetic errors of constant
/// expressions (of `expr`, `if`, `while`: folded when compiled), and syntax errors, after
/// `(parsing expression ...)`.
fn relabel(e: Exception) -> Exception {
    let msg = e.value().as_str().to_string();
    let info = e.error_info().as_str().to_string();
    let head = format!("{msg}\n    while executing\n\"");
    if !info.starts_with(&head) {
        return e;
    }
    // Only a constant expression fails while it is compiled (Tcl folds constants).
    let constant = !info[head.len()..].contains(['$', '[']);
    let arithmetic = constant
        && (msg == "divide by zero"
            || msg.starts_with("can't use non-numeric string as operand of")
            || msg.starts_with("can't use empty string as operand of")
            || msg.starts_with("can't use floating-point value as operand of"));
    let parse_line = msg.find("\nin expression \"").map(|p| {
        let expr = msg[p + 16..].strip_suffix('"').unwrap_or(&msg[p + 16..]);
        format!(
            "\n    (parsing expression \"{}\")",
            expr.replacen("_@_", "", 1)
        )
    });
    if !arithmetic && parse_line.is_none() {
        return e;
    }
    let rest = &info[head.len() - 1..];
    let fixed = format!(
        "{msg}{}\n    invoked from within\n{rest}",
        parse_line.unwrap_or_default()
    );
    let code = e.error_data().map(|d| d.error_code());
    Exception::molt_return_err(e.value(), 0, code, Some(Value::from(fixed)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_are_found_by_their_substituted_words() {
        let body =
            "\n    set y [expr {$x * 2}]\n    if {$y} {\n        error \"bad value $y\"\n    }\n";
        let cmds = commands(body);
        let words = [Value::from("error"), Value::from("bad value 6")];
        let hit = cmds
            .iter()
            .find(|c| fit(c, &words).is_some())
            .expect("a fit");
        assert_eq!(hit.text, "error \"bad value $y\"");
        assert_eq!(hit.line, 4);
        assert!(cmds
            .iter()
            .any(|c| c.text == "set y [expr {$x * 2}]" && c.line == 2));
    }

    /// The trace of an uncaught error in a main script, as `run_script_file` prints it.
    fn main_trace(script: &str) -> String {
        let mut interp = molt::Interp::new();
        crate::install(&mut interp);
        let r = crate::eval_file_text(&mut interp, script);
        match annotate_main(r, script, "m.tcl") {
            Err(e) => e.error_info().as_str().to_string(),
            Ok(_) => "no error".into(),
        }
    }

    #[test]
    fn main_script_traces_match_tclsh() {
        // Verified with tclsh 8.6.13.
        assert_eq!(
            main_trace("proc p {} { error boom }\nputs [p]\n"),
            "boom\n    while executing\n\"error boom \"\n    (procedure \"p\" line 1)\n    invoked from within\n\"p\"\n    invoked from within\n\"puts [p]\"\n    (file \"m.tcl\" line 2)"
        );
        assert_eq!(
            main_trace("foreach i {1 2} {\n  if {$i == 2} {\n    puts [expr {$i / 0}]\n  }\n}\n"),
            "divide by zero\n    while executing\n\"expr {$i / 0}\"\n    (\"foreach\" body line 3)\n    invoked from within\n\"foreach i {1 2} {\n  if {$i == 2} {\n    puts [expr {$i / 0}]\n  }\n}\"\n    (file \"m.tcl\" line 1)"
        );
    }

    #[test]
    fn long_commands_are_cut_and_rewritten_names_restored() {
        let long = "x".repeat(200);
        assert_eq!(logged(&long).len(), 153);
        assert_eq!(
            unrewrite("puts [::set ::a::b] [set x] [::set {::c::d}]"),
            "puts $::a::b [set x] ${::c::d}"
        );
    }
}
