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
use vfleet::render::{render, FastLightCache, RenderOptions, RenderSettings, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{read_tfn, EvalRegion};

struct Match {
    exact: f64,
    within1: f64,
    within2: f64,
    within4: f64,
    worst: i32,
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
        }
    }
    let n = (img.width * img.height) as f64;
    let m = Match {
        exact: 100.0 * exact as f64 / n,
        within1: 100.0 * w1 as f64 / n,
        within2: 100.0 * w2 as f64 / n,
        within4: 100.0 * w4 as f64 / n,
        worst,
    };
    Some(m)
}

fn render_case(tfn: &str, settings: &RenderSettings) -> Option<Image> {
    let hdf = vfleet::shared::shared_file("legacy/vortices.hdf")?;
    let tfn = vfleet::shared::shared_file(&format!("legacy/{tfn}"))?;
    let (vol, _info) = vfleet::volume::load(&hdf).expect("load vortices.hdf");
    let tf = read_tfn(&tfn).expect("read .tfn");
    let sv = SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims()))
        .expect("build sample volume");
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 300, 300);
    let out = render(&sv, &view, settings, &AtomicBool::new(false)).expect("render");
    assert!(!out.aborted);
    Some(out.image)
}

fn check(tfn: &str, name: &str, label: &str, settings: &RenderSettings, min_within2: f64) {
    let Some(img) = render_case(tfn, settings) else {
        return;
    };
    let Some(m) = compare(&img, name) else { return };
    println!(
        "{name} [{label}]: exact {:.2}%  ≤1 {:.2}%  ≤2 {:.2}%  ≤4 {:.2}%  worst {}",
        m.exact, m.within1, m.within2, m.within4, m.worst
    );
    assert!(
        m.within2 >= min_within2,
        "{name} [{label}]: only {:.2}% of pixels within 2 levels",
        m.within2
    );
}

#[test]
fn sample_unlit_matches_the_original() {
    let s = RenderSettings {
        options: RenderOptions::NONE,
        ..Default::default()
    };
    check(
        "sample.tfn",
        "vortices_sample_unlit_300",
        "all options off",
        &s,
        99.0,
    );
}

#[test]
fn test_tfn_unlit_matches_the_original() {
    let s = RenderSettings {
        options: RenderOptions::NONE,
        ..Default::default()
    };
    check(
        "test.tfn",
        "vortices_test_unlit_300",
        "all options off",
        &s,
        99.0,
    );
}

/// The default picture (lighting + fast lighting). The original's fast-lighting bins held
/// whichever gradient was traced into them first, which no deterministic renderer can
/// reproduce; the per-gradient cache is the measured best choice (99.55 % within 2 levels),
/// held to the same 99 % as the unlit pictures.
#[test]
fn sample_default_matches_the_original() {
    let s = RenderSettings::default();
    check(
        "sample.tfn",
        "vortices_sample_default_300",
        "default: fast, per-gradient cache",
        &s,
        99.0,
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
