//! Ctrl-C: a SIGINT during a render aborts the render instead of killing the program.
//!
//! Two flags: *interrupted* is what a running render or script checks (set by Ctrl-C and
//! by the GUI's Abort Render / Abort Script, [`abort`]); *signalled* records a Ctrl-C
//! alone, so that the GUI's idle loop can tell a Ctrl-C at the terminal (leave) from an
//! Abort pressed in a page while nothing ran (ignore).

use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
static SIGNALLED: AtomicBool = AtomicBool::new(false);

/// The *interrupted* flag itself, for the Tcl library to check before every command
/// ([`tcl86::set_interrupt_flag`]).
pub fn flag() -> &'static AtomicBool {
    &INTERRUPTED
}

/// Installs the SIGINT handler (once). Without it Ctrl-C keeps its default meaning.
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        INTERRUPTED.store(true, Ordering::SeqCst);
        SIGNALLED.store(true, Ordering::SeqCst);
    });
}

/// Whether Ctrl-C (or an abort) came since the last call; clears the flag.
pub fn take() -> bool {
    INTERRUPTED.swap(false, Ordering::SeqCst)
}

/// Whether Ctrl-C (or an abort) came and has not been taken yet; leaves the flag as it
/// is. Cheap enough to ask before every Tcl command (then [`take`] clears it).
pub fn pending() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}

/// Asks the running render or script to stop, as Ctrl-C does, without the program
/// seeing a Ctrl-C (the GUI's Abort Render and Abort Script).
pub fn abort() {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Whether a real Ctrl-C came since the last call; clears that record.
pub fn take_signal() -> bool {
    SIGNALLED.swap(false, Ordering::SeqCst)
}
