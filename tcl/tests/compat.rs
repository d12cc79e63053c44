//! Runs the shared Tcl 8.6 compatibility suite (`compat/run_compat.sh`) and this crate's
//! own cases (`tests/compat_cases/`, expected output made with real `tclsh` 8.6) against
//! the `vfleet-tclsh` runner, and asserts that every case passes.

use std::path::Path;
use std::process::Command;

fn run_suite(script: &Path, case_dir: Option<&Path>) -> (usize, usize, String) {
    let bin = env!("CARGO_BIN_EXE_vfleet-tclsh");
    let mut cmd = Command::new("bash");
    cmd.arg(script).arg("-v");
    if let Some(d) = case_dir {
        cmd.arg("-d").arg(d);
    }
    let out = cmd.arg(bin).output().expect("run run_compat.sh");
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let last = text.lines().last().unwrap_or("").to_string();
    let nums: Vec<usize> = last
        .split(|c: char| !c.is_ascii_digit())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect();
    assert_eq!(
        nums.len(),
        2,
        "unexpected summary line {:?}\n{}",
        last,
        text
    );
    (nums[0], nums[1], text)
}

#[test]
fn shared_compat_cases_all_pass() {
    let script = vfleet::shared_or_skip!("compat/run_compat.sh");
    let (pass, fail, text) = run_suite(&script, None);
    assert!(pass > 0, "no cases ran:\n{}", text);
    assert_eq!(fail, 0, "compat failures:\n{}", text);
}

#[test]
fn own_compat_cases_all_pass() {
    let script = vfleet::shared_or_skip!("compat/run_compat.sh");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/compat_cases");
    let (pass, fail, text) = run_suite(&script, Some(&dir));
    assert!(pass > 0, "no cases ran:\n{}", text);
    assert_eq!(fail, 0, "compat failures:\n{}", text);
}
