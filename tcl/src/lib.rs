//! # VFleet Tcl host
//!
//! The molt interpreter with the VFleet [`session::Session`] as its context: the VFleet
//! commands ([`commands`]), the script runner ([`script`]) and the REPL ([`repl`]). The
//! commands only translate Tcl words into Session operations; the Session talks to the
//! renderer actors through messages.

pub mod args;
pub mod commands;
pub mod gui_host;
pub mod interrupt;
pub mod progress;
pub mod repl;
pub mod script;
pub mod session;
pub mod session_script;
pub mod stdlib;

pub use session::Session;

/// A molt interpreter with the VFleet commands installed around `session`.
pub fn interpreter(session: Session) -> molt::Interp {
    interpreter_with_context(session).0
}

/// [`interpreter`], and the context id under which the interpreter holds the session
/// (for code that reads the session between commands, like the GUI host).
pub fn interpreter_with_context(session: Session) -> (molt::Interp, molt::types::ContextID) {
    let mut interp = molt::Interp::new();
    stdlib::install(&mut interp);
    let ctx = commands::install(&mut interp, session);
    (interp, ctx)
}

/// Ends the program with `code`: flushes Tcl's channels and, under `mpirun`, shuts every
/// other rank down first (each acknowledges, then MPI is finalised).
pub fn exit(code: i32) -> ! {
    stdlib::io::flush_all();
    #[cfg(feature = "mpi")]
    vfleet_actors::mpi::finish();
    std::process::exit(code)
}
