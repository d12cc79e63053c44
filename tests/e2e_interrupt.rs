//! Ctrl-C (SIGINT) during a render aborts that render — the `Abort` message reaches the
//! ray caster between tiles — and `render` fails with the Tcl error `render aborted`; the
//! script carries on and the program exits normally.

mod common;

use std::io::{BufRead, BufReader, Read};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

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
    let mut child = Command::new(common::vfleet_bin())
        .arg("-T")
        .arg("1")
        .arg("s.tcl")
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the render to start (the logger says so on stderr).
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let start = Instant::now();
    let mut line = String::new();
    loop {
        line.clear();
        assert!(
            err.read_line(&mut line).unwrap() > 0,
            "vfleet ended before rendering"
        );
        if line.contains("render started") {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no render started"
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
    let mut child = Command::new(common::vfleet_bin())
        .args(["-q", "s.tcl"])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    err.read_line(&mut line).unwrap();
    assert_eq!(line, "ready\n");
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
    assert!(status.success(), "vfleet died: {status:?}");
    assert_eq!(out, "caught: script aborted\nafter\n");
}
