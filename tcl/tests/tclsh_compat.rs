//! The `vfleet-tclsh` runner (the `tcl86` library under VFleet's host set-up) and the
//! `vfleet` program itself pass the shared Tcl 8.6 compatibility suite
//! (`compat/run_compat.sh`: its `cases/` and the deeper `more/`). The suite and this
//! crate's own cases also run against the library alone in `tcl86/tests/`.

use std::process::Command;

/// Runs `run_compat.sh -v [-d DIR] BIN` and asserts that every case passed.
fn suite_passes(bin: &str, dir: Option<&str>) {
    let script = vfleet::shared_or_skip!("compat/run_compat.sh");
    let mut cmd = Command::new("bash");
    cmd.arg(&script).arg("-v");
    if let Some(d) = dir {
        cmd.arg("-d").arg(script.with_file_name(d));
    }
    let out = cmd.arg(bin).output().expect("run run_compat.sh");
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let last = text.lines().last().unwrap_or("").to_string();
    let nums: Vec<usize> = last
        .split(|c: char| !c.is_ascii_digit())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect();
    assert_eq!(nums.len(), 2, "unexpected summary line {last:?}\n{text}");
    assert!(nums[0] > 0, "no cases ran:\n{text}");
    assert_eq!(nums[1], 0, "compat failures:\n{text}");
}

#[test]
fn shared_compat_cases_all_pass_through_vfleet_tclsh() {
    suite_passes(env!("CARGO_BIN_EXE_vfleet-tclsh"), None);
}

#[test]
fn shared_more_cases_all_pass_through_vfleet_tclsh() {
    suite_passes(env!("CARGO_BIN_EXE_vfleet-tclsh"), Some("more"));
}

#[test]
fn shared_compat_cases_all_pass_through_vfleet() {
    suite_passes(env!("CARGO_BIN_EXE_vfleet"), None);
}

#[test]
fn shared_more_cases_all_pass_through_vfleet() {
    suite_passes(env!("CARGO_BIN_EXE_vfleet"), Some("more"));
}
