//! Control-flow, procedure and variable-scope commands, one concept to a file:
//! [`procs`](self) (`proc`, `apply`, `rename`), scopes (`global`, `upvar`, `uplevel`),
//! exceptions (`return`, `error`, `catch`, `try`), script evaluation (`eval`, `subst`,
//! `source`, `time`, `exit`), loops (`foreach`, `lmap`, `switch`), `info`,
//! variables and arrays (`set`, `unset`, `array`), `dict`, [`namespace`] (`namespace`,
//! `variable`, qualified names), [`errorinfo`] (the source text and line of a failing
//! command in `errorInfo`) and coroutines (`coroutine`, `yield`, `yieldto`, `tailcall`).
//!
//! This file holds what they share: the call-frame stack that emulates Tcl's levels on
//! top of molt's scopes, variable snapshots, and the completion of `return` at a
//! procedure boundary.

use crate::expr::loop_body;
use crate::num::parse_int;
use crate::strings::glob_match;
use crate::{err, wrong_args};
use molt::{ContextID, Exception, Interp, MoltList, MoltResult, ResultCode, Value};
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

mod coroutine;
mod dict;
pub mod errorinfo;
mod errors;
mod info;
mod loops;
pub mod namespace;
mod procs;
mod scope;
mod script;
mod vars;

pub use coroutine::*;
pub use dict::*;
pub use errors::*;
pub use info::*;
pub use loops::*;
pub use namespace::*;
pub use procs::*;
pub use scope::*;
pub use script::*;
pub use vars::*;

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

/// Completes a `return` exception at a procedure boundary.
fn finish_return(e: Exception) -> MoltResult {
    if e.level() > 1 {
        if e.next_code() == ResultCode::Error {
            // Keep `-errorcode` and `-errorinfo` on the way out.
            let (code, info) = match e.error_data() {
                Some(d) => (Some(d.error_code()), Some(d.error_info())),
                None => (None, None),
            };
            return Err(Exception::molt_return_err(
                e.value(),
                e.level() - 1,
                code,
                info,
            ));
        }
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
            if info.as_ref().is_none_or(|i| i.as_str().is_empty()) {
                // No `-errorinfo`: a new error at the call, which the caller logs as
                // `while executing "the call"`, as Tcl does.
                let code = code.unwrap_or_else(|| Value::from("NONE"));
                return Err(Exception::molt_err2(code, e.value()));
            }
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

/// Sets a global variable from any level.
pub fn set_global(interp: &mut Interp, name: &str, v: Value) {
    with_var_at(interp, 0, name, |interp| {
        let _ = interp.set_scalar(name, v);
    });
}

#[cfg(test)]
mod tests;
