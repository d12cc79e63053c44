//! `tailcall`, `coroutine`, `yield`, `yieldto` and `info coroutine`.
//!
//! **tailcall** records the command words and ends the procedure body like `return`;
//! [`run_body`](super::procs) then drops the frame and runs the command in the caller's
//! context: a procedure of ours in a loop (so tail recursion of any depth keeps one Rust
//! frame and one Tcl level), anything else evaluated in the caller's scope.
//!
//! **coroutine** runs its command on a separate machine stack (a [`corosensei`]
//! coroutine) of the same thread, inside the same [`Interp`]. molt keeps all variable
//! scopes in one stack inside the interpreter, so a `yield` takes the coroutine's scopes
//! and our call frames off the interpreter (saving their variables) before it switches
//! back, and puts them back on top of the resumer's scopes when it is resumed: the
//! resumer always sees exactly its own scopes and frames.
//!
//! # Safety invariant
//!
//! The coroutine body uses the interpreter through `&mut Interp` references held in its
//! own (suspended) stack frames while the resumer uses the interpreter too. This is sound
//! in practice because control is strictly handed over, and only from inside a command
//! call: the resumer's side is always inside `cmd_resume` when the coroutine runs, and the
//! coroutine's side is always inside `yield` when the resumer runs. molt calls a command
//! with its `&mut Interp` and, by the borrow checker, keeps no reference into the
//! interpreter across that call (only its own locals), so to either side the other one
//! running looks exactly like a nested evaluation made by the command it is in. Only one
//! of the two stacks runs at any time (same thread, [`Interp`] is not `Send`), every
//! switch passes the interpreter's
//! address through the opaque switch (the resumer's `&mut Interp` goes in with the resume
//! value, the yielding command's `&mut Interp` escapes into the suspend call), so the
//! compiler cannot keep interpreter state cached across a switch on either side, and a
//! coroutine is only resumed with the very interpreter (same address) it was created in;
//! a resume from another interpreter or after the interpreter moved is refused. A
//! suspended coroutine is never unwound from outside (that would run its stack with no
//! interpreter): deleting it resumes it with an error that its own frames propagate to the
//! end, and one that is still suspended when its table goes away is leaked, not dropped.
//! While a deleted coroutine unwinds, `catch` and `try` inside it pass errors on (Tcl runs
//! none of its code), and one that still manages to keep yielding is given up (leaked)
//! after [`KILL_YIELDS`] tries.
//!
//! molt's count of nested evaluations (checked against its recursion limit) goes on
//! across switches: a suspended coroutine holds the levels it had entered until it is
//! resumed and returns. So that suspended coroutines do not use up the resumer's
//! nesting, a `yield` measures the levels its coroutine holds ([`nesting`]) and raises the
//! limit by as much until the coroutine is resumed.

use super::*;
use corosensei::stack::DefaultStack;
use corosensei::{Coroutine, CoroutineResult, Yielder};
use std::cell::Cell;
use std::mem::ManuallyDrop;

/// What a resume hands into the coroutine: the resumer's interpreter and the value for
/// `yield` (or the order to unwind).
struct Msg {
    interp: *mut Interp,
    kill: bool,
    value: Value,
}

type Body = Coroutine<Msg, Value, MoltResult, DefaultStack>;

/// The machine stack of one coroutine (reserved, committed as used): twice a stack that
/// held the deepest nesting molt allows (its recursion limit) in a `dev` build.
const STACK_BYTES: usize = 64 << 20;

/// A coroutine known to the interpreter.
struct Entry {
    /// The command name (without `::`).
    name: String,
    /// The coroutine; `None` while it runs.
    body: Option<ManuallyDrop<Body>>,
    /// The interpreter it was created in.
    interp: *mut Interp,
    /// Its `Yielder`, once started.
    yielder: *const Yielder<Msg, Value>,
    /// The command a `yieldto` handed over, for the resumer to run.
    yieldto: Option<Vec<Value>>,
    /// Suspended in `yieldto`: a resume takes any number of arguments.
    multi: bool,
    /// The evaluation levels it holds while suspended (added to the recursion limit).
    held: usize,
}

impl Drop for Entry {
    fn drop(&mut self) {
        if let Some(b) = self.body.take() {
            // A finished coroutine owns nothing but its stack; a suspended one is leaked
            // (see the module's safety invariant).
            if b.done() {
                drop(ManuallyDrop::into_inner(b));
            }
        }
    }
}

/// A coroutine that is running now (innermost last).
struct Active {
    id: u64,
    /// The resumer's molt scope level: the coroutine's scopes lie above it.
    base: usize,
    /// The number of our call frames that belong to the resumer.
    frames_at: usize,
    /// Being unwound: every `yield` fails at once, and `catch`/`try` let errors through.
    kill: bool,
    /// The `yield`s tried while being unwound.
    kill_yields: u32,
    /// molt's evaluation nesting when it was resumed.
    levels_at: usize,
}

/// molt's current evaluation nesting (its count is private: found by trying an empty
/// script under lower recursion limits).
fn nesting(interp: &mut Interp) -> usize {
    let limit = interp.recursion_limit();
    // The smallest limit under which one more level is allowed: the nesting plus one.
    let (mut lo, mut hi) = (1usize, limit + 1);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        interp.set_recursion_limit(mid);
        if interp.eval("").is_ok() {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    interp.set_recursion_limit(limit);
    lo - 1
}

/// After this many `yield`s tried while being unwound a deleted coroutine is given up.
const KILL_YIELDS: u32 = 100;

/// Whether the coroutine running now is being unwound because it was deleted: `catch` and
/// `try` then pass errors on instead of handling them.
pub fn unwinding() -> bool {
    ACTIVE.with(|a| a.borrow().last().is_some_and(|a| a.kill))
}

thread_local! {
    static COROS: RefCell<HashMap<u64, Entry>> = RefCell::new(HashMap::new());
    static ACTIVE: RefCell<Vec<Active>> = const { RefCell::new(Vec::new()) };
    static NEXT_ID: Cell<u64> = const { Cell::new(1) };
    /// A pending `tailcall`: the frame depth it was made at and its words.
    static TAILCALL: RefCell<Option<(usize, Vec<Value>)>> = const { RefCell::new(None) };
}

/// Implements Tcl's `tailcall ?command arg ...?`.
pub fn cmd_tailcall(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let depth = STATE.with(|s| {
        let s = s.borrow();
        match s.frames.last() {
            Some(f) if !f.call.is_empty() && f.real == interp.scope_level() => Some(s.frames.len()),
            _ => None,
        }
    });
    let Some(depth) = depth else {
        return err("tailcall can only be called from a proc, lambda or method");
    };
    TAILCALL.with(|t| *t.borrow_mut() = Some((depth, argv[1..].to_vec())));
    Err(Exception::molt_return(Value::empty()))
}

/// The words of the `tailcall` made in the current (innermost) frame, if any.
pub(super) fn take_tailcall() -> Option<Vec<Value>> {
    let depth = STATE.with(|s| s.borrow().frames.len());
    TAILCALL.with(|t| {
        let mut t = t.borrow_mut();
        match &*t {
            Some((d, _)) if *d == depth => t.take().map(|(_, w)| w),
            // One made deeper that nobody took (a frame left without its body's end).
            Some((d, _)) if *d > depth => {
                *t = None;
                None
            }
            _ => None,
        }
    })
}

/// The definition of the procedure of ours that the tailcall words `words` call, if their
/// command is one.
pub(super) fn tailcall_proc(interp: &Interp, words: &[Value]) -> Option<Rc<ProcDef>> {
    let name = words.first()?.as_str().trim_start_matches("::");
    if !interp.has_command(name) {
        return None;
    }
    STATE.with(|s| s.borrow().procs.get(name).cloned())
}

/// The variables of one scope taken off the interpreter.
struct SavedScope {
    vars: Vec<(String, Snap)>,
    links: Vec<String>,
}

/// Takes the coroutine's scopes (above `base`) and frames (from `frames_at`) off.
fn save(interp: &mut Interp, base: usize, frames_at: usize) -> (Vec<SavedScope>, Vec<Frame>) {
    let mut scopes = Vec::new();
    while interp.scope_level() > base {
        let local: Vec<String> = interp
            .vars_in_local_scope()
            .iter()
            .map(|v| v.as_str().to_string())
            .collect();
        let links: Vec<String> = interp
            .vars_in_scope()
            .iter()
            .map(|v| v.as_str().to_string())
            .filter(|n| !local.contains(n))
            .collect();
        let vars = local
            .into_iter()
            .map(|n| {
                let s = snap(interp, &n);
                (n, s)
            })
            .collect();
        scopes.push(SavedScope { vars, links });
        interp.pop_scope();
    }
    scopes.reverse();
    let frames = STATE.with(|s| {
        let mut s = s.borrow_mut();
        let at = frames_at.min(s.frames.len());
        s.frames.split_off(at)
    });
    (scopes, frames)
}

/// Puts saved scopes and frames back on top of the interpreter's current scope.
fn restore_saved(
    interp: &mut Interp,
    old_base: usize,
    scopes: Vec<SavedScope>,
    frames: Vec<Frame>,
) {
    let new_base = interp.scope_level();
    let shift = |l: usize| {
        if l >= old_base {
            l - old_base + new_base
        } else {
            l
        }
    };
    let names: Vec<Vec<String>> = scopes
        .iter()
        .map(|s| {
            s.vars
                .iter()
                .map(|(n, _)| n.clone())
                .chain(s.links.iter().cloned())
                .collect()
        })
        .collect();
    for (i, sc) in scopes.into_iter().enumerate() {
        interp.push_scope();
        for link in &sc.links {
            // A link goes to the nearest lower scope of the coroutine that has the name,
            // else to the global scope (the coroutine's caller).
            let target = (0..i)
                .rev()
                .find(|&j| names[j].contains(link))
                .map(|j| new_base + 1 + j)
                .unwrap_or(0);
            interp.upvar(target, link);
        }
        for (n, s) in sc.vars {
            restore(interp, &n, s, None);
        }
    }
    STATE.with(|s| {
        let mut s = s.borrow_mut();
        for mut f in frames {
            f.real = shift(f.real);
            for l in f.links.iter_mut() {
                l.1 = shift(l.1);
            }
            s.frames.push(f);
        }
    });
}

/// Implements Tcl's `yield ?value?`.
pub fn cmd_yield(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() > 2 {
        return wrong_args("yield ?value?");
    }
    suspend(
        interp,
        argv.get(1).cloned().unwrap_or_else(Value::empty),
        None,
    )
}

/// Implements Tcl's `yieldto command ?arg ...?`: suspends the coroutine and runs the
/// command in the resumer's place (its result is the resume's); the next resume's
/// arguments, as a list, are the result of `yieldto`.
pub fn cmd_yieldto(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("yieldto command ?arg ...?");
    }
    suspend(interp, Value::empty(), Some(argv[1..].to_vec()))
}

/// Suspends the running coroutine, handing `value` (or the `yieldto` command) to the
/// resumer; returns the value it is resumed with.
fn suspend(interp: &mut Interp, value: Value, yieldto: Option<Vec<Value>>) -> MoltResult {
    let Some((id, base, frames_at, kill)) = ACTIVE.with(|a| {
        a.borrow()
            .last()
            .map(|a| (a.id, a.base, a.frames_at, a.kill))
    }) else {
        let what = if yieldto.is_some() {
            "yieldto"
        } else {
            "yield"
        };
        return err(&format!("{what} can only be called in a coroutine"));
    };
    if kill {
        let tries = ACTIVE.with(|a| {
            let mut a = a.borrow_mut();
            let last = a.last_mut().expect("active coroutine");
            last.kill_yields += 1;
            last.kill_yields
        });
        // A body that keeps yielding while it is unwound is left suspended (leaked).
        if tries < KILL_YIELDS {
            return Err(killed());
        }
    }
    let yielder = COROS.with(|c| c.borrow().get(&id).map(|e| e.yielder));
    let Some(yielder) = yielder.filter(|y| !y.is_null()) else {
        return err("yield can only be called in a coroutine");
    };
    let levels_at = ACTIVE.with(|a| a.borrow().last().map_or(0, |a| a.levels_at));
    let held = nesting(interp).saturating_sub(levels_at);
    COROS.with(|c| {
        if let Some(e) = c.borrow_mut().get_mut(&id) {
            e.yieldto = yieldto;
            e.held = held;
        }
    });
    interp.set_recursion_limit(interp.recursion_limit() + held);
    let (scopes, frames) = save(interp, base, frames_at);
    // The interpreter's address escapes into the switch (see the safety invariant).
    let here: *mut Interp = interp;
    std::hint::black_box(here);
    // SAFETY: the yielder lives in the coroutine's first stack frame, which outlives
    // every command the coroutine runs; we are running on that coroutine's stack.
    let msg = unsafe { &*yielder }.suspend(value);
    debug_assert!(std::ptr::eq(msg.interp, here));
    let _ = msg.interp;
    restore_saved(interp, base, scopes, frames);
    if msg.kill {
        return Err(killed());
    }
    Ok(msg.value)
}

/// The error that unwinds a deleted coroutine.
fn killed() -> Exception {
    Exception::molt_err(Value::from("coroutine deleted"))
}

/// The name (`::name`) of the coroutine running now, or "".
pub fn current_coroutine() -> String {
    let id = ACTIVE.with(|a| a.borrow().last().map(|a| a.id));
    id.and_then(|id| COROS.with(|c| c.borrow().get(&id).map(|e| format!("::{}", e.name))))
        .unwrap_or_default()
}

/// Implements Tcl's `coroutine name cmd ?arg ...?`.
pub fn cmd_coroutine(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 3 {
        return wrong_args("coroutine name cmd ?arg ...?");
    }
    let name = argv[1].as_str().trim_start_matches("::").to_string();
    if interp.has_command(&name) {
        command_deleted(interp, &name, None);
        STATE.with(|s| s.borrow_mut().procs.remove(&name));
        interp.remove_command(&name);
    }
    let stack = match DefaultStack::new(STACK_BYTES) {
        Ok(s) => s,
        Err(e) => return err(&format!("can't create coroutine stack: {e}")),
    };
    let id = NEXT_ID.with(|n| {
        let id = n.get();
        n.set(id + 1);
        id
    });
    let words = crate::tcl_list(&argv[2..]);
    let argv_words: Vec<Value> = argv[2..].to_vec();
    let body: Body =
        Coroutine::with_stack(stack, move |yielder: &Yielder<Msg, Value>, msg: Msg| {
            COROS.with(|c| {
                if let Some(e) = c.borrow_mut().get_mut(&id) {
                    e.yielder = yielder;
                }
            });
            // SAFETY: the resumer handed over its interpreter (see the safety invariant).
            let interp = unsafe { &mut *msg.interp };
            if msg.kill {
                return Err(killed());
            }
            // The coroutine's command runs as if called from the global level: a procedure
            // of ours under a frame of level 0, anything else as `uplevel #0` would.
            let first = argv_words
                .first()
                .map(|w| w.as_str().trim_start_matches("::"));
            let is_proc = first.is_some_and(|n| STATE.with(|s| s.borrow().procs.contains_key(n)));
            if !is_proc && logical_level() > 0 {
                let up = [Value::from("uplevel"), Value::from("#0"), words.clone()];
                // A `return` at its top ends the resume with that code, as in Tcl.
                return super::cmd_uplevel(interp, ctx, &up);
            }
            STATE.with(|s| {
                s.borrow_mut().frames.push(Frame {
                    real: interp.scope_level(),
                    logical: 0,
                    call: Vec::new(),
                    links: Vec::new(),
                    caller_vars: Vec::new(),
                })
            });
            let r = interp.eval_value(&words);
            STATE.with(|s| s.borrow_mut().frames.pop());
            r
        });
    COROS.with(|c| {
        c.borrow_mut().insert(
            id,
            Entry {
                name: name.clone(),
                body: Some(ManuallyDrop::new(body)),
                interp,
                yielder: std::ptr::null(),
                yieldto: None,
                multi: false,
                held: 0,
            },
        )
    });
    let ctx = interp.save_context(id);
    interp.add_context_command(&name, cmd_resume, ctx);
    with_call_logged(resume(interp, id, false, Value::empty()), argv)
}

/// The command of a coroutine: `name ?value?` resumes it.
fn cmd_resume(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    let id = *interp.context::<u64>(ctx);
    let multi = COROS.with(|c| c.borrow().get(&id).is_some_and(|e| e.multi));
    let value = if multi {
        crate::tcl_list(&argv[1..])
    } else if argv.len() > 2 {
        return wrong_args(&format!("{} ?arg?", argv[0].as_str()));
    } else {
        argv.get(1).cloned().unwrap_or_else(Value::empty)
    };
    crate::check_interrupt()?;
    with_call_logged(resume(interp, id, false, value), argv)
}

/// An error out of a coroutine's body, as Tcl logs it: the command that resumed (or
/// created) the coroutine is the call after the body's own.
fn with_call_logged(r: MoltResult, argv: &[Value]) -> MoltResult {
    r.map_err(|mut e| {
        if e.code() == ResultCode::Error {
            e.add_error_info("    invoked from within");
            e.add_error_info(&format!("\"{}\"", crate::tcl_list(argv).as_str()));
        }
        e
    })
}

/// Resumes coroutine `id` with `value` for its `yield` (or unwinds it when `kill`).
fn resume(interp: &mut Interp, id: u64, kill: bool, value: Value) -> MoltResult {
    let here: *mut Interp = interp;
    let taken = COROS.with(|c| {
        let mut c = c.borrow_mut();
        let e = c.get_mut(&id)?;
        if !std::ptr::eq(e.interp, here) {
            return Some(Err(format!(
                "coroutine \"{}\" belongs to another interpreter",
                e.name
            )));
        }
        match e.body.take() {
            Some(b) => Some(Ok(b)),
            None => Some(Err(format!("coroutine \"{}\" is already running", e.name))),
        }
    });
    let mut body = match taken {
        Some(Ok(b)) => b,
        Some(Err(msg)) => return err(&msg),
        None => return err("invalid command name"),
    };
    let frames_at = STATE.with(|s| s.borrow().frames.len());
    // The levels it held come back into play.
    let held = COROS.with(|c| {
        c.borrow_mut()
            .get_mut(&id)
            .map_or(0, |e| std::mem::take(&mut e.held))
    });
    interp.set_recursion_limit(interp.recursion_limit().saturating_sub(held));
    let levels_at = nesting(interp);
    ACTIVE.with(|a| {
        a.borrow_mut().push(Active {
            id,
            base: interp.scope_level(),
            frames_at,
            kill,
            kill_yields: 0,
            levels_at,
        })
    });
    let r = body.resume(Msg {
        interp: here,
        kill,
        value,
    });
    ACTIVE.with(|a| a.borrow_mut().pop());
    match r {
        CoroutineResult::Yield(v) => {
            let yieldto = COROS.with(|c| {
                let mut c = c.borrow_mut();
                let e = c.get_mut(&id)?;
                e.body = Some(body);
                let t = e.yieldto.take();
                e.multi = t.is_some();
                t
            });
            match yieldto {
                Some(words) => interp.eval_value(&crate::tcl_list(&words)),
                None => Ok(v),
            }
        }
        CoroutineResult::Return(result) => {
            drop(ManuallyDrop::into_inner(body));
            let entry = COROS.with(|c| c.borrow_mut().remove(&id));
            if let Some(e) = entry {
                if !kill && interp.has_command(&e.name) {
                    interp.remove_command(&e.name);
                }
            }
            result
        }
    }
}

/// Called before command `name` is deleted (`new` `None`) or renamed: a suspended
/// coroutine of that name is unwound and forgotten, or follows the new name.
pub fn command_deleted(interp: &mut Interp, name: &str, new: Option<&str>) {
    let name = name.trim_start_matches("::");
    let found = COROS.with(|c| {
        c.borrow()
            .iter()
            .find(|(_, e)| e.name == name && std::ptr::eq(e.interp, interp))
            .map(|(id, e)| (*id, e.body.is_some()))
    });
    let Some((id, suspended)) = found else { return };
    if let Some(new) = new {
        COROS.with(|c| {
            if let Some(e) = c.borrow_mut().get_mut(&id) {
                e.name = new.trim_start_matches("::").to_string();
            }
        });
        return;
    }
    if suspended {
        let _ = resume(interp, id, true, Value::empty());
    }
    COROS.with(|c| c.borrow_mut().remove(&id));
}

#[cfg(test)]
mod tests {
    use molt::Interp;

    fn interp() -> Interp {
        let mut i = Interp::new();
        crate::install(&mut i);
        i
    }

    #[test]
    fn an_interpreter_dropped_with_suspended_coroutines_leaves_no_harm() {
        let mut a = interp();
        a.eval("proc g {} { set n 0; while 1 { yield [incr n] } }; coroutine c1 g; c1")
            .unwrap();
        drop(a);
        let mut b = interp();
        let v = b
            .eval("proc g {} { yield 1; return 2 }; coroutine c1 g; c1")
            .unwrap();
        assert_eq!(v.as_str(), "2");
        assert!(b.eval("c1").is_err());
    }

    #[test]
    fn a_moved_interpreter_refuses_to_resume() {
        let mut a = interp();
        a.eval("proc g {} { yield 1; yield 2 }; coroutine c g")
            .unwrap();
        let mut moved: Vec<Interp> = std::iter::once(a).collect();
        let e = moved[0].eval("c").unwrap_err();
        assert!(
            e.value().as_str().contains("another interpreter"),
            "{}",
            e.value()
        );
        // In a Box it can move freely.
        let mut boxed = Box::new(interp());
        boxed
            .eval("proc g {} { yield 1; yield 2 }; coroutine c g")
            .unwrap();
        let mut v: Vec<Box<Interp>> = std::iter::once(boxed).collect();
        assert_eq!(v[0].eval("c").unwrap().as_str(), "2");
    }

    #[test]
    fn scopes_and_levels_are_restored_around_yields() {
        let mut a = interp();
        let v = a
            .eval(
                "proc g {} { set x 1; yield [info level]; incr x; yield $x }
                 proc caller {} { set mine 5; set r [c]; return \"$r $mine [info level]\" }
                 coroutine c g
                 caller",
            )
            .unwrap();
        assert_eq!(v.as_str(), "2 5 1");
        assert_eq!(a.scope_level(), 0);
    }
}
