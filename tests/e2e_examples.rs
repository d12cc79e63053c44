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
