//! What the GUI server (and the REPL under `--gui -i`) asks of the interpreter's
//! thread, and what it answers. Requests travel over a crossbeam channel; each carries
//! the channel its [`Reply`] goes back on.

use crossbeam_channel::Sender;

/// Who sent a command; shown beside it in every page's message area.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Source {
    /// A dialog, menu or button of the page.
    Gui,
    /// The page's Tcl console.
    Console,
    /// The terminal's interactive prompt.
    Repl,
    /// A script given on the command line (each top-level command).
    Script,
}

/// The Tcl to run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Command {
    /// Tcl text, evaluated as the REPL evaluates a line.
    Script(String),
    /// The words of one command: made into a Tcl list (so that no word needs quoting)
    /// and evaluated as one command.
    Words(Vec<String>),
    /// The command names the interpreter knows (for the REPL's completion); not Tcl.
    CommandNames,
    /// Whether the text is a complete command by Tcl's rule (for the REPL's multi-line
    /// input); not Tcl.
    IsComplete(String),
    /// The REPL was left (end of input): the program ends.
    Quit,
}

/// One request to the interpreter's thread.
#[derive(Debug)]
pub struct Request {
    /// What to run.
    pub command: Command,
    /// Who asks.
    pub source: Source,
    /// True: not echoed to the pages (the drag preview, many a second).
    pub quiet: bool,
    /// Where the answer goes.
    pub reply: Sender<Reply>,
}

/// The interpreter's answer.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Reply {
    /// False when the command raised a Tcl error.
    pub ok: bool,
    /// The result, or the error message.
    pub text: String,
    /// The command as it ran (for `Words`, the list's text: a command a script can run).
    pub command: String,
    /// A picture made by the command, as PNG (`render_preview`).
    pub png: Option<Vec<u8>>,
    /// For `CommandNames`: the names.
    pub names: Vec<String>,
}
