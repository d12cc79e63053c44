//! The `vfleet` binary: runs a Tcl animation script, or an interactive prompt.

use anyhow::Context;
use clap::Parser;
use std::io::{IsTerminal, Read};
use vfleet_actors::fault::{Fault, FaultKind};
use vfleet_actors::RendererConfig;
use vfleet_tcl::{interrupt, progress, repl, script, Session};

/// VFleet: a parallel volume renderer driven by Tcl scripts.
///
/// Runs SCRIPT, a Tcl script that loads data and a transfer function, turns the model or
/// the camera, renders and saves images (load_data, load_tfun, rotate, render,
/// save_image...), with ARG... in argv; with no script (or after it, with -i) it reads
/// commands at an interactive prompt. At the prompt "help" lists the VFleet commands and
/// "help COMMAND" describes one with its keys, ranges and defaults. --gui serves the
/// original's windows (image, camera, settings, transfer-function editor, slices, log) as
/// a web page. The manual page is vfleet(1).
#[derive(Parser, Debug)]
#[command(name = "vfleet", version)]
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
    /// Start the interactive prompt after the script (with --gui: beside the GUI, on the
    /// same session).
    #[arg(short = 'i')]
    interactive: bool,
    /// Serve the GUI, the original's windows as a web page, and print its URL.
    #[arg(long)]
    gui: bool,
    /// The GUI's port (0: any free port).
    #[arg(long, value_name = "P", default_value_t = 8642, requires = "gui")]
    port: u16,
    /// The address the GUI listens on (only this machine unless told otherwise).
    #[arg(
        long,
        value_name = "ADDR",
        default_value = "127.0.0.1",
        requires = "gui"
    )]
    bind: std::net::IpAddr,
    /// The folder the GUI's file dialogs show; paths from the page stay inside it.
    #[arg(long, value_name = "DIR", default_value = ".", requires = "gui")]
    root: std::path::PathBuf,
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
    // Every ray caster keeps a thread: refuse a tree the machine cannot start (a thread
    // that the kernel refused once panicked deep in the actor system).
    if cli.workers > 1 {
        let limit = vfleet_actors::limits::max_ray_casters(cli.threads);
        if cli.workers > limit.max {
            eprintln!(
                "vfleet: -n {}: this machine can run at most {} ray casters, one thread each ({})",
                cli.workers, limit.max, limit.reason
            );
            std::process::exit(2);
        }
    }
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
    if cli.gui {
        return run_gui(cli);
    }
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
    let mut status = run_scripts(&mut interp, &cli, &mut |_, _, _| {})?;
    let tty = std::io::stdin().is_terminal();
    if (script_path.is_none() && tty) || cli.interactive {
        repl::run(&mut interp).context("the interactive prompt failed")?;
    } else if script_path.is_none() {
        let mut bytes = Vec::new();
        std::io::stdin()
            .read_to_end(&mut bytes)
            .context("cannot read the script from stdin")?;
        let text = tcl86::io::decode_system(&bytes);
        if let Err(e) = script::run(&mut interp, &text, "stdin") {
            vfleet_tcl::progress::settle_log();
            eprintln!("{}", e.report());
            status = 1;
        }
    }
    Ok(status)
}

/// `vfleet --gui`: the GUI server beside the session, the script (if any) run first with
/// its commands shown in the pages, then the interpreter serves the pages (and the REPL
/// with `-i`) until Quit, the end of the REPL, or Ctrl-C while idle.
fn run_gui(cli: Cli) -> anyhow::Result<i32> {
    use std::sync::Arc;
    use vfleet_tcl::gui_host::{GuiHost, RemoteInterp};
    let hub = Arc::new(vfleet_gui::Hub::new());
    // Every log line goes to the pages, and to stderr unless -q.
    let (log_tx, log_rx) = crossbeam_channel::unbounded::<String>();
    {
        let hub = hub.clone();
        let print = !cli.quiet;
        std::thread::Builder::new()
            .name("vfleet-gui-log".into())
            .spawn(move || {
                for line in log_rx.iter() {
                    hub.log(&line);
                    if print {
                        progress::print_line(&line);
                    }
                }
            })
            .context("cannot start the log thread")?;
    }
    let session = Session::new(RendererConfig {
        threads: cli.threads,
        quiet: true,
        log_tap: Some(log_tx),
        procs: cli.workers,
        fault: fault_from_env(),
    })
    .context("cannot start the renderer")?;
    let (mut interp, ctx) = vfleet_tcl::interpreter_with_context(session);
    interrupt::install();
    let (req_tx, req_rx) = crossbeam_channel::unbounded();
    let server = vfleet_gui::start(
        vfleet_gui::GuiConfig {
            bind: cli.bind,
            port: cli.port,
            root: cli.root.clone(),
        },
        hub.clone(),
        req_tx.clone(),
        Arc::new(interrupt::abort),
    )
    .with_context(|| {
        format!(
            "cannot serve the GUI on {}:{} (another program may hold the port; --port 0 takes any free one)",
            cli.bind, cli.port
        )
    })?;
    let root = std::path::absolute(&cli.root).unwrap_or(cli.root.clone());
    let mut host = GuiHost::new(hub, &mut interp, ctx, &root.canonicalize().unwrap_or(root));
    host.publish(&mut interp);
    {
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        let _ = writeln!(out, "{}", server.url);
        let _ = out.flush();
    }
    if !cli.quiet {
        eprintln!(
            "vfleet: open the URL above in a browser; from another machine: ssh -L {port}:127.0.0.1:{port} THIS_HOST, then the same URL",
            port = server.addr.port()
        );
    }
    // As without the GUI, each command shown in the pages.
    let status = run_scripts(&mut interp, &cli, &mut |interp, cmd, step| {
        host.script_step(interp, cmd, step)
    })?;
    let repl_thread = if cli.interactive {
        let mut remote = RemoteInterp::new(req_tx.clone());
        Some(
            std::thread::Builder::new()
                .name("vfleet-repl".into())
                .spawn(move || {
                    let r = repl::run(&mut remote);
                    remote.quit();
                    r
                })
                .context("cannot start the prompt")?,
        )
    } else {
        None
    };
    drop(req_tx);
    host.serve(&mut interp, &req_rx, !cli.interactive);
    if let Some(t) = repl_thread {
        if let Ok(Err(e)) = t.join() {
            eprintln!("vfleet: the interactive prompt failed: {e}");
        }
    }
    interp.context::<Session>(ctx).shutdown();
    server.stop();
    Ok(status)
}

/// Runs `-s PRELUDE`, then SCRIPT, with `argv0` the script's name and `argv` the words
/// after it (with `-s` alone, `argv0` is the prelude's name); each file read as tclsh
/// reads it (UTF-8, any byte that is not UTF-8 as Latin-1), `observer` told of each
/// top-level command. An error prints tclsh's message and ends the run (the script may
/// rely on the prelude): the exit status, 0 or 1.
fn run_scripts(
    interp: &mut molt::Interp,
    cli: &Cli,
    observer: &mut dyn FnMut(&mut molt::Interp, &str, script::Step<'_>),
) -> anyhow::Result<i32> {
    set_argv(
        interp,
        cli,
        cli.script.as_deref().or(cli.startup.as_deref()),
    );
    for path in [cli.startup.as_deref(), cli.script.as_deref()]
        .into_iter()
        .flatten()
    {
        let text = tcl86::io::read_script_file(path)
            .with_context(|| format!("cannot read script {path}"))?;
        if let Err(e) = script::run_observed(interp, &text, path, observer) {
            vfleet_tcl::progress::settle_log();
            eprintln!("{}", e.report());
            return Ok(1);
        }
    }
    Ok(0)
}

/// Sets `argv0`, `argc` and `argv` as tclsh does.
fn set_argv(interp: &mut molt::Interp, cli: &Cli, script: Option<&str>) {
    let argv0 = script.unwrap_or("vfleet");
    let _ = interp.set_scalar("argv0", molt::types::Value::from(argv0));
    let argv: Vec<molt::types::Value> = cli
        .args
        .iter()
        .map(|a| molt::types::Value::from(a.as_str()))
        .collect();
    let _ = interp.set_scalar("argc", molt::types::Value::from(argv.len() as i64));
    let _ = interp.set_scalar("argv", molt::types::Value::from(argv));
}
