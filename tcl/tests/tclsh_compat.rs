//! The `vfleet-tclsh` runner (the `tcl86` library under VFleet's host set-up) passes the
//! shared Tcl 8.6 compatibility suite (`compat/run_compat.sh`, its `cases/`). The suite
//! and this crate's own cases also run against the library alone in `tcl86/tests/`.

use std::process::Command;

#[test]
fn shared_compat_cases_all_pass_through_vfleet_tclsh() {
    let script = vfleet::shared_or_skip!("compat/run_compat.sh");
    let bin = env!("CARGO_BIN_EXE_vfleet-tclsh");
    let out = Command::new("bash")
        .arg(&script)
        .arg("-v")
        .arg(bin)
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
    assert!(nums[0] > 0, "no cases ran:\n{text}");
    assert_eq!(nums[1], 0, "compat failures:\n{text}");
}
