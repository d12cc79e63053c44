//! `vfleet-tclsh`: a minimal `tclsh` look-alike for testing the Tcl 8.6 library (`tcl86`).
//! Usage: `vfleet-tclsh script.tcl ?arg ...?`.

use molt::Interp;

fn main() {
    // Deep Tcl recursion needs a deep Rust stack.
    let child = std::thread::Builder::new()
        .stack_size(512 << 20)
        .spawn(run)
        .expect("spawn interpreter thread");
    let code = child.join().unwrap_or(1);
    std::process::exit(code);
}

/// The program described for `--help` and `--version` (its command line is tclsh's: the
/// script, then the script's arguments).
fn command() -> clap::Command {
    clap::Command::new("vfleet-tclsh")
        .version(env!("CARGO_PKG_VERSION"))
        .about(
            "Runs a Tcl script with VFleet's Tcl 8.6 library and no VFleet commands (a tclsh \
             look-alike for testing)",
        )
        .override_usage("vfleet-tclsh script.tcl ?arg ...?")
        .arg(vfleet::cli::operand("script.tcl", "The script to run"))
        .arg(vfleet::cli::operand(
            "arg",
            "The script's arguments, in argv (argv0 is the script, argc their number)",
        ))
}

fn run() -> i32 {
    let args: Vec<String> = std::env::args().collect();
    if vfleet::cli::help_or_version(command(), &args[1..]) {
        return 0;
    }
    let mut interp = Interp::new();
    vfleet_tcl::install_tcl86(&mut interp);
    let Some(script) = args.get(1) else {
        eprintln!("usage: vfleet-tclsh script.tcl ?arg ...?");
        return 2;
    };
    tcl86::run_script_file(&mut interp, script, &args[2..])
}
