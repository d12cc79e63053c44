//! Running Tcl scripts one top-level command at a time, so that an error can name the
//! line it happened on.

use molt::types::Value;
use molt::Interp;

/// A script that stopped with an error.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct ScriptError {
    /// The script's name as given.
    pub file: String,
    /// 1-based line where the failing top-level command starts.
    pub line: usize,
    /// The Tcl error message.
    pub message: String,
    /// The stack as Tcl's `errorInfo` tells it: the message, then where it happened,
    /// innermost first (`while executing`, `(procedure "f" line 3)`, `invoked from
    /// within` …), without the script's own line.
    pub info: String,
}

impl ScriptError {
    /// What tclsh prints on stderr for an uncaught error in a script: the whole stack,
    /// ending with the script's file and line. The first line is `Tcl error: MESSAGE`.
    pub fn report(&self) -> String {
        format!(
            "Tcl error: {}\n    (file \"{}\" line {})",
            self.info, self.file, self.line
        )
    }
}

/// `info` without its last line when that is `    (file "FILE" line N)`, and N.
fn split_file_line<'a>(info: &'a str, file: &str) -> Option<(&'a str, usize)> {
    let at = info.rfind('\n')?;
    let rest = info[at + 1..].strip_prefix(&format!("    (file \"{file}\" line "))?;
    let n = rest.strip_suffix(')')?.parse().ok()?;
    Some((&info[..at], n))
}

/// Splits `text` into top-level commands, each with its 1-based starting line, using the
/// interpreter's completeness rule (braces, quotes, brackets, backslash-newline).
pub fn commands(interp: &mut Interp, text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut chunk = String::new();
    let mut start = 1;
    for (n, line) in text.split_inclusive('\n').enumerate() {
        if chunk.is_empty() {
            start = n + 1;
        }
        chunk.push_str(line);
        if is_complete(interp, &chunk) {
            out.push((start, std::mem::take(&mut chunk)));
        }
    }
    if !chunk.trim().is_empty() {
        out.push((start, chunk));
    }
    out
}

/// Whether `text` is a complete command by Tcl's rule: no open brace, quote or bracket,
/// and no backslash-newline at its end.
pub fn is_complete(interp: &mut Interp, text: &str) -> bool {
    let body = text.trim_end_matches(['\n', '\r']);
    let trailing_backslashes = body.len() - body.trim_end_matches('\\').len();
    trailing_backslashes % 2 == 0 && interp.complete(text)
}

/// Evaluates `text` (named `file` in errors and in `info script`) command by command;
/// stops at the first error.
pub fn run(interp: &mut Interp, text: &str, file: &str) -> Result<Value, ScriptError> {
    run_observed(interp, text, file, &mut |_, _, _| {})
}

/// What [`run_observed`] tells its observer: a top-level command is about to run
/// (`None`), or ran with this outcome.
pub type Step<'a> = Option<&'a Result<Value, molt::types::Exception>>;

/// [`run`], telling `observer` before and after each top-level command (the GUI shows a
/// script's commands and the state after each).
pub fn run_observed(
    interp: &mut Interp,
    text: &str,
    file: &str,
    observer: &mut dyn FnMut(&mut Interp, &str, Step<'_>),
) -> Result<Value, ScriptError> {
    tcl86::control::push_script(file);
    let result = run_commands(interp, text, file, observer);
    tcl86::io::flush_all();
    result
}

fn run_commands(
    interp: &mut Interp,
    text: &str,
    file: &str,
    observer: &mut dyn FnMut(&mut Interp, &str, Step<'_>),
) -> Result<Value, ScriptError> {
    let mut last = Value::empty();
    for (line, cmd) in commands(interp, text) {
        if crate::interrupt::take() {
            return Err(ScriptError {
                file: file.to_string(),
                line,
                message: "script aborted".into(),
                info: "script aborted".into(),
            });
        }
        observer(interp, &cmd, None);
        // errorInfo quotes the failing command as written, with its line in procedure
        // bodies and the commands around it, as tclsh's does for a main script
        // (`tcl86::control::errorinfo`); the file line it appends is made ours below.
        let outcome = tcl86::control::errorinfo::annotate_main(
            interp.eval(&tcl86::prepare_script(&cmd)),
            &cmd,
            file,
        );
        observer(interp, &cmd, Some(&outcome));
        match outcome {
            Ok(v) => last = v,
            Err(e) if e.is_error() => {
                let message = e.value().to_string();
                let info = e
                    .error_data()
                    .map(|d| d.error_info().to_string())
                    .filter(|i| i.starts_with(message.as_str()))
                    .unwrap_or_else(|| message.clone());
                // `(file "F" line N)` with N counted in this command's text: the script's
                // line is the command's first line plus N − 1.
                let (info, line) = match split_file_line(&info, file) {
                    Some((head, n)) => (head.to_string(), line + n.max(1) - 1),
                    None => (info, line),
                };
                // As tclsh leaves them after an uncaught error.
                if let Some(d) = e.error_data() {
                    let _ = interp.set_var(&Value::from("::errorInfo"), Value::from(info.as_str()));
                    let _ = interp.set_var(&Value::from("::errorCode"), d.error_code());
                }
                return Err(ScriptError {
                    file: file.to_string(),
                    line,
                    message,
                    info,
                });
            }
            Err(e) => {
                // `return`, `break` or `continue` at top level end the script quietly.
                last = e.value();
                break;
            }
        }
    }
    Ok(last)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_multi_line_commands_and_reports_lines() {
        let mut interp = Interp::new();
        let text = "set a 1\nproc p {} {\n  return 2\n}\n\nset b [p]\nerror boom\n";
        let cmds = commands(&mut interp, text);
        assert_eq!(
            cmds.iter().map(|c| c.0).collect::<Vec<_>>(),
            vec![1, 2, 5, 6, 7]
        );
        let err = run(&mut interp, text, "t.tcl").unwrap_err();
        assert_eq!(err.line, 7);
        assert_eq!(err.message, "boom");
        assert_eq!(interp.eval("set b").unwrap().as_str(), "2");
    }

    #[test]
    fn an_uncaught_error_reports_the_whole_stack() {
        let mut interp = Interp::new();
        crate::install_tcl86(&mut interp);
        let text = "proc f {x} {\n  error \"boom $x\"\n}\nproc g {} { f 3 }\ng\n";
        let err = run(&mut interp, text, "t.tcl").unwrap_err();
        assert_eq!(err.message, "boom 3");
        let report = err.report();
        let lines: Vec<&str> = report.lines().collect();
        assert_eq!(lines[0], "Tcl error: boom 3", "{report}");
        assert_eq!(lines[1], "    while executing", "{report}");
        for want in [
            "    (procedure \"f\" line",
            "    (procedure \"g\" line 1)",
            "\"g\"",
        ] {
            assert!(
                lines.iter().any(|l| l.starts_with(want)),
                "{want}: {report}"
            );
        }
        assert_eq!(*lines.last().unwrap(), "    (file \"t.tcl\" line 5)");
        let info = interp.eval("set ::errorInfo").unwrap();
        assert!(info.as_str().starts_with("boom 3\n"), "{info}");
    }

    #[test]
    fn backslash_newline_continues_a_command() {
        let mut interp = Interp::new();
        let cmds = commands(&mut interp, "set a \\\n 5\nset c 1\n");
        assert_eq!(cmds.len(), 2);
        assert_eq!(cmds[1].0, 3);
    }
}
