//! The example scripts of `examples/` run unchanged against the built-in demo data and
//! write their frames (at a small image size, set before the script is sourced).

mod common;

use common::*;
use std::path::{Path, PathBuf};
use vfleet::demo::{frame_path, write, DemoSpec, Kind};

fn examples_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("examples")
}

/// A working directory laid out as `scripts/demo.sh` lays it out.
fn demo_dir(size: usize) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    std::fs::create_dir(&data).unwrap();
    write(&DemoSpec::cube(size, Kind::Mixed), &data.join("vortex.hdf")).unwrap();
    for t in 0..4 {
        let spec = DemoSpec {
            dims: [size; 3],
            kind: Kind::Mixed,
            frame: t,
        };
        write(&spec, &frame_path(&data.join("series.hdf"), t, 4)).unwrap();
    }
    std::fs::copy(
        examples_dir().join("data/vortex.tfn"),
        data.join("vortex.tfn"),
    )
    .unwrap();
    dir
}

fn run_example(dir: &Path, name: &str) {
    let script = examples_dir().join(name);
    let pre = format!("resize_image 40 32\nsource {}\n", script.display());
    let out = run_script(dir, "pre.tcl", &pre);
    assert!(
        out.status.success(),
        "{name} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn frames(dir: &Path, prefix: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with(prefix))
        .collect();
    v.sort();
    v
}

fn assert_frames(dir: &Path, prefix: &str, n: usize) {
    let f = frames(dir, prefix);
    assert_eq!(f.len(), n, "{prefix}: {f:?}");
    let mut distinct = std::collections::HashSet::new();
    for p in &f {
        let (px, w, h) = read_rgba(p);
        assert_eq!((w, h), (40, 32));
        assert!(px.chunks(4).any(|c| c[3] > 0), "{} is empty", p.display());
        distinct.insert(px);
    }
    assert!(
        distinct.len() > 1,
        "{prefix}: every frame is the same picture"
    );
}

#[test]
fn rotate_script_writes_a_full_turn() {
    let dir = demo_dir(24);
    run_example(dir.path(), "rotate.tcl");
    assert_frames(dir.path(), "rotate", 36);
}

#[test]
fn zoom_script_moves_the_eye() {
    let dir = demo_dir(24);
    run_example(dir.path(), "zoom.tcl");
    assert_frames(dir.path(), "zoom", 11);
}

#[test]
fn timeseries_script_replaces_the_data() {
    let dir = demo_dir(24);
    run_example(dir.path(), "timeseries.tcl");
    assert_frames(dir.path(), "series", 4);
}

/// `curl.tcl` renders the curl magnitude of the demo velocity field with a seed sphere and
/// the axes drawn as lines: ten frames of a turn, the sphere's opaque yellow in the first
/// and the x axis's red along the bottom.
#[test]
fn curl_script_draws_the_vorticity_with_geometry() {
    let dir = demo_dir(8);
    let data = dir.path().join("data");
    vfleet::demo::velocity::write_velocity([48; 3], &data.join("velocity.hdf")).unwrap();
    std::fs::copy(examples_dir().join("data/curl.tfn"), data.join("curl.tfn")).unwrap();
    let pre = format!(
        "resize_image 96 96\nsource {}\n",
        examples_dir().join("curl.tcl").display()
    );
    let out = run_script(dir.path(), "pre.tcl", &pre);
    assert!(
        out.status.success(),
        "curl.tcl failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let f = frames(dir.path(), "curl");
    assert_eq!(f.len(), 10, "{f:?}");
    let (px, _, _) = read_rgba(&f[0]);
    let count = |want: fn(&[u8]) -> bool| px.chunks(4).filter(|c| want(c)).count();
    let yellow = count(|c| c[3] == 255 && c[0] > 170 && c[1] > 120 && c[2] < 90);
    let red = count(|c| c[3] == 255 && c[0] > 170 && c[1] < 90 && c[2] < 90);
    // The curl magnitude's colours: blue to red through the core, translucent.
    let volume = count(|c| c[3] > 0 && c[3] < 255 && c[2] > c[0]);
    assert!(yellow >= 4, "the seed sphere: {yellow} pixels");
    assert!(red >= 20, "the x axis: {red} pixels");
    assert!(volume >= 50, "the vortex core: {volume} pixels");
}

/// Mean over pixels of the largest channel difference of two RGBA images, in levels.
fn mean_difference(a: &[u8], b: &[u8]) -> f64 {
    let n = a.len() / 4;
    let sum: u64 = a
        .chunks(4)
        .zip(b.chunks(4))
        .map(|(p, q)| (0..4).map(|c| p[c].abs_diff(q[c])).max().unwrap() as u64)
        .sum();
    sum as f64 / n as f64
}

/// `renderers.tcl` draws the same turn with the ray caster and with the shear-warp
/// renderer: every frame pair shows the same picture (the precise bounds, against the
/// trilinear ray caster, are `tests/shearwarp.rs`'s; this checks that the same state
/// reaches both renderers through the Tcl command and the actors: a mean difference of
/// at most 12 levels — the demo table's one-voxel box lines, 1.5 pixels wide here, are
/// most of what differs: shear-warp's two tent filters spread them), and the frames of the turn differ from each other. Then the
/// shear-warp turn alone through a split renderer (`-n 2`, sort-last compositing).
#[test]
fn renderers_script_draws_the_turn_with_both() {
    let dir = demo_dir(64);
    let script = examples_dir().join("renderers.tcl");
    let pre = format!("resize_image 96 96\nsource {}\n", script.display());
    let out = run_script(dir.path(), "pre.tcl", &pre);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("raycast: 10 frames") && stdout.contains("shearwarp: 10 frames"));
    let rc = frames(dir.path(), "turn_raycast");
    let sw = frames(dir.path(), "turn_shearwarp");
    assert_eq!((rc.len(), sw.len()), (10, 10));
    let mut distinct = std::collections::HashSet::new();
    for (a, b) in rc.iter().zip(&sw) {
        let (pa, wa, ha) = read_rgba(a);
        let (pb, wb, hb) = read_rgba(b);
        assert_eq!((wa, ha, wb, hb), (96, 96, 96, 96));
        assert!(pb.chunks(4).any(|c| c[3] > 0), "{} is empty", b.display());
        let m = mean_difference(&pa, &pb);
        println!("{}: mean difference {m:.3} levels", b.display());
        assert!(m <= 12.0, "{}: mean difference {m:.3}", b.display());
        distinct.insert(pb);
    }
    assert!(
        distinct.len() > 1,
        "every shear-warp frame is the same picture"
    );
    // Split in two: each part renders its brick, the parts composited front to back.
    let pre = format!(
        "resize_image 96 96\nset renderers shearwarp\nsource {}\n",
        script.display()
    );
    std::fs::write(dir.path().join("split.tcl"), pre).unwrap();
    let out = run_vfleet(dir.path(), &["-q", "-n", "2", "split.tcl"]);
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    for (a, b) in rc.iter().zip(frames(dir.path(), "turn_shearwarp")) {
        let (pa, _, _) = read_rgba(a);
        let (pb, _, _) = read_rgba(&b);
        let m = mean_difference(&pa, &pb);
        println!("split {}: mean difference {m:.3} levels", b.display());
        assert!(m <= 12.0, "split {}: mean difference {m:.3}", b.display());
    }
}

/// A view from inside the volume that shear-warp cannot factor fails with a Tcl error
/// that says why and names the renderer to use; the ray caster draws it.
#[test]
fn shearwarp_says_which_views_it_cannot_draw() {
    let dir = demo_dir(16);
    let script = "load_data data/vortex.hdf\nload_tfun data/vortex.tfn\nresize_image 32 32\n\
         set_control renderer shearwarp\nputs [get_control renderer]\n\
         camera set_at 0.5 0.0 -0.5\ncamera set_from 0.0 0.0 0.0\ncamera set_fovea 90\ncamera set_hither_yon 0.001 10\n\
         puts [catch render m]:$m\nset_control renderer raycast\nputs [catch render m]:$m\n\
         puts [catch {set_control renderer fast} m]:$m\n";
    let out = run_script(dir.path(), "inside.tcl", script);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines[0], "shearwarp");
    assert!(
        lines[1].starts_with("1:") && lines[1].contains("set_control renderer raycast"),
        "{stdout}"
    );
    assert_eq!(lines[2], "0:", "{stdout}");
    assert_eq!(
        lines[3],
        "1:bad renderer \"fast\": must be raycast or shearwarp"
    );
}
