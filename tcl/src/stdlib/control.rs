//! Control-flow, procedure and variable-scope commands: `proc`, `return`, `catch`, `error`,
//! `upvar`, `uplevel`, `global`, `eval`, `foreach`, `switch`, `info`, `source`, `exit`,
//! `rename`, `subst`.

use super::expr::loop_body;
use super::num::parse_int;
use super::strings::glob_match;
use super::{err, subst_opts, wrong_args};
use molt::{ContextID, Exception, Interp, MoltList, MoltResult, ResultCode, Value};
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

/// A procedure defined with our `proc`.
struct ProcDef {
    /// Parameter specs: name and optional default.
    params: Vec<(String, Option<Value>)>,
    /// The original argument list text.
    arglist: Value,
    /// The body script, as evaluated.
    body: Value,
    /// The body as written (for `info body`).
    text: Value,
}

/// One entry of the call stack.
struct Frame {
    /// The molt scope level of this frame.
    real: usize,
    /// The Tcl level (`info level`) of this frame.
    logical: usize,
    /// The words of the call (empty for `uplevel` frames).
    call: Vec<Value>,
    /// `upvar` links with differing names: (local name, target real level, target name).
    links: Vec<(String, usize, String)>,
    /// Names of the caller's variables when this frame was entered (for `uplevel`).
    caller_vars: Vec<String>,
}

#[derive(Default)]
struct State {
    /// Element creation order per array name (for Tcl's hash-table iteration order).
    array_keys: HashMap<String, Vec<String>>,
    procs: HashMap<String, Rc<ProcDef>>,
    frames: Vec<Frame>,
    scripts: Vec<String>,
}

thread_local! {
    static STATE: RefCell<State> = RefCell::new(State::default());
}

/// The script currently being `source`d (for `info script`).
pub fn current_script() -> String {
    STATE.with(|s| s.borrow().scripts.last().cloned().unwrap_or_default())
}

/// Sets the script name reported by `info script` (used by runners before evaluating a file).
pub fn push_script(name: &str) {
    STATE.with(|s| s.borrow_mut().scripts.push(name.to_string()));
}

fn logical_level() -> usize {
    STATE.with(|s| s.borrow().frames.last().map(|f| f.logical).unwrap_or(0))
}

/// Maps a Tcl level to the molt scope level of the most recent frame at that level.
fn real_of_logical(l: usize) -> usize {
    if l == 0 {
        return 0;
    }
    STATE.with(|s| {
        s.borrow()
            .frames
            .iter()
            .rev()
            .find(|f| f.logical == l)
            .map(|f| f.real)
            .unwrap_or(0)
    })
}

/// Whether an argument has the form of a level (`N` or `#N`).
fn looks_like_level(s: &str) -> bool {
    let d = s.strip_prefix('#').unwrap_or(s);
    !d.is_empty() && d.chars().all(|c| c.is_ascii_digit())
}

/// Parses an `upvar`/`uplevel` level argument; returns the target Tcl level.
fn parse_level(s: &str) -> Option<usize> {
    let cur = logical_level() as i128;
    let t = if let Some(abs) = s.strip_prefix('#') {
        abs.parse::<i128>().ok()?
    } else {
        if !s.chars().all(|c| c.is_ascii_digit()) || s.is_empty() {
            return None;
        }
        cur - s.parse::<i128>().ok()?
    };
    if t < 0 || t > cur {
        None
    } else {
        Some(t as usize)
    }
}

/// Runs `f` with the variable `name` of molt scope level `level` visible under the same
/// name in a temporary scope.
fn with_var_at<T>(
    interp: &mut Interp,
    level: usize,
    name: &str,
    f: impl FnOnce(&mut Interp) -> T,
) -> T {
    if level == interp.scope_level() {
        return f(interp);
    }
    interp.push_scope();
    interp.upvar(level, name);
    let r = f(interp);
    interp.pop_scope();
    r
}

/// A snapshot of a variable: scalar value or array contents.
enum Snap {
    Scalar(Value),
    Array(Vec<Value>),
    Missing,
}

/// A comparable text form of a snapshot.
fn snap_repr(s: &Snap) -> String {
    match s {
        Snap::Scalar(v) => format!("s{}", v.as_str()),
        Snap::Array(kv) => {
            let mut pairs: Vec<String> = kv
                .chunks(2)
                .map(|c| {
                    format!(
                        "{}\u{0}{}",
                        c[0].as_str(),
                        c.get(1).map(|v| v.as_str()).unwrap_or("")
                    )
                })
                .collect();
            pairs.sort();
            format!("a{}", pairs.join("\u{1}"))
        }
        Snap::Missing => "m".into(),
    }
}

fn snap(interp: &mut Interp, name: &str) -> Snap {
    if interp.array_exists(name) {
        Snap::Array(interp.array_get(name))
    } else {
        match interp.scalar(name) {
            Ok(v) => Snap::Scalar(v),
            Err(_) => Snap::Missing,
        }
    }
}

/// Writes a snapshot into `name`; `relink` re-creates an `upvar` link to that molt level
/// after unsetting (molt's unset removes the link along with the target).
fn restore(interp: &mut Interp, name: &str, s: Snap, relink: Option<usize>) {
    let relink = |interp: &mut Interp| {
        if let Some(l) = relink {
            if l < interp.scope_level() {
                interp.upvar(l, name);
            }
        }
    };
    match s {
        Snap::Scalar(v) => {
            if interp.array_exists(name) {
                interp.unset(name);
                relink(interp);
            }
            let _ = interp.set_scalar(name, v);
        }
        Snap::Array(kv) => {
            interp.unset(name);
            relink(interp);
            let _ = interp.array_set(name, &kv);
        }
        Snap::Missing => {
            interp.unset(name);
            relink(interp);
        }
    }
}

/// The parameter specs of an argument list: names with optional defaults.
fn parse_params(arglist: &Value) -> Result<Vec<(String, Option<Value>)>, Exception> {
    let mut params = Vec::new();
    for spec in super::lists::as_list(arglist)?.iter() {
        let v = super::lists::as_list(spec)?;
        match v.len() {
            1 => params.push((v[0].as_str().to_string(), None)),
            2 => params.push((v[0].as_str().to_string(), Some(v[1].clone()))),
            0 => return Err(Exception::molt_err(Value::from("argument with no name"))),
            _ => {
                return Err(Exception::molt_err(Value::from(format!(
                    "too many fields in argument specifier \"{}\"",
                    spec.as_str()
                ))))
            }
        }
    }
    Ok(params)
}

/// Implements Tcl's `proc name args body`.
pub fn cmd_proc(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 4 {
        return wrong_args("proc name args body");
    }
    let name = argv[1].as_str().trim_start_matches("::").to_string();
    let params = parse_params(&argv[2])?;
    let def = ProcDef {
        params,
        arglist: argv[2].clone(),
        body: Value::from(super::rewrite_globals(argv[3].as_str())),
        text: argv[3].clone(),
    };
    STATE.with(|s| s.borrow_mut().procs.insert(name.clone(), Rc::new(def)));
    interp.add_command(&name, call_proc);
    Ok(Value::empty())
}

fn proc_usage(name: &str, def: &ProcDef) -> String {
    let mut msg = format!("wrong # args: should be \"{}", name);
    let n = def.params.len();
    for (i, (p, d)) in def.params.iter().enumerate() {
        msg.push(' ');
        if p == "args" && i == n - 1 {
            msg.push_str("?arg ...?");
        } else if d.is_some() {
            msg.push_str(&format!("?{}?", p));
        } else {
            msg.push_str(p);
        }
    }
    msg.push('"');
    msg
}

/// Invokes a procedure defined by our `proc` (the command function of every proc).
pub fn call_proc(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let name = argv[0].as_str().trim_start_matches("::").to_string();
    let def = match STATE.with(|s| s.borrow().procs.get(&name).cloned()) {
        Some(d) => d,
        None => return err(&format!("invalid command name \"{}\"", name)),
    };
    let usage_name = argv[0].as_str().to_string();
    run_body(
        interp,
        &def,
        argv,
        1,
        &usage_name,
        &format!("procedure \"{}\"", name),
    )
}

/// Implements Tcl's `apply lambdaExpr ?arg ...?`: calls an anonymous procedure
/// `{args body}` (a third element, a namespace, is accepted and ignored: no namespaces).
pub fn cmd_apply(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("apply lambdaExpr ?arg ...?");
    }
    let lambda = super::lists::as_list(&argv[1])?;
    if !(2..=3).contains(&lambda.len()) {
        return err(&format!(
            "can't interpret \"{}\" as a lambda expression",
            argv[1].as_str()
        ));
    }
    let def = ProcDef {
        params: parse_params(&lambda[0])?,
        arglist: lambda[0].clone(),
        body: Value::from(super::rewrite_globals(lambda[1].as_str())),
        text: lambda[1].clone(),
    };
    run_body(
        interp,
        &def,
        argv,
        2,
        "apply lambdaExpr",
        &format!("lambda term \"{}\"", argv[1].as_str()),
    )
}

/// Binds `argv[first..]` to the parameters of `def`, runs its body in a new frame and
/// turns `return`/`break`/`continue` and errors into what a procedure call gives.
/// `usage_name` starts the `wrong # args` message; `what` names the body in `errorInfo`.
fn run_body(
    interp: &mut Interp,
    def: &ProcDef,
    argv: &[Value],
    first: usize,
    usage_name: &str,
    what: &str,
) -> MoltResult {
    // Bind the arguments before pushing anything.
    let mut bindings: Vec<(String, Value)> = Vec::new();
    let mut argi = first;
    let n = def.params.len();
    for (i, (p, d)) in def.params.iter().enumerate() {
        if p == "args" && i == n - 1 {
            let rest = if argi < argv.len() {
                &argv[argi..]
            } else {
                &[]
            };
            bindings.push((p.clone(), super::tcl_list(rest)));
            argi = argv.len();
            break;
        }
        if argi < argv.len() {
            bindings.push((p.clone(), argv[argi].clone()));
            argi += 1;
        } else if let Some(d) = d {
            bindings.push((p.clone(), d.clone()));
        } else {
            return err(&proc_usage(usage_name, def));
        }
    }
    if argi < argv.len() {
        return err(&proc_usage(usage_name, def));
    }
    // Make the caller's renamed `upvar` aliases visible to the callee.
    let caller_links = STATE.with(|s| {
        s.borrow()
            .frames
            .last()
            .map(|f| f.links.clone())
            .unwrap_or_default()
    });
    copy_out_links(interp, &caller_links);
    let written: Vec<String> = caller_links
        .iter()
        .map(|(local, _, _)| snap_repr(&snap(interp, local)))
        .collect();
    let caller_vars: Vec<String> = interp
        .vars_in_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .collect();
    let logical = logical_level() + 1;
    interp.push_scope();
    let real = interp.scope_level();
    STATE.with(|s| {
        s.borrow_mut().frames.push(Frame {
            real,
            logical,
            call: argv.to_vec(),
            links: Vec::new(),
            caller_vars,
        })
    });
    for (p, v) in bindings {
        let _ = interp.set_scalar(&p, v);
    }
    let result = interp.eval_value(&def.body);
    let frame = STATE.with(|s| s.borrow_mut().frames.pop());
    if let Some(frame) = frame {
        copy_out_links(interp, &frame.links);
    }
    interp.pop_scope();
    // And pick up whatever the callee changed through them.
    for ((local, level, target), w) in caller_links.iter().zip(&written) {
        let sn = target_snap(interp, *level, target);
        if snap_repr(&sn) != *w {
            restore(interp, local, sn, None);
        }
    }
    match result {
        Ok(v) => Ok(v),
        Err(e) => match e.code() {
            ResultCode::Return => finish_return(e),
            ResultCode::Break => err("invoked \"break\" outside of a loop"),
            ResultCode::Continue => err("invoked \"continue\" outside of a loop"),
            ResultCode::Error
                if e.value()
                    .as_str()
                    .starts_with("too many nested calls to Interp::eval") =>
            {
                err("too many nested evaluations (infinite loop?)")
            }
            ResultCode::Error => {
                let mut e = e;
                let line = error_line(e.error_info().as_str(), def.text.as_str());
                e.add_error_info(&format!("    ({what} line {line})"));
                e.add_error_info("    invoked from within");
                e.add_error_info(&format!("\"{}\"", super::tcl_list(argv).as_str()));
                Err(e)
            }
            _ => Err(e),
        },
    }
}

/// The renamed `upvar` aliases of the frame at the interpreter's current scope (none if the
/// current scope is not a proc frame of ours).
fn current_links(interp: &Interp) -> Vec<(String, usize, String)> {
    STATE.with(|s| {
        s.borrow()
            .frames
            .last()
            .filter(|f| f.real == interp.scope_level())
            .map(|f| f.links.clone())
            .unwrap_or_default()
    })
}

/// Writes the current frame's renamed `upvar` aliases back to their targets (so that a
/// direct access to a target sees the alias's latest value).
pub fn flush_links(interp: &mut Interp) {
    let links = current_links(interp);
    if !links.is_empty() {
        copy_out_links(interp, &links);
    }
}

/// Writes `upvar` aliases with differing names back to their targets.
fn copy_out_links(interp: &mut Interp, links: &[(String, usize, String)]) {
    for (local, level, target) in links {
        let s = snap(interp, local);
        target_write(interp, *level, target, s);
    }
}

/// Splits `name(index)` into its parts.
fn split_elem(target: &str) -> Option<(&str, &str)> {
    let p = target.find('(')?;
    if !target.ends_with(')') {
        return None;
    }
    Some((&target[..p], &target[p + 1..target.len() - 1]))
}

/// Reads an alias target (a variable or an array element) at molt level `level`.
fn target_snap(interp: &mut Interp, level: usize, target: &str) -> Snap {
    match split_elem(target) {
        Some((base, idx)) => with_var_at(interp, level, base, |interp| {
            match interp.element(base, idx) {
                Ok(v) => Snap::Scalar(v),
                Err(_) => Snap::Missing,
            }
        }),
        None => with_var_at(interp, level, target, |interp| snap(interp, target)),
    }
}

/// Writes an alias target (a variable or an array element) at molt level `level`.
fn target_write(interp: &mut Interp, level: usize, target: &str, s: Snap) {
    match split_elem(target) {
        Some((base, idx)) => with_var_at(interp, level, base, |interp| match s {
            Snap::Scalar(v) => {
                let _ = interp.set_element(base, idx, v);
            }
            Snap::Missing => interp.unset_element(base, idx),
            Snap::Array(_) => {}
        }),
        None => with_var_at(interp, level, target, |interp| {
            restore(interp, target, s, Some(level))
        }),
    }
}

/// Completes a `return` exception at a procedure boundary.
fn finish_return(e: Exception) -> MoltResult {
    if e.level() > 1 {
        return Err(Exception::molt_return_ext(
            e.value(),
            e.level() - 1,
            e.next_code(),
        ));
    }
    match e.next_code() {
        ResultCode::Okay => Ok(e.value()),
        ResultCode::Error => {
            let (code, info) = match e.error_data() {
                Some(d) => (Some(d.error_code()), Some(d.error_info())),
                None => (None, None),
            };
            Err(Exception::molt_return_err(e.value(), 0, code, info))
        }
        ResultCode::Return => Err(Exception::molt_return(e.value())),
        c => Err(Exception::molt_return_ext(e.value(), 0, c)),
    }
}

fn code_of(s: &str) -> Option<ResultCode> {
    Some(match s {
        "ok" | "0" => ResultCode::Okay,
        "error" | "1" => ResultCode::Error,
        "return" | "2" => ResultCode::Return,
        "break" | "3" => ResultCode::Break,
        "continue" | "4" => ResultCode::Continue,
        _ => ResultCode::Other(parse_int(s)? as i64),
    })
}

/// Implements Tcl's `return ?-code code? ?-level level? ?-errorinfo i? ?-errorcode c? ?value?`.
pub fn cmd_return(_interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let mut code = ResultCode::Okay;
    let mut level: usize = 1;
    let mut einfo = None;
    let mut ecode = None;
    let mut i = 1;
    let mut opts: Vec<(String, Value)> = Vec::new();
    while i + 1 < argv.len() {
        opts.push((argv[i].as_str().to_string(), argv[i + 1].clone()));
        i += 2;
    }
    let value = if i < argv.len() {
        argv[i].clone()
    } else {
        Value::empty()
    };
    let mut expanded = Vec::new();
    for (k, v) in opts {
        if k == "-options" {
            let l = super::lists::as_list(&v)?;
            for pair in l.chunks(2) {
                if pair.len() == 2 {
                    expanded.push((pair[0].as_str().to_string(), pair[1].clone()));
                }
            }
        } else {
            expanded.push((k, v));
        }
    }
    for (k, v) in expanded {
        match k.as_str() {
            "-code" => {
                code = match code_of(v.as_str()) {
                    Some(c) => c,
                    None => {
                        return err(&format!(
                            "bad completion code \"{}\": must be ok, error, return, break, continue, or an integer",
                            v.as_str()
                        ))
                    }
                }
            }
            "-level" => {
                level = match parse_int(v.as_str()) {
                    Some(l) if l >= 0 => l as usize,
                    _ => {
                        return err(&format!(
                            "bad -level value: expected non-negative integer but got \"{}\"",
                            v.as_str()
                        ))
                    }
                }
            }
            "-errorinfo" => einfo = Some(v),
            "-errorcode" => ecode = Some(v),
            _ => {}
        }
    }
    if code == ResultCode::Return {
        code = ResultCode::Okay;
        level += 1;
    }
    if code == ResultCode::Error {
        return Err(Exception::molt_return_err(value, level, ecode, einfo));
    }
    if level == 0 {
        return match code {
            ResultCode::Okay => Ok(value),
            c => Err(Exception::molt_return_ext(value, 0, c)),
        };
    }
    Err(Exception::molt_return_ext(value, level, code))
}

/// Implements Tcl's `error message ?info? ?code?`.
pub fn cmd_error(_interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 || argv.len() > 4 {
        return wrong_args("error message ?errorInfo? ?errorCode?");
    }
    let code = argv.get(3).cloned().unwrap_or_else(|| Value::from("NONE"));
    match argv.get(2) {
        Some(info) if !info.as_str().is_empty() => Err(Exception::molt_return_err(
            argv[1].clone(),
            0,
            Some(code),
            Some(info.clone()),
        )),
        _ => Err(Exception::molt_err2(code, argv[1].clone())),
    }
}

/// Implements Tcl's `catch script ?resultVarName? ?optionsVarName?`.
pub fn cmd_catch(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 || argv.len() > 4 {
        return wrong_args("catch script ?resultVarName? ?optionVarName?");
    }
    let depth = STATE.with(|s| s.borrow().frames.len());
    let result = interp.eval_value(&argv[1]);
    // Defensive: drop frames a failed command left behind.
    STATE.with(|s| s.borrow_mut().frames.truncate(depth));
    let (code, value, level, edata): (i64, Value, usize, Option<(Value, Value)>) = match &result {
        Ok(v) => (0, v.clone(), 0, None),
        Err(e) => {
            let ed = e.error_data().map(|d| (d.error_code(), d.error_info()));
            let c = match e.code() {
                ResultCode::Okay => 0,
                ResultCode::Error => 1,
                ResultCode::Return => 2,
                ResultCode::Break => 3,
                ResultCode::Continue => 4,
                ResultCode::Other(n) => n,
            };
            (c, e.value(), e.level(), ed)
        }
    };
    if code == 1 {
        if let Some((c, i)) = &edata {
            set_global(interp, "errorCode", c.clone());
            set_global(interp, "errorInfo", i.clone());
        }
    }
    if argv.len() >= 3 {
        interp.set_var(&argv[2], value)?;
    }
    if argv.len() == 4 {
        let mut opts = vec![Value::from("-code"), Value::from(code.to_string())];
        if code == 2 {
            let nc = match &result {
                Err(e) => match e.next_code() {
                    ResultCode::Okay => 0,
                    ResultCode::Error => 1,
                    ResultCode::Return => 2,
                    ResultCode::Break => 3,
                    ResultCode::Continue => 4,
                    ResultCode::Other(n) => n,
                },
                _ => 0,
            };
            opts[1] = Value::from(nc.to_string());
        }
        opts.push(Value::from("-level"));
        opts.push(Value::from(level.to_string()));
        if let Some((c, i)) = edata {
            opts.push(Value::from("-errorcode"));
            opts.push(c);
            opts.push(Value::from("-errorinfo"));
            opts.push(i);
        }
        interp.set_var(&argv[3], super::tcl_list(opts))?;
    }
    Ok(Value::from(code.to_string()))
}

/// Sets a global variable from any level.
pub fn set_global(interp: &mut Interp, name: &str, v: Value) {
    with_var_at(interp, 0, name, |interp| {
        let _ = interp.set_scalar(name, v);
    });
}

/// Implements Tcl's `eval arg ?arg ...?`.
pub fn cmd_eval(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("eval arg ?arg ...?");
    }
    let script = if argv.len() == 2 {
        argv[1].clone()
    } else {
        super::lists::concat_values(&argv[1..])
    };
    if script.as_str().contains("\\\n") {
        return interp.eval(&super::join_continuations(script.as_str()));
    }
    interp.eval_value(&script)
}

/// Implements Tcl's `global ?varName ...?`.
pub fn cmd_global(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if interp.scope_level() == 0 {
        return Ok(Value::empty());
    }
    flush_links(interp);
    for name in &argv[1..] {
        let n = name.as_str().trim_start_matches("::");
        interp.upvar(0, n);
    }
    Ok(Value::empty())
}

/// Implements Tcl's `upvar ?level? otherVar myVar ?otherVar myVar ...?`.
pub fn cmd_upvar(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let usage = "upvar ?level? otherVar localVar ?otherVar localVar ...?";
    if argv.len() < 3 {
        return wrong_args(usage);
    }
    let looks = looks_like_level(argv[1].as_str());
    let (target, mut i) = match parse_level(argv[1].as_str()) {
        Some(t) if argv.len() % 2 == 0 => (t, 2),
        None if looks && argv.len() % 2 == 0 => {
            return err(&format!("bad level \"{}\"", argv[1].as_str()))
        }
        _ => (logical_level().saturating_sub(1), 1),
    };
    if (argv.len() - i) % 2 != 0 {
        return wrong_args(usage);
    }
    let cur = logical_level();
    if cur == 0 && target == 0 && argv.len() - i == 2 && argv[i].as_str() == argv[i + 1].as_str() {
        return Ok(Value::empty());
    }
    let real = real_of_logical(target);
    while i + 1 < argv.len() {
        let other = argv[i].as_str().trim_start_matches("::").to_string();
        let local = argv[i + 1].as_str().to_string();
        i += 2;
        if other == local && real < interp.scope_level() && !other.contains('(') {
            interp.upvar(real, &local);
            continue;
        }
        // Differing names: molt can only alias same-named variables, so copy the value in
        // now and write it back when this frame ends.
        let (oname, oidx) = match other.find('(') {
            Some(p) if other.ends_with(')') => (
                other[..p].to_string(),
                Some(other[p + 1..other.len() - 1].to_string()),
            ),
            _ => (other.clone(), None),
        };
        let target = match &oidx {
            Some(idx) => format!("{}({})", oname, idx),
            None => oname.clone(),
        };
        let s = target_snap(interp, real, &target);
        restore(interp, &local, s, None);
        STATE.with(|st| {
            if let Some(f) = st.borrow_mut().frames.last_mut() {
                f.links.push((local.clone(), real, target.clone()));
            }
        });
    }
    Ok(Value::empty())
}

/// Implements Tcl's `uplevel ?level? arg ?arg ...?`.
pub fn cmd_uplevel(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("uplevel ?level? command ?arg ...?");
    }
    let looks = looks_like_level(argv[1].as_str());
    let (target, first) = match parse_level(argv[1].as_str()) {
        Some(t) if argv.len() > 2 => (t, 2),
        None if looks && argv.len() > 2 => {
            return err(&format!("bad level \"{}\"", argv[1].as_str()))
        }
        _ => (logical_level().saturating_sub(1), 1),
    };
    let script = if argv.len() - first == 1 {
        argv[first].clone()
    } else {
        super::lists::concat_values(&argv[first..])
    };
    let cur = logical_level();
    if target == cur {
        return interp.eval_value(&script);
    }
    flush_links(interp);
    let real = real_of_logical(target);
    let names: Vec<String> = if real == 0 {
        interp
            .vars_in_global_scope()
            .iter()
            .map(|v| v.as_str().to_string())
            .collect()
    } else {
        STATE.with(|s| {
            s.borrow()
                .frames
                .iter()
                .find(|f| f.real == real + 1 || f.real > real)
                .map(|f| f.caller_vars.clone())
                .unwrap_or_default()
        })
    };
    interp.push_scope();
    for n in &names {
        interp.upvar(real, n);
    }
    let rl = interp.scope_level();
    STATE.with(|s| {
        s.borrow_mut().frames.push(Frame {
            real: rl,
            logical: target,
            call: Vec::new(),
            links: Vec::new(),
            caller_vars: Vec::new(),
        })
    });
    let result = interp.eval_value(&script);
    let frame = STATE.with(|s| s.borrow_mut().frames.pop());
    if let Some(frame) = frame {
        copy_out_links(interp, &frame.links);
    }
    // Variables the script created belong to the target level.
    let created: Vec<String> = interp
        .vars_in_local_scope()
        .iter()
        .map(|v| v.as_str().to_string())
        .collect();
    for n in &created {
        let s = snap(interp, n);
        interp.unset(n);
        interp.upvar(real, n);
        restore(interp, n, s, Some(real));
    }
    if real > 0 {
        STATE.with(|s| {
            if let Some(f) = s
                .borrow_mut()
                .frames
                .iter_mut()
                .find(|f| f.real == real + 1)
            {
                f.caller_vars.extend(created.iter().cloned());
            }
        });
    }
    interp.pop_scope();
    // Pick up changes the script made to targets of this frame's renamed aliases.
    let links = current_links(interp);
    for (local, level, target) in &links {
        let sn = target_snap(interp, *level, target);
        restore(interp, local, sn, None);
    }
    result
}

/// The `varList list` pairs of `foreach`/`lmap` (`argv[1..len-1]`) with the number of
/// iterations they make; `cmd` names the command in errors.
fn var_groups(argv: &[Value], cmd: &str) -> Result<(Vec<(MoltList, MoltList)>, usize), Exception> {
    if argv.len() < 4 || argv.len() % 2 != 0 {
        return wrong_args(&format!("{cmd} varList list ?varList list ...? command"));
    }
    let mut groups = Vec::new();
    let mut iters = 0;
    for pair in argv[1..argv.len() - 1].chunks(2) {
        let vars = pair[0].to_list()?;
        if vars.is_empty() {
            return err(&format!("{cmd} varlist is empty"));
        }
        let vals = pair[1].to_list()?;
        iters = iters.max(vals.len().div_ceil(vars.len()));
        groups.push((vars, vals));
    }
    Ok((groups, iters))
}

/// Sets the loop variables of iteration `k` of [`var_groups`] (missing values: empty).
fn set_iteration(
    interp: &mut Interp,
    groups: &[(MoltList, MoltList)],
    k: usize,
) -> Result<(), Exception> {
    for (vars, vals) in groups {
        for (j, v) in vars.iter().enumerate() {
            let val = vals
                .get(k * vars.len() + j)
                .cloned()
                .unwrap_or_else(Value::empty);
            interp.set_var(v, val)?;
        }
    }
    Ok(())
}

/// Implements Tcl's `foreach varList list ?varList list ...? command`.
pub fn cmd_foreach(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let (groups, iters) = var_groups(argv, "foreach")?;
    let body = &argv[argv.len() - 1];
    for k in 0..iters {
        set_iteration(interp, &groups, k)?;
        if loop_body(interp, body)? {
            break;
        }
    }
    Ok(Value::empty())
}

/// Implements Tcl's `switch ?options? string pattern body ?pattern body ...?`.
pub fn cmd_switch(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let usage = "switch ?-option ...? string ?pattern body ...? ?default body?";
    let mut mode = "exact";
    let mut nocase = false;
    let mut i = 1;
    while i < argv.len() {
        let a = argv[i].as_str();
        if !a.starts_with('-') || i == argv.len() - 1 {
            break;
        }
        match a {
            "-exact" => mode = "exact",
            "-glob" => mode = "glob",
            "-regexp" => mode = "regexp",
            "-nocase" => nocase = true,
            "--" => {
                i += 1;
                break;
            }
            _ => {
                if argv.len() - i > 2
                    || (argv.len() - i == 2
                        && super::lists::as_list(&argv[i + 1])
                            .map(|l| l.len() > 1)
                            .unwrap_or(false))
                {
                    return err(&format!(
                        "bad option \"{}\": must be -exact, -glob, -indexvar, -matchvar, -nocase, -regexp, or --",
                        a
                    ));
                }
                break;
            }
        }
        i += 1;
    }
    if i >= argv.len() {
        return wrong_args(usage);
    }
    let subject = argv[i].as_str().to_string();
    i += 1;
    let pairs: Vec<Value> = if argv.len() - i == 1 {
        argv[i].to_list()?
    } else {
        argv[i..].to_vec()
    };
    if pairs.is_empty() {
        return wrong_args(usage);
    }
    if pairs.len() % 2 != 0 {
        return err("extra switch pattern with no body");
    }
    let n = pairs.len() / 2;
    for k in 0..n {
        let pat = pairs[2 * k].as_str();
        let matched = if k == n - 1 && pat == "default" {
            true
        } else {
            match mode {
                "glob" => glob_match(pat, &subject, nocase),
                "regexp" => {
                    let re = super::strings::build_regex(pat, nocase)?;
                    re.is_match(&subject)
                }
                _ => {
                    if nocase {
                        pat.to_lowercase() == subject.to_lowercase()
                    } else {
                        pat == subject
                    }
                }
            }
        };
        if matched {
            let mut b = 2 * k + 1;
            while b < pairs.len() && pairs[b].as_str() == "-" {
                b += 2;
            }
            if b >= pairs.len() {
                return err(&format!(
                    "no body specified for pattern \"{}\"",
                    pairs[2 * k].as_str()
                ));
            }
            return interp.eval_value(&pairs[b]);
        }
    }
    Ok(Value::empty())
}

/// Implements Tcl's `time command ?count?`: evaluates `command` `count` times (once by
/// default) and returns the mean wall-clock time as `N microseconds per iteration`, as
/// Tcl 8.6 does: a whole number for a count of one (zero for a count of zero or less), a
/// real for more. An error (or `break`, `continue`, `return`) in the command ends the
/// timing and is the result.
pub fn cmd_time(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let count = match argv.len() {
        2 => 1,
        3 => match parse_int(argv[2].as_str()) {
            Some(n) if i32::try_from(n).is_ok() => n as i64,
            _ => {
                return err(&format!(
                    "expected integer but got \"{}\"",
                    argv[2].as_str()
                ))
            }
        },
        _ => return wrong_args("time command ?count?"),
    };
    let start = std::time::Instant::now();
    for _ in 0..count.max(0) {
        interp.eval_value(&argv[1])?;
    }
    let micros = start.elapsed().as_secs_f64() * 1e6;
    let per = if count <= 1 {
        ((count > 0) as i64 * micros as i64).to_string()
    } else {
        super::format::tcl_double(micros / count as f64)
    };
    Ok(Value::from(format!("{per} microseconds per iteration")))
}

/// Implements Tcl's `source ?-encoding name? fileName`.
///
/// The file is read as tclsh reads it: UTF-8, with every byte that is not part of a valid
/// sequence read as Latin-1 ([`super::io::decode_system`]); `-encoding iso8859-1` reads
/// it all as Latin-1, `-encoding utf-8` as the default does.
pub fn cmd_source(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let (encoding, path) = match argv {
        [_, path] => ("utf-8", path.as_str()),
        [_, opt, name, path] if opt.as_str() == "-encoding" => (name.as_str(), path.as_str()),
        _ => return wrong_args("source ?-encoding name? fileName"),
    };
    if super::io::decode_in(encoding, b"").is_none() {
        return err(&format!("unknown encoding \"{encoding}\""));
    }
    let path = &crate::args::home_path(path);
    let read = std::fs::read(path)
        .map(|bytes| super::io::decode_in(encoding, &bytes).expect("a known encoding"));
    let text = match read {
        Ok(t) => t,
        Err(e) => {
            return err(&format!(
                "couldn't read file \"{}\": {}",
                path,
                super::io::posix_msg(&e)
            ))
        }
    };
    push_script(path);
    let r = super::eval_file_text(interp, &text);
    STATE.with(|s| s.borrow_mut().scripts.pop());
    match r {
        Err(e) if e.code() == ResultCode::Return => finish_return(e),
        r => r,
    }
}

/// Implements Tcl's `exit ?returnCode?`.
pub fn cmd_exit(_interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() > 2 {
        return wrong_args("exit ?returnCode?");
    }
    let code = match argv.get(1) {
        Some(v) => match parse_int(v.as_str()) {
            Some(i) => i as i32,
            None => return err(&format!("expected integer but got \"{}\"", v.as_str())),
        },
        None => 0,
    };
    super::io::flush_all();
    std::process::exit(code);
}

/// Implements Tcl's `rename oldName newName`.
pub fn cmd_rename(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 3 {
        return wrong_args("rename oldName newName");
    }
    let old = argv[1].as_str().trim_start_matches("::");
    let new = argv[2].as_str().trim_start_matches("::");
    if !interp.has_command(old) {
        let what = if new.is_empty() { "delete" } else { "rename" };
        return err(&format!(
            "can't {} \"{}\": command doesn't exist",
            what, old
        ));
    }
    if !new.is_empty() && interp.has_command(new) {
        return err(&format!(
            "can't rename to \"{}\": command already exists",
            new
        ));
    }
    let def = STATE.with(|s| s.borrow_mut().procs.remove(old));
    if new.is_empty() {
        interp.remove_command(old);
    } else {
        interp.rename_command(old, new);
        if let Some(d) = def {
            STATE.with(|s| s.borrow_mut().procs.insert(new.to_string(), d));
        }
    }
    Ok(Value::empty())
}

/// Implements Tcl's `subst ?-nobackslashes? ?-nocommands? ?-novariables? string`.
pub fn cmd_subst(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("subst ?-nobackslashes? ?-nocommands? ?-novariables? string");
    }
    let (mut bs, mut vars, mut cmds) = (true, true, true);
    for a in &argv[1..argv.len() - 1] {
        match a.as_str() {
            "-nobackslashes" => bs = false,
            "-novariables" => vars = false,
            "-nocommands" => cmds = false,
            o => {
                return err(&format!(
                    "bad option \"{}\": must be -nobackslashes, -nocommands, or -novariables",
                    o
                ))
            }
        }
    }
    Ok(Value::from(subst_opts(
        interp,
        argv[argv.len() - 1].as_str(),
        bs,
        vars,
        cmds,
    )?))
}

fn filter(names: impl Iterator<Item = String>, pat: Option<&Value>) -> Value {
    let mut v: Vec<Value> = names
        .filter(|n| {
            pat.map(|p| glob_match(p.as_str(), n, false))
                .unwrap_or(true)
        })
        .map(Value::from)
        .collect();
    v.dedup();
    super::tcl_list(v)
}

/// Implements Tcl's `info` subcommands (exists, level, script, commands, procs, vars,
/// locals, globals, body, args, default, tclversion, patchlevel, complete).
pub fn cmd_info(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("info subcommand ?arg ...?");
    }
    let sub = argv[1].as_str();
    let proc_def = |name: &Value| -> Result<Rc<ProcDef>, Exception> {
        let n = name.as_str().trim_start_matches("::");
        match STATE.with(|s| s.borrow().procs.get(n).cloned()) {
            Some(d) => Ok(d),
            None => err(&format!("\"{}\" isn't a procedure", name.as_str())),
        }
    };
    match sub {
        "exists" => {
            if argv.len() != 3 {
                return wrong_args("info exists varName");
            }
            let exists = super::with_qualified(interp, &argv[2], |i, n| i.var_exists(n));
            Ok(Value::from(if exists { "1" } else { "0" }))
        }
        "level" => {
            if argv.len() == 2 {
                return Ok(Value::from(logical_level().to_string()));
            }
            let cur = logical_level() as i128;
            let n = match parse_int(argv[2].as_str()) {
                Some(n) => n,
                None => return err(&format!("expected integer but got \"{}\"", argv[2].as_str())),
            };
            let l = if n <= 0 { cur + n } else { n };
            if l <= 0 || l > cur {
                return err(&format!("bad level \"{}\"", argv[2].as_str()));
            }
            STATE.with(|s| {
                s.borrow()
                    .frames
                    .iter()
                    .rev()
                    .find(|f| f.logical == l as usize && !f.call.is_empty())
                    .map(|f| Ok(super::tcl_list(&f.call[..])))
                    .unwrap_or_else(|| err(&format!("bad level \"{}\"", argv[2].as_str())))
            })
        }
        "script" => Ok(Value::from(current_script())),
        "commands" => {
            let names = interp.command_names();
            Ok(filter(names.iter().map(|v| v.as_str().to_string()), argv.get(2)))
        }
        "procs" => {
            let names: Vec<String> = STATE.with(|s| s.borrow().procs.keys().cloned().collect());
            Ok(filter(names.into_iter(), argv.get(2)))
        }
        "vars" | "locals" => {
            let names = if sub == "vars" { interp.vars_in_scope() } else { interp.vars_in_local_scope() };
            Ok(filter(names.iter().map(|v| v.as_str().to_string()), argv.get(2)))
        }
        "globals" => {
            let names = interp.vars_in_global_scope();
            Ok(filter(names.iter().map(|v| v.as_str().to_string()), argv.get(2)))
        }
        "body" => {
            if argv.len() != 3 {
                return wrong_args("info body procname");
            }
            Ok(proc_def(&argv[2])?.text.clone())
        }
        "args" => {
            if argv.len() != 3 {
                return wrong_args("info args procname");
            }
            let d = proc_def(&argv[2])?;
            let names: Vec<Value> = d.params.iter().map(|(n, _)| Value::from(n.as_str())).collect();
            Ok(super::tcl_list(names))
        }
        "default" => {
            if argv.len() != 5 {
                return wrong_args("info default procname arg varname");
            }
            let d = proc_def(&argv[2])?;
            match d.params.iter().find(|(n, _)| n == argv[3].as_str()) {
                Some((_, Some(v))) => {
                    interp.set_var(&argv[4], v.clone())?;
                    Ok(Value::from("1"))
                }
                Some((_, None)) => {
                    interp.set_var(&argv[4], Value::empty())?;
                    Ok(Value::from("0"))
                }
                None => err(&format!(
                    "procedure \"{}\" doesn't have an argument \"{}\"",
                    argv[2].as_str(),
                    argv[3].as_str()
                )),
            }
        }
        "tclversion" => Ok(Value::from("8.6")),
        "patchlevel" => Ok(Value::from("8.6.13")),
        "complete" => {
            if argv.len() != 3 {
                return wrong_args("info complete command");
            }
            Ok(Value::from(if interp.complete(argv[2].as_str()) { "1" } else { "0" }))
        }
        "nameofexecutable" => Ok(Value::from(
            std::env::current_exe().map(|p| p.display().to_string()).unwrap_or_default(),
        )),
        "hostname" => Ok(Value::from(std::env::var("HOSTNAME").unwrap_or_default())),
        "cmdcount" => Ok(Value::from("0")),
        _ => err(&format!(
            "unknown or ambiguous subcommand \"{}\": must be args, body, class, cmdcount, commands, complete, coroutine, default, errorstack, exists, frame, functions, globals, hostname, level, library, loaded, locals, nameofexecutable, object, patchlevel, procs, script, sharedlibextension, tclversion, or vars",
            sub
        )),
    }
}

/// The original argument list of a procedure (for introspection by other modules).
pub fn proc_arglist(name: &str) -> Option<Value> {
    STATE.with(|s| s.borrow().procs.get(name).map(|d| d.arglist.clone()))
}

/// Implements Tcl's `array exists|get|names|size|set|unset arrayName ?arg ...?`.
pub fn cmd_array(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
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
            Ok(super::tcl_list(names))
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
            Ok(super::tcl_list(out))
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
        2 => super::with_qualified(interp, &argv[1], |i, n| i.var(n)),
        3 => {
            let s = argv[1].as_str().trim_start_matches("::");
            if let Some(p) = s.find('(') {
                if s.ends_with(')') {
                    note_array_key(&s[..p], &s[p + 1..s.len() - 1]);
                }
            }
            let v = argv[2].clone();
            super::with_qualified(interp, &argv[1], |i, n| i.set_var_return(n, v))
        }
        _ => wrong_args("set varName ?newValue?"),
    }
}

/// Guesses the body line of the failing command from the error trace so far: the last
/// quoted command in `info`, located in `body`.
fn error_line(info: &str, body: &str) -> usize {
    let tail = match info.rfind("\n\"") {
        Some(p) => &info[p + 2..],
        None => return 1,
    };
    let cmd = tail.strip_suffix('"').unwrap_or(tail);
    let first = cmd.lines().next().unwrap_or("");
    if first.is_empty() {
        return 1;
    }
    match body.find(first) {
        Some(p) => 1 + body[..p].matches('\n').count(),
        None => 1,
    }
}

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
        super::tcl_list(flat)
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
                    super::tcl_list(l)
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

/// Implements Tcl's `lmap varList list ?varList list ...? command`.
pub fn cmd_lmap(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let (groups, iters) = var_groups(argv, "lmap")?;
    let body = &argv[argv.len() - 1];
    let mut out = Vec::new();
    for k in 0..iters {
        set_iteration(interp, &groups, k)?;
        match interp.eval_value(body) {
            Ok(v) => out.push(v),
            Err(e) => match e.code() {
                ResultCode::Break => break,
                ResultCode::Continue => {}
                _ => return Err(e),
            },
        }
    }
    Ok(super::tcl_list(out))
}

/// Implements Tcl's `update ?idletasks?` (there is no event loop: a no-op).
pub fn cmd_update(_: &mut Interp, _: ContextID, _argv: &[Value]) -> MoltResult {
    Ok(Value::empty())
}

/// Implements Tcl 8.6's `try body ?on code varList script ...? ?trap pattern varList script ...? ?finally script?`.
pub fn cmd_try(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("try body ?handler ...? ?finally script?");
    }
    let result = interp.eval_value(&argv[1]);
    let code = match &result {
        Ok(_) => 0,
        Err(e) => match e.code() {
            ResultCode::Okay => 0,
            ResultCode::Error => 1,
            ResultCode::Return => 2,
            ResultCode::Break => 3,
            ResultCode::Continue => 4,
            ResultCode::Other(n) => n,
        },
    };
    let value = match &result {
        Ok(v) => v.clone(),
        Err(e) => e.value(),
    };
    let ecode = result
        .as_ref()
        .err()
        .and_then(|e| e.error_data().map(|d| d.error_code()))
        .unwrap_or_else(|| Value::from("NONE"));
    let mut i = 2;
    let mut outcome: Option<MoltResult> = None;
    let mut finally: Option<Value> = None;
    while i < argv.len() {
        match argv[i].as_str() {
            "on" | "trap" if i + 3 < argv.len() => {
                let matched = outcome.is_none()
                    && if argv[i].as_str() == "on" {
                        code_of(argv[i + 1].as_str()).map(|c| {
                            let n = match c {
                                ResultCode::Okay => 0,
                                ResultCode::Error => 1,
                                ResultCode::Return => 2,
                                ResultCode::Break => 3,
                                ResultCode::Continue => 4,
                                ResultCode::Other(n) => n,
                            };
                            n == code
                        }) == Some(true)
                    } else {
                        let pat = argv[i + 1].to_list()?;
                        let ec = ecode.to_list()?;
                        code == 1
                            && pat.len() <= ec.len()
                            && pat
                                .iter()
                                .zip(ec.iter())
                                .all(|(a, b)| a.as_str() == b.as_str())
                    };
                if matched {
                    let mut body = i + 3;
                    while body < argv.len() && argv[body].as_str() == "-" {
                        body += 4;
                    }
                    let vars = argv[i + 2].to_list()?;
                    if let Some(v) = vars.first() {
                        interp.set_var(v, value.clone())?;
                    }
                    if let Some(v) = vars.get(1) {
                        let opts = vec![
                            Value::from("-code"),
                            Value::from(code.to_string()),
                            Value::from("-errorcode"),
                            ecode.clone(),
                        ];
                        interp.set_var(v, super::tcl_list(opts))?;
                    }
                    outcome = Some(match argv.get(body) {
                        Some(b) => interp.eval_value(b),
                        None => Ok(Value::empty()),
                    });
                }
                i += 4;
            }
            "finally" if i + 1 < argv.len() => {
                finally = Some(argv[i + 1].clone());
                i += 2;
            }
            _ => return wrong_args("try body ?handler ...? ?finally script?"),
        }
    }
    let r = outcome.unwrap_or(result);
    if let Some(f) = finally {
        interp.eval_value(&f)?;
    }
    r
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
fn tcl_hash(key: &str) -> u32 {
    let mut r: u32 = 0;
    for b in key.bytes() {
        r = r.wrapping_add(r << 3).wrapping_add(b as u32);
    }
    r
}

/// Orders the present keys of array `name` as Tcl 8.6's hash table iterates them, given
/// the creation order we recorded (unrecorded keys count as created last, in sorted order).
fn tcl_key_order(name: &str, present: Vec<String>) -> Vec<String> {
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

#[cfg(test)]
mod tests {
    fn run(script: &str) -> String {
        super::super::run_for_test(script)
    }

    #[test]
    fn procs_and_scopes_match_tclsh() {
        // Verified with tclsh 8.6.13.
        assert_eq!(
            run("proc f {a {b 2} args} {}; f"),
            "ERR wrong # args: should be \"f a ?b? ?arg ...?\""
        );
        assert_eq!(
            run("proc inner {} {return -code return x}; proc outer {} {inner; return y}; outer"),
            "x"
        );
        assert_eq!(run("proc f {} {uplevel 1 {set v 42}}; f; set v"), "42");
        assert_eq!(run("proc f {n} {upvar $n x; set x 7}; f q; set q"), "7");
        assert_eq!(
            run("set x 0; proc q {} {global x; return $x}; proc p {} {upvar x y; set y 5; q}; p"),
            "5"
        );
        assert_eq!(run("proc n2 {a b} {}; catch {n2 1}; info level"), "0");
        assert_eq!(run("catch {error boom} m o; dict get $o -code"), "1");
        assert_eq!(
            run("switch -glob -- a.tif {*.tiff - *.tif {set r tiff} default {set r x}}"),
            "tiff"
        );
        assert_eq!(
            run("set s {}; foreach {a b} {1 2 3} {append s <$a$b>}; set s"),
            "<12><3>"
        );
    }

    /// `time` reports microseconds as tclsh 8.6 does: a whole number for one iteration
    /// (`10133 microseconds per iteration` for `time {after 10}`), 0 for none, a real
    /// mean for more; errors and usage as Tcl's.
    #[test]
    fn time_reports_microseconds_per_iteration() {
        let one = run("time {after 10}");
        let words: Vec<&str> = one.split(' ').collect();
        assert_eq!(words[1..], ["microseconds", "per", "iteration"], "{one}");
        let us: u64 = words[0].parse().expect(&one);
        assert!((10_000..5_000_000).contains(&us), "{one}");
        assert_eq!(run("time {set a 1} 0"), "0 microseconds per iteration");
        assert_eq!(run("time {set a 1} -5"), "0 microseconds per iteration");
        let many = run("set n 0; time {incr n} 100");
        let mean: f64 = many.split(' ').next().unwrap().parse().expect(&many);
        assert!(mean > 0.0 && mean < 1e6, "{many}");
        assert!(many.ends_with(" microseconds per iteration"), "{many}");
        assert_eq!(run("set n 0; time {incr n} 7; set n"), "7");
        assert_eq!(run("time {set a 1} 100; llength [time {set a 1} 3]"), "4");
        assert_eq!(run("time {error boom} 3"), "ERR boom");
        assert_eq!(
            run("time"),
            "ERR wrong # args: should be \"time command ?count?\""
        );
        assert_eq!(run("time {} x"), "ERR expected integer but got \"x\"");
    }
}
