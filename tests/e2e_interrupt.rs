//! Ctrl-C (SIGINT) during a render aborts that render — the `Abort` message reaches the
//! ray caster between tiles — and `render` fails with the Tcl error `render aborted`; the
//! script carries on and the program exits normally.

mod common;

use std::io::{BufRead, BufReader, Read};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs `vfleet ARGS` in `dir`, waits until a line of its stderr contains `ready`, sends
/// SIGINT 200 ms later and returns the exit status and stdout.
fn interrupt_when(
    dir: &std::path::Path,
    args: &[&str],
    ready: &str,
) -> (std::process::ExitStatus, String) {
    let mut child = Command::new(common::vfleet_bin())
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let start = Instant::now();
    let mut line = String::new();
    loop {
        line.clear();
        assert!(
            err.read_line(&mut line).unwrap() > 0,
            "vfleet ended before {ready:?}"
        );
        if line.contains(ready) {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no {ready:?} on stderr"
        );
    }
    std::thread::sleep(Duration::from_millis(200));
    // SAFETY: kill(2) on our own child's pid.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
    let status = child.wait().unwrap();
    let mut out = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    (status, out)
}

#[test]
fn sigint_aborts_the_render_not_the_program() {
    let dir = tempfile::tempdir().unwrap();
    let vol = dir.path().join("v.h5");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(64, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    let script = format!(
        "load_data {}\nload_tfun {}\nresize_image 6000 6000\n\
         if {{[catch render msg]}} {{ puts \"caught: $msg\" }} else {{ puts finished }}\nputs after\n",
        vol.display(),
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn").display()
    );
    std::fs::write(dir.path().join("s.tcl"), script).unwrap();
    // The logger says when the render has started.
    let (status, out) = interrupt_when(dir.path(), &["-T", "1", "s.tcl"], "render started");
    assert!(status.success(), "vfleet died: {status:?}");
    assert_eq!(out, "caught: render aborted\nafter\n");
}

#[test]
fn sigint_stops_a_running_script_at_the_next_vfleet_command() {
    let dir = tempfile::tempdir().unwrap();
    let script = "puts stderr ready\nset i 0\n\
                  if {[catch {while 1 { incr i; resize_image 10 10 }} msg]} { puts \"caught: $msg\" }\n\
                  puts after\n";
    std::fs::write(dir.path().join("s.tcl"), script).unwrap();
    let (status, out) = interrupt_when(dir.path(), &["-q", "s.tcl"], "ready");
    assert!(status.success(), "vfleet died: {status:?}");
    assert_eq!(out, "caught: script aborted\nafter\n");
}
