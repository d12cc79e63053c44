//! The interactive prompt, driven through a pseudo-terminal (rexpect) as a user would:
//! a multi-line `proc`, history recall with the up arrow, tab completion, an error, a
//! long render with its progress spinner interrupted by Ctrl-C, and two Ctrl-C in a row
//! at the prompt to leave. The history file lands in `$XDG_DATA_HOME/vfleet/history`.
//!
//! Only output is waited for (with generous bounds); nothing is timed.

mod common;

use rexpect::session::{spawn_command, PtySession};
use std::path::Path;
use std::process::Command;

/// How long any one expected output may take (the machine may be busy).
const PATIENCE_MS: u64 = 180_000;

/// `vfleet ARGS` on a fresh pseudo-terminal, with its history under `data_home` (also its
/// `$HOME`).
fn spawn_repl(dir: &Path, data_home: &Path, args: &[&str]) -> PtySession {
    let mut cmd = Command::new(common::vfleet_bin());
    cmd.args(args)
        .current_dir(dir)
        .env("XDG_DATA_HOME", data_home)
        .env("HOME", data_home)
        .env("TERM", "xterm")
        .env_remove("NO_COLOR");
    spawn_command(cmd, Some(PATIENCE_MS)).expect("cannot start vfleet on a pty")
}

/// The main prompt.
const PROMPT: &str = "vfleet> ";

/// Types `line` and Enter, as a user does.
fn enter(p: &mut PtySession, line: &str) {
    p.send_line(line).expect("cannot write to the pty");
}

/// Types `keys` (no Enter added) and sends them at once.
fn keys(p: &mut PtySession, keys: &str) {
    p.send(keys).expect("cannot write to the pty");
    p.flush().expect("cannot write to the pty");
}

/// Types `line`, waits for `output` (if any) and then for the next main prompt; returns
/// what was shown meanwhile.
fn command(p: &mut PtySession, line: &str, output: Option<&str>) -> String {
    enter(p, line);
    let mut shown = String::new();
    if let Some(text) = output {
        shown.push_str(&expect(p, text));
    }
    shown + &expect(p, PROMPT)
}

/// Waits for `text` in the output (the echo of typed input counts too, so the tests wait
/// for strings the input does not contain).
/// Returns the output up to and including `text`.
fn expect(p: &mut PtySession, text: &str) -> String {
    match p.exp_string(text) {
        Ok(before) => before + text,
        Err(e) => panic!("no {text:?} from the REPL: {e}"),
    }
}

#[test]
fn prompt_edits_recalls_completes_reports_and_leaves() {
    let dir = tempfile::tempdir().unwrap();
    let home = tempfile::tempdir().unwrap();
    let mut p = spawn_repl(dir.path(), home.path(), &["-q"]);
    expect(&mut p, PROMPT);

    // A procedure typed over three lines: the continuation prompt, then its result.
    enter(&mut p, "proc sq {n} {");
    expect(&mut p, "> ");
    enter(&mut p, "  return [expr {$n * $n}]");
    expect(&mut p, "> ");
    command(&mut p, "}", None);
    command(&mut p, "sq 12", Some("144"));

    // History: the up arrow brings `incr x` back.
    command(&mut p, "set x 41", None);
    command(&mut p, "incr x", Some("42"));
    keys(&mut p, "\x1b[A");
    keys(&mut p, "\r");
    expect(&mut p, "43");
    expect(&mut p, PROMPT);

    // Completion: `help rota<Tab>` becomes `help rotate`, whose usage then shows.
    keys(&mut p, "help rota");
    keys(&mut p, "\t");
    keys(&mut p, "\r");
    expect(&mut p, "angle axis_x axis_y axis_z");
    expect(&mut p, PROMPT);
    // And a subcommand after `camera`: `camera set_hi<Tab>` completes to set_hither_yon,
    // whose usage then shows in the `wrong # args` message.
    keys(&mut p, "camera set_hi");
    keys(&mut p, "\t");
    keys(&mut p, " 1\r");
    expect(&mut p, "should be \"camera set_hither_yon hither yon\"");
    expect(&mut p, PROMPT);

    // An error is reported as tclsh reports it, and the prompt carries on.
    command(
        &mut p,
        "nosuchcmd 1",
        Some("invalid command name \"nosuchcmd\""),
    );
    command(
        &mut p,
        "puts [string toupper carried_on]",
        Some("CARRIED_ON"),
    );

    // Ctrl-C with half a command typed drops it; the next Ctrl-C on the empty prompt only
    // says how to leave; a third one (the second in a row on an empty prompt) leaves.
    keys(&mut p, "puts never");
    p.send_control('c').unwrap();
    expect(&mut p, PROMPT);
    command(
        &mut p,
        "puts [string toupper still_here]",
        Some("STILL_HERE"),
    );
    p.send_control('c').unwrap();
    expect(&mut p, "Ctrl-C again");
    expect(&mut p, PROMPT);
    p.send_control('c').unwrap();
    p.exp_eof()
        .expect("the REPL did not leave on the second Ctrl-C");
    let status = p.process.wait().unwrap();
    assert!(
        matches!(status, rexpect::process::wait::WaitStatus::Exited(_, 0)),
        "{status:?}"
    );

    let history = std::fs::read_to_string(home.path().join("vfleet").join("history"))
        .expect("no history file");
    assert!(history.contains("incr x"), "{history}");
    assert!(history.contains("sq 12"), "{history}");
    assert!(!history.contains("puts never"), "{history}");
}

/// Tab twice lists the candidates; file names complete after the commands that take
/// files; `history` lists what was entered, as tclsh lists it.
#[test]
fn tab_lists_candidates_completes_file_names_and_history_lists() {
    let dir = tempfile::tempdir().unwrap();
    let home = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("scene_script.tcl"),
        "puts [string toupper sourced_ok]\n",
    )
    .unwrap();
    let mut p = spawn_repl(dir.path(), home.path(), &["-q"]);
    expect(&mut p, PROMPT);

    // `camera set_` has several candidates: the second Tab lists them, the line stays.
    keys(&mut p, "camera set_");
    keys(&mut p, "\t\t");
    expect(&mut p, "set_fovea");
    expect(&mut p, "set_hither_yon");
    keys(&mut p, "hi\t 1\r");
    expect(&mut p, "should be \"camera set_hither_yon hither yon\"");
    expect(&mut p, PROMPT);

    // A file name after `source`.
    keys(&mut p, "source scene_s");
    keys(&mut p, "\t");
    keys(&mut p, "\r");
    expect(&mut p, "SOURCED_OK");
    expect(&mut p, PROMPT);

    // `history`: the events of this session, numbered, `history` itself the last.
    command(&mut p, "set h 1", None);
    let shown = command(&mut p, "history", Some("     4  history"));
    assert!(shown.contains("     3  set h 1"), "{shown}");
    assert!(shown.contains("     2  source scene_script.tcl"), "{shown}");
    enter(&mut p, "exit");
    p.exp_eof().expect("exit did not end the REPL");
}

/// `~` stands for `$HOME` in the file names the commands take, and completes there.
#[test]
fn a_tilde_in_a_file_name_is_the_home_folder() {
    let dir = tempfile::tempdir().unwrap();
    let home = tempfile::tempdir().unwrap();
    std::fs::write(
        home.path().join("home_script.tcl"),
        "puts [string toupper from_home]\n",
    )
    .unwrap();
    let tfn = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    std::fs::copy(tfn, home.path().join("tf.tfn")).unwrap();
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(8, vfleet::demo::Kind::Mixed),
        &home.path().join("v.h5"),
    )
    .unwrap();
    let mut p = spawn_repl(dir.path(), home.path(), &["-q"]);
    expect(&mut p, PROMPT);
    keys(&mut p, "source ~/home_sc");
    keys(&mut p, "\t");
    keys(&mut p, "\r");
    expect(&mut p, "FROM_HOME");
    expect(&mut p, PROMPT);
    command(
        &mut p,
        "load_data ~/v.h5; load_tfun ~/tf.tfn; save_tfun ~/copy.tfn; camera save_list ~/cams.txt; puts [string toupper saved]",
        Some("SAVED"),
    );
    enter(&mut p, "exit");
    p.exp_eof().expect("exit did not end the REPL");
    assert!(home.path().join("copy.tfn").is_file());
    assert!(home.path().join("cams.txt").is_file());
}

/// A log line that arrives while the prompt waits (here from a page of `--gui -i`) is
/// printed above the prompt, and the prompt is drawn again with what was typed.
#[test]
fn log_lines_print_above_the_prompt_which_redraws() {
    let dir = tempfile::tempdir().unwrap();
    let home = tempfile::tempdir().unwrap();
    let tfn = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    std::fs::copy(tfn, dir.path().join("v.tfn")).unwrap();
    let mut p = spawn_repl(
        dir.path(),
        home.path(),
        &["--gui", "--port", "0", "--root", ".", "-i"],
    );
    let (_, url) = p
        .exp_regex(r"http://127\.0\.0\.1:[0-9]+/\?token=[0-9a-f]{32}")
        .expect("no URL shown");
    expect(&mut p, PROMPT);
    keys(&mut p, "set half");
    expect(&mut p, "set half");
    let (base, token) = url.split_once("/?token=").unwrap();
    // No volume yet: the load fails and the log says so, while the prompt waits.
    let reply = ureq::post(&format!("{base}/api/tcl"))
        .set("X-VFleet-Token", token)
        .send_string(r#"{"script": "load_tfun v.tfn", "source": "console"}"#)
        .expect("POST /api/tcl")
        .into_string()
        .unwrap();
    assert!(reply.contains("no data volume loaded"), "{reply}");
    let shown = expect(&mut p, "Tfun load of v.tfn failed!");
    // The line was not appended to the prompt's line: the row was cleared first.
    assert!(!shown.contains("set halfDatavol"), "{shown:?}");
    // The prompt comes back below the line, with the typed text.
    expect(&mut p, &format!("{PROMPT}set half"));
    keys(&mut p, "way 1\r");
    expect(&mut p, "way 1");
    command(&mut p, "puts V=[expr {$halfway + 41}]", Some("V=42"));
    enter(&mut p, "exit");
    p.exp_eof().expect("exit did not end the REPL");
}

/// Lines typed while a command runs, and several lines sent at once, are all read in
/// turn, as tclsh reads them.
#[test]
fn input_typed_ahead_is_kept() {
    let dir = tempfile::tempdir().unwrap();
    let home = tempfile::tempdir().unwrap();
    let mut p = spawn_repl(dir.path(), home.path(), &["-q"]);
    expect(&mut p, PROMPT);
    enter(&mut p, "after 1000; puts [string toupper first]");
    std::thread::sleep(std::time::Duration::from_millis(300));
    keys(
        &mut p,
        "puts [string toupper second]\rputs [string toupper third]\r",
    );
    expect(&mut p, "FIRST");
    expect(&mut p, "SECOND");
    expect(&mut p, "THIRD");
    expect(&mut p, PROMPT);
    keys(&mut p, "set a 1\rputs [string toupper burst]\r");
    expect(&mut p, "BURST");
    enter(&mut p, "exit");
    p.exp_eof().expect("exit did not end the REPL");
}

/// Ctrl-C while plain Tcl runs at the prompt (`while 1 {incr n}`) stops it at its next
/// command, as tclsh stops; the prompt carries on with the variables as they were, and
/// that Ctrl-C does not count towards leaving.
#[test]
fn ctrl_c_stops_a_tcl_loop_at_the_prompt() {
    let dir = tempfile::tempdir().unwrap();
    let home = tempfile::tempdir().unwrap();
    let mut p = spawn_repl(dir.path(), home.path(), &["-q"]);
    expect(&mut p, PROMPT);
    command(&mut p, "set n 0", None);
    enter(&mut p, "while 1 {incr n}");
    // The loop is running once the typed line has been echoed and taken; give it time.
    expect(&mut p, "while 1 {incr n}");
    std::thread::sleep(std::time::Duration::from_millis(500));
    p.send_control('c').unwrap();
    expect(&mut p, "script aborted");
    expect(&mut p, PROMPT);
    command(
        &mut p,
        "puts [expr {$n > 0 ? \"COUNTED\" : \"none\"}]",
        Some("COUNTED"),
    );
    p.send_control('c').unwrap();
    expect(&mut p, "Ctrl-C again");
    expect(&mut p, PROMPT);
    enter(&mut p, "exit 4");
    p.exp_eof().expect("exit did not end the REPL");
    let status = p.process.wait().unwrap();
    assert!(
        matches!(status, rexpect::process::wait::WaitStatus::Exited(_, 4)),
        "{status:?}"
    );
}

#[test]
fn ctrl_c_during_a_render_aborts_it_and_keeps_the_prompt() {
    let dir = tempfile::tempdir().unwrap();
    let home = tempfile::tempdir().unwrap();
    let vol = dir.path().join("v.h5");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(64, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    let tfn = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    // Not quiet: on a terminal the log lines go through the progress module's printer
    // (above the prompt, or above the spinner).
    let mut p = spawn_repl(dir.path(), home.path(), &["-T", "1"]);
    expect(&mut p, PROMPT);
    // The log lines come asynchronously (before or after the next prompt), so they are
    // looked for in all that was shown up to the spinner.
    let mut shown = command(&mut p, &format!("load_data {}", vol.display()), None);
    shown += &command(&mut p, &format!("load_tfun {}", tfn.display()), None);
    shown += &command(&mut p, "resize_image 6000 6000", None);
    // Renders until interrupted; each long render shows the spinner after a second.
    enter(&mut p, "while 1 { render }");
    shown.push_str(&expect(&mut p, "rendering 6000x6000"));
    assert!(shown.contains("Dataset v.h5 loaded"), "{shown}");
    p.send_control('c').unwrap();
    // Most likely the running render is aborted; should the Ctrl-C fall between two
    // renders, the next `render` stops the loop instead. Either way the loop ends.
    if let Err(e) = p.exp_regex("(render|script) aborted") {
        panic!("Ctrl-C did not stop the render: {e}");
    }
    expect(&mut p, PROMPT);
    command(&mut p, "puts [string toupper alive]", Some("ALIVE"));
    // The Ctrl-C that aborted the render does not count towards leaving.
    p.send_control('c').unwrap();
    expect(&mut p, "Ctrl-C again");
    expect(&mut p, PROMPT);
    enter(&mut p, "exit 3");
    p.exp_eof().expect("exit did not end the REPL");
    let status = p.process.wait().unwrap();
    assert!(
        matches!(status, rexpect::process::wait::WaitStatus::Exited(_, 3)),
        "{status:?}"
    );
}
