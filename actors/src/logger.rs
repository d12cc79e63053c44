//! The Logger actor: collects log lines from every renderer and the user interface and
//! prints them to stderr, tagged with who sent them (`[raycaster 1/1] render complete: …`).

use crate::messages::Log;
use actix::{Actor, Context, Handler, Message};
use crossbeam_channel::Sender;

/// Prints log lines to stderr (unless quiet) and optionally copies them to a channel.
pub struct Logger {
    quiet: bool,
    tap: Option<Sender<String>>,
    muted: bool,
}

/// Drops (`true`) or again passes (`false`) the renderers' lines; lines from the user
/// interface always pass. The GUI's drag preview renders a dozen frames a second, and
/// their `render started` / `render complete` lines would bury the log. A renderer's line
/// follows the `Render` that caused it, so a `Mute(true)` sent before a frame's `Render`
/// and a `Mute(false)` sent once its image is back cover exactly that frame's lines
/// (lines relayed from other MPI ranks may still arrive after it).
#[derive(Clone, Copy, Debug, Message)]
#[rtype(result = "()")]
pub struct Mute(pub bool);

/// Answers on its channel once every line sent to the logger before it has been printed
/// (or passed to the tap): the Tcl host waits for it before printing an error, so that
/// the log lines of the failing command come first.
#[derive(Clone, Debug, Message)]
#[rtype(result = "()")]
pub struct Flush(pub Sender<()>);

impl Logger {
    /// A logger that prints to stderr unless `quiet`, and sends every formatted line to
    /// `tap` if given (used by tests and by the Tcl host to show the latest line).
    pub fn new(quiet: bool, tap: Option<Sender<String>>) -> Self {
        Logger {
            quiet,
            tap,
            muted: false,
        }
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
        if self.muted && msg.from.is_some() {
            return;
        }
        let line = Logger::format(&msg);
        if !self.quiet {
            eprintln!("{line}");
        }
        if let Some(tap) = &self.tap {
            let _ = tap.send(line);
        }
    }
}

impl Handler<Mute> for Logger {
    type Result = ();
    fn handle(&mut self, msg: Mute, _: &mut Context<Self>) {
        self.muted = msg.0;
    }
}

impl Handler<Flush> for Logger {
    type Result = ();
    fn handle(&mut self, msg: Flush, _: &mut Context<Self>) {
        let _ = msg.0.send(());
    }
}
