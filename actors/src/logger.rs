//! The Logger actor: collects log lines from every renderer and the user interface and
//! prints them to stderr, tagged with who sent them (`[raycaster 1/1] render complete: …`).

use crate::messages::Log;
use actix::{Actor, Context, Handler};
use crossbeam_channel::Sender;

/// Prints log lines to stderr (unless quiet) and optionally copies them to a channel.
pub struct Logger {
    quiet: bool,
    tap: Option<Sender<String>>,
}

impl Logger {
    /// A logger that prints to stderr unless `quiet`, and sends every formatted line to
    /// `tap` if given (used by tests and by the Tcl host to show the latest line).
    pub fn new(quiet: bool, tap: Option<Sender<String>>) -> Self {
        Logger { quiet, tap }
    }

    /// The printed form of a line: `[who] text`, or just `text` from the user interface.
    pub fn format(msg: &Log) -> String {
        match &msg.from {
            Some(id) => format!("[{id}] {}", msg.text),
            None => msg.text.clone(),
        }
    }
}

impl Actor for Logger {
    type Context = Context<Self>;
}

impl Handler<Log> for Logger {
    type Result = ();
    fn handle(&mut self, msg: Log, _: &mut Context<Self>) {
        let line = Logger::format(&msg);
        if !self.quiet {
            eprintln!("{line}");
        }
        if let Some(tap) = &self.tap {
            let _ = tap.send(line);
        }
    }
}
