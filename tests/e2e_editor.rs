//! The Tcl commands behind the GUI's editors (docs/gui.md, "Node paths and the Tcl
//! commands behind the editor"): `tfun …` edits of the transfer function, the camera
//! list (`camera choose`, `clear_list`, `load_list`), the drag shift, and
//! `set_orientation` / `get_orientation`, run through the built `vfleet` binary on
//! generated demo data.

mod common;

use common::*;
use std::path::{Path, PathBuf};

/// Writes a 24³ demo volume of `kind` to `dir/name` and returns its path.
fn demo_volume(dir: &Path, name: &str, kind: vfleet::demo::Kind) -> PathBuf {
    let path = dir.join(name);
    vfleet::demo::write(&vfleet::demo::DemoSpec::cube(24, kind), &path).unwrap();
    path
}

/// Runs `script` in `dir`, asserts success and returns stdout.
fn stdout_of(dir: &Path, script: &str) -> String {
    let out = run_script(dir, "t.tcl", script);
    assert!(
        out.status.success(),
        "script failed: {}\n{}",
        String::from_utf8_lossy(&out.stderr),
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The `.tfn` text of a Table on volume `dvol` (0-based) with `entries`, in the file
/// format of semantics §1.3 (written here, not by the program's writer).
fn table_text(dvol: usize, entries: &[[u8; 4]]) -> String {
    let mut s = format!("3 1 TableTransferFunction\n{dvol}\n");
    for (i, e) in entries.iter().enumerate() {
        s.push_str(&format!("{i}: {} {} {} {}\n", e[0], e[1], e[2], e[3]));
    }
    s
}

/// The documented default table: entry v = (v, v, v, v).
fn grey_ramp() -> Vec<[u8; 4]> {
    (0..=255u8).map(|v| [v, v, v, v]).collect()
}

fn pixels(dir: &Path, file: &str) -> Vec<u8> {
    read_rgba(&dir.join(file)).0
}

#[test]
fn set_entries_then_render_matches_an_equivalent_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let v1 = demo_volume(d, "mixed.h5", vfleet::demo::Kind::Mixed);
    let v2 = demo_volume(d, "tubes.h5", vfleet::demo::Kind::Tubes);

    // The edits: opacity 0 for entries 0..=59, red 255 for entries 100..=149.
    let mut entries = grey_ramp();
    for e in &mut entries[..60] {
        e[3] = 0;
    }
    for e in &mut entries[100..150] {
        e[0] = 255;
    }
    // A Sum of the edited Table and a BoundBox, weights 1 and 1.
    let sum = format!(
        "2 1 SumTransferFunction\n2\n1.0 1.0\n{}1 0 BoundBoxTransferFunction\n",
        table_text(0, &entries)
    );
    std::fs::write(d.join("edited.tfn"), sum).unwrap();
    // The untouched default table read from the second volume.
    std::fs::write(d.join("second.tfn"), table_text(1, &grey_ramp())).unwrap();

    let zeros = vec!["0"; 60].join(" ");
    let reds = vec!["255"; 50].join(" ");
    let script = format!(
        "load_data {v1}\nload_data {v2}\nresize_image 64 48\n\
         tfun new Sum\nputs [tfun add {{}} Table]\nputs [tfun add {{}} BoundBox]\n\
         render\nsave_image before.png\n\
         tfun set_entries 0 a 0 {zeros}\ntfun set_entries 0 r 100 {reds}\n\
         render\nsave_image after.png\n\
         load_tfun edited.tfn\nrender\nsave_image from_file.png\n\
         tfun new Table\ntfun set_volume {{}} 2\nrender\nsave_image vol2.png\n\
         load_tfun second.tfn\nrender\nsave_image vol2_file.png\n\
         tfun set_volume {{}} 1\nrender\nsave_image vol1.png\n",
        v1 = v1.display(),
        v2 = v2.display()
    );
    let out = stdout_of(d, &script);
    assert_eq!(out, "0\n1\n", "tfun add returns the new child's path");
    let before = pixels(d, "before.png");
    let after = pixels(d, "after.png");
    assert_ne!(before, after, "the edit reached the renderer");
    assert_eq!(
        after,
        pixels(d, "from_file.png"),
        "an edited table renders exactly as the same table read from a file"
    );
    let vol2 = pixels(d, "vol2.png");
    assert_eq!(vol2, pixels(d, "vol2_file.png"));
    assert_ne!(
        vol2,
        pixels(d, "vol1.png"),
        "set_volume chose the other volume"
    );
}

#[test]
fn add_delete_weights_and_params_round_trip_through_get() {
    use vfleet::color::Rgba8;
    use vfleet::tfun::{Block, Mask, Table, TransferFunction, Weighted};
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let v = demo_volume(d, "v.h5", vfleet::demo::Kind::Mixed);
    let script = format!(
        "load_data {}\ntfun new sum\n\
         puts [tfun add {{}} Table]\nputs [tfun add {{}} BoundBox]\nputs [tfun add {{}} MASK]\n\
         puts [tfun add 2 Block]\nputs [tfun add 2 GradTable]\n\
         tfun set_weight 1 0.5\ntfun set_weight 2 2\n\
         tfun set_param {{2 0}} min 0.9 0.2 -3\ntfun set_param {{2 0}} color 1 2 3 4\n\
         tfun set_param {{2 0}} inside false\ntfun set_param 2 mask_weight 0.25\n\
         tfun set_param 2 input_weight 3\ntfun set_entries {{2 1}} g 0 7 8\n\
         puts [tfun get 1]\n\
         tfun save 2 mask.tfn\ntfun delete 0\nputs [tfun add_file {{}} mask.tfn]\n\
         tfun delete {{1 1}}\nputs [catch {{tfun get}} m]:$m\nputs [tfun add 1 BoundBox]\n\
         puts ===\nputs -nonewline [tfun get]\n",
        v.display()
    );
    let out = stdout_of(d, &script);
    let (head, tree) = out.split_once("===\n").unwrap();
    assert_eq!(
        head,
        "0\n1\n2\n2 0\n2 1\n1 0 BoundBoxTransferFunction\n\n2\n\
         1:tfun get: cannot write transfer function: top-level Sum > child 2 (Mask): the Mask \
         has no input child; a .tfn file cannot express that (the original wrote a truncated \
         file, quirk C-14)\n1 1\n"
    );
    let mut grad = Table {
        dvol: 0,
        entries: grey_ramp().into_iter().map(Rgba8).collect(),
    };
    grad.entries[0] = Rgba8::new(0, 7, 0, 0);
    grad.entries[1] = Rgba8::new(1, 8, 1, 1);
    // `min 0.9 0.2 -3` against the default 0.25..0.75: x reordered, z clamped.
    let block = TransferFunction::Block(Block {
        min: [0.75, 0.2, 0.0],
        max: [0.9, 0.75, 0.75],
        color: Rgba8::new(1, 2, 3, 4),
        inside: false,
    });
    let mask = |input: TransferFunction| {
        TransferFunction::Mask(Mask {
            mask_weight: 0.25,
            input_weight: 3.0,
            mask: Some(Box::new(block.clone())),
            input: Some(Box::new(input)),
        })
    };
    // The Table deleted; the BoundBox (0.5); the Mask (2) whose GradTable input was
    // deleted and replaced by a BoundBox; the Mask as saved before, re-added from its file
    // (weight 1).
    let want = TransferFunction::Sum(vec![
        Weighted {
            weight: 0.5,
            tfun: TransferFunction::BoundBox,
        },
        Weighted {
            weight: 2.0,
            tfun: mask(TransferFunction::BoundBox),
        },
        Weighted {
            weight: 1.0,
            tfun: mask(TransferFunction::GradTable(grad.clone())),
        },
    ]);
    let got = vfleet::tfun::parse_tfn(tree).unwrap();
    assert_eq!(got, want, "{tree}");
    assert_eq!(
        vfleet::tfun::read_tfn(&d.join("mask.tfn")).unwrap(),
        mask(TransferFunction::GradTable(grad)),
        "tfun save wrote the subtree"
    );
}

#[test]
fn camera_choose_lists_and_shift() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let v = demo_volume(d, "v.h5", vfleet::demo::Kind::Mixed);
    let script = format!(
        "load_data {}\ncamera add_cam_to_list\ncamera set_from 1 2 3\ncamera set_fovea 20\n\
         camera add_cam_to_list\ncamera set_from 0 0 9\n\
         camera choose 1\nputs [dict get [camera get] from]\n\
         camera choose 2\nputs [dict get [camera get] from]\nputs [dict get [camera get] fovea]\n\
         puts [catch {{camera choose 3}} m]:$m\nputs [catch {{camera choose 0}} m]:$m\n\
         camera save_list cams.tcl\ncamera clear_list\nputs [camera list_size]\n\
         puts [catch {{camera choose 1}} m]:$m\n\
         camera set_from 0 0 7\ncamera load_list cams.tcl\nputs [camera list_size]\n\
         puts [dict get [camera get] from]\n\
         camera choose 1\ncamera shift 1 0 at\nputs [dict get [camera get] at]\n\
         puts [dict get [camera get] from]\n\
         camera choose 1\ncamera shift 0 -0.5 both\nputs [dict get [camera get] at]\n\
         puts [dict get [camera get] from]\n\
         camera parallel\ncamera shift 1 0 at\nputs [dict get [camera get] at]\n",
        v.display()
    );
    let out = stdout_of(d, &script);
    // D = 5, φ = 15°: a whole-width drag shifts by 5·sin(7.5°) = 0.6526…, quantised to
    // 3 decimals by the Camera Controls dialog.
    let k = 5.0f64 * 7.5f64.to_radians().sin();
    assert!((k - 0.6526).abs() < 1e-4);
    assert_eq!(
        out,
        "0.0 0.0 5.0\n1.0 2.0 3.0\n20.0\n\
         1:camera choose: no camera 3: the camera list has 2 cameras\n\
         1:camera choose: no camera 0: the camera list has 2 cameras\n0\n\
         1:camera choose: no camera 1: the camera list is empty\n\
         2\n1.0 2.0 3.0\n\
         -0.653 0.0 0.0\n0.0 0.0 5.0\n\
         0.0 0.326 0.0\n0.0 0.326 5.0\n\
         -0.653 0.326 0.0\n"
    );
}

#[test]
fn set_orientation_of_get_orientation_renders_identically() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let v = demo_volume(d, "v.h5", vfleet::demo::Kind::Mixed);
    let script = format!(
        "load_data {}\nresize_image 64 64\ntfun new Sum\ntfun add {{}} Table\ntfun add {{}} BoundBox\n\
         rotate 33 1 2 3\nrotate -71 0.2 1 0\nrotate 12.5 0 0 1\nset o [get_orientation]\n\
         puts [llength $o]\nrender\nsave_image a.png\n\
         orient 0 0 0 1\nputs [get_orientation]\nrender\nsave_image b.png\n\
         set_orientation {{*}}$o\nputs [expr {{[get_orientation] eq $o}}]\nrender\nsave_image c.png\n\
         orient 0 0 0 1\nset_orientation $o\nputs [expr {{[get_orientation] eq $o}}]\n\
         render\nsave_image d.png\n\
         set_orientation 0 -1 0 1 0 0 0 0 1\nputs [get_orientation]\n",
        v.display()
    );
    let out = stdout_of(d, &script);
    assert_eq!(out, "9\n1 0 0 0 1 0 0 0 1\n1\n1\n0 -1 0 1 0 0 0 0 1\n");
    let a = pixels(d, "a.png");
    assert_ne!(a, pixels(d, "b.png"), "the rotations changed the picture");
    assert_eq!(a, pixels(d, "c.png"), "nine words restore it exactly");
    assert_eq!(
        a,
        pixels(d, "d.png"),
        "one list of nine restores it exactly"
    );
}

#[test]
fn errors_for_wrong_arity_and_bad_values() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let v = demo_volume(d, "v.h5", vfleet::demo::Kind::Mixed);
    let cases: &[(&str, &str)] = &[
        ("tfun new Table", "tfun new: no data volume loaded"),
        ("tfun get", "tfun get: no transfer function loaded"),
        ("LOAD", ""),
        (
            "tfun",
            "wrong # args: should be \"tfun subcommand ?arg ...?\"",
        ),
        (
            "tfun bogus",
            "bad subcommand \"bogus\": must be new, add, add_file, delete, set_entries, \
             set_volume, set_weight, set_param, get, or save",
        ),
        (
            "tfun set_weight 0",
            "wrong # args: should be \"tfun set_weight path weight\"",
        ),
        (
            "tfun set_entries {} r 0",
            "wrong # args: should be \"tfun set_entries path channel first value ?value ...?\"",
        ),
        (
            "tfun get {} 1",
            "wrong # args: should be \"tfun get ?path?\"",
        ),
        ("tfun delete {}", "tfun delete: no transfer function loaded"),
        (
            "tfun new Cone",
            "bad kind \"Cone\": must be Table, GradTable, Sum, SSum, Mask, Block, BoundBox, VectorMagnitude, CurlMagnitude, or RgbDirect",
        ),
        ("tfun new table", ""),
        (
            "tfun set_entries {} r 0 300",
            "expected integer 0..255 but got \"300\"",
        ),
        (
            "tfun set_entries {} r 0 1 x",
            "expected integer 0..255 but got \"x\"",
        ),
        (
            "tfun set_entries {} q 0 1",
            "bad channel \"q\": must be r, g, b, or a",
        ),
        (
            "tfun set_entries {} r 250 1 2 3 4 5 6 7",
            "tfun set_entries: entries 250 to 256 do not fit the table (entries 0 to 255)",
        ),
        (
            "tfun set_entries 0 r 0 1",
            "tfun set_entries: {} is a Table, which has no children",
        ),
        (
            "tfun set_volume {} 2",
            "tfun set_volume: no data volume 2 (1 loaded)",
        ),
        (
            "tfun set_volume {} 0",
            "tfun set_volume: no data volume 0 (1 loaded)",
        ),
        (
            "tfun set_weight {} 2",
            "tfun set_weight: {} has no weight of its own: it is the root",
        ),
        (
            "tfun set_weight x 1",
            "expected a node path (a list of child indices 0, 1, ...) but got \"x\"",
        ),
        (
            "tfun add {} Table",
            "tfun add: {} is a Table, which has no children",
        ),
        (
            "tfun set_param {} inside 1",
            "tfun set_param: {} is a Table, not a Block",
        ),
        (
            "tfun set_param {} min 0 0",
            "wrong # args: should be \"tfun set_param path min fx fy fz\"",
        ),
        (
            "tfun set_param {} bogus 1",
            "bad key \"bogus\": must be mask_weight, input_weight, min, max, color, inside, volumes, range, or alpha_volume",
        ),
        ("tfun new Sum", ""),
        (
            "tfun get 0",
            "tfun get: no child 0 at {}: a Sum with no children",
        ),
        ("tfun add {} Block", ""),
        (
            "tfun set_param 0 color 1 2 3 256",
            "expected integer 0..255 but got \"256\"",
        ),
        (
            "tfun set_param 0 min 0 nan 0",
            "tfun set_param: a Block fraction must be a finite number, not NaN",
        ),
        (
            "tfun set_weight 0 inf",
            "tfun set_weight: a weight must be a finite number, not inf",
        ),
        (
            "tfun add_file {} nothere.tfn",
            "tfun add_file: nothere.tfn: ",
        ),
        ("tfun save {} /nonexistent-dir/x.tfn", "tfun save: "),
        ("tfun delete {}", ""),
        ("render", "cannot render: no transfer function loaded"),
        (
            "set_orientation 1 0 0",
            "wrong # args: should be \"set_orientation m00 m01 m02 m10 m11 m12 m20 m21 m22\"",
        ),
        (
            "set_orientation {1 0 0}",
            "set_orientation: expected 9 matrix entries but got 3",
        ),
        (
            "set_orientation 1 0 0 0 1 0 0 0 x",
            "expected floating-point number but got \"x\"",
        ),
        (
            "set_orientation 2 0 0 0 1 0 0 0 1",
            "set_orientation: the orientation matrix is not orthonormal",
        ),
        (
            "set_orientation -1 0 0 0 1 0 0 0 1",
            "set_orientation: the orientation matrix is a reflection",
        ),
        (
            "set_orientation 1 0 0 0 1 0 0 0 nan",
            "set_orientation: orientation entry M22 is not finite",
        ),
        (
            "get_orientation 1",
            "wrong # args: should be \"get_orientation\"",
        ),
        (
            "camera shift 1 0 sideways",
            "bad mode \"sideways\": must be at or both",
        ),
        (
            "camera shift 1 0",
            "wrong # args: should be \"camera shift dx dy at|both\"",
        ),
        ("camera choose x", "expected integer but got \"x\""),
        (
            "camera load_list nothere.tcl",
            "camera load_list: cannot read nothere.tcl: ",
        ),
        (
            "camera bogus",
            "bad subcommand \"bogus\": must be set_from,",
        ),
    ];
    let mut script = String::new();
    for (cmd, _) in cases {
        if *cmd == "LOAD" {
            script.push_str(&format!("load_data {}\nputs OK\n", v.display()));
            continue;
        }
        script.push_str(&format!(
            "if {{[catch {{{cmd}}} m]}} {{puts \"ERR: $m\"}} else {{puts OK}}\n"
        ));
    }
    script.push_str("puts [help tfun]\nputs [help set_orientation]\nputs [help]\n");
    let out = stdout_of(d, &script);
    let lines: Vec<&str> = out.lines().collect();
    for (i, (cmd, want)) in cases.iter().enumerate() {
        if want.is_empty() {
            assert_eq!(lines[i], "OK", "{cmd}");
        } else {
            assert!(
                lines[i].starts_with(&format!("ERR: {want}")),
                "{cmd}: got {:?}, want {want:?}",
                lines[i]
            );
        }
    }
    let help = lines[cases.len()..].join("\n");
    assert!(help.contains("tfun set_weight path weight"), "{help}");
    assert!(help.contains("tfun set_param path key value ?value ...?"));
    assert!(help.contains("set_orientation m00 m01 m02 m10 m11 m12 m20 m21 m22"));
    assert!(help.contains("  get_orientation\n"));
    assert!(help.contains("  tfun subcommand ?arg ...?\n"));
    assert!(help.contains("  camera choose index\n"));
    assert!(help.contains("  camera shift dx dy at|both\n"));
}
