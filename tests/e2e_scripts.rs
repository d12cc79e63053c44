//! Animation scripts in the legacy style (`tests/scripts/`) run through `vfleet` against
//! the demo data: `format` for frame names and reports, `expr` braced and unbraced with
//! Tcl's number printing, and list handling. Each script's stdout must be exactly what
//! `tclsh` 8.6 prints for it with the VFleet commands stubbed out
//! (`tests/scripts/vfleet_stubs.tcl`; the `.expected` files were made that way), and the
//! frames it saves must exist. Also: `set_control progress` frame reports go to stderr
//! only when asked for, never to stdout.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use vfleet::demo::{frame_path, write, DemoSpec, Kind};

fn scripts_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/scripts")
}

/// A working directory with `data/vortex.hdf`, `data/series_00N.hdf` (N = 0..3) and
/// `data/vortex.tfn`, and the named scripts copied in.
fn work_dir(scripts: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    std::fs::create_dir(&data).unwrap();
    write(&DemoSpec::cube(12, Kind::Mixed), &data.join("vortex.hdf")).unwrap();
    for t in 0..4 {
        let spec = DemoSpec {
            dims: [12; 3],
            kind: Kind::Mixed,
            frame: t,
        };
        write(&spec, &frame_path(&data.join("series.hdf"), t, 4)).unwrap();
    }
    let tfn = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    std::fs::copy(tfn, data.join("vortex.tfn")).unwrap();
    for s in scripts {
        std::fs::copy(scripts_dir().join(s), dir.path().join(s)).unwrap();
    }
    dir
}

fn expected(script: &str) -> String {
    let name = script.trim_end_matches(".tcl");
    std::fs::read_to_string(scripts_dir().join(format!("{name}.expected"))).unwrap()
}

/// Runs `vfleet -q ARGS` in `dir`; returns (stdout, stderr) after checking it succeeded.
fn run_ok(dir: &Path, args: &[&str]) -> (String, String) {
    let mut all = vec!["-q"];
    all.extend_from_slice(args);
    let out = run_vfleet(dir, &all);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        out.status.success(),
        "vfleet {args:?} failed:\n{stdout}\n{stderr}"
    );
    (stdout, stderr)
}

fn assert_frames(dir: &Path, names: &[String]) {
    for n in names {
        let p = dir.join(n);
        let (_, w, h) = read_rgba(&p);
        assert!(w > 0 && h > 0, "{} is empty", p.display());
    }
}

#[test]
fn orbit_script_formats_names_and_a_report_table() {
    let dir = work_dir(&["orbit.tcl"]);
    let (out, _) = run_ok(dir.path(), &["orbit.tcl"]);
    assert_eq!(out, expected("orbit.tcl"));
    let names: Vec<String> = (0..6).map(|i| format!("orbit_{i:03}.png")).collect();
    assert_frames(dir.path(), &names);
}

#[test]
fn zoom_script_prints_doubles_and_integers_as_tcl_does() {
    let dir = work_dir(&["zoom_report.tcl"]);
    let (out, _) = run_ok(dir.path(), &["zoom_report.tcl"]);
    assert_eq!(out, expected("zoom_report.tcl"));
    let names: Vec<String> = (0..=4).map(|i| format!("zoom{i:02}.png")).collect();
    assert_frames(dir.path(), &names);
}

#[test]
fn time_series_script_handles_its_frame_list() {
    let dir = work_dir(&["timeseries_lists.tcl"]);
    let (out, _) = run_ok(dir.path(), &["timeseries_lists.tcl"]);
    assert_eq!(out, expected("timeseries_lists.tcl"));
    let names: Vec<String> = (0..4).map(|i| format!("ts_{i:03}.png")).collect();
    assert_frames(dir.path(), &names);
}

#[test]
fn frame_progress_only_when_asked_and_only_on_stderr() {
    let dir = work_dir(&["orbit.tcl"]);
    // Not asked: stderr (a pipe here) has no progress at all.
    let (out, err) = run_ok(dir.path(), &["orbit.tcl"]);
    assert_eq!(out, expected("orbit.tcl"));
    assert!(!err.contains("frame"), "unasked progress: {err}");
    assert!(!err.contains("rendering"), "a spinner on a pipe: {err}");

    // Asked, with the number of frames: one report per saved image, on stderr.
    std::fs::write(
        dir.path().join("asked.tcl"),
        "set_control progress 6\nputs stderr \"progress [get_control progress]\"\nsource orbit.tcl\n",
    )
    .unwrap();
    let (out, err) = run_ok(dir.path(), &["asked.tcl"]);
    assert_eq!(out, expected("orbit.tcl"), "progress leaked into stdout");
    let reports: Vec<&str> = err.lines().filter(|l| l.starts_with("frame ")).collect();
    assert_eq!(reports.len(), 6, "{err}");
    assert!(err.starts_with("progress 6\n"), "{err}");
    assert!(reports[0].starts_with("frame 1/6: orbit_000.png"), "{err}");
    assert!(reports[5].starts_with("frame 6/6: orbit_005.png"), "{err}");

    // Asked without a count; then switched off again.
    std::fs::write(
        dir.path().join("count.tcl"),
        "load_data data/vortex.hdf\nload_tfun data/vortex.tfn\nresize_image 8 8\nrender\n\
         set_control progress on\nsave_image a.png\nsave_image b.png\n\
         set_control progress off\nsave_image c.png\nputs [get_control progress]\n\
         puts [catch {set_control progress sometimes} m]:$m\n",
    )
    .unwrap();
    let (out, err) = run_ok(dir.path(), &["count.tcl"]);
    assert_eq!(
        out,
        "0\n1:bad progress \"sometimes\": must be a boolean or a number of frames\n"
    );
    assert_eq!(err, "frame 1: a.png\nframe 2: b.png\n");
}

/// `vfleet -s PRELUDE SCRIPT ARGS…` runs the prelude, then the script with `argv0` the
/// script's name and `argv` the words after it; what the prelude set is there for the
/// script. An error in the prelude ends the run (status 1) before the script.
#[test]
fn startup_script_then_script_with_its_arguments() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("prelude.tcl"),
        "set from_prelude yes\nproc twice {x} {expr {2 * $x}}\nputs \"prelude argv0=$argv0\"\n",
    )
    .unwrap();
    std::fs::write(
        d.join("rotate.tcl"),
        "puts \"script argv0=$argv0 argc=$argc argv=$argv\"\nputs \"$from_prelude [twice 21]\"\n",
    )
    .unwrap();
    let out = run_vfleet(d, &["-q", "-s", "prelude.tcl", "rotate.tcl", "a", "b c"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        "prelude argv0=rotate.tcl\nscript argv0=rotate.tcl argc=2 argv=a {b c}\nyes 42\n"
    );
    // The prelude alone: argv0 is its name.
    let out = run_vfleet(d, &["-q", "-s", "prelude.tcl"]);
    assert!(out.status.success());
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        "prelude argv0=prelude.tcl\n"
    );
    // A failing prelude: the script does not run.
    std::fs::write(d.join("bad.tcl"), "puts before\nerror oops\n").unwrap();
    let out = run_vfleet(d, &["-q", "-s", "bad.tcl", "rotate.tcl", "a"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(String::from_utf8_lossy(&out.stdout), "before\n");
    assert!(String::from_utf8_lossy(&out.stderr).contains("oops"));
}

/// A legacy script with Latin-1 bytes (`360°` with `°` as the byte 0xB0) runs as tclsh
/// runs it: bytes that are not UTF-8 read as Latin-1, valid UTF-8 as UTF-8, whether the
/// script is named on the command line, comes on stdin, or is `source`d (also with
/// `-encoding iso8859-1`).
#[test]
fn latin1_scripts_run_as_tclsh_runs_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let latin1: &[u8] =
        b"# rotate by 360\xb0 in 36 steps\nputs \"360\xb0 [string length \xb0] caf\xc3\xa9\"\n";
    std::fs::write(d.join("legacy.tcl"), latin1).unwrap();
    let want = "360° 1 café\n";
    let out = run_vfleet(d, &["-q", "legacy.tcl"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout), want);
    // Through `source`, and with an explicit Latin-1 encoding (then é is two characters).
    std::fs::write(
        d.join("pure.tcl"),
        b"puts [string length \"\xc3\xa9\xb0\"]\n",
    )
    .unwrap();
    std::fs::write(
        d.join("main.tcl"),
        "source legacy.tcl\nsource -encoding iso8859-1 pure.tcl\nsource pure.tcl\n\
         puts [catch {source -encoding koi9 pure.tcl} m]:$m\n",
    )
    .unwrap();
    let out = run_vfleet(d, &["-q", "main.tcl"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        format!("{want}3\n2\n1:unknown encoding \"koi9\"\n")
    );
    // On stdin.
    use std::io::Write;
    let mut child = std::process::Command::new(vfleet_bin())
        .arg("-q")
        .current_dir(d)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(latin1).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout), want);
}
