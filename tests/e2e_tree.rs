//! `vfleet -n N`: the renderer tree in one process, through the binary. The pictures must
//! be local mode's, the logger must hear every renderer, and `-q` silences it.

mod common;

use common::*;
use vfleet::shared::shared_file;

/// Runs `script` (in a fresh folder) with `args`, returning the saved image and stderr.
fn run(script: &str, args: &[&str]) -> (Vec<u8>, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.tcl"), script).unwrap();
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["-s", "s.tcl"]);
    let out = run_vfleet(dir.path(), &all);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "vfleet {args:?} failed: {err}");
    let (px, _, _) = read_rgba(&dir.path().join("out.tiff"));
    (px, err)
}

/// The largest channel difference and the pixels off by more than one level, of two RGBA
/// byte buffers.
fn max_diff(a: &[u8], b: &[u8]) -> (u8, usize) {
    let mut worst = 0;
    let mut off = 0;
    for (p, q) in a.chunks(4).zip(b.chunks(4)) {
        let d = (0..4).map(|c| p[c].abs_diff(q[c])).max().unwrap();
        worst = worst.max(d);
        off += (d > 1) as usize;
    }
    (worst, off)
}

/// A script that renders vortices.hdf with sample.tfn after `extra` and saves
/// `out.tiff`; `None` (after the skip note) without the shared files.
fn vortices_script(extra: &str) -> Option<String> {
    let hdf = shared_file("legacy/vortices.hdf")?;
    let tfn = shared_file("legacy/sample.tfn")?;
    Some(format!(
        "load_data {}\nload_tfun {}\n{extra}\nrender\nsave_image out.tiff\n",
        hdf.display(),
        tfn.display()
    ))
}

#[test]
fn tree_pictures_are_local_modes() {
    let Some(script) = vortices_script("rotate 40 1 2 0.5") else {
        return;
    };
    let (local, _) = run(&script, &["-q"]);
    for n in ["2", "3", "8"] {
        let (img, _) = run(&script, &["-q", "-n", n]);
        let (worst, off) = max_diff(&img, &local);
        eprintln!("-n {n}: worst {worst}, {off} pixels off by more than 1");
        // Within one level but for a ray that meets a coarse cell across a split face,
        // which the unsplit walk may accept whole while a piece, lacking the far side,
        // descends (see tests/split_render.rs): a few pixels at some views.
        assert!(
            off * 5_000 <= img.len() / 4,
            "-n {n}: {off} pixels off by more than 1"
        );
    }
}

#[test]
fn the_logger_names_every_renderer_and_q_silences_it() {
    let Some(script) = vortices_script("") else {
        return;
    };
    let (_, err) = run(&script, &["-n", "3"]);
    for id in ["raycaster 1/3", "raycaster 2/3", "raycaster 3/3"] {
        let tag = format!("[{id}] render complete: ");
        assert_eq!(err.matches(&tag).count(), 1, "{tag}\n{err}");
    }
    for id in ["compositor 1/2", "compositor 2/2"] {
        let tag = format!("[{id}] Compositing done; ");
        assert_eq!(err.matches(&tag).count(), 1, "{tag}\n{err}");
    }
    let (_, quiet) = run(&script, &["-q", "-n", "3"]);
    assert!(!quiet.contains("render complete"), "{quiet}");
}
