//! The event loop: `after`, `update` and `vwait`.
//!
//! Timer and idle callbacks wait in a queue of this thread until the script enters the
//! event loop (`update`, `update idletasks`, `vwait`); they run at the global level, in
//! Tcl's order: the timers that are due (by due time, then creation), then the idle
//! callbacks. A callback's error is reported on stderr, as Tcl's default `bgerror` does,
//! and the loop goes on.

use crate::{check_interrupt, err, wrong_args};
use molt::{ContextID, Interp, MoltResult, Value};
use std::cell::RefCell;
use std::time::{Duration, Instant};

/// A pending callback.
struct Event {
    id: u64,
    script: Value,
    /// `None` for an idle callback.
    due: Option<Instant>,
}

#[derive(Default)]
struct Queue {
    next_id: u64,
    events: Vec<Event>,
}

thread_local! {
    static QUEUE: RefCell<Queue> = RefCell::new(Queue::default());
}

fn concat(args: &[Value]) -> Value {
    if args.len() == 1 {
        return args[0].clone();
    }
    let parts: Vec<&str> = args.iter().map(|a| a.as_str().trim()).collect();
    Value::from(parts.join(" "))
}

fn schedule(script: Value, due: Option<Instant>) -> Value {
    QUEUE.with(|q| {
        let mut q = q.borrow_mut();
        let id = q.next_id;
        q.next_id += 1;
        q.events.push(Event { id, script, due });
        Value::from(format!("after#{}", id))
    })
}

fn parse_id(s: &str) -> Option<u64> {
    s.strip_prefix("after#")?.parse().ok()
}

/// Implements Tcl's `after ms ?script ...?`, `after idle`, `after cancel`, `after info`.
pub fn cmd_after(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("after option ?arg ...?");
    }
    if let Some(ms) = crate::num::parse_int(argv[1].as_str()) {
        let ms = ms.clamp(0, u64::MAX as i128) as u64;
        if argv.len() == 2 {
            sleep(Duration::from_millis(ms))?;
            return Ok(Value::empty());
        }
        let due = Instant::now().checked_add(Duration::from_millis(ms));
        // Past the clock's range: never due.
        let due = due.unwrap_or_else(|| Instant::now() + Duration::from_secs(1 << 40));
        return Ok(schedule(concat(&argv[2..]), Some(due)));
    }
    match argv[1].as_str() {
        "idle" => {
            if argv.len() < 3 {
                return wrong_args("after idle script ?script ...?");
            }
            Ok(schedule(concat(&argv[2..]), None))
        }
        "cancel" => {
            if argv.len() < 3 {
                return wrong_args("after cancel id|command");
            }
            let by_id = if argv.len() == 3 {
                parse_id(argv[2].as_str())
            } else {
                None
            };
            let script = concat(&argv[2..]);
            QUEUE.with(|q| {
                let mut q = q.borrow_mut();
                let pos = q.events.iter().position(|e| match by_id {
                    Some(id) => e.id == id,
                    None => e.script.as_str() == script.as_str(),
                });
                let pos = pos.or_else(|| {
                    q.events
                        .iter()
                        .position(|e| e.script.as_str() == script.as_str())
                });
                if let Some(p) = pos {
                    q.events.remove(p);
                }
            });
            Ok(Value::empty())
        }
        "info" => match argv.len() {
            2 => Ok(crate::tcl_list(QUEUE.with(|q| {
                q.borrow()
                    .events
                    .iter()
                    .rev()
                    .map(|e| Value::from(format!("after#{}", e.id)))
                    .collect::<Vec<_>>()
            }))),
            3 => {
                let want = parse_id(argv[2].as_str());
                let found = QUEUE.with(|q| {
                    q.borrow()
                        .events
                        .iter()
                        .find(|e| Some(e.id) == want)
                        .map(|e| {
                            crate::tcl_list([
                                e.script.clone(),
                                Value::from(if e.due.is_some() { "timer" } else { "idle" }),
                            ])
                        })
                });
                match found {
                    Some(v) => Ok(v),
                    None => err(&format!("event \"{}\" doesn't exist", argv[2].as_str())),
                }
            }
            _ => wrong_args("after info ?id?"),
        },
        o => err(&format!(
            "bad argument \"{}\": must be cancel, idle, info, or an integer",
            o
        )),
    }
}

/// Sleeps in slices, so that Ctrl-C ends the wait (with `script aborted`).
fn sleep(wait: Duration) -> Result<(), molt::Exception> {
    let slice = Duration::from_millis(20);
    // `None`: past the clock's range, a wait only Ctrl-C ends.
    let end = Instant::now().checked_add(wait);
    loop {
        check_interrupt()?;
        let left = end.map_or(slice, |e| e.saturating_duration_since(Instant::now()));
        if left.is_zero() {
            return Ok(());
        }
        std::thread::sleep(left.min(slice));
    }
}

/// Runs one callback at the global level, reporting an error on stderr.
fn run_event(interp: &mut Interp, ctx: ContextID, script: Value) -> Result<(), molt::Exception> {
    let argv = [Value::from("uplevel"), Value::from("#0"), script];
    if let Err(e) = crate::control::cmd_uplevel(interp, ctx, &argv) {
        if e.value().as_str() == "script aborted" {
            return Err(e);
        }
        if e.code() == molt::ResultCode::Error {
            let info = e.error_info();
            let info = info.as_str();
            let text = if info.is_empty() {
                e.value().as_str().to_string()
            } else {
                info.to_string()
            };
            eprintln!("{}\n    (\"after\" script)", text);
        }
    }
    Ok(())
}

/// Takes the first due timer (earliest due, then oldest).
fn take_due_timer() -> Option<Value> {
    take_due_timer_before(u64::MAX)
}

/// Takes the oldest idle callback created before `limit`.
fn take_idle(limit: u64) -> Option<Value> {
    QUEUE.with(|q| {
        let mut q = q.borrow_mut();
        let pos = q
            .events
            .iter()
            .position(|e| e.due.is_none() && e.id < limit)?;
        Some(q.events.remove(pos).script)
    })
}

fn next_id() -> u64 {
    QUEUE.with(|q| q.borrow().next_id)
}

/// One pass of the event loop without waiting: the due timers, then the idle callbacks
/// that existed when it started. Returns whether anything ran.
fn run_once(interp: &mut Interp, ctx: ContextID, idle_only: bool) -> Result<bool, molt::Exception> {
    let mut ran = false;
    if !idle_only {
        let limit = next_id();
        // Timers created by these callbacks wait for the next pass.
        while let Some(s) = take_due_timer_before(limit) {
            run_event(interp, ctx, s)?;
            ran = true;
        }
    }
    let limit = next_id();
    while let Some(s) = take_idle(limit) {
        run_event(interp, ctx, s)?;
        ran = true;
    }
    Ok(ran)
}

/// [`take_due_timer`] among the timers made before id `limit`.
fn take_due_timer_before(limit: u64) -> Option<Value> {
    let now = Instant::now();
    QUEUE.with(|q| {
        let mut q = q.borrow_mut();
        let pos = q
            .events
            .iter()
            .enumerate()
            .filter(|(_, e)| e.id < limit && e.due.is_some_and(|d| d <= now))
            .min_by_key(|(_, e)| (e.due, e.id))
            .map(|(i, _)| i)?;
        Some(q.events.remove(pos).script)
    })
}

/// Implements Tcl's `update ?idletasks?`.
pub fn cmd_update(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    let idle_only = match argv.get(1).map(|v| v.as_str()) {
        None => false,
        Some("idletasks") if argv.len() == 2 => true,
        Some(o) if argv.len() == 2 => {
            return err(&format!("bad option \"{}\": must be idletasks", o));
        }
        _ => return wrong_args("update ?idletasks?"),
    };
    while run_once(interp, ctx, idle_only)? {
        check_interrupt()?;
    }
    Ok(Value::empty())
}

/// A comparable snapshot of a global variable (its value, or array contents), `None` if
/// unset.
fn var_state(interp: &mut Interp, name: &str) -> Option<String> {
    let name = name.trim_start_matches("::");
    let at_top = interp.scope_level() == 0;
    if !at_top {
        interp.push_scope();
        interp.upvar(0, name);
    }
    let r = if interp.array_exists(name) {
        Some(crate::tcl_list(interp.array_get(name)).as_str().to_string())
    } else {
        interp.scalar(name).ok().map(|v| format!("s{}", v.as_str()))
    };
    if !at_top {
        interp.pop_scope();
    }
    r
}

/// Implements Tcl's `vwait varName`: runs the event loop until the (global) variable is
/// set or unset; an error if there is nothing left that could do it.
pub fn cmd_vwait(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 2 {
        return wrong_args("vwait name");
    }
    let name = argv[1].as_str();
    let before = var_state(interp, name);
    loop {
        check_interrupt()?;
        // One callback at a time, so that the wait ends right after the one that set it.
        let ran = if let Some(s) = take_due_timer() {
            run_event(interp, ctx, s)?;
            true
        } else if let Some(s) = take_idle(u64::MAX) {
            run_event(interp, ctx, s)?;
            true
        } else {
            false
        };
        if ran {
            if var_state(interp, name) != before {
                return Ok(Value::empty());
            }
            continue;
        }
        let next = QUEUE.with(|q| q.borrow().events.iter().filter_map(|e| e.due).min());
        match next {
            Some(due) => sleep(
                due.saturating_duration_since(Instant::now())
                    .min(Duration::from_millis(20)),
            )?,
            None => {
                return err(&format!(
                    "can't wait for variable \"{}\": would wait forever",
                    name
                ))
            }
        }
    }
}
