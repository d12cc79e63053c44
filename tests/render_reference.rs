//! The ray caster against the original renderer's pictures (`shared/reference/`):
//! vortices.hdf with sample.tfn (default options, and all options off) and test.tfn
//! (unlit), 300×300, default camera. Prints the match statistics of every comparison.
//!
//! A pixel matches when every channel (premultiplied R, G, B and alpha) is within 2 levels
//! of the reference.

use std::sync::atomic::AtomicBool;
use vfleet::camera::Camera;
use vfleet::grid::BBox;
use vfleet::image::Image;
use vfleet::render::{
    render, FastLightCache, RenderOptions, RenderSettings, TrilinearCorners, View,
};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{read_tfn, EvalRegion};

struct Match {
    exact: f64,
    within1: f64,
    within2: f64,
    within4: f64,
    worst: i32,
    /// Mean over pixels of the largest channel difference, in levels.
    mean: f64,
}

/// Compares `img` with `reference/<name>.png` (RGB) and `<name>_alpha.png`.
fn compare(img: &Image, name: &str) -> Option<Match> {
    let rgb_path = vfleet::shared::shared_file(&format!("reference/{name}.png"))?;
    let alpha_path = vfleet::shared::shared_file(&format!("reference/{name}_alpha.png"))?;
    let rgb = image::open(rgb_path)
        .expect("decode reference RGB")
        .to_rgb8();
    let alpha = image::open(alpha_path)
        .expect("decode reference alpha")
        .to_luma8();
    assert_eq!(
        (rgb.width() as usize, rgb.height() as usize),
        (img.width, img.height)
    );
    let (mut exact, mut w1, mut w2, mut w4, mut worst) = (0usize, 0usize, 0usize, 0usize, 0i32);
    let mut sum = 0i64;
    for y in 0..img.height {
        for x in 0..img.width {
            let p = img.get(x, y).0;
            let r = rgb.get_pixel(x as u32, y as u32).0;
            let a = alpha.get_pixel(x as u32, y as u32).0[0];
            let want = [r[0], r[1], r[2], a];
            let d = (0..4)
                .map(|c| (p[c] as i32 - want[c] as i32).abs())
                .max()
                .unwrap();
            exact += (d == 0) as usize;
            w1 += (d <= 1) as usize;
            w2 += (d <= 2) as usize;
            w4 += (d <= 4) as usize;
            worst = worst.max(d);
            sum += d as i64;
        }
    }
    let n = (img.width * img.height) as f64;
    let m = Match {
        exact: 100.0 * exact as f64 / n,
        within1: 100.0 * w1 as f64 / n,
        within2: 100.0 * w2 as f64 / n,
        within4: 100.0 * w4 as f64 / n,
        worst,
        mean: sum as f64 / n,
    };
    Some(m)
}

fn render_case(tfn: &str, settings: &RenderSettings) -> Option<Image> {
    let hdf = vfleet::shared::shared_file("legacy/vortices.hdf")?;
    let (vol, _info) = vfleet::volume::load(&hdf).expect("load vortices.hdf");
    render_volume(&vol, tfn, settings, 300)
}

/// `vol` under `legacy/TFN` at the default camera, `size`², with `settings`.
fn render_volume(
    vol: &vfleet::volume::DataVolume,
    tfn: &str,
    settings: &RenderSettings,
    size: usize,
) -> Option<Image> {
    let tfn = vfleet::shared::shared_file(&format!("legacy/{tfn}"))?;
    let tf = read_tfn(&tfn).expect("read .tfn");
    let sv = SampleVolume::build(&tf, &[vol], &EvalRegion::whole(vol.dims()))
        .expect("build sample volume");
    let view = View::new(Camera::for_bbox(&BBox::UNIT), size, size);
    let out = render(&sv, &view, settings, &AtomicBool::new(false)).expect("render");
    assert!(!out.aborted);
    Some(out.image)
}

/// The reference's synthetic 256³ float volume ([`vfleet::demo::synth256`]).
fn synth256() -> vfleet::volume::DataVolume {
    vfleet::demo::synth256::synth256()
}

fn check(tfn: &str, name: &str, label: &str, settings: &RenderSettings, min_within2: f64) {
    let Some(img) = render_case(tfn, settings) else {
        return;
    };
    check_image(&img, name, label, min_within2);
}

/// [`check`], and the mean error at most 0.3 levels (issue 14's bar).
fn check_close(tfn: &str, name: &str, label: &str, settings: &RenderSettings) {
    let Some(img) = render_case(tfn, settings) else {
        return;
    };
    check_image_close(&img, name, label);
}

fn check_image_close(img: &Image, name: &str, label: &str) {
    if let Some(m) = check_image(img, name, label, 99.0) {
        assert!(m.mean <= 0.3, "{name} [{label}]: mean error {:.3}", m.mean);
    }
}

fn check_image(img: &Image, name: &str, label: &str, min_within2: f64) -> Option<Match> {
    let m = compare(img, name)?;
    println!(
        "{name} [{label}]: exact {:.2}%  ≤1 {:.2}%  ≤2 {:.2}%  ≤4 {:.2}%  worst {}  mean {:.3}",
        m.exact, m.within1, m.within2, m.within4, m.worst, m.mean
    );
    assert!(
        m.within2 >= min_within2,
        "{name} [{label}]: only {:.2}% of pixels within 2 levels",
        m.within2
    );
    Some(m)
}

#[test]
fn sample_unlit_matches_the_original() {
    let s = RenderSettings {
        options: RenderOptions::NONE,
        ..Default::default()
    };
    check_close(
        "sample.tfn",
        "vortices_sample_unlit_300",
        "all options off",
        &s,
    );
}

#[test]
fn test_tfn_unlit_matches_the_original() {
    let s = RenderSettings {
        options: RenderOptions::NONE,
        ..Default::default()
    };
    check_close("test.tfn", "vortices_test_unlit_300", "all options off", &s);
}

/// The default picture (lighting + fast lighting). The original's fast-lighting bins held
/// whichever gradient was traced into them first in its trace order (quirk C-12, Fix: the
/// default per-gradient cache keeps every `-n` bit-identical); both are held to 99 % within
/// 2 levels and a mean of 0.3 (99.55 % and 99.92 %).
#[test]
fn sample_default_matches_the_original() {
    let s = RenderSettings::default();
    check_close(
        "sample.tfn",
        "vortices_sample_default_300",
        "default: fast, per-gradient cache",
        &s,
    );
    let bins = RenderSettings {
        fast_light_cache: FastLightCache::BinCentre,
        ..Default::default()
    };
    check(
        "sample.tfn",
        "vortices_sample_default_300",
        "fast, bin-centre table",
        &bins,
        0.0,
    );
    let first = RenderSettings {
        fast_light_cache: FastLightCache::FirstCome,
        ..Default::default()
    };
    check_close(
        "sample.tfn",
        "vortices_sample_default_300",
        "fast, first-come bins in the original's order",
        &first,
    );
    let exact = RenderSettings {
        options: RenderOptions {
            fast_light: false,
            ..Default::default()
        },
        ..Default::default()
    };
    check(
        "sample.tfn",
        "vortices_sample_default_300",
        "exact lighting",
        &exact,
        0.0,
    );
}

/// Trilinear mode with the GUI's other defaults (lighting, fast lighting). The original's
/// corner cache keeps stale corners in the volume's low faces (quirk T-1, reproduced by
/// default): 99.6 % within 2 levels with it, 93.9 % with the exact corners (the bounding
/// box's low-face lines, brighter by up to 67 levels).
#[test]
fn sample_trilinear_matches_the_original() {
    let s = RenderSettings {
        options: RenderOptions {
            trilinear: true,
            ..Default::default()
        },
        ..Default::default()
    };
    check_close(
        "sample.tfn",
        "vortices_sample_trilinear_default_300",
        "trilinear, lit, fast",
        &s,
    );
    let first = RenderSettings {
        fast_light_cache: FastLightCache::FirstCome,
        ..s
    };
    check_close(
        "sample.tfn",
        "vortices_sample_trilinear_default_300",
        "trilinear, first-come bins",
        &first,
    );
    let exact = RenderSettings {
        trilinear_corners: TrilinearCorners::Exact,
        ..s
    };
    check(
        "sample.tfn",
        "vortices_sample_trilinear_default_300",
        "trilinear, exact corners",
        &exact,
        93.5,
    );
}

/// Specular lighting with the GUI's other defaults: 98.5 % with the default per-gradient
/// cache, 99.8 % with the first-come bins.
#[test]
fn sample_specular_matches_the_original() {
    let s = RenderSettings {
        options: RenderOptions {
            specular: true,
            ..Default::default()
        },
        ..Default::default()
    };
    check(
        "sample.tfn",
        "vortices_sample_lit_specular_300",
        "specular, lit, fast",
        &s,
        98.0,
    );
    let first = RenderSettings {
        fast_light_cache: FastLightCache::FirstCome,
        ..s
    };
    check_close(
        "sample.tfn",
        "vortices_sample_lit_specular_300",
        "specular, first-come bins",
        &first,
    );
}

/// The 256³ float volume at 512², GUI defaults: 95.7 % with the default per-gradient
/// cache, 99.4 % with the first-come bins (the difference is the fast-lighting table,
/// which on a large volume holds many gradients per bin).
#[test]
fn synth256_default_matches_the_original() {
    if vfleet::shared::shared_file("reference/synth256_sample_default_512.png").is_none() {
        return;
    }
    let vol = synth256();
    let Some(img) = render_volume(&vol, "sample.tfn", &RenderSettings::default(), 512) else {
        return;
    };
    check_image(&img, "synth256_sample_default_512", "default", 95.0);
    let first = RenderSettings {
        fast_light_cache: FastLightCache::FirstCome,
        ..Default::default()
    };
    let Some(img) = render_volume(&vol, "sample.tfn", &first, 512) else {
        return;
    };
    check_image_close(&img, "synth256_sample_default_512", "first-come bins");
}
