//! The command fuzzer (issue 17, "Done when"): a property test that drives every VFleet
//! command — the `USAGE` table, every `camera` and `tfun` subcommand, every
//! `set_control`/`set_quality` key — with random arguments (NaN, ±inf, huge and negative
//! numbers, empty, long and non-ASCII strings, Tcl's special characters, wrong counts),
//! inside one interpreter whose session has a small volume (a 12³ demo cube) and
//! `examples/data/vortex.tfn` loaded.
//!
//! How it runs:
//!
//! * A *case* is one fuzzed command: called through its function, or (one in four) as a
//!   Tcl command through the interpreter, its words quoted as a list. A proptest case is
//!   a run of [`RUN`] commands; after each run the session renders a 24×24 picture in
//!   whatever state the commands left it (every fuzzed `render` and `render_preview` is
//!   timed as well), then it is put back in a known state with commands only (data
//!   freed and loaded again, the transfer function, camera, orientation, every
//!   `set_control`/`set_quality` key, image size and type, no geometric primitives), and
//!   it must render the
//!   reference picture it rendered at the start, bit for bit. So renders come every
//!   [`RUN`] cases, plus the fuzzed ones.
//! * Properties: no command panics; no render takes longer than [`DEADLINE`]; the
//!   reference picture comes back; `camera get` and `get_orientation` read as at the start.
//! * [`RUNS`] runs of [`RUN`] commands: 40 000 cases by default (`VFLEET_FUZZ_RUNS`
//!   overrides the number of runs, `VFLEET_FUZZ_SEED` the fixed seed). The test prints
//!   the count and the longest render; `VFLEET_FUZZ_TRACE=1` prints every refused
//!   command with its error.
//!
//! Files: the process works in a temporary directory and every file-name argument is a
//! name inside it (relative, or absolute under it); any generated word that could name a
//! place outside it (`/…`, `~…`, `..`) is replaced before the command runs. `quit_vfleet`
//! is not fuzzed, and `exit`, `quit_vfleet` and `source` are replaced by commands that
//! fail, because `camera load_list` evaluates whatever file it is given as a script.

use molt::types::{CommandFunc, ContextID, Value};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use vfleet_tcl::commands::{self, camera, control, data, geometry, gui, image, render, tfun};
use vfleet_tcl::Session;

/// Fuzzed commands per proptest case (between two checks of the reference picture).
const RUN: usize = 80;
/// Proptest cases by default: `RUNS × RUN` = 40 000 fuzzed commands (about 10 s on two
/// cores in the dev profile).
const RUNS: u32 = 500;
/// The longest any render may take.
const DEADLINE: Duration = Duration::from_secs(5);

/// Every fuzzed command's function, by name (`quit_vfleet` left out: it exits).
fn command_table() -> Vec<(&'static str, CommandFunc)> {
    vec![
        ("load_data", data::cmd_load_data),
        ("replace_data", data::cmd_replace_data),
        ("load_remote_data", data::cmd_load_remote_data),
        ("replace_remote_data", data::cmd_replace_remote_data),
        ("load_tfun", tfun::cmd_load_tfun),
        ("render", render::cmd_render),
        ("save_image", image::cmd_save_image),
        ("rotate", render::cmd_rotate),
        ("orient", render::cmd_orient),
        ("resize_image", image::cmd_resize_image),
        ("set_control", control::cmd_set_control),
        ("camera", camera::cmd_camera),
        ("tfun", tfun::cmd_tfun),
        ("set_orientation", render::cmd_set_orientation),
        ("get_orientation", render::cmd_get_orientation),
        ("get_control", control::cmd_get_control),
        ("set_quality", control::cmd_set_quality),
        ("get_quality", control::cmd_get_quality),
        ("free_data", data::cmd_free_data),
        ("data_info", data::cmd_data_info),
        ("save_tfun", tfun::cmd_save_tfun),
        ("set_image_type", image::cmd_set_image_type),
        ("save_slice", image::cmd_save_slice),
        ("render_preview", gui::cmd_render_preview),
        ("save_session", gui::cmd_save_session),
        ("help", commands::cmd_help),
        ("geometry", geometry::cmd_geometry),
    ]
}

/// File names the commands read and write: all inside the working (temporary) directory.
fn file_word(tmp: &Path) -> BoxedStrategy<String> {
    let abs = |n: &str| tmp.join(n).display().to_string();
    let names: Vec<String> = vec![
        "cube.hdf".into(),
        "vortex.tfn".into(),
        abs("cube.hdf"),
        abs("vortex.tfn"),
        "out.tif".into(),
        "out.png".into(),
        "out.ps".into(),
        "out.ppm".into(),
        "out.jpg".into(),
        "out.gif".into(),
        abs("abs.png"),
        "f.tfn".into(),
        "s.tcl".into(),
        "cams.tcl".into(),
        "sub".into(),
        "sub/".into(),
        "sub/x.png".into(),
        "missing/x.png".into(),
        "".into(),
        ".".into(),
        "./".into(),
        "é°日本.png".into(),
        "a b.tif".into(),
        "x".repeat(300),
        "nul\0byte".into(),
        tmp.display().to_string(),
    ];
    prop::sample::select(names).boxed()
}

/// Numbers: the boundaries, non-finite and huge values, and any f64 and i64.
fn number_word() -> BoxedStrategy<String> {
    let special: Vec<&'static str> = vec![
        "nan",
        "NaN",
        "-nan",
        "inf",
        "-inf",
        "Inf",
        "infinity",
        "1e300",
        "-1e300",
        "1e39",
        "-1e39",
        "3.5e38",
        "1e-45",
        "1e-300",
        "0",
        "-0",
        "0.0",
        "-0.0",
        "1",
        "-1",
        "2",
        "3",
        "0.5",
        "-0.5",
        "1.5",
        "12",
        "13",
        "90",
        "-90",
        "180",
        "360",
        "255",
        "256",
        "1000",
        "2147483648",
        "-2147483649",
        "9223372036854775807",
        "-9223372036854775808",
        "9223372036854775808",
        "99999999999999999999",
        "0x10",
        "0xFF",
        "0b101",
        "0o17",
        "1e3",
        " 1",
        "1 ",
        "+1",
        "--1",
        "1.2.3",
        "0x",
        "1e",
        ".",
        "-",
    ];
    prop_oneof![
        6 => prop::sample::select(special).prop_map(String::from),
        2 => (-40i64..40).prop_map(|i| i.to_string()),
        1 => any::<i64>().prop_map(|i| i.to_string()),
        1 => any::<f64>().prop_map(|f| f.to_string()),
        1 => any::<f32>().prop_map(|f| format!("{f:e}")),
    ]
    .boxed()
}

/// An image side: small sizes and out-of-range ones, never a valid large one (a fuzzed
/// `render` stays small enough for its deadline in the dev profile).
fn side_word() -> BoxedStrategy<String> {
    prop_oneof![
        3 => (-2i64..40).prop_map(|i| i.to_string()),
        1 => prop::sample::select(vec![
            "16385", "1025", "99999999", "1e9", "nan", "inf", "-inf", "", "x", "24.5", "0x18",
            "9223372036854775808",
        ])
        .prop_map(String::from),
    ]
    .boxed()
}

/// Any word: numbers, keywords of every command, Tcl's special characters, empty, long
/// and non-ASCII strings.
fn any_word() -> BoxedStrategy<String> {
    let keywords: Vec<&'static str> = vec![
        "",
        " ",
        "x",
        "y",
        "z",
        "X",
        "r",
        "g",
        "b",
        "a",
        "at",
        "both",
        "true",
        "false",
        "yes",
        "no",
        "on",
        "off",
        "tiff",
        "png",
        "ps",
        "ppm",
        "jpeg",
        "gif",
        "auto",
        "-partial",
        "-alpha_scaled",
        "-format",
        "-size",
        "-dims",
        "-type",
        "-order",
        "-header",
        "raw",
        "hdf4",
        "hdf5",
        "u8",
        "u16",
        "f32",
        "big",
        "little",
        "native",
        "Table",
        "GradTable",
        "Sum",
        "SSum",
        "Mask",
        "Block",
        "BoundBox",
        "table",
        "mask_weight",
        "input_weight",
        "min",
        "max",
        "color",
        "inside",
        "{",
        "}",
        "{}",
        "[",
        "]",
        "[exit]",
        "$x",
        "\\",
        "\"",
        ";",
        "\n",
        "a b",
        "0 1",
        "{0 1} 2",
        "0 0",
        "1 2 3",
        "é",
        "°",
        "日本語",
        "🦀",
        "\u{0}",
        "\u{7f}",
        "\u{fffd}",
        "\t",
    ];
    prop_oneof![
        4 => number_word(),
        4 => prop::sample::select(keywords).prop_map(String::from),
        1 => (0usize..5000).prop_map(|n| "x".repeat(n)),
        1 => "[a-zA-Z0-9 é°日\\{\\}\\[\\]\\$\\\\\"_.-]{0,24}",
        1 => any::<String>(),
    ]
    .boxed()
}

/// A node path of the transfer-function tree.
fn node_path_word() -> BoxedStrategy<String> {
    prop_oneof![
        4 => prop::collection::vec(0usize..4, 0..4).prop_map(|p| p
            .iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(" ")),
        1 => prop::sample::select(vec![
            "-1",
            "x",
            "{",
            "0 -1",
            "{0 1}",
            "99999999999999999999",
            "0 1 2 3 4 5 6",
        ])
            .prop_map(String::from),
    ]
    .boxed()
}

/// A word for an argument named `hint` in a usage line (`x`, `filename`, `kind`, …), or
/// sometimes any word at all.
fn arg_word(hint: &str, tmp: &Path) -> BoxedStrategy<String> {
    let pick = |v: Vec<&'static str>| prop::sample::select(v).prop_map(String::from).boxed();
    let typed: BoxedStrategy<String> = match hint {
        "filename" => file_word(tmp),
        "path" => prop_oneof![node_path_word(), file_word(tmp)].boxed(),
        "width" | "height" => side_word(),
        "kind" => pick(vec![
            "Table",
            "GradTable",
            "Sum",
            "SSum",
            "Mask",
            "Block",
            "BoundBox",
            "ssum",
            "Cone",
        ]),
        "channel" => pick(vec!["r", "g", "b", "a", "rgba", ""]),
        "at|both" => pick(vec!["at", "both", "neither"]),
        "axis" => pick(vec!["x", "y", "z", "X", "w", "1"]),
        "type" => pick(vec![
            "tiff", "png", "ps", "ppm", "jpeg", "auto", "gif", "TIFF",
        ]),
        "command" => prop::sample::select(
            commands::USAGE
                .iter()
                .map(|(n, _)| n.to_string())
                .chain(["camera".into(), "nope".into()])
                .collect::<Vec<String>>(),
        )
        .boxed(),
        "first" | "value" | "index" => prop_oneof![
            2 => (-2i64..260).prop_map(|i| i.to_string()),
            1 => number_word(),
        ]
        .boxed(),
        "boolean" => pick(vec!["1", "0", "true", "no", "maybe", "2", ""]),
        "-option" => pick(vec![
            "-format", "-size", "-dims", "-type", "-order", "-header",
        ]),
        _ => number_word(),
    };
    prop_oneof![5 => typed, 1 => any_word()].boxed()
}

/// One signature to fuzz: the fixed words (command, subcommand, key), the hints of its
/// required arguments, and of an optional repeated one.
struct Signature {
    head: Vec<String>,
    args: Vec<String>,
    optional: Option<String>,
}

/// Splits a usage's argument part into required hints and an optional one.
fn parse_args(args: &str) -> (Vec<String>, Option<String>) {
    let mut required = Vec::new();
    let mut optional = None;
    for w in args.split_whitespace() {
        if let Some(o) = w.strip_prefix('?') {
            if optional.is_none() {
                optional = Some(o.trim_end_matches('?').to_string());
            }
        } else if !w.ends_with('?') {
            required.push(w.to_string());
        }
    }
    (required, optional)
}

/// Every signature: each command of the USAGE table (but `quit_vfleet`), each `camera`
/// and `tfun` subcommand, each `set_control`, `get_control`, `set_quality`, `get_quality`
/// and `tfun set_param` key, and `help`.
fn signatures() -> Vec<Signature> {
    let mut out = Vec::new();
    let mut add = |head: &[&str], args: &str| {
        let (args, optional) = parse_args(args);
        out.push(Signature {
            head: head.iter().map(|s| s.to_string()).collect(),
            args,
            optional,
        });
    };
    for (name, usage) in commands::USAGE {
        let args = usage.strip_prefix(name).unwrap_or("").trim();
        match *name {
            "quit_vfleet" => {}
            "camera" => {
                for (sub, a) in camera::SUBCOMMANDS {
                    add(&[name, sub], a);
                }
                add(&[name], "?arg?");
            }
            "geometry" => {
                for (sub, a) in geometry::SUBCOMMANDS {
                    add(&[name, sub], a);
                }
                add(&[name], "?arg?");
            }
            "tfun" => {
                for (sub, a) in tfun::SUBCOMMANDS {
                    if *sub == "set_param" {
                        for (key, v) in tfun::PARAM_KEYS {
                            add(&[name, sub], &format!("path {key} {v}"));
                        }
                    }
                    add(&[name, sub], a);
                }
                add(&[name], "?arg?");
            }
            "set_control" | "get_control" => {
                for key in control::CONTROL_KEYS {
                    let value = match *key {
                        "opacity" => "value",
                        _ => "boolean",
                    };
                    let a = if *name == "set_control" { value } else { "" };
                    add(&[name, key], a);
                }
                add(&[name], args);
            }
            "set_quality" | "get_quality" => {
                for key in control::QUALITY_KEYS {
                    let a = if *name == "set_quality" { "value" } else { "" };
                    add(&[name, key], a);
                }
                add(&[name], args);
            }
            "load_data" => {
                add(&[name], "filename");
                add(&[name], "-option value filename");
                add(
                    &[name],
                    "-option value -option value -option value filename",
                );
                add(&[name], args);
            }
            _ => add(&[name], args),
        }
    }
    add(&["help"], "?command?");
    add(&["help"], "command");
    out
}

/// The words of one fuzzed command (the command name first).
fn command_strategy(tmp: &Path) -> BoxedStrategy<Vec<String>> {
    let arms: Vec<BoxedStrategy<Vec<String>>> = signatures()
        .into_iter()
        .map(|sig| {
            let fixed: Vec<BoxedStrategy<String>> = sig
                .head
                .iter()
                .map(|h| Just(h.clone()).boxed())
                .chain(sig.args.iter().map(|a| arg_word(a, tmp)))
                .collect();
            let hint = sig.optional.clone().unwrap_or_default();
            let extra = prop::collection::vec(arg_word(&hint, tmp), 0..4);
            let has_optional = sig.optional.is_some();
            (
                fixed,
                extra,
                0u8..20,
                prop::collection::vec(any_word(), 0..3),
            )
                .prop_map(move |(mut words, extra, mutation, junk)| {
                    if has_optional {
                        words.extend(extra);
                    }
                    match mutation {
                        // A word short (or several).
                        0 | 1 => {
                            let keep = words.len().saturating_sub(1 + mutation as usize);
                            words.truncate(keep.max(1));
                        }
                        // Words too many.
                        2 | 3 => words.extend(junk),
                        _ => {}
                    }
                    words
                })
                .boxed()
        })
        .collect();
    prop::strategy::Union::new(arms).boxed()
}

/// Replaces any word that could name a place outside `tmp` (absolute elsewhere, `~`,
/// `..`) with a harmless name.
fn confine(words: &mut [String], tmp: &Path) {
    let inside = tmp.display().to_string();
    for w in words.iter_mut().skip(1) {
        let outside = (w.starts_with('/') && !w.starts_with(&inside))
            || w.starts_with('~')
            || w.contains("..")
            || w.contains("pristine");
        if outside {
            *w = "confined".into();
        }
    }
}

/// The interpreter with its session, and what the fuzzer measures.
struct Fuzz {
    interp: molt::Interp,
    ctx: ContextID,
    table: Vec<(&'static str, CommandFunc)>,
    tmp: PathBuf,
    reference: Vec<vfleet::color::Rgba8>,
    camera: String,
    orientation: String,
    defaults: Vec<String>,
    cases: usize,
    accepted: usize,
    renders: usize,
    longest: Duration,
    longest_what: String,
}

impl Fuzz {
    /// Runs a script of the test's own (not fuzzed); its errors fail the test.
    fn eval(&mut self, script: &str) -> String {
        match self.interp.eval(script) {
            Ok(v) => v.as_str().to_string(),
            Err(e) => panic!("{script}: {}", e.value()),
        }
    }

    /// Calls a command by its function with `words`, as the interpreter would.
    fn call(&mut self, words: &[String]) -> Result<Result<String, String>, String> {
        let func = self
            .table
            .iter()
            .find(|(n, _)| *n == words[0])
            .map(|(_, f)| *f)
            .expect("a fuzzed command");
        let argv: Vec<Value> = words.iter().map(|w| Value::from(w.as_str())).collect();
        let ctx = self.ctx;
        let interp = &mut self.interp;
        outcome(catch_unwind(AssertUnwindSafe(|| func(interp, ctx, &argv))))
    }

    /// Evaluates `words` as one Tcl command, quoted as a list, through the interpreter
    /// (its parser and substitutions, and the commands' registration).
    fn eval_words(&mut self, words: &[String]) -> Result<Result<String, String>, String> {
        let argv: Vec<Value> = words.iter().map(|w| Value::from(w.as_str())).collect();
        let script = tcl86::tcl_list(argv).as_str().to_string();
        let interp = &mut self.interp;
        outcome(catch_unwind(AssertUnwindSafe(|| interp.eval(&script))))
    }

    /// Notes how long a render took and checks the deadline.
    fn timed(&mut self, what: &str, took: Duration) -> Result<(), TestCaseError> {
        self.renders += 1;
        if took > self.longest {
            self.longest = took;
            self.longest_what = what.to_string();
        }
        if took > DEADLINE {
            return Err(TestCaseError::fail(format!(
                "{what} took {took:?}, past the {DEADLINE:?} deadline"
            )));
        }
        Ok(())
    }

    /// Puts the session back in the known state, with commands only.
    fn reset(&mut self) {
        // The fuzzed commands may have written over the working copies.
        let keep = self.tmp.join("pristine");
        for f in ["cube.hdf", "vortex.tfn"] {
            std::fs::copy(keep.join(f), self.tmp.join(f)).unwrap();
        }
        for _ in 0..64 {
            if self.interp.eval("data_info 1").is_err() {
                break;
            }
            self.eval("free_data 1");
        }
        assert!(self.interp.eval("data_info 1").is_err(), "free_data frees");
        let script = format!(
            "load_data pristine/cube.hdf\nload_tfun pristine/vortex.tfn\ncamera clear_list\n{}\n\
             set_orientation 1 0 0 0 1 0 0 0 1\nresize_image 24 24\nset_image_type auto\n\
             geometry clear\n{}",
            restore_camera(&self.camera),
            self.defaults.join("\n")
        );
        self.eval(&script);
    }

    /// Renders the current state, timed; the render's own error (no data, …) is fine.
    fn render(&mut self, what: &str) -> Result<Result<String, String>, TestCaseError> {
        let start = Instant::now();
        let r = self
            .call(&["render".into()])
            .map_err(|p| TestCaseError::fail(format!("render panicked: {p}")))?;
        self.timed(what, start.elapsed())?;
        Ok(r)
    }

    /// The pixels of the last image.
    fn last_pixels(&mut self) -> Vec<vfleet::color::Rgba8> {
        self.interp
            .context::<Session>(self.ctx)
            .last_image()
            .expect("an image")
            .pixels
            .clone()
    }

    /// One run: the commands, a render of what they left, then the reference picture.
    fn run(&mut self, commands: &[Vec<String>]) -> Result<(), TestCaseError> {
        self.reset();
        for words in commands {
            let mut words = words.clone();
            confine(&mut words, &self.tmp);
            self.cases += 1;
            let start = Instant::now();
            // One command in four goes through the interpreter, the others straight to
            // the command's function.
            let r = if self.cases % 4 == 0 {
                self.eval_words(&words)
            } else {
                self.call(&words)
            };
            let took = start.elapsed();
            match r {
                Err(p) => return Err(TestCaseError::fail(format!("{words:?} panicked: {p}"))),
                Ok(Ok(_)) => {
                    self.accepted += 1;
                    if std::env::var_os("VFLEET_FUZZ_TRACE").is_some() {
                        eprintln!("{words:?}: ok");
                    }
                }
                Ok(Err(e)) => {
                    if std::env::var_os("VFLEET_FUZZ_TRACE").is_some() {
                        eprintln!("{words:?}: {}", e.chars().take(200).collect::<String>());
                    }
                }
            }
            if words[0] == "render" || words[0] == "render_preview" {
                self.timed(&format!("{words:?}"), took)?;
            }
        }
        // The picture of whatever state the commands left, at a small size.
        let _ = self.call(&["resize_image".into(), "24".into(), "24".into()]);
        let _ = self.render("the render after a run")?;
        // Back to the known state: the reference picture, bit for bit.
        self.reset();
        match self.render("the reference render")? {
            Ok(_) => {}
            Err(e) => return Err(TestCaseError::fail(format!("reference render: {e}"))),
        }
        let got = self.last_pixels();
        prop_assert!(got == self.reference, "the reference picture changed");
        let camera = self.eval("camera get");
        prop_assert_eq!(&camera, &self.camera);
        let orientation = self.eval("get_orientation");
        prop_assert_eq!(&orientation, &self.orientation);
        Ok(())
    }
}

/// `camera set_…` commands that give back the camera `camera get` described (a Tcl
/// dict).
fn restore_camera(described: &str) -> String {
    let list = Value::from(described).as_list().expect("a dict").to_vec();
    let field = |name: &str| -> String {
        let i = list
            .iter()
            .position(|w| w.as_str() == name)
            .expect("a camera field");
        list[i + 1].as_str().to_string()
    };
    format!(
        "camera set_from {}\ncamera set_at {}\ncamera set_up {}\ncamera set_fovea {}\n\
         camera set_hither_yon {} {}\ncamera {}",
        field("from"),
        field("at"),
        field("up"),
        field("fovea"),
        field("hither"),
        field("yon"),
        field("projection"),
    )
}

#[test]
fn every_command_with_random_arguments_leaves_the_session_rendering_its_reference() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().canonicalize().unwrap();
    std::env::set_current_dir(&tmp).unwrap();
    std::fs::create_dir(tmp.join("sub")).unwrap();
    // The data the session is reset from, in a folder no fuzzed word names.
    std::fs::create_dir(tmp.join("pristine")).unwrap();
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(12, vfleet::demo::Kind::Mixed),
        &tmp.join("pristine/cube.hdf"),
    )
    .unwrap();
    let tfn = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    std::fs::copy(tfn, tmp.join("pristine/vortex.tfn")).unwrap();

    // Every command of the USAGE table is fuzzed (but quit_vfleet).
    let table = command_table();
    for (name, _) in commands::USAGE {
        assert!(
            *name == "quit_vfleet" || table.iter().any(|(n, _)| n == name),
            "{name} is not fuzzed"
        );
    }

    let session = Session::new(vfleet_actors::RendererConfig {
        threads: 2,
        quiet: true,
        log_tap: None,
        procs: 0,
        fault: None,
    })
    .unwrap();
    let (mut interp, ctx) = vfleet_tcl::interpreter_with_context(session);
    for name in ["exit", "quit_vfleet", "source"] {
        interp
            .eval(&format!(
                "proc {name} args {{error \"{name}: not while fuzzing\"}}"
            ))
            .unwrap();
    }
    interp
        .eval("load_data pristine/cube.hdf; load_tfun pristine/vortex.tfn; resize_image 24 24")
        .unwrap();
    let camera = interp.eval("camera get").unwrap().as_str().to_string();
    let orientation = interp.eval("get_orientation").unwrap().as_str().to_string();
    // The start-up value of every set_control and set_quality key, as commands.
    let mut defaults = Vec::new();
    for key in control::CONTROL_KEYS {
        let v = interp.eval(&format!("get_control {key}")).unwrap();
        defaults.push(format!("set_control {key} {}", v.as_str()));
    }
    for key in control::QUALITY_KEYS {
        let v = interp.eval(&format!("get_quality {key}")).unwrap();
        defaults.push(format!("set_quality {key} {}", v.as_str()));
    }
    let mut fuzz = Fuzz {
        interp,
        ctx,
        table,
        tmp: tmp.clone(),
        reference: Vec::new(),
        camera,
        orientation,
        defaults,
        cases: 0,
        accepted: 0,
        renders: 0,
        longest: Duration::ZERO,
        longest_what: String::new(),
    };
    // The reference picture, after the same reset every run ends with.
    fuzz.reset();
    fuzz.render("the first reference render").unwrap().unwrap();
    fuzz.reference = fuzz.last_pixels();
    assert_eq!(fuzz.reference.len(), 24 * 24);
    assert!(
        fuzz.reference.iter().any(|p| p.0[3] > 0),
        "the reference picture shows the cube"
    );

    let runs = std::env::var("VFLEET_FUZZ_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(RUNS);
    let config = Config {
        cases: runs,
        failure_persistence: None,
        max_shrink_iters: 200,
        ..Config::default()
    };
    // A fixed seed, so that CI runs the same cases every time; VFLEET_FUZZ_SEED=N explores
    // others.
    let rng = match std::env::var("VFLEET_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse::<u64>().ok())
    {
        Some(seed) => {
            let mut bytes = [0u8; 32];
            bytes[..8].copy_from_slice(&seed.to_le_bytes());
            TestRng::from_seed(RngAlgorithm::ChaCha, &bytes)
        }
        None => TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    };
    let mut runner = TestRunner::new_with_rng(config, rng);
    let strategy = prop::collection::vec(command_strategy(&tmp), RUN);
    let fuzz = std::cell::RefCell::new(fuzz);
    let started = Instant::now();
    let result = runner.run(&strategy, |commands| fuzz.borrow_mut().run(&commands));
    let fuzz = fuzz.into_inner();
    println!(
        "command fuzzer: {} cases ({} accepted; {} runs of {RUN}), {} renders, \
         longest render {:?} ({}), {:?} in all",
        fuzz.cases,
        fuzz.accepted,
        runs,
        fuzz.renders,
        fuzz.longest,
        fuzz.longest_what,
        started.elapsed()
    );
    if let Err(e) = result {
        panic!("{e}");
    }
    assert!(fuzz.cases >= runs as usize * RUN);
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    drop(dir);
}

/// A command's outcome as the fuzzer records it: `Ok(Ok(result))`, `Ok(Err(Tcl error))`,
/// or `Err(panic message)`.
fn outcome(r: std::thread::Result<molt::MoltResult>) -> Result<Result<String, String>, String> {
    r.map(|r| {
        r.map(|v| v.as_str().to_string())
            .map_err(|e| e.value().to_string())
    })
    .map_err(|p| {
        p.downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "a panic".into())
    })
}
