//! Differential tests: every `tests/differential/*.tcl` script runs through real `tclsh`
//! and through this library, and the two standard outputs must be identical. Add a case
//! by dropping a `.tcl` file in that folder (it runs with the folder as its working
//! directory and `/dev/null` as stdin).
//!
//! When `tclsh` is not installed the cases are skipped with a printed note, unless
//! `VFLEET_REQUIRE_TCLSH=1`, which makes that a failure. `TCLSH` names another `tclsh`.

mod support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The reference interpreter: `$TCLSH`, else `tclsh` on the `PATH`.
fn tclsh() -> Option<String> {
    let name = std::env::var("TCLSH").unwrap_or_else(|_| "tclsh".to_string());
    let found = Command::new("sh")
        .arg("-c")
        .arg(format!("command -v '{name}'"))
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    found.then_some(name)
}

/// The stdout of `sh -c "RUNNER script"` in the case folder.
fn run(runner: &str, script: &Path) -> String {
    let dir = script.parent().expect("case folder");
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("{runner} \"$1\""))
        .arg("differential")
        .arg(script)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("run a case");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn cases() -> Vec<PathBuf> {
    let dir = support::crate_dir().join("tests/differential");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/differential")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "tcl"))
        .collect();
    v.sort();
    v
}

/// The first differing line of two outputs, for the failure message.
fn first_difference(want: &str, got: &str) -> String {
    let (w, g): (Vec<&str>, Vec<&str>) = (want.lines().collect(), got.lines().collect());
    for i in 0..w.len().max(g.len()) {
        if w.get(i) != g.get(i) {
            return format!(
                "line {}:\n  tclsh: {:?}\n  tcl86: {:?}",
                i + 1,
                w.get(i).copied().unwrap_or("<end>"),
                g.get(i).copied().unwrap_or("<end>")
            );
        }
    }
    "(only the final newline differs)".into()
}

fn main() {
    support::run_script_if_asked();
    let Some(tclsh) = tclsh() else {
        if std::env::var("VFLEET_REQUIRE_TCLSH").is_ok_and(|v| v == "1") {
            eprintln!("VFLEET_REQUIRE_TCLSH=1 but tclsh is not installed");
            std::process::exit(101);
        }
        println!("note: skipping the differential cases: tclsh is not installed");
        return;
    };
    let ours = support::runner_command();
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let mut failed = 0;
    let mut ran = 0;
    for case in cases() {
        let name = case.file_stem().unwrap().to_string_lossy().into_owned();
        if !filter.is_empty() && !filter.iter().any(|f| name.contains(f.as_str())) {
            continue;
        }
        ran += 1;
        let want = run(&tclsh, &case);
        let got = run(&ours, &case);
        if want == got && !want.is_empty() {
            println!("test {name} ... ok");
        } else {
            failed += 1;
            println!("test {name} ... FAILED");
            if want.is_empty() {
                println!("  tclsh printed nothing");
            } else {
                println!("  {}", first_difference(&want, &got));
            }
        }
    }
    println!(
        "\ntest result: {}. {} passed; {} failed",
        if failed == 0 { "ok" } else { "FAILED" },
        ran - failed,
        failed
    );
    if failed > 0 {
        std::process::exit(101);
    }
}
