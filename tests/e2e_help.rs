//! `vfleet` and `vfleet-tclsh` answer `--help` and `--version` in clap's conventions,
//! `vfleet --help` describes the program, `help` teaches from a script, and the manual
//! page vfleet(1) documents every option (issue 17).

mod common;

use std::path::Path;
use std::process::Command;

fn output(bin: &str, args: &[&str]) -> (i32, String) {
    let out = Command::new(bin).args(args).output().expect("run");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
    )
}

/// The long options and short flags `vfleet --help` lists.
fn options_of_help(help: &str) -> Vec<String> {
    let mut opts = Vec::new();
    for line in help.lines() {
        let t = line.trim_start();
        if !t.starts_with('-') {
            continue;
        }
        for word in t.split([' ', ',']) {
            let w = word.trim_end_matches(|c: char| !c.is_ascii_alphanumeric());
            if w.starts_with('-') && w.len() > 1 {
                opts.push(w.to_string());
            }
        }
    }
    opts
}

#[test]
fn vfleet_and_tclsh_have_help_and_version() {
    let vfleet = env!("CARGO_BIN_EXE_vfleet");
    let tclsh = env!("CARGO_BIN_EXE_vfleet-tclsh");
    for (name, bin) in [("vfleet", vfleet), ("vfleet-tclsh", tclsh)] {
        for flag in ["--version", "-V"] {
            let (code, out) = output(bin, &[flag]);
            assert_eq!(code, 0, "{name} {flag}");
            assert_eq!(out, format!("{name} {}\n", env!("CARGO_PKG_VERSION")));
        }
        for flag in ["--help", "-h"] {
            let (code, out) = output(bin, &[flag]);
            assert_eq!(code, 0, "{name} {flag}");
            assert!(out.contains(&format!("Usage: {name}")), "{out}");
            assert!(out.contains("-h, --help") && out.contains("-V, --version"));
        }
    }
    // The program, not the crate.
    let (_, help) = output(vfleet, &["--help"]);
    assert!(help.starts_with("VFleet: a parallel volume renderer driven by Tcl scripts"));
    assert!(!help.contains("builds the `vfleet` binary"), "{help}");
    assert!(help.contains("help COMMAND") && help.contains("--gui"));
    // tclsh's own command line still runs a script with its arguments.
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("a.tcl");
    std::fs::write(&script, "puts \"$argc $argv\"").unwrap();
    let (code, out) = output(tclsh, &[script.to_str().unwrap(), "x", "--help"]);
    assert_eq!((code, out.as_str()), (0, "2 x --help\n"));
}

#[test]
fn help_in_a_script_explains_keys() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::run_script(
        dir.path(),
        "h.tcl",
        "puts [help set_control]\nputs [help camera set_fovea]\nputs [help load_data]",
    );
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for want in [
        "usage: set_control key value",
        "mipmap BOOLEAN",
        "(default 0)",
        "usage: camera set_fovea degrees",
        "1..90",
        "-order native|little|big",
    ] {
        assert!(text.contains(want), "{want}: {text}");
    }
}

#[test]
fn the_manual_page_documents_every_option() {
    let page_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/man/vfleet.1");
    let page = std::fs::read_to_string(&page_path).expect("docs/man/vfleet.1");
    assert!(page.starts_with(".TH VFLEET 1"));
    let plain = page.replace("\\-", "-");
    assert!(plain.contains("--gui"));
    assert!(plain.contains(&format!("vfleet {}", env!("CARGO_PKG_VERSION"))));
    let (_, help) = output(env!("CARGO_BIN_EXE_vfleet"), &["--help"]);
    let opts = options_of_help(&help);
    assert!(opts.len() >= 12, "{opts:?}");
    for opt in &opts {
        assert!(
            plain.contains(opt.as_str()),
            "vfleet.1 does not mention {opt}"
        );
    }
    // Every VFleet command is listed.
    for (name, _) in vfleet_tcl::commands::USAGE {
        assert!(plain.contains(name), "vfleet.1 does not list {name}");
    }
    // After scripts/setup.sh (scripts/man_setup.sh) the installed page is this one.
    let installed = Path::new("/usr/local/share/man/man1/vfleet.1");
    if installed.exists() {
        assert_eq!(std::fs::read_to_string(installed).unwrap(), page);
        let man = Command::new("man").args(["-w", "vfleet"]).output();
        if let Ok(man) = man {
            assert!(man.status.success(), "man -w vfleet");
        }
    } else {
        eprintln!("note: vfleet.1 is not installed (scripts/setup.sh installs it)");
    }
}
