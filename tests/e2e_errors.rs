//! Bad input in scripts gives Tcl errors that name the problem, catchable with `catch`,
//! and the script carries on; an uncaught error ends the run with a non-zero status and
//! the line on stderr.

mod common;

use common::*;

/// Runs `body` inside `catch` and prints the message; returns stdout.
fn caught(dir: &std::path::Path, body: &str) -> String {
    let script = format!("if {{[catch {{{body}}} msg]}} {{ puts \"ERR: $msg\" }} else {{ puts OK }}\nputs carried-on\n");
    let out = run_script(dir, "t.tcl", &script);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        stdout.contains("carried-on"),
        "script did not carry on: {stdout} / {}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

#[test]
fn wrong_arguments_use_tcl_messages() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    assert!(
        caught(d, "rotate 30 x 0 0").contains("ERR: expected floating-point number but got \"x\"")
    );
    assert!(caught(d, "rotate 30")
        .contains("ERR: wrong # args: should be \"rotate angle axis_x axis_y axis_z\""));
    assert!(caught(d, "camera")
        .contains("ERR: wrong # args: should be \"camera subcommand ?arg ...?\""));
    assert!(caught(d, "camera set_from 1 2")
        .contains("ERR: wrong # args: should be \"camera set_from x y z\""));
    assert!(caught(d, "camera bogus 1 2").contains("ERR: bad subcommand \"bogus\""));
    assert!(caught(d, "set_control nonsense 1").contains("ERR: bad key \"nonsense\""));
    assert!(caught(d, "set_control use_light maybe")
        .contains("ERR: expected boolean value but got \"maybe\""));
    assert!(caught(d, "resize_image 10 x").contains("ERR: expected integer but got \"x\""));
}

#[test]
fn missing_inputs_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = caught(d, "load_data no_such_file.hdf");
    assert!(
        out.contains("ERR: Data load failed on no_such_file.hdf"),
        "{out}"
    );
    assert!(caught(d, "render").contains("ERR: cannot render: no data volume loaded"));
    assert!(caught(d, "save_image x.tiff").contains("ERR: No image to save!"));
    assert!(!d.join("x.tiff").exists());
}

#[test]
fn bad_files_and_indices_with_data_loaded() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let vol = d.join("v.h5");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(16, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    std::fs::write(
        d.join("bad.tfn"),
        "3 1 TableTransferFunction\n0\n0: 1 2 3\n",
    )
    .unwrap();
    let load = format!("load_data {}\n", vol.display());
    let run = |body: &str| {
        let script = format!(
            "{load}if {{[catch {{{body}}} msg]}} {{ puts \"ERR: $msg\" }} else {{ puts OK }}\nputs carried-on\n"
        );
        let out = run_script(d, "t.tcl", &script);
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let out = run("load_tfun bad.tfn");
    assert!(
        out.contains("ERR: tfun load failed on bad.tfn") && out.contains("bad.tfn:"),
        "{out}"
    );
    let out = run("replace_data 7 f.hdf");
    assert!(
        out.contains("ERR: replace_data: no data volume 7 to replace (1 loaded)"),
        "{out}"
    );
    let out = run("render");
    assert!(
        out.contains("ERR: cannot render: no transfer function loaded"),
        "{out}"
    );
    assert!(out.contains("carried-on"));
}

#[test]
fn uncaught_error_fails_the_run_with_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_script(
        dir.path(),
        "fail.tcl",
        "puts one\n\nrotate 1 2\nputs never\n",
    );
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("wrong # args") && err.contains("line 3"),
        "{err}"
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout), "one\n");
}

/// Runs `vfleet -q NAME` on `script` in `dir`, killing it after `limit`; returns its
/// stdout and stderr, or panics when it had to be killed (a render that never ended).
fn run_within(
    dir: &std::path::Path,
    name: &str,
    script: &str,
    limit: std::time::Duration,
) -> (String, String) {
    use std::io::Read;
    std::fs::write(dir.join(name), script).unwrap();
    let mut child = std::process::Command::new(vfleet_bin())
        .args(["-q", "-T", "2", name])
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("vfleet {name} did not end within {limit:?}");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let (mut out, mut err) = (String::new(), String::new());
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    (out, err)
}

/// NaN, infinities and numbers beyond `f32` (`1e300`) are refused by every command that
/// would put them into the camera, the orientation or the opacity scale, with an error
/// naming the word; the session is unchanged, and the render after them ends with a
/// picture (a `rotate nan 0 1 0` once made the next render spin for ever).
#[test]
fn non_finite_numbers_are_refused_and_the_render_ends() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let vol = d.join("v.h5");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(16, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    let tfn = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    let cases = [
        ("rotate nan 0 1 0", "nan"),
        ("rotate inf 0 1 0", "inf"),
        ("rotate 1e300 0 1 0", "1e300"),
        ("rotate 30 0 -inf 0", "-inf"),
        ("orient nan 1 0 0", "nan"),
        ("orient 10 0 0 NaN", "NaN"),
        ("camera set_from 0 nan 5", "nan"),
        ("camera set_at 1e39 0 0", "1e39"),
        ("camera set_up 0 inf 0", "inf"),
        ("camera set_fovea nan", "nan"),
        ("camera set_hither_yon 0.1 inf", "inf"),
        ("camera dolly 1e300", "1e300"),
        ("camera twist nan", "nan"),
        ("camera shift nan 0 at", "nan"),
        ("set_control opacity nan", "nan"),
        ("set_control opacity inf", "inf"),
        ("render_preview 8 8 nan 0 1 0", "nan"),
    ];
    let mut script = format!(
        "load_data {}\nload_tfun {}\nresize_image 24 24\n",
        vol.display(),
        tfn.display()
    );
    for (cmd, _) in &cases {
        script += &format!(
            "if {{[catch {{{cmd}}} msg]}} {{ puts \"ERR: $msg\" }} else {{ puts \"OK: {cmd}\" }}\n"
        );
    }
    script += "puts [get_orientation]\nrender\nsave_image out.png\nputs rendered\n";
    let (out, err) = run_within(d, "t.tcl", &script, std::time::Duration::from_secs(120));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), cases.len() + 2, "{out}\n{err}");
    for ((cmd, word), line) in cases.iter().zip(&lines) {
        assert_eq!(
            *line,
            format!("ERR: expected finite floating-point number but got \"{word}\""),
            "{cmd}"
        );
    }
    assert_eq!(lines[cases.len()], "1 0 0 0 1 0 0 0 1");
    assert_eq!(lines[cases.len() + 1], "rendered", "{err}");
    assert!(d.join("out.png").exists());
}

/// `load_tfun` loads a file with a colour value out of range and a misspelled type name
/// as the original did (300 read as 255), and logs a warning for each, with its line and
/// column.
#[test]
fn load_tfun_logs_each_value_it_clamps() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let vol = d.join("v.h5");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(8, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    let rows: Vec<String> = (0..256)
        .map(|i| match i {
            5 => "5: 10 300 0 0".to_string(),
            9 => "9: -2 0 0 0".to_string(),
            _ => format!("{i}: 0 0 0 0"),
        })
        .collect();
    let text = format!("3 1 TableTransferFuntion\n0\n{}\n", rows.join("\n"));
    std::fs::write(d.join("odd.tfn"), text).unwrap();
    std::fs::write(
        d.join("t.tcl"),
        format!(
            "load_data {}\nload_tfun odd.tfn\nputs [lindex [split [tfun get] \\n] 7]\n",
            vol.display()
        ),
    )
    .unwrap();
    let out = run_vfleet(d, &["t.tcl"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert_eq!(String::from_utf8_lossy(&out.stdout), "5: 10 255 0 0 \n");
    for want in [
        "Tfun odd.tfn:1:5: warning: type code 3 is TableTransferFunction, but the type name is \"TableTransferFuntion\"",
        "Tfun odd.tfn:8:7: warning: the green value of Table row 5 is 300, outside 0..=255 (read as 255)",
        "Tfun odd.tfn:12:4: warning: the red value of Table row 9 is -2, outside 0..=255 (read as 254)",
        "Tfun odd.tfn loaded",
    ] {
        assert!(err.contains(want), "no {want:?} in:\n{err}");
    }
}

/// An uncaught error inside procedures prints the whole stack on stderr as tclsh does
/// (the message, each procedure and call, the script's line), and the run fails.
#[test]
fn an_uncaught_error_in_a_proc_prints_the_stack() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_script(
        dir.path(),
        "stack.tcl",
        "proc inner {x} {\n  error \"boom $x\"\n}\nproc outer {} { inner 3 }\nouter\n",
    );
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let at = err
        .find("Tcl error: boom 3")
        .unwrap_or_else(|| panic!("{err}"));
    let stack: Vec<&str> = err[at..].lines().collect();
    assert_eq!(stack[1], "    while executing", "{err}");
    for want in [
        "    (procedure \"inner\" line",
        // As tclsh quotes it: the body `{ inner 3 }` ends with a blank.
        "\"inner 3 \"",
        "    (procedure \"outer\" line 1)",
        "\"outer\"",
        "    (file \"stack.tcl\" line 5)",
    ] {
        assert!(
            stack.iter().any(|l| l.starts_with(want)),
            "no {want:?} in:\n{err}"
        );
    }
}

/// A file with two volumes loads the first, as the original did, and the log says so;
/// the log lines of the commands before a failing one are printed before its error.
#[test]
fn a_file_with_two_volumes_says_which_it_loads() {
    let p = vfleet::shared_or_skip!("legacy/hdf4-fixtures/two_volumes_12cubed.hdf");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("t.tcl"),
        format!("load_data {}\ndata_info 7\n", p.display()),
    )
    .unwrap();
    for _ in 0..3 {
        let out = run_vfleet(dir.path(), &["t.tcl"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{err}");
        let note = err
            .find("two_volumes_12cubed.hdf holds 2 volumes; the first, \"first\", is loaded and the other 1 is ignored, as the original did")
            .unwrap_or_else(|| panic!("{err}"));
        let loaded = err.find("Dataset two_volumes_12cubed.hdf loaded").unwrap();
        let error = err.find("Tcl error: data_info").unwrap();
        assert!(note < loaded && loaded < error, "{err}");
    }
}

/// The trace of an uncaught error is tclsh's, line for line, after the `Tcl error: `
/// label of its first line (and without the renderer's own log lines): the failing
/// command as written, the line within each procedure, the commands around a bracketed
/// call, a loop body's line, `source` and `uplevel`. Checked against the installed
/// `tclsh` (skipped with a note without one, unless `VFLEET_REQUIRE_TCLSH=1`).
#[test]
fn an_uncaught_errors_trace_is_tclshs() {
    let have = std::process::Command::new("sh")
        .args(["-c", "command -v tclsh"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !have {
        assert!(
            std::env::var("VFLEET_REQUIRE_TCLSH").as_deref() != Ok("1"),
            "VFLEET_REQUIRE_TCLSH=1 but tclsh is not installed"
        );
        eprintln!("note: skipping: tclsh is not installed");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("helper.tcl"),
        "proc deep {n} {\n    set m [expr {$n * 2}]\n    uplevel 1 [list error \"deep $m\"]\n}\n",
    )
    .unwrap();
    let cases = [
        "proc inner {x} {\n    set y [expr {$x + 1}]\n    error \"bad value $y\"\n}\nproc outer {} {\n    inner 6\n}\nputs start\nouter\n",
        "proc g {b} {\n    set q [string repeat x $b]\n    llength $nosuch\n}\nputs \"r: [g 2]\"\n",
        "set total 0\nforeach x {1 2 3} {\n    incr total $x\n    if {$x == 2} {\n        error \"stop at $x\"\n    }\n}\n",
        "source helper.tcl\nproc caller {} {\n    deep 4\n}\ncaller\n",
        "namespace eval ::job {\n    proc run {f} {\n        return [frame $f]\n    }\n    proc frame {f} {\n        lindex {a b} $f oops\n        error \"frame $f failed\"\n    }\n}\njob::run 1\n",
    ];
    for (k, text) in cases.iter().enumerate() {
        let name = format!("trace{k}.tcl");
        std::fs::write(dir.path().join(&name), text).unwrap();
        let want = std::process::Command::new("tclsh")
            .arg(&name)
            .current_dir(dir.path())
            .output()
            .unwrap();
        let out = run_script(dir.path(), &name, text);
        assert_eq!(out.status.code(), Some(1), "case {k}");
        assert_eq!(out.stdout, want.stdout, "case {k}: stdout");
        let err = String::from_utf8_lossy(&out.stderr);
        let at = err
            .find("Tcl error: ")
            .unwrap_or_else(|| panic!("case {k}: no error in:\n{err}"));
        let ours = err[at + "Tcl error: ".len()..].trim_end();
        let theirs = String::from_utf8_lossy(&want.stderr);
        assert_eq!(ours, theirs.trim_end(), "case {k}:\n{text}");
    }
}
