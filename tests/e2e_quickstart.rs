//! The guide's Quick Start through the `vfleet` binary, compared with the original's
//! reference renders in `../shared/reference/`.

mod common;

use common::*;
use vfleet::shared::shared_file;

fn quickstart(tfn: &str, extra: &str, reference: &str) {
    let (Some(hdf), Some(tfn), Some(rgb), Some(alpha)) = (
        shared_file("legacy/vortices.hdf"),
        shared_file(&format!("legacy/{tfn}")),
        shared_file(&format!("reference/{reference}.png")),
        shared_file(&format!("reference/{reference}_alpha.png")),
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let script = format!(
        "load_data {}\nload_tfun {}\n{extra}\nrender\nsave_image out.tiff\n",
        hdf.display(),
        tfn.display()
    );
    std::fs::write(dir.path().join("s.tcl"), script).unwrap();
    let out = run_vfleet(dir.path(), &["-q", "-s", "s.tcl"]);
    assert!(
        out.status.success(),
        "vfleet failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (px, w, h) = read_rgba(&dir.path().join("out.tiff"));
    let m = compare_with_reference(&px, w, h, &rgb, &alpha, 2);
    eprintln!(
        "{reference}: {:.3}% of pixels within 2 levels, max diff {}",
        100.0 * m.fraction(),
        m.max_diff
    );
    assert!(
        m.fraction() >= 0.99,
        "{reference}: only {:.3}% within 2 levels",
        100.0 * m.fraction()
    );
}

#[test]
fn default_settings_match_the_original() {
    quickstart("sample.tfn", "", "vortices_sample_default_300");
}

#[test]
fn unlit_sample_matches_the_original() {
    quickstart(
        "sample.tfn",
        "set_control use_lighting 0\nset_control fast_lighting 0\nset_control specular 0\nset_control trilinear 0",
        "vortices_sample_unlit_300",
    );
}

#[test]
fn unlit_test_tfn_matches_the_original() {
    quickstart(
        "test.tfn",
        "set_control use_lighting 0\nset_control fast_lighting 0\nset_control specular 0\nset_control trilinear 0",
        "vortices_test_unlit_300",
    );
}
