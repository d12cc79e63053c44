//! The `vfleet` binary: runs a Tcl animation script, or an interactive prompt.

use anyhow::Context;
use clap::Parser;
use std::io::{IsTerminal, Read};
use vfleet_actors::fault::{Fault, FaultKind};
use vfleet_actors::RendererConfig;
use vfleet_tcl::{interrupt, progress, repl, script, Session};

/// VFleet: a volume renderer driven by Tcl scripts.
#[derive(Parser, Debug)]
#[command(name = "vfleet", version, about)]
struct Cli {
    /// Number of ray casters (the actor tree of compositors and ray casters, each caster
    /// with its own part of the volume); 0 or absent: local mode, one ray caster.
    #[arg(short = 'n', value_name = "N", default_value_t = 0)]
    workers: usize,
    /// Threads per ray caster (0: all cores).
    #[arg(short = 'T', value_name = "THREADS", default_value_t = 0)]
    threads: usize,
    /// Start-up script.
    #[arg(short = 's', value_name = "SCRIPT")]
    startup: Option<String>,
    /// Quiet: no log lines on stderr.
    #[arg(short = 'q')]
    quiet: bool,
    /// Start the interactive prompt after the script.
    #[arg(short = 'i')]
    interactive: bool,
    /// Script to run, followed by its arguments (`argv`).
    #[arg(value_name = "SCRIPT")]
    script: Option<String>,
    /// Arguments for the script.
    #[arg(
        value_name = "ARG",
        trailing_var_arg = true,
        allow_hyphen_values = true
    )]
    args: Vec<String>,
}

fn main() {
    let cli = Cli::parse();
    // Under mpirun every rank but 0 serves renderers here until rank 0 ends the run.
    #[cfg(feature = "mpi")]
    if let Err(e) = vfleet_actors::mpi::start(cli.quiet) {
        eprintln!("vfleet: {e}");
        std::process::exit(1);
    }
    // Deep Tcl recursion needs a deep Rust stack: the interpreter runs on a thread of its
    // own with 512 MiB of (lazily committed) stack.
    let worker = std::thread::Builder::new()
        .name("tcl".into())
        .stack_size(512 << 20)
        .spawn(move || run(cli));
    let code = match worker.map(|h| h.join()) {
        Ok(Ok(Ok(code))) => code,
        Ok(Ok(Err(e))) => {
            eprintln!("vfleet: {e:#}");
            1
        }
        Ok(Err(_)) => {
            eprintln!("vfleet: internal error (the interpreter thread panicked)");
            70
        }
        Err(e) => {
            eprintln!("vfleet: cannot start the interpreter thread: {e}");
            1
        }
    };
    vfleet_tcl::progress::drain_log();
    vfleet_tcl::exit(code);
}

/// A fault planted in one ray caster, from `VFLEET_FAULT` — for the failure tests only:
/// `panic:LEAF:FRAME` or `hang:LEAF:FRAME:MILLISECONDS` (LEAF as in `raycaster LEAF/N`).
fn fault_from_env() -> Option<Fault> {
    let spec = std::env::var("VFLEET_FAULT").ok()?;
    let parts: Vec<&str> = spec.split(':').collect();
    let num = |i: usize| parts.get(i).and_then(|p| p.parse::<u64>().ok());
    let kind = match (parts.first().copied(), num(3)) {
        (Some("panic"), _) => FaultKind::Panic,
        (Some("hang"), Some(ms)) => FaultKind::Hang(std::time::Duration::from_millis(ms)),
        _ => {
            eprintln!(
                "vfleet: ignoring VFLEET_FAULT={spec}: want panic:LEAF:FRAME or hang:LEAF:FRAME:MS"
            );
            return None;
        }
    };
    Some(Fault {
        leaf: num(1)? as usize,
        frame: num(2)?,
        kind,
    })
}

fn run(cli: Cli) -> anyhow::Result<i32> {
    // On a terminal the log lines go through the progress module, which prints them
    // above a render's spinner instead of through it.
    let tap = if !cli.quiet && std::io::stderr().is_terminal() {
        progress::log_tap()
    } else {
        None
    };
    let session = Session::new(RendererConfig {
        threads: cli.threads,
        quiet: cli.quiet || tap.is_some(),
        log_tap: tap,
        procs: cli.workers,
        fault: fault_from_env(),
    })
    .context("cannot start the renderer")?;
    let mut interp = vfleet_tcl::interpreter(session);
    interrupt::install();

    let script_path = cli.startup.clone().or(cli.script.clone());
    let argv0 = script_path.clone().unwrap_or_else(|| "vfleet".into());
    let _ = interp.set_scalar("argv0", molt::types::Value::from(argv0.as_str()));
    let argv: Vec<molt::types::Value> = cli
        .args
        .iter()
        .map(|a| molt::types::Value::from(a.as_str()))
        .collect();
    let _ = interp.set_scalar("argc", molt::types::Value::from(argv.len() as i64));
    let _ = interp.set_scalar("argv", molt::types::Value::from(argv));

    let mut status = 0;
    if let Some(path) = &script_path {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("cannot read script {path}"))?;
        if let Err(e) = script::run(&mut interp, &text, path) {
            eprintln!(
                "Tcl error: {}\n    (file \"{}\" line {})",
                e.message, e.file, e.line
            );
            status = 1;
        }
    }
    let tty = std::io::stdin().is_terminal();
    if (script_path.is_none() && tty) || cli.interactive {
        repl::run(&mut interp).context("the interactive prompt failed")?;
    } else if script_path.is_none() {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .context("cannot read the script from stdin")?;
        if let Err(e) = script::run(&mut interp, &text, "stdin") {
            eprintln!(
                "Tcl error: {}\n    (file \"{}\" line {})",
                e.message, e.file, e.line
            );
            status = 1;
        }
    }
    Ok(status)
}
