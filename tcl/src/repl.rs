//! The interactive prompt: line editing and history (rustyline), multi-line input
//! completed by Tcl's completeness rule, results and errors shown as tclsh shows them.

use molt::Interp;
use rustyline::error::ReadlineError;

/// Runs the prompt until end of input or `quit_vfleet`.
pub fn run(interp: &mut Interp) -> rustyline::Result<()> {
    let mut rl = rustyline::DefaultEditor::new()?;
    let mut pending = String::new();
    loop {
        let prompt = if pending.is_empty() { "vfleet> " } else { "> " };
        match rl.readline(prompt) {
            Ok(line) => {
                pending.push_str(&line);
                pending.push('\n');
                if !interp.complete(&pending) {
                    continue;
                }
                let cmd = std::mem::take(&mut pending);
                if cmd.trim().is_empty() {
                    continue;
                }
                let _ = rl.add_history_entry(cmd.trim_end());
                match interp.eval(&cmd) {
                    Ok(v) if !v.as_str().is_empty() => println!("{}", v.as_str()),
                    Ok(_) => {}
                    Err(e) => eprintln!("{}", e.value().as_str()),
                }
            }
            Err(ReadlineError::Interrupted) => {
                if pending.is_empty() {
                    return Ok(());
                }
                pending.clear();
            }
            Err(ReadlineError::Eof) => return Ok(()),
            Err(e) => return Err(e),
        }
    }
}
