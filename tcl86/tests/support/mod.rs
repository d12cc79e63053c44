//! Shared support of the tcl86 integration tests: the test binary doubles as a `tclsh`
//! look-alike. Run with `--tcl86-run script.tcl ?arg ...?`, it evaluates the script with
//! the library installed (as `tclsh` would) and exits; the tests hand that command line to
//! case runners.

#![allow(dead_code)]

use molt::Interp;
use std::path::PathBuf;

/// The argument that turns a test binary into the script runner.
pub const RUN_FLAG: &str = "--tcl86-run";

/// If the process was started as the script runner, runs the script and exits.
pub fn run_script_if_asked() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) != Some(RUN_FLAG) {
        return;
    }
    let rest = args[2..].to_vec();
    // Deep Tcl recursion needs a deep Rust stack.
    let child = std::thread::Builder::new()
        .stack_size(512 << 20)
        .spawn(move || run_script(&rest))
        .expect("spawn interpreter thread");
    let code = child.join().unwrap_or(1);
    std::process::exit(code);
}

/// Runs `args[0]` with arguments `args[1..]` as tclsh does; returns the exit status.
fn run_script(args: &[String]) -> i32 {
    let Some(script) = args.first() else {
        eprintln!("usage: {RUN_FLAG} script.tcl ?arg ...?");
        return 2;
    };
    let mut interp = Interp::new();
    tcl86::install(&mut interp);
    tcl86::run_script_file(&mut interp, script, &args[1..])
}

/// The shell command line that runs a script through this library (the script's path is
/// appended).
pub fn runner_command() -> String {
    let exe = std::env::current_exe().expect("current exe");
    format!("'{}' {RUN_FLAG}", exe.display())
}

/// The directory of this crate.
pub fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shared compatibility suite (`compat/` of the project's shared folder:
/// `$VFLEET_SHARED/compat`, else `../../shared/compat` from this crate), if present.
pub fn shared_compat_dir() -> Option<PathBuf> {
    let base = match std::env::var_os("VFLEET_SHARED") {
        Some(d) => PathBuf::from(d),
        None => crate_dir().join("..").join("..").join("shared"),
    };
    let dir = base.join("compat");
    dir.join("run_compat.sh").exists().then_some(dir)
}

/// Whether a missing shared suite must fail (`VFLEET_REQUIRE_SHARED=1`).
pub fn shared_required() -> bool {
    std::env::var("VFLEET_REQUIRE_SHARED").is_ok_and(|v| v == "1")
}

/// A tiny test list for `harness = false` tests: runs each named check, prints
/// `test NAME ... ok|FAILED`, and exits non-zero if any failed (a check fails by
/// panicking).
pub fn run_checks(checks: &[(&str, fn())]) {
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let mut failed = Vec::new();
    let mut ran = 0;
    for (name, f) in checks {
        if !filter.is_empty() && !filter.iter().any(|p| name.contains(p.as_str())) {
            continue;
        }
        ran += 1;
        match std::panic::catch_unwind(f) {
            Ok(()) => println!("test {name} ... ok"),
            Err(_) => {
                println!("test {name} ... FAILED");
                failed.push(*name);
            }
        }
    }
    println!(
        "\ntest result: {}. {} passed; {} failed",
        if failed.is_empty() { "ok" } else { "FAILED" },
        ran - failed.len(),
        failed.len()
    );
    if !failed.is_empty() {
        std::process::exit(101);
    }
}
