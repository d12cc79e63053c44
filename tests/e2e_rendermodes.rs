//! The rendering options through the `vfleet` binary: the opacity scale set before any data
//! and kept across sample-volume rebuilds (quirk C-16 fixed), trilinear interpolation and
//! 3D mipmapping selected with `set_control`, and the Camera Controls quantisation of
//! scripted cameras (quirk C-38 kept).

mod common;

use common::*;
use std::path::Path;

/// A temporary folder with a 32³ demo volume `v.h5` and the example transfer function
/// `t.tfn`.
fn setup() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(32, vfleet::demo::Kind::Mixed),
        &dir.path().join("v.h5"),
    )
    .unwrap();
    let tfn = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    std::fs::copy(tfn, dir.path().join("t.tfn")).unwrap();
    dir
}

/// Runs `script` in `dir` and returns its standard output; the script must succeed.
fn run_ok(dir: &Path, script: &str) -> String {
    let out = run_script(dir, "s.tcl", script);
    assert!(
        out.status.success(),
        "vfleet failed: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn pixels(dir: &Path, name: &str) -> Vec<u8> {
    read_rgba(&dir.join(name)).0
}

fn alpha_sum(px: &[u8]) -> u64 {
    px.chunks(4).map(|p| p[3] as u64).sum()
}

#[test]
fn opacity_scale_is_kept_before_data_and_across_rebuilds() {
    let dir = setup();
    let d = dir.path();
    run_ok(
        d,
        "set_control opacity 2.0\nload_data v.h5\nload_tfun t.tfn\nresize_image 40 40\n\
         render\nsave_image a.tiff\n\
         load_tfun t.tfn\nrender\nsave_image b.tiff\n\
         set_control opacity 1\nrender\nsave_image c.tiff\nputs [get_control opacity]\n",
    );
    run_ok(
        d,
        "load_data v.h5\nload_tfun t.tfn\nresize_image 40 40\nset_control opacity 2.0\n\
         render\nsave_image d.tiff\n",
    );
    let (a, b, c, e) = (
        pixels(d, "a.tiff"),
        pixels(d, "b.tiff"),
        pixels(d, "c.tiff"),
        pixels(d, "d.tiff"),
    );
    // Set before any sample volume existed, kept when load_tfun rebuilt it.
    assert_eq!(a, b);
    assert_eq!(a, e);
    // And it matters: twice the optical length is more opaque.
    assert_ne!(a, c);
    assert!(alpha_sum(&a) > alpha_sum(&c));
}

#[test]
fn trilinear_and_mipmap_are_selected_with_set_control() {
    let dir = setup();
    let d = dir.path();
    // 24² of a 32³ volume: rays at the volume are farther apart (≈ 0.05) than voxels
    // (1/32), so mipmapping applies.
    let out = run_ok(
        d,
        "load_data v.h5\nload_tfun t.tfn\nresize_image 24 24\nrender\nsave_image base.tiff\n\
         set_control trilinear 1\nputs [get_control trilin]\nrender\nsave_image tri.tiff\n\
         set_control trilin 0\nset_control mipmap yes\nputs [get_control mipmap]\nrender\nsave_image mip.tiff\n\
         set_control trilin on\nrender\nsave_image both.tiff\n\
         set_control trilin off\nset_control mipmap false\nrender\nsave_image again.tiff\n\
         puts [catch {set_control trilin maybe} m]\n",
    );
    assert_eq!(out, "1\n1\n1\n");
    let base = pixels(d, "base.tiff");
    for name in ["tri.tiff", "mip.tiff", "both.tiff"] {
        let px = pixels(d, name);
        assert_eq!(px.len(), base.len());
        assert_ne!(px, base, "{name} should differ from the default picture");
        assert!(alpha_sum(&px) > 0);
    }
    assert_ne!(pixels(d, "tri.tiff"), pixels(d, "both.tiff"));
    // Switching both off again gives the default picture back.
    assert_eq!(pixels(d, "again.tiff"), base);
}

/// `set_control corners`: trilinear mode's corners from the original's cache (quirk T-1,
/// the default) dim the bounding box's lines in the low faces, which `exact` draws whole.
#[test]
fn trilinear_corners_are_selected_with_set_control() {
    let dir = setup();
    let d = dir.path();
    let out = run_ok(
        d,
        "load_data v.h5\nload_tfun t.tfn\nresize_image 64 64\nset_control trilin 1\n\
         puts [get_control corners]\nrender\nsave_image o.tiff\n\
         set_control corners exact\nputs [get_control corners]\nrender\nsave_image e.tiff\n\
         set_control corners original\nrender\nsave_image o2.tiff\n\
         puts [catch {set_control corners sideways} m]$m\n",
    );
    assert_eq!(
        out.lines().collect::<Vec<_>>(),
        [
            "original",
            "exact",
            "1bad corners \"sideways\": must be original or exact"
        ]
    );
    let (o, e) = (pixels(d, "o.tiff"), pixels(d, "e.tiff"));
    assert_eq!(o, pixels(d, "o2.tiff"));
    assert_ne!(o, e);
    assert!(
        alpha_sum(&e) > alpha_sum(&o),
        "exact corners draw the low-face lines whole"
    );
}

#[test]
fn scripted_cameras_are_quantised_like_the_dialog() {
    let dir = setup();
    let d = dir.path();
    let out = run_ok(
        d,
        "load_data v.h5\nload_tfun t.tfn\nresize_image 32 32\nrender\nsave_image base.tiff\n\
         camera set_from 0.0004 -0.0004 5.0003\ncamera set_fovea 15.9\ncamera set_up 0 1.0002 0\n\
         puts [camera get]\nrender\nsave_image q.tiff\n\
         camera set_fovea 120\nputs [dict get [camera get] fovea]\n\
         camera set_hither_yon 3 2\nputs [dict get [camera get] hither]\n\
         camera set_hither_yon 1 -4\nputs [list [dict get [camera get] hither] [dict get [camera get] yon]]\n\
         puts [catch {camera dolly} m]:$m\nputs [catch {camera twist a} m]:$m\n",
    );
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[0],
        "from {0.0 0.0 5.0} at {0.0 0.0 0.0} up {0.0 1.0 0.0} fovea 15.0 hither 0.05 yon 7.5 projection perspective"
    );
    // Rounded to 3 decimals and an integer fovea: the default camera again.
    assert_eq!(pixels(d, "q.tiff"), pixels(d, "base.tiff"));
    assert_eq!(lines[1], "90.0");
    assert_eq!(lines[2], "2.0");
    assert_eq!(lines[3], "0.0 0.0");
    assert_eq!(
        lines[4],
        "1:wrong # args: should be \"camera dolly amount\""
    );
    assert!(
        lines[5].starts_with("1:expected floating-point number but got \"a\""),
        "{}",
        lines[5]
    );
}
