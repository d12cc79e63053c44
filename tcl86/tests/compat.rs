//! Runs the shared Tcl 8.6 compatibility suite (`compat/run_compat.sh` of the project's
//! shared folder, its `cases/` and its deeper `more/`) and this crate's own cases (`tests/compat_cases/`, expected output made
//! with real `tclsh` 8.6) through the library, and asserts that every case passes. The
//! test binary is its own script runner (see `support`).

mod support;

use std::path::Path;
use std::process::Command;

fn run_suite(script: &Path, case_dir: Option<&Path>) -> (usize, usize, String) {
    let mut cmd = Command::new("bash");
    cmd.arg(script).arg("-v");
    if let Some(d) = case_dir {
        cmd.arg("-d").arg(d);
    }
    let out = cmd
        .arg(support::runner_command())
        .output()
        .expect("run run_compat.sh");
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let last = text.lines().last().unwrap_or("").to_string();
    let nums: Vec<usize> = last
        .split(|c: char| !c.is_ascii_digit())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect();
    assert_eq!(nums.len(), 2, "unexpected summary line {last:?}\n{text}");
    (nums[0], nums[1], text)
}

fn suite_script() -> Option<std::path::PathBuf> {
    match support::shared_compat_dir() {
        Some(d) => Some(d.join("run_compat.sh")),
        None if support::shared_required() => {
            panic!("VFLEET_REQUIRE_SHARED=1 but the shared compat suite is missing")
        }
        None => {
            eprintln!("note: skipping: shared compat/run_compat.sh not found (set VFLEET_SHARED)");
            None
        }
    }
}

fn shared_compat_cases_all_pass() {
    let Some(script) = suite_script() else { return };
    let (pass, fail, text) = run_suite(&script, None);
    assert!(pass > 0, "no cases ran:\n{text}");
    assert_eq!(fail, 0, "compat failures:\n{text}");
}

/// The deeper cases of the shared suite (`compat/more/`: dicts, namespaces, coroutines,
/// `clock`, more list and string options).
fn shared_more_cases_all_pass() {
    let Some(script) = suite_script() else { return };
    let more = script.with_file_name("more");
    let (pass, fail, text) = run_suite(&script, Some(&more));
    assert!(pass > 0, "no cases ran:\n{text}");
    assert_eq!(fail, 0, "compat failures:\n{text}");
}

fn own_compat_cases_all_pass() {
    let Some(script) = suite_script() else { return };
    let dir = support::crate_dir().join("tests/compat_cases");
    let (pass, fail, text) = run_suite(&script, Some(&dir));
    assert!(pass > 0, "no cases ran:\n{text}");
    assert_eq!(fail, 0, "compat failures:\n{text}");
}

fn main() {
    support::run_script_if_asked();
    support::run_checks(&[
        ("shared_compat_cases_all_pass", shared_compat_cases_all_pass),
        ("shared_more_cases_all_pass", shared_more_cases_all_pass),
        ("own_compat_cases_all_pass", own_compat_cases_all_pass),
    ]);
}
