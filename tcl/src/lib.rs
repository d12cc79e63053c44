//! # VFleet Tcl host
//!
//! The molt interpreter with the VFleet [`session::Session`] as its context: the VFleet
//! commands ([`commands`]), the script runner ([`script`]) and the REPL ([`repl`]). The
//! commands only translate Tcl words into Session operations; the Session talks to the
//! renderer actors through messages. The Tcl 8.6 behaviour underneath is the [`tcl86`]
//! crate, installed by [`install_tcl86`].

pub mod args;
pub mod commands;
pub mod gui_host;
pub mod interrupt;
pub mod progress;
pub mod repl;
pub mod script;
pub mod session;
pub mod session_script;

pub use session::Session;

/// A molt interpreter with the VFleet commands installed around `session`.
pub fn interpreter(session: Session) -> molt::Interp {
    interpreter_with_context(session).0
}

/// [`interpreter`], and the context id under which the interpreter holds the session
/// (for code that reads the session between commands, like the GUI host).
pub fn interpreter_with_context(session: Session) -> (molt::Interp, molt::types::ContextID) {
    let mut interp = molt::Interp::new();
    install_tcl86(&mut interp);
    let ctx = commands::install(&mut interp, session);
    (interp, ctx)
}

/// Installs the Tcl 8.6 library ([`tcl86::install`]) in `interp`, with VFleet's Ctrl-C /
/// Abort flag ([`interrupt`]) as its interrupt flag, so that a running script stops at its
/// next command when the flag is raised.
pub fn install_tcl86(interp: &mut molt::Interp) {
    tcl86::set_interrupt_flag(interrupt::flag());
    tcl86::install(interp);
}

/// Ends the program with `code`: flushes Tcl's channels and, under `mpirun`, shuts every
/// other rank down first (each acknowledges, then MPI is finalised).
pub fn exit(code: i32) -> ! {
    tcl86::io::flush_all();
    #[cfg(feature = "mpi")]
    vfleet_actors::mpi::finish();
    std::process::exit(code)
}
