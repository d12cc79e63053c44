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

/// As [`interrupt_when`], also returning all of stderr (the lines before `ready` too).
fn interrupt_collecting(
    dir: &std::path::Path,
    args: &[&str],
    ready: &str,
) -> (std::process::ExitStatus, String, String) {
    let mut child = Command::new(common::vfleet_bin())
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let start = Instant::now();
    let mut all = String::new();
    let mut line = String::new();
    loop {
        line.clear();
        assert!(
            err.read_line(&mut line).unwrap() > 0,
            "vfleet ended before {ready:?}: {all}"
        );
        all += &line;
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
    err.read_to_string(&mut all).unwrap();
    let status = child.wait().unwrap();
    let mut out = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    (status, out, all)
}

/// After `render aborted`, the picture is partial: `save_image` refuses it with an error
/// that says so and names `-partial`, and writes nothing; `save_image FILE -partial`
/// saves it; the log says `render aborted`, never `render complete`, for that frame.
#[test]
fn an_aborted_render_is_marked_and_saved_only_when_asked() {
    let dir = tempfile::tempdir().unwrap();
    let vol = dir.path().join("v.h5");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(64, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    let script = format!(
        "load_data {}\nload_tfun {}\nresize_image 6000 6000\n\
         if {{[catch render msg]}} {{ puts \"caught: $msg\" }}\n\
         puts [catch {{save_image out.png}} msg]:$msg\n\
         puts [catch {{save_image part.png -partial}} msg]:$msg\n\
         puts [catch {{save_image part.png -parshal}} msg]:$msg\n",
        vol.display(),
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../examples/data/vortex.tfn")
            .display()
    );
    std::fs::write(dir.path().join("s.tcl"), script).unwrap();
    let (status, out, err) =
        interrupt_collecting(dir.path(), &["-T", "1", "s.tcl"], "render started");
    assert!(status.success(), "vfleet died: {status:?}\n{err}");
    assert_eq!(
        out,
        "caught: render aborted\n\
         1:cannot save out.png: the last render was aborted and its picture is partial \
         (render again, or save it anyway with \"save_image out.png -partial\")\n\
         0:\n\
         1:bad option \"-parshal\": must be -partial\n"
    );
    assert!(!dir.path().join("out.png").exists());
    assert!(dir.path().join("part.png").exists());
    assert!(err.contains("render aborted: "), "{err}");
    assert!(!err.contains("render complete"), "{err}");
    assert!(
        err.contains("part.png holds a partial picture: its render was aborted"),
        "{err}"
    );
}

/// Ctrl-C stops plain Tcl too, at its next command: a loop of `incr`, an empty loop, and
/// a long `after`, each caught as `script aborted`, after which the script carries on.
#[test]
fn sigint_stops_tcl_loops_and_waits() {
    for body in ["while 1 {incr n}", "while 1 {}", "after 600000"] {
        let dir = tempfile::tempdir().unwrap();
        let script = format!(
            "set n 0\nputs stderr ready\n\
             if {{[catch {{{body}}} msg]}} {{ puts \"caught: $msg\" }}\nputs after\n"
        );
        std::fs::write(dir.path().join("s.tcl"), script).unwrap();
        let start = Instant::now();
        let (status, out) = interrupt_when(dir.path(), &["-q", "s.tcl"], "ready");
        assert!(status.success(), "{body}: vfleet died: {status:?}");
        assert_eq!(out, "caught: script aborted\nafter\n", "{body}");
        assert!(start.elapsed() < Duration::from_secs(60), "{body}");
    }
}
