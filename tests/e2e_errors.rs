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
