//! # VFleet Tcl host
//!
//! The molt interpreter with the VFleet [`session::Session`] as its context: the VFleet
//! commands ([`commands`]), the script runner ([`script`]) and the REPL ([`repl`]). The
//! commands only translate Tcl words into Session operations; the Session talks to the
//! renderer actors through messages.

pub mod args;
pub mod commands;
pub mod interrupt;
pub mod progress;
pub mod repl;
pub mod script;
pub mod session;
pub mod stdlib;

pub use session::Session;

/// A molt interpreter with the VFleet commands installed around `session`.
pub fn interpreter(session: Session) -> molt::Interp {
    let mut interp = molt::Interp::new();
    stdlib::install(&mut interp);
    commands::install(&mut interp, session);
    interp
}

/// Ends the program with `code`: flushes Tcl's channels and, under `mpirun`, shuts every
/// other rank down first (each acknowledges, then MPI is finalised).
pub fn exit(code: i32) -> ! {
    stdlib::io::flush_all();
    #[cfg(feature = "mpi")]
    vfleet_actors::mpi::finish();
    std::process::exit(code)
}
