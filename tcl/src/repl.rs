//! The interactive prompt: line editing and history (rustyline; the history is kept in
//! `$XDG_DATA_HOME/vfleet/history`, else `~/.local/share/vfleet/history`), multi-line input
//! completed by Tcl's completeness rule, tab completion of command names and of VFleet
//! subcommands and keys and of file names after the commands that take files (Tab lists
//! the candidates when there are several), Tcl's `history` listing, results and errors
//! shown as tclsh shows them.

use crate::commands::{camera::SUBCOMMANDS, control::CONTROL_KEYS};
use molt::Interp;
use rustyline::completion::{Completer, FilenameCompleter, Pair};
use rustyline::error::ReadlineError;
use rustyline::highlight::Highlighter;
use rustyline::hint::Hinter;
use rustyline::validate::Validator;
use rustyline::{
    Cmd, CompletionType, ConditionalEventHandler, Config, Context, Editor, Event, EventContext,
    EventHandler, Helper, KeyEvent, RepeatCount,
};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Completes the word under the cursor: command names in command position, subcommands
/// after `camera` and `tfun`, keys after `set_control`, command names after `help`, file
/// names where a command takes a file ([`is_file_argument`]).
pub struct TclHelper {
    /// Command names known to the interpreter (refreshed before every prompt).
    pub commands: Vec<String>,
    files: FilenameCompleter,
}

impl TclHelper {
    /// A helper that knows `commands`.
    pub fn new(commands: Vec<String>) -> Self {
        TclHelper {
            commands,
            files: FilenameCompleter::new(),
        }
    }
}

/// Whether the word being typed at the end of `head` (the line up to the cursor) is a
/// file name argument: any argument of `load_data`, `replace_data`, `load_tfun`,
/// `save_image`, `save_tfun`, `save_session` and `source`, the third of `save_slice`, the
/// argument of `camera save_list`/`load_list`, the file of `tfun add_file`/`save`.
pub fn is_file_argument(head: &str) -> bool {
    // The words of the command the cursor is in (after the last `[` or `;`).
    let cmd_start = head.rfind(['[', ';']).map_or(0, |i| i + 1);
    let head = &head[cmd_start..];
    let start = head.rfind(char::is_whitespace).map_or(0, |i| i + 1);
    let before: Vec<&str> = head[..start].split_whitespace().collect();
    match before.as_slice() {
        [] => false,
        [cmd, ..]
            if matches!(
                *cmd,
                "load_data"
                    | "replace_data"
                    | "load_tfun"
                    | "save_image"
                    | "save_tfun"
                    | "save_session"
                    | "source"
            ) =>
        {
            true
        }
        ["save_slice", _, _] => true,
        ["camera", "save_list" | "load_list"] => true,
        ["tfun", "add_file" | "save", _] => true,
        _ => false,
    }
}

/// The candidates for the word before `pos` in `line`: `(start of word, matches)`.
pub fn candidates(commands: &[String], line: &str, pos: usize) -> (usize, Vec<String>) {
    let head = &line[..pos];
    let start = head
        .rfind(|c: char| c.is_whitespace() || c == '[' || c == ';' || c == '{')
        .map_or(0, |i| i + 1);
    let word = &head[start..];
    let before: Vec<&str> = head[..start].split_whitespace().collect();
    let command_position = before.is_empty()
        || head[..start].trim_end().ends_with(['[', ';', '{'])
        || before.last().is_some_and(|w| w.ends_with(['[', ';', '{']));
    let pool: Vec<String> = match before.last().copied() {
        _ if command_position => commands.to_vec(),
        Some("camera") if before.len() == 1 => {
            SUBCOMMANDS.iter().map(|(n, _)| n.to_string()).collect()
        }
        Some("tfun") if before.len() == 1 => crate::commands::tfun::SUBCOMMANDS
            .iter()
            .map(|(n, _)| n.to_string())
            .collect(),
        Some("set_control") if before.len() == 1 => {
            CONTROL_KEYS.iter().map(|k| k.to_string()).collect()
        }
        Some("help") if before.len() == 1 => commands.to_vec(),
        _ => Vec::new(),
    };
    let mut out: Vec<String> = pool.into_iter().filter(|c| c.starts_with(word)).collect();
    out.sort();
    out.dedup();
    (start, out)
}

impl Completer for TclHelper {
    type Candidate = Pair;
    fn complete(
        &self,
        line: &str,
        pos: usize,
        ctx: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<Pair>)> {
        if is_file_argument(&line[..pos]) {
            return self.files.complete(line, pos, ctx);
        }
        let (start, c) = candidates(&self.commands, line, pos);
        Ok((
            start,
            c.into_iter()
                .map(|s| Pair {
                    display: s.clone(),
                    replacement: s,
                })
                .collect(),
        ))
    }
}

impl Hinter for TclHelper {
    type Hint = String;
}
impl Highlighter for TclHelper {}
impl Validator for TclHelper {}
impl Helper for TclHelper {}

/// Where the history is kept.
pub fn history_path() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_DATA_HOME")
        .map(PathBuf::from)
        .or_else(|| {
            std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local").join("share"))
        })?;
    Some(base.join("vfleet").join("history"))
}

/// What the prompt needs of an interpreter: the interpreter itself on this thread, or
/// one on another thread that the prompt sends its lines to
/// ([`crate::gui_host::RemoteInterp`], under `--gui -i`).
pub trait Evaluator {
    /// Evaluates one complete command and shows the outcome as tclsh does: a non-empty
    /// result on stdout, an error message on stderr.
    fn eval_and_show(&mut self, cmd: &str);
    /// The command names known (for completion).
    fn command_names(&mut self) -> Vec<String>;
    /// Whether `text` is a complete command by Tcl's rule.
    fn is_complete(&mut self, text: &str) -> bool;
}

/// The command names to offer for completion: the interpreter's, without the `::name`
/// twin `tcl86` registers for every global command (so that `::set` works inside a
/// namespace); namespaced commands (`::a::b`) stay.
pub fn completion_names(names: &[molt::types::Value]) -> Vec<String> {
    names
        .iter()
        .map(|v| v.as_str().to_string())
        .filter(|n| !n.starts_with("::") || n[2..].contains("::"))
        .collect()
}

impl Evaluator for Interp {
    fn eval_and_show(&mut self, cmd: &str) {
        eval_and_show(self, cmd)
    }
    fn command_names(&mut self) -> Vec<String> {
        completion_names(&Interp::command_names(self))
    }
    fn is_complete(&mut self, text: &str) -> bool {
        crate::script::is_complete(self, text)
    }
}

/// What Ctrl-C at the prompt does: the first one drops the input being typed (or, on an
/// empty prompt, says how to leave); a second one in a row leaves the REPL.
#[derive(Debug, Default)]
pub struct InterruptAtPrompt {
    armed: bool,
}

/// The outcome of one Ctrl-C at the prompt.
#[derive(Debug, PartialEq, Eq)]
pub enum PromptInterrupt {
    /// The pending input was dropped; the prompt starts afresh.
    Cleared,
    /// Nothing was pending: tell the user that another Ctrl-C leaves.
    Warn,
    /// The second Ctrl-C in a row: leave.
    Leave,
}

/// The line shown after a first Ctrl-C on an empty prompt.
pub const LEAVE_HINT: &str = "(Ctrl-C again, Ctrl-D or exit leaves)";

impl InterruptAtPrompt {
    /// A Ctrl-C at the prompt, with `pending` input (`true` if a line was half typed or a
    /// multi-line command was open).
    pub fn interrupt(&mut self, pending: bool) -> PromptInterrupt {
        if self.armed {
            return PromptInterrupt::Leave;
        }
        self.armed = true;
        if pending {
            PromptInterrupt::Cleared
        } else {
            PromptInterrupt::Warn
        }
    }

    /// Anything else was entered: the next Ctrl-C is a first one again.
    pub fn reset(&mut self) {
        self.armed = false;
    }
}

/// How many events the `history` listing shows (tclsh's default `history keep`).
pub const HISTORY_KEEP: usize = 20;

/// Whether `cmd` asks for the history listing (`history`, or `history info ?count?`);
/// `Some(count)` if so. Other forms of `history` go to the interpreter.
pub fn history_request(cmd: &str) -> Option<usize> {
    let words: Vec<&str> = cmd.split_whitespace().collect();
    match words.as_slice() {
        ["history"] | ["history", "info"] => Some(HISTORY_KEEP),
        ["history", "info", n] => n.parse().ok(),
        _ => None,
    }
}

/// The listing of the last `count` of `entries` (the oldest first) as tclsh's `history`
/// shows it: the event number right-aligned in six columns, two spaces, the command; the
/// further lines of a multi-line command indented with a tab.
pub fn history_listing(entries: &[String], count: usize) -> String {
    let first = entries.len().saturating_sub(count);
    entries[first..]
        .iter()
        .enumerate()
        .map(|(i, e)| format!("{:6}  {}", first + i + 1, e.replace('\n', "\n\t")))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Evaluates one complete command as the REPL does and prints the outcome as tclsh does:
/// a non-empty result on stdout, an error message on stderr.
pub fn eval_and_show(interp: &mut Interp, cmd: &str) {
    // A Ctrl-C pressed before this command must not abort it.
    crate::interrupt::take();
    let outcome = interp.eval(&tcl86::prepare_script(cmd));
    tcl86::io::flush_all();
    // The command's own log lines first, then its result or error.
    crate::progress::settle_log();
    match outcome {
        Ok(v) if !v.as_str().is_empty() => println!("{}", v.as_str()),
        Ok(_) => {}
        Err(e) => eprintln!("{}", e.value().as_str()),
    }
}

/// Runs the prompt until end of input, `exit`, `quit_vfleet`, or two Ctrl-C in a row at
/// the prompt. A Ctrl-C while a command runs interrupts that command instead (a render
/// aborts; a script stops at its next VFleet command).
pub fn run(interp: &mut impl Evaluator) -> rustyline::Result<()> {
    // Tab completes as far as the candidates agree; a second Tab lists them.
    let config = Config::builder()
        .completion_type(CompletionType::List)
        .build();
    let mut rl: Editor<TclHelper, rustyline::history::DefaultHistory> =
        Editor::with_config(config)?;
    rl.set_helper(Some(TclHelper::new(interp.command_names())));
    let history = history_path();
    if let Some(h) = &history {
        let _ = rl.load_history(h);
    }
    // Ctrl-C keeps its meaning (abandon the line); the handler only notes whether the
    // line being abandoned had text, which rustyline's `Interrupted` does not say.
    let typed = Arc::new(AtomicBool::new(false));
    rl.bind_sequence(
        KeyEvent::ctrl('C'),
        EventHandler::Conditional(Box::new(NoteTyped(typed.clone()))),
    );
    // Log lines that arrive while the prompt waits print above it (rustyline redraws the
    // prompt and what was typed). Only when all three streams are the terminal: a
    // redirected stderr keeps the log.
    use std::io::IsTerminal;
    if std::io::stderr().is_terminal() && std::io::stdout().is_terminal() {
        if let Ok(mut printer) = rl.create_external_printer() {
            crate::progress::set_prompt_printer(Some(Box::new(move |line| {
                rustyline::ExternalPrinter::print(&mut printer, line).map_err(|_| ())
            })));
        }
    }
    let mut pending = String::new();
    let mut ctrl_c = InterruptAtPrompt::default();
    let result = loop {
        if let Some(h) = rl.helper_mut() {
            h.commands = interp.command_names();
        }
        let prompt = if pending.is_empty() { "vfleet> " } else { "> " };
        let reading = crate::progress::PromptReading::start();
        let line = rl.readline(prompt);
        drop(reading);
        match line {
            Ok(line) => {
                ctrl_c.reset();
                pending.push_str(&line);
                pending.push('\n');
                if !interp.is_complete(&pending) {
                    continue;
                }
                let cmd = std::mem::take(&mut pending);
                if cmd.trim().is_empty() {
                    continue;
                }
                let _ = rl.add_history_entry(cmd.trim_end());
                // Saved now, so that a script's `exit` keeps the history too.
                save_history(&mut rl, history.as_deref());
                if let Some(count) = history_request(&cmd) {
                    let entries: Vec<String> = rl.history().iter().cloned().collect();
                    println!("{}", history_listing(&entries, count));
                    continue;
                }
                interp.eval_and_show(&cmd);
            }
            Err(ReadlineError::Interrupted) => {
                let had_text = typed.swap(false, Ordering::SeqCst);
                match ctrl_c.interrupt(had_text || !pending.is_empty()) {
                    PromptInterrupt::Leave => break Ok(()),
                    PromptInterrupt::Warn => eprintln!("{LEAVE_HINT}"),
                    PromptInterrupt::Cleared => {}
                }
                pending.clear();
            }
            Err(ReadlineError::Eof) => break Ok(()),
            Err(e) => break Err(e),
        }
    };
    crate::progress::set_prompt_printer(None);
    save_history(&mut rl, history.as_deref());
    result
}

/// Records whether the line had text when Ctrl-C was pressed; leaves the key's default.
struct NoteTyped(Arc<AtomicBool>);

impl ConditionalEventHandler for NoteTyped {
    fn handle(&self, _: &Event, _: RepeatCount, _: bool, ctx: &EventContext) -> Option<Cmd> {
        self.0.store(!ctx.line().is_empty(), Ordering::SeqCst);
        None
    }
}

fn save_history(
    rl: &mut Editor<TclHelper, rustyline::history::DefaultHistory>,
    path: Option<&std::path::Path>,
) {
    if let Some(h) = path {
        if let Some(dir) = h.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        let _ = rl.save_history(h);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn completion_leaves_out_the_global_twins_only() {
        let mut interp = Interp::new();
        tcl86::install(&mut interp);
        interp
            .eval("namespace eval ::job { proc run {} {} }")
            .unwrap();
        let names = completion_names(&interp.command_names());
        assert!(names.iter().any(|n| n == "set"));
        assert!(!names.iter().any(|n| n == "::set"));
        assert!(names.iter().any(|n| n.ends_with("job::run")), "{names:?}");
    }

    #[test]
    fn completes_commands_subcommands_and_keys() {
        let cmds: Vec<String> = [
            "render",
            "rotate",
            "replace_data",
            "camera",
            "set_control",
            "set",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        assert_eq!(candidates(&cmds, "ro", 2), (0, vec!["rotate".to_string()]));
        assert_eq!(candidates(&cmds, "r", 1).1.len(), 3);
        assert_eq!(
            candidates(&cmds, "camera set_fr", 13),
            (7, vec!["set_from".to_string()])
        );
        assert_eq!(
            candidates(&cmds, "set_control spec", 16).1,
            vec!["specular".to_string()]
        );
        assert_eq!(
            candidates(&cmds, "puts [ren", 9),
            (6, vec!["render".to_string()])
        );
        assert!(candidates(&cmds, "rotate 3", 8).1.is_empty());
        assert_eq!(
            candidates(&cmds, "tfun set_w", 10),
            (5, vec!["set_weight".to_string()])
        );
    }

    #[test]
    fn file_names_are_completed_where_commands_take_files() {
        for head in [
            "load_data ",
            "load_data -level 2 vol",
            "replace_data 1 x",
            "load_tfun ex",
            "save_image out",
            "save_tfun t",
            "save_session s",
            "source ",
            "save_slice z 3 sl",
            "camera save_list ",
            "camera load_list c",
            "tfun add_file 0 f",
            "tfun save 0 ",
            "puts [load_tfun ",
            "set a 1; source ",
        ] {
            assert!(is_file_argument(head), "{head:?}");
        }
        for head in [
            "",
            "load_da",
            "sour",
            "save_slice z",
            "save_slice z 3",
            "camera save_",
            "tfun add_file ",
            "tfun set_weight 0 ",
            "rotate 30 ",
            "source x; rot",
        ] {
            assert!(!is_file_argument(head), "{head:?}");
        }
        // The candidates are the files there.
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("scene_one.tcl"), "").unwrap();
        std::fs::write(dir.path().join("scene_two.tcl"), "").unwrap();
        std::fs::write(dir.path().join("other.tfn"), "").unwrap();
        let helper = TclHelper::new(vec!["source".to_string()]);
        let history = rustyline::history::DefaultHistory::new();
        let line = format!("source {}/sc", dir.path().display());
        let (start, found) = helper
            .complete(&line, line.len(), &Context::new(&history))
            .unwrap();
        assert_eq!(start, "source ".len());
        let mut names: Vec<&str> = found.iter().map(|p| p.display.as_str()).collect();
        names.sort();
        assert_eq!(names, ["scene_one.tcl", "scene_two.tcl"]);
    }

    #[test]
    fn history_lists_as_tclsh_does() {
        let entries: Vec<String> = ["set a 1", "proc p {} {\n  return 1\n}", "history"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(
            history_listing(&entries, 20),
            "     1  set a 1\n     2  proc p {} {\n\t  return 1\n\t}\n     3  history"
        );
        assert_eq!(history_listing(&entries, 1), "     3  history");
        assert_eq!(history_request("history\n"), Some(HISTORY_KEEP));
        assert_eq!(history_request(" history info 5"), Some(5));
        assert_eq!(history_request("history redo"), None);
        assert_eq!(history_request("puts history"), None);
    }

    #[test]
    fn a_second_ctrl_c_in_a_row_leaves() {
        let mut c = InterruptAtPrompt::default();
        assert_eq!(c.interrupt(false), PromptInterrupt::Warn);
        assert_eq!(c.interrupt(false), PromptInterrupt::Leave);
        let mut c = InterruptAtPrompt::default();
        assert_eq!(c.interrupt(true), PromptInterrupt::Cleared);
        c.reset();
        assert_eq!(c.interrupt(false), PromptInterrupt::Warn);
        c.reset();
        assert_eq!(c.interrupt(false), PromptInterrupt::Warn);
        assert_eq!(c.interrupt(true), PromptInterrupt::Leave);
    }
}
