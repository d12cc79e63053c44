//! # tcl86: Tcl 8.6 behaviour for molt
//!
//! molt 0.3.1 implements a subset of Tcl with several differences from Tcl 8.6 (number
//! formatting, `expr` rules, missing commands).  [`install`] registers replacement and
//! additional commands so that legacy scripts written for `tclsh` 8.6 run unchanged.
//! Nothing here is specific to one host: any molt host can call [`install`].
//!
//! Hooks a host may install: [`set_interrupt_flag`] (stop a running script, e.g. on
//! Ctrl-C) and [`control::push_script`] (the file name `info script` reports).
//!
//! Runners should evaluate script files with [`eval_file_text`] (or at least pass the text
//! through [`prepare_script`]) so that backslash-newline continuations and `$::name`
//! references work; see those functions.
//!
//! Known gaps that live in molt's private core (parser, scope stack, error trace):
//! * `upvar` with differing names is emulated by copying (synchronised around procedure
//!   calls, `uplevel` and `::name` access), not a true alias;
//! * `$::name` and `$ns::name` are rewritten textually, so they also change inside
//!   never-evaluated braced text;
//! * namespaces are emulated on molt's flat command table and scopes (see
//!   [`control::namespace`] for how, and for the limits);
//! * `errorInfo` gets the source text and line of a failing command by matching the
//!   substituted words against the script's text ([`control::errorinfo`]); two commands
//!   that fit equally are told apart by order only, and lines after a backslash-newline
//!   in a procedure body count as Tcl counts them only by accident;
//! * integers beyond 128 bits (bignums) are exact in `expr` arithmetic, comparisons,
//!   shifts, bit operations, `abs` and `incr`, but other functions read them as doubles.

#![warn(missing_docs)]

pub mod bignum;
pub mod binary;
pub mod clock;
pub mod control;
pub mod events;
pub mod expr;
pub mod format;
pub mod io;
pub mod lists;
pub mod num;
pub mod strings;

use molt::{Exception, Interp, Value};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;

/// Wraps a command function so that a Rust panic inside it becomes a Tcl error instead of
/// taking the whole interpreter down, and so that a Ctrl-C stops the script at the next
/// command ([`check_interrupt`]).
macro_rules! guarded {
    ($f:path) => {{
        fn wrapped(interp: &mut Interp, ctx: molt::ContextID, argv: &[Value]) -> molt::MoltResult {
            check_interrupt()?;
            match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| $f(interp, ctx, argv))) {
                Ok(r) => r,
                Err(_) => err(&format!(
                    "internal error in \"{}\"",
                    argv.first().map(|v| v.as_str()).unwrap_or("")
                )),
            }
        }
        wrapped as molt::CommandFunc
    }};
}

/// Registers the Tcl 8.6 compatibility commands in `interp`, replacing molt's own versions
/// where they differ from Tcl, and sets `tcl_version`, `tcl_patchLevel`, `tcl_platform` and
/// `errorCode`/`errorInfo`. Each command is also registered as `::name` (the global
/// command reached from any namespace, see [`control::namespace`]); a host that replaces
/// one of them afterwards should replace its `::name` too.
pub fn install(interp: &mut Interp) {
    let cmds: &[(&str, molt::CommandFunc)] = &[
        ("expr", guarded!(expr::cmd_expr)),
        ("if", guarded!(expr::cmd_if)),
        ("while", guarded!(expr::cmd_while)),
        ("for", guarded!(expr::cmd_for)),
        ("incr", guarded!(expr::cmd_incr)),
        ("format", guarded!(format::cmd_format)),
        ("proc", guarded!(control::cmd_proc)),
        ("apply", guarded!(control::cmd_apply)),
        ("upvar", guarded!(control::cmd_upvar)),
        ("uplevel", guarded!(control::cmd_uplevel)),
        ("global", guarded!(control::cmd_global)),
        ("catch", guarded!(control::cmd_catch)),
        ("error", guarded!(control::cmd_error)),
        ("return", guarded!(control::cmd_return)),
        ("eval", guarded!(control::cmd_eval)),
        ("info", guarded!(control::cmd_info)),
        ("switch", guarded!(control::cmd_switch)),
        ("foreach", guarded!(control::cmd_foreach)),
        ("source", guarded!(control::cmd_source)),
        ("exit", guarded!(control::cmd_exit)),
        ("rename", guarded!(control::cmd_rename)),
        ("subst", guarded!(control::cmd_subst)),
        ("lmap", guarded!(control::cmd_lmap)),
        ("update", guarded!(events::cmd_update)),
        ("vwait", guarded!(events::cmd_vwait)),
        ("try", guarded!(control::cmd_try)),
        ("set", guarded!(control::cmd_set)),
        ("unset", guarded!(control::cmd_unset)),
        ("array", guarded!(control::cmd_array)),
        ("parray", guarded!(control::cmd_parray)),
        ("after", guarded!(events::cmd_after)),
        ("puts", guarded!(io::cmd_puts)),
        ("open", guarded!(io::cmd_open)),
        ("close", guarded!(io::cmd_close)),
        ("gets", guarded!(io::cmd_gets)),
        ("read", guarded!(io::cmd_read)),
        ("eof", guarded!(io::cmd_eof)),
        ("flush", guarded!(io::cmd_flush)),
        ("file", guarded!(io::cmd_file)),
        ("glob", guarded!(io::cmd_glob)),
        ("clock", guarded!(clock::cmd_clock)),
        ("pwd", guarded!(io::cmd_pwd)),
        ("exec", guarded!(io::cmd_exec)),
        ("fconfigure", guarded!(io::cmd_fconfigure)),
        ("tell", guarded!(io::cmd_tell)),
        ("seek", guarded!(io::cmd_seek)),
        ("pid", guarded!(io::cmd_pid)),
        ("cd", guarded!(io::cmd_cd)),
        ("list", guarded!(lists::cmd_list)),
        ("llength", guarded!(lists::cmd_llength)),
        ("lindex", guarded!(lists::cmd_lindex)),
        ("lrange", guarded!(lists::cmd_lrange)),
        ("lappend", guarded!(lists::cmd_lappend)),
        ("linsert", guarded!(lists::cmd_linsert)),
        ("lreplace", guarded!(lists::cmd_lreplace)),
        ("lsort", guarded!(lists::cmd_lsort)),
        ("lsearch", guarded!(lists::cmd_lsearch)),
        ("lassign", guarded!(lists::cmd_lassign)),
        ("lrepeat", guarded!(lists::cmd_lrepeat)),
        ("lreverse", guarded!(lists::cmd_lreverse)),
        ("lset", guarded!(lists::cmd_lset)),
        ("concat", guarded!(lists::cmd_concat)),
        ("join", guarded!(lists::cmd_join)),
        ("split", guarded!(lists::cmd_split)),
        ("string", guarded!(strings::cmd_string)),
        ("append", guarded!(strings::cmd_append)),
        ("regexp", guarded!(strings::cmd_regexp)),
        ("regsub", guarded!(strings::cmd_regsub)),
        ("scan", guarded!(strings::cmd_scan)),
        ("time", guarded!(control::cmd_time)),
        ("binary", guarded!(binary::cmd_binary)),
        ("tailcall", guarded!(control::cmd_tailcall)),
        ("coroutine", guarded!(control::cmd_coroutine)),
        ("yield", guarded!(control::cmd_yield)),
        ("yieldto", guarded!(control::cmd_yieldto)),
        ("namespace", guarded!(control::cmd_namespace)),
        ("variable", guarded!(control::cmd_variable)),
    ];
    if interp.has_command("dict") && !interp.has_command("::molt_dict") {
        interp.rename_command("dict", "::molt_dict");
        interp.add_command("dict", control::cmd_dict);
    }
    for (name, f) in cmds {
        interp.add_command(name, *f);
        // `::name` reaches the global command from any namespace.
        if !name.starts_with("::") {
            interp.add_command(&format!("::{name}"), *f);
        }
    }
    control::install_qualified_builtins(interp);
    // molt counts every nested script evaluation; Tcl allows 1000 nested procedure calls,
    // each of which costs molt about three evaluations.
    if interp.recursion_limit() < 3000 {
        interp.set_recursion_limit(3000);
    }
    let _ = interp.set_scalar("tcl_version", Value::from("8.6"));
    let _ = interp.set_scalar("tcl_patchLevel", Value::from("8.6.13"));
    let _ = interp.set_scalar("errorCode", Value::from("NONE"));
    let _ = interp.set_element("tcl_platform", "platform", Value::from("unix"));
    let _ = interp.set_element("tcl_platform", "os", Value::from(std::env::consts::OS));
}

/// The Tcl error `script aborted` if the host's interrupt flag ([`set_interrupt_flag`]) is
/// set, clearing it; checked before every command of this library and at every turn
/// of a loop, so that `while 1 {incr n}` stops at its next command as a script stops at
/// its next host command.
pub fn check_interrupt() -> Result<(), Exception> {
    if let Some(flag) = INTERRUPT_FLAG.get() {
        if flag.load(Ordering::Relaxed) && flag.swap(false, Ordering::SeqCst) {
            return err("script aborted");
        }
    }
    Ok(())
}

/// The host's interrupt flag, once [`set_interrupt_flag`] installed it.
static INTERRUPT_FLAG: OnceLock<&'static AtomicBool> = OnceLock::new();

/// Installs the host's interrupt flag: whenever it is found set (by a Ctrl-C handler, an
/// Abort button, ...) before a command of this library or at a turn of a loop, the flag is
/// cleared and the script stops with the Tcl error `script aborted`
/// ([`check_interrupt`]). The first flag installed in the process stays; later calls are
/// ignored and return `false`. Without a flag, scripts are never interrupted.
pub fn set_interrupt_flag(flag: &'static AtomicBool) -> bool {
    INTERRUPT_FLAG.set(flag).is_ok()
}

/// Returns a Tcl error with the given message.
pub fn err<T>(msg: &str) -> Result<T, Exception> {
    Err(Exception::molt_err(Value::from(msg)))
}

/// Returns Tcl's `wrong # args: should be "USAGE"` error.
pub fn wrong_args<T>(usage: &str) -> Result<T, Exception> {
    err(&format!("wrong # args: should be \"{}\"", usage))
}

/// Reads a global variable from any scope level.
pub fn get_global(interp: &mut Interp, name: &str) -> Option<Value> {
    if interp.scope_level() == 0 {
        return interp.scalar(name).ok();
    }
    interp.push_scope();
    interp.upvar(0, name);
    let v = interp.scalar(name).ok();
    interp.pop_scope();
    v
}

/// Given `s[open] == '['`, returns the index of the matching `]`, honouring nested
/// brackets, braces, quotes and backslashes as the Tcl parser does.
pub fn find_close_bracket(s: &[char], open: usize) -> Option<usize> {
    let mut i = open + 1;
    let mut depth = 1;
    let mut at_word_start = true;
    while i < s.len() {
        match s[i] {
            '\\' => i += 1,
            '[' => depth += 1,
            ']' => {
                depth -= 1;
                if depth == 0 {
                    return Some(i);
                }
            }
            '{' if at_word_start => {
                i = find_close_brace(s, i)?;
            }
            '"' if at_word_start => {
                i += 1;
                while i < s.len() && s[i] != '"' {
                    if s[i] == '\\' {
                        i += 1;
                    } else if s[i] == '[' {
                        i = find_close_bracket(s, i)?;
                    }
                    i += 1;
                }
            }
            _ => {}
        }
        at_word_start = i < s.len() && (s[i].is_whitespace() || s[i] == ';' || s[i] == '[');
        i += 1;
    }
    None
}

/// Given `s[open] == '{'`, returns the index of the matching `}`.
pub fn find_close_brace(s: &[char], open: usize) -> Option<usize> {
    let mut i = open + 1;
    let mut depth = 1;
    while i < s.len() {
        match s[i] {
            '\\' => i += 1,
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return Some(i);
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

/// A parsed `$` reference: a scalar name, or an array name and its (unsubstituted) index.
pub enum VarRef {
    /// `$name` or `${name}`.
    Scalar(String),
    /// `$name(index)`.
    Elem(String, String),
}

/// Scans a variable reference starting at `s[start] == '$'`; returns the reference and the
/// index just past it, or `None` if the `$` does not start a reference.
pub fn scan_var_ref(s: &[char], start: usize) -> Option<(VarRef, usize)> {
    let mut i = start + 1;
    if i < s.len() && s[i] == '{' {
        let end = (i + 1..s.len()).find(|&k| s[k] == '}')?;
        return Some((VarRef::Scalar(s[i + 1..end].iter().collect()), end + 1));
    }
    let nstart = i;
    while i < s.len() {
        if s[i].is_alphanumeric() || s[i] == '_' {
            i += 1;
        } else if s[i] == ':' && i + 1 < s.len() && s[i + 1] == ':' {
            i += 2;
        } else {
            break;
        }
    }
    let name: String = s[nstart..i].iter().collect();
    if i < s.len() && s[i] == '(' {
        let mut depth = 0;
        let mut k = i + 1;
        while k < s.len() {
            match s[k] {
                '\\' => k += 1,
                '[' => k = find_close_bracket(s, k).unwrap_or(s.len()),
                '(' => depth += 1,
                ')' => {
                    if depth == 0 {
                        break;
                    }
                    depth -= 1;
                }
                _ => {}
            }
            k += 1;
        }
        if k >= s.len() {
            return None;
        }
        let idx: String = s[i + 1..k].iter().collect();
        return Some((VarRef::Elem(name, idx), k + 1));
    }
    if name.is_empty() {
        return None;
    }
    Some((VarRef::Scalar(name), i))
}

/// Reads the variable a [`VarRef`] names, substituting the array index.
pub fn read_var_ref(interp: &mut Interp, r: &VarRef) -> Result<String, Exception> {
    match r {
        VarRef::Scalar(n) => {
            control::with_qualified_named(interp, &Value::from(n.as_str()), |i, n| i.var(n))
                .map(|v| v.as_str().to_string())
        }
        VarRef::Elem(n, idx) => {
            let idx = subst_str(interp, idx)?;
            let full = Value::from(format!("{}({})", n, idx));
            control::with_qualified_named(interp, &full, |i, n| i.var(n))
                .map(|v| v.as_str().to_string())
        }
    }
}

/// Decodes one backslash sequence starting at `s[i] == '\\'`; returns the text and the
/// index just past the sequence.
pub fn backslash(s: &[char], i: usize) -> (String, usize) {
    let mut j = i + 1;
    if j >= s.len() {
        return ("\\".into(), j);
    }
    let c = s[j];
    j += 1;
    let hex = |j: &mut usize, max: usize| -> Option<u32> {
        let st = *j;
        while *j < s.len() && *j - st < max && s[*j].is_ascii_hexdigit() {
            *j += 1;
        }
        if *j == st {
            None
        } else {
            u32::from_str_radix(&s[st..*j].iter().collect::<String>(), 16).ok()
        }
    };
    let out = match c {
        'n' => "\n".into(),
        't' => "\t".into(),
        'r' => "\r".into(),
        'a' => "\x07".into(),
        'b' => "\x08".into(),
        'f' => "\x0c".into(),
        'v' => "\x0b".into(),
        'x' => match hex(&mut j, 2) {
            Some(v) => char::from_u32(v).map(String::from).unwrap_or_default(),
            None => "x".into(),
        },
        'u' => match hex(&mut j, 4) {
            Some(v) => char::from_u32(v).map(String::from).unwrap_or_default(),
            None => "u".into(),
        },
        'U' => match hex(&mut j, 8) {
            Some(v) => char::from_u32(v).map(String::from).unwrap_or_default(),
            None => "U".into(),
        },
        '0'..='7' => {
            let st = j - 1;
            while j < s.len() && j - st < 3 && ('0'..='7').contains(&s[j]) {
                j += 1;
            }
            let v = u32::from_str_radix(&s[st..j].iter().collect::<String>(), 8).unwrap_or(0);
            char::from_u32(v & 0xff)
                .map(String::from)
                .unwrap_or_default()
        }
        '\n' => {
            while j < s.len() && (s[j] == ' ' || s[j] == '\t') {
                j += 1;
            }
            " ".into()
        }
        other => other.to_string(),
    };
    (out, j)
}

/// Performs Tcl backslash, variable and command substitution on `text`.
pub fn subst_str(interp: &mut Interp, text: &str) -> Result<String, Exception> {
    subst_opts(interp, text, true, true, true)
}

/// Substitution with each kind selectable (for `subst -nobackslashes` etc.).
pub fn subst_opts(
    interp: &mut Interp,
    text: &str,
    bs: bool,
    vars: bool,
    cmds: bool,
) -> Result<String, Exception> {
    subst_with(interp, text, bs, vars, cmds, false)
}

/// The `subst` command's substitution: as [`subst_opts`], and a command substitution that
/// ends with `break` stops the substitution (the text so far is the result), one that
/// ends with `continue` substitutes nothing, one that ends with `return` substitutes the
/// returned value (as Tcl 8.6 does).
pub fn subst_command(
    interp: &mut Interp,
    text: &str,
    bs: bool,
    vars: bool,
    cmds: bool,
) -> Result<String, Exception> {
    subst_with(interp, text, bs, vars, cmds, true)
}

/// [`subst_opts`], with the `subst` command's handling of `break`, `continue` and
/// `return` when `loop_codes` is set.
fn subst_with(
    interp: &mut Interp,
    text: &str,
    bs: bool,
    vars: bool,
    cmds: bool,
    loop_codes: bool,
) -> Result<String, Exception> {
    let s: Vec<char> = text.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < s.len() {
        match s[i] {
            '\\' if bs => {
                let (t, j) = backslash(&s, i);
                out.push_str(&t);
                i = j;
            }
            '$' if vars => match scan_var_ref(&s, i) {
                Some((r, j)) => {
                    out.push_str(&read_var_ref(interp, &r)?);
                    i = j;
                }
                None => {
                    out.push('$');
                    i += 1;
                }
            },
            '[' if cmds => {
                let end = match find_close_bracket(&s, i) {
                    Some(e) => e,
                    None => return err("missing close-bracket"),
                };
                let script: String = s[i + 1..end].iter().collect();
                i = end + 1;
                match interp.eval(&script) {
                    Ok(v) => out.push_str(v.as_str()),
                    Err(e) if loop_codes => match e.code() {
                        molt::ResultCode::Break => return Ok(out),
                        molt::ResultCode::Continue => {}
                        // Whatever its `-code`, a `return` substitutes its value.
                        molt::ResultCode::Return => out.push_str(e.value().as_str()),
                        _ => return Err(e),
                    },
                    Err(e) => return Err(e),
                }
            }
            c => {
                out.push(c);
                i += 1;
            }
        }
    }
    Ok(out)
}

/// Makes a list value from string items.
pub fn list_of(items: &[Value]) -> Value {
    Value::from(items)
}

/// Formats one list element with Tcl 8.6's quoting rules (`first`: it is the first element,
/// where a leading `#` must be quoted).
pub fn list_element(s: &str, first: bool) -> String {
    if s.is_empty() {
        return "{}".into();
    }
    let chars: Vec<char> = s.chars().collect();
    let mut brace = matches!(chars[0], '{' | '"') || (first && chars[0] == '#');
    let mut escape = false;
    let mut quote_only = false;
    let mut depth = 0i32;
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth < 0 {
                    escape = true;
                }
            }
            '\\' => {
                brace = true;
                if i + 1 == chars.len() || chars[i + 1] == '\n' {
                    escape = true;
                }
                i += 1;
            }
            '"' => quote_only = true,
            '[' | ']' | '$' | ';' => brace = true,
            c if c.is_whitespace() => brace = true,
            _ => {}
        }
        i += 1;
    }
    if depth != 0 {
        escape = true;
    }
    if !escape && brace {
        return format!("{{{}}}", s);
    }
    if !escape && !quote_only {
        return s.to_string();
    }
    let mut out = String::new();
    for (k, c) in chars.iter().enumerate() {
        match c {
            '{' | '}' | '[' | ']' | '$' | ';' | '"' | '\\' | ' ' => {
                out.push('\\');
                out.push(*c);
            }
            '#' if k == 0 && first => out.push_str("\\#"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            '\x0b' => out.push_str("\\v"),
            '\x0c' => out.push_str("\\f"),
            c => out.push(*c),
        }
    }
    out
}

/// Builds a list value whose string form follows Tcl 8.6's quoting rules.
pub fn tcl_list<T: AsRef<[Value]>>(items: T) -> Value {
    let items = items.as_ref();
    let parts: Vec<String> = items
        .iter()
        .enumerate()
        .map(|(k, v)| list_element(v.as_str(), k == 0))
        .collect();
    Value::from(parts.join(" "))
}

/// Runs `f` on the variable `name`, resolving a leading `::` (global namespace) by
/// temporarily linking the global variable; `f` gets the unqualified name.
pub fn with_qualified<T>(
    interp: &mut Interp,
    name: &Value,
    f: impl FnOnce(&mut Interp, &Value) -> T,
) -> T {
    let s = name.as_str();
    let base_part = s.split('(').next().unwrap_or(s);
    let key = if base_part.contains("::") {
        Some(control::var_key(s))
    } else {
        None
    };
    match key.as_deref() {
        Some(rest) if !rest.is_empty() => {
            control::flush_links(interp);
            let plain = Value::from(rest);
            let base = rest.split('(').next().unwrap_or(rest).to_string();
            if interp.scope_level() == 0 {
                return f(interp, &plain);
            }
            interp.push_scope();
            interp.upvar(0, &base);
            let r = f(interp, &plain);
            interp.pop_scope();
            r
        }
        _ => f(interp, name),
    }
}

/// Sets the variable `name` (qualified names reach namespace and global variables, see
/// [`with_qualified`]).
pub fn set_var_q(interp: &mut Interp, name: &Value, value: Value) -> Result<(), Exception> {
    if name.as_str().contains("::") {
        with_qualified(interp, name, |i, n| i.set_var(n, value))
    } else {
        interp.set_var(name, value)
    }
}

/// Prepares script text for molt: joins backslash-newline continuations and rewrites
/// `$::name` global references (see [`rewrite_globals`]).  Runners should pass top-level
/// scripts through this before `Interp::eval`.
pub fn prepare_script(script: &str) -> String {
    rewrite_globals(script)
}

/// Joins continuations (see [`join_continuations`]) and rewrites references to qualified
/// variables — `$::name`, `$ns::name`, `$::ns::name(index)`, `${::ns::name}` — into
/// `[::set ::name]` etc. so that they reach the namespace or global variable (see
/// [`control::namespace`]): molt's own parser (private to molt) stops a name at `:`.
/// (`::set`: a namespace's own `set` command does not get in the way.)  Applied to procedure bodies and to sourced scripts; runners should apply
/// it to the top-level script too.  (A `$::name` inside a braced literal that is never
/// evaluated is rewritten as well, a known limitation.)
pub fn rewrite_globals(script: &str) -> String {
    let joined;
    let script = if script.contains("\\\n") {
        joined = join_continuations(script);
        joined.as_str()
    } else {
        script
    };
    if !script.contains("::") {
        return script.to_string();
    }
    let s: Vec<char> = script.chars().collect();
    let mut out = String::with_capacity(script.len() + 16);
    let mut i = 0;
    while i < s.len() {
        if s[i] == '\\' && i + 1 < s.len() {
            out.push(s[i]);
            out.push(s[i + 1]);
            i += 2;
            continue;
        }
        if s[i] == '$' && i + 1 < s.len() && s[i + 1] == '{' {
            // `${::a::x}`: molt would look the literal name up in the local scope.
            if let Some(k) = (i + 2..s.len()).find(|&k| s[k] == '}') {
                let name: String = s[i + 2..k].iter().collect();
                if name.contains("::") && !name.contains(['{', '\\']) {
                    out.push_str("[::set {");
                    out.push_str(&name);
                    out.push_str("}]");
                    i = k + 1;
                    continue;
                }
            }
        }
        if s[i] == '$' && i + 1 < s.len() {
            // A name with a `::` in it: `$::x`, `$a::x`, `$::a::b::x`.
            let mut j = i + 1;
            let mut qualified = false;
            loop {
                if j < s.len() && (s[j].is_alphanumeric() || s[j] == '_') {
                    j += 1;
                } else if j + 1 < s.len() && s[j] == ':' && s[j + 1] == ':' {
                    qualified = true;
                    j += 2;
                    while j < s.len() && s[j] == ':' {
                        j += 1;
                    }
                } else {
                    break;
                }
            }
            let named = j > i + 1 && (s[j - 1].is_alphanumeric() || s[j - 1] == '_');
            if qualified && named {
                let mut end = j;
                if j < s.len() && s[j] == '(' {
                    if let Some(k) = (j + 1..s.len()).find(|&k| s[k] == ')' || s[k].is_whitespace())
                    {
                        if s[k] == ')' {
                            end = k + 1;
                        }
                    }
                }
                let name: String = s[i + 1..end].iter().collect();
                out.push_str("[::set ");
                out.push_str(&name);
                out.push(']');
                i = end;
                continue;
            }
        }
        out.push(s[i]);
        i += 1;
    }
    out
}

/// Replaces each backslash-newline (and the white space after it) by one space, as the Tcl
/// parser does before anything else; molt's parser turns it into a newline word instead.
pub fn join_continuations(script: &str) -> String {
    let s: Vec<char> = script.chars().collect();
    let mut out = String::with_capacity(script.len());
    let mut i = 0;
    while i < s.len() {
        if s[i] == '\\' && i + 1 < s.len() {
            if s[i + 1] == '\n' {
                out.push(' ');
                i += 2;
                while i < s.len() && (s[i] == ' ' || s[i] == '\t') {
                    i += 1;
                }
                continue;
            }
            out.push(s[i]);
            out.push(s[i + 1]);
            i += 2;
            continue;
        }
        out.push(s[i]);
        i += 1;
    }
    out
}

/// Evaluates a whole script file the way `tclsh` does: when the script has a syntax error,
/// the commands before it still run (molt parses a script completely before running any of
/// it, so such a script is run command by command).  The text is passed through [`prepare_script`] first.
pub fn eval_file_text(interp: &mut Interp, text: &str) -> molt::MoltResult {
    let text = prepare_script(text);
    if interp.complete(&text) {
        // Well-formed: evaluate in one piece so that a top-level `return` ends the script.
        return interp.eval(&text);
    }
    let mut chunk = String::new();
    let mut result = Ok(Value::empty());
    for line in text.split_inclusive('\n') {
        chunk.push_str(line);
        if !interp.complete(&chunk) {
            continue;
        }
        let r = interp.eval(&chunk);
        chunk.clear();
        result = Ok(r?);
    }
    if !chunk.is_empty() {
        result = interp.eval(&chunk);
    }
    result
}

/// Runs the script file `script` in `interp` as `tclsh script ?arg ...?` does: sets
/// `argv0`, `argc` and `argv` (from `args`), reads the file (UTF-8, Latin-1 for other
/// bytes), evaluates it, flushes the channels, and prints an uncaught error's `errorInfo`
/// (or its message) on stderr. Returns the exit status: 0, or 1 after an error or when
/// the file cannot be read.
pub fn run_script_file(interp: &mut Interp, script: &str, args: &[String]) -> i32 {
    let rest: Vec<Value> = args.iter().map(|s| Value::from(s.as_str())).collect();
    let _ = interp.set_scalar("argv0", Value::from(script));
    let _ = interp.set_scalar("argc", Value::from(rest.len() as i64));
    let _ = interp.set_scalar("argv", tcl_list(rest));
    let text = match io::read_script_file(script) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("couldn't read file \"{}\": {}", script, io::posix_msg(&e));
            return 1;
        }
    };
    control::push_script(script);
    let result = eval_file_text(interp, &text);
    let result = control::errorinfo::annotate_main(result, &text, script);
    io::flush_all();
    match result {
        Err(e) if e.code() == molt::ResultCode::Error => {
            let info = e.error_info();
            if info.as_str().is_empty() {
                eprintln!("{}", e.value().as_str());
            } else {
                eprintln!("{}", info.as_str());
            }
            1
        }
        _ => 0,
    }
}

/// Test support: evaluates `script` in a fresh interpreter with the library installed and
/// returns the result, or `ERR message`.
#[cfg(test)]
pub(crate) fn run_for_test(script: &str) -> String {
    let mut interp = Interp::new();
    install(&mut interp);
    match interp.eval(script) {
        Ok(v) => v.as_str().to_string(),
        Err(e) => format!("ERR {}", e.value()),
    }
}
