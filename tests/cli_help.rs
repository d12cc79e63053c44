//! Every program of the core crate answers `--help`/`-h` and `--version`/`-V` in clap's
//! conventions (issue 17), and the converters' own getopt command lines still work.

use std::process::Command;

fn run(bin: &str, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(bin).args(args).output().expect("run");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const PROGRAMS: &[(&str, &str)] = &[
    ("bytestohdf", env!("CARGO_BIN_EXE_bytestohdf")),
    ("shortstohdf", env!("CARGO_BIN_EXE_shortstohdf")),
    ("floatstohdf", env!("CARGO_BIN_EXE_floatstohdf")),
    ("hdftobytes", env!("CARGO_BIN_EXE_hdftobytes")),
    ("tfntool", env!("CARGO_BIN_EXE_tfntool")),
    ("vfleet-demo-data", env!("CARGO_BIN_EXE_vfleet-demo-data")),
    ("vfleet-montage", env!("CARGO_BIN_EXE_vfleet-montage")),
];

#[test]
fn every_program_has_help_and_version() {
    for (name, bin) in PROGRAMS {
        for flag in ["--version", "-V"] {
            let (code, out, err) = run(bin, &[flag]);
            assert_eq!(code, 0, "{name} {flag}: {err}");
            assert_eq!(out, format!("{name} {}\n", env!("CARGO_PKG_VERSION")));
        }
        for flag in ["--help", "-h"] {
            let (code, out, err) = run(bin, &[flag]);
            assert_eq!(code, 0, "{name} {flag}: {err}");
            assert!(
                out.contains(&format!("Usage: {name}")),
                "{name} {flag}: {out}"
            );
            assert!(out.contains("-h, --help"), "{name} {flag}: {out}");
            assert!(out.contains("-V, --version"), "{name} {flag}: {out}");
            // A sentence saying what it does, before the usage.
            let about = out.lines().next().unwrap_or("");
            assert!(
                about.len() > 20 && !about.starts_with("Usage"),
                "{name}: {out}"
            );
        }
    }
    // The converters list every getopt letter they take.
    let (_, out, _) = run(env!("CARGO_BIN_EXE_floatstohdf"), &["--help"]);
    for opt in ["-l", "-u", "-f", "-c", "-o", "-b", "-s", "-M", "-m"] {
        assert!(
            out.contains(&format!("  {opt} ")),
            "floatstohdf {opt}: {out}"
        );
    }
}

#[test]
fn the_converters_command_lines_are_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b.hdf");
    let mut child = Command::new(env!("CARGO_BIN_EXE_bytestohdf"))
        .arg(format!("-o{}", out.display()))
        .args(["-lvort", "2", "2", "2"])
        .stdin(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child.stdin.take().unwrap().write_all(&[1u8; 8]).unwrap();
    assert!(child.wait().unwrap().success());
    assert!(out.exists());
    // A bad option is still the usage line and status 255, and -h inside a command line
    // is still an option error, not help.
    let (code, _, err) = run(env!("CARGO_BIN_EXE_bytestohdf"), &["-x", "1", "2", "3"]);
    assert_eq!(code, 255);
    assert!(err.contains("usage: bytestohdf"), "{err}");
    let (code, out, _) = run(env!("CARGO_BIN_EXE_hdftobytes"), &["1", "-h"]);
    assert_eq!(code, 255);
    assert_eq!(out, "");
}

/// `vfleet-demo-data --dims` takes the form its help shows, `NX,NY,NZ`, and three words.
#[test]
fn demo_data_dims_take_commas_or_three_words() {
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_vfleet-demo-data");
    for (i, dims) in [
        &["--dims", "3,4,5"][..],
        &["--dims", "3", "4", "5"],
        &["--dims=3,4,5"],
    ]
    .iter()
    .enumerate()
    {
        let out = dir.path().join(format!("d{i}.hdf"));
        let mut args: Vec<&str> = dims.to_vec();
        args.push(out.to_str().unwrap());
        let (code, _, err) = run(bin, &args);
        assert_eq!(code, 0, "{dims:?}: {err}");
        assert!(err.contains("(3x4x5, frame 0)"), "{dims:?}: {err}");
    }
    let (code, _, _) = run(bin, &["--dims", "3,4", "x.hdf"]);
    assert_eq!(code, 2);
    let (_, help, _) = run(bin, &["--help"]);
    assert!(help.contains("NX,NY,NZ"), "{help}");
}
