//! The shear-warp renderer against the ray caster's trilinear picture of the same state
//! (same sample volume, transfer function, lighting, opacity scale and view), on the
//! vortices data set (shared legacy file; skipped when missing) and on the demo volume,
//! in parallel and perspective projection; and its own properties (same bits for any
//! thread count, hither/yon, views from inside the volume).
//!
//! # The error bound, from the method's resampling
//!
//! Per pixel the difference is the largest of the four channels (premultiplied, in byte
//! levels). Shear-warp resamples twice where the ray caster samples once: bilinearly
//! within each slice and again bilinearly in the warp to the final image, and its samples
//! lie on the slices (spaced `1/cos θ` voxels along the ray) with one opacity correction
//! per image. Where the data are smooth the two pictures agree to a level or two (the
//! demo volume: means of 0.2–0.7 levels). The error sits at edges: each tent filter is
//! one voxel wide, and the ray caster's trilinear mode keeps the cells that pass its
//! accuracy test constant (sharp-edged), so at an edge of contrast `Δ` the pictures differ
//! by up to about `Δ/2` within half a voxel of it, i.e. over bands one voxel wide. The
//! vortices data set at 300² shows its 48³ voxels 4.7 pixels wide, with one-voxel box
//! lines of full contrast across the picture: such bands cover up to a fifth of its
//! image. Bounds: a mean of 6 levels (2.4 % of full scale) and a 99th percentile of 64
//! levels (a full-contrast edge misplaced by a quarter of a voxel).

use std::sync::atomic::AtomicBool;
use vfleet::camera::Camera;
use vfleet::grid::BBox;
use vfleet::render::{render, RenderOptions, RenderSettings, ShearWarp, ShearWarpError, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{read_tfn, EvalRegion, TransferFunction};

/// The bounds of the module documentation.
const MEAN_BOUND: f64 = 6.0;
const P99_BOUND: u8 = 64;

fn trilinear() -> RenderSettings {
    RenderSettings {
        options: RenderOptions {
            trilinear: true,
            ..RenderOptions::default()
        },
        ..RenderSettings::default()
    }
}

/// Shear-warp against the trilinear ray caster for `view`; returns the measured error.
fn compare(label: &str, sv: &SampleVolume, view: &View, settings: &RenderSettings) -> (f64, u8) {
    let abort = AtomicBool::new(false);
    let rc = render(sv, view, settings, &abort).expect("ray cast");
    let sw = ShearWarp::new()
        .render(sv, view, settings, &abort)
        .expect("shear-warp");
    let covered = rc.image.pixels.iter().filter(|p| p.a() > 0).count();
    assert!(
        covered * 20 > rc.image.pixels.len(),
        "{label}: the volume covers too little of the image to mean something"
    );
    let (mean, p99) = rc.image.difference_mean_p99(&sw.image);
    if let Ok(dir) = std::env::var("SW_DUMP") {
        let f = label.replace(' ', "_");
        rc.image
            .save(
                std::path::Path::new(&format!("{dir}/{f}_rc.png")),
                vfleet::image::ImageFormat::Png,
            )
            .unwrap();
        sw.image
            .save(
                std::path::Path::new(&format!("{dir}/{f}_sw.png")),
                vfleet::image::ImageFormat::Png,
            )
            .unwrap();
    }
    println!("{label}: mean {mean:.3} levels, 99th percentile {p99} levels");
    assert!(
        mean <= MEAN_BOUND && p99 <= P99_BOUND,
        "{label}: mean {mean:.3} (bound {MEAN_BOUND}), 99th percentile {p99} (bound {P99_BOUND})"
    );
    assert_eq!(rc.rect.is_some(), sw.rect.is_some());
    (mean, p99)
}

fn demo_volume(n: usize) -> SampleVolume {
    use vfleet::demo::{DemoSpec, Kind};
    let vol = vfleet::demo::volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT).unwrap();
    let tf = TransferFunction::Table(vfleet::demo::ramp_table(40, 160, 4));
    SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims())).unwrap()
}

fn vortices() -> Option<SampleVolume> {
    let hdf = vfleet::shared::shared_file("legacy/vortices.hdf")?;
    let tfn = vfleet::shared::shared_file("legacy/sample.tfn")?;
    let (vol, _) = vfleet::volume::load(&hdf).expect("load vortices.hdf");
    let tf = read_tfn(&tfn).expect("read sample.tfn");
    Some(SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims())).unwrap())
}

/// The views compared: the start-up camera, parallel and perspective, unrotated and
/// turned off the axes (so the slices are sheared in both directions).
fn views(size: usize) -> Vec<(String, View)> {
    let mut out = Vec::new();
    let turned = glam::Mat3::from_rotation_y(0.5) * glam::Mat3::from_rotation_x(0.35);
    for parallel in [true, false] {
        for (name, model) in [("front", glam::Mat3::IDENTITY), ("turned", turned)] {
            let mut cam = Camera::for_bbox(&BBox::UNIT);
            cam.parallel = parallel;
            let mut v = View::new(cam, size, size);
            v.model = model;
            let p = if parallel { "parallel" } else { "perspective" };
            out.push((format!("{p} {name}"), v));
        }
    }
    out
}

#[test]
fn vortices_match_the_trilinear_ray_caster() {
    let Some(sv) = vortices() else {
        return;
    };
    for (label, view) in views(300) {
        compare(&format!("vortices {label}"), &sv, &view, &trilinear());
    }
}

#[test]
fn demo_volume_matches_the_trilinear_ray_caster() {
    let sv = demo_volume(96);
    for (label, view) in views(256) {
        compare(&format!("demo 96³ {label}"), &sv, &view, &trilinear());
    }
    // Unlit, and with specular highlights and a larger opacity scale.
    let (_, view) = views(256).swap_remove(3);
    let mut s = trilinear();
    s.options.use_light = false;
    compare("demo 96³ perspective turned, unlit", &sv, &view, &s);
    let mut s = trilinear();
    s.options.specular = true;
    s.opacity_scale = 3.0;
    compare("demo 96³ perspective turned, specular ×3", &sv, &view, &s);
}

#[test]
fn any_thread_count_gives_the_same_picture() {
    let sv = demo_volume(64);
    for (_, view) in views(200) {
        let mut images = Vec::new();
        for threads in [1, 2, 3, 5] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let out = pool.install(|| {
                ShearWarp::new()
                    .render(&sv, &view, &trilinear(), &AtomicBool::new(false))
                    .unwrap()
            });
            images.push(out);
        }
        for o in &images[1..] {
            assert_eq!(o.image, images[0].image);
            // Voxels shaded depend on the band size (so on the thread count); the rest not.
            let (a, b) = (o.stats, images[0].stats);
            assert_eq!(
                (a.rays_traced, a.rays_terminated, a.cells_integrated),
                (b.rays_traced, b.rays_terminated, b.cells_integrated)
            );
        }
    }
}

#[test]
fn hither_and_yon_cut_the_volume_as_the_ray_caster_does() {
    let sv = demo_volume(64);
    for parallel in [true, false] {
        let mut cam = Camera::for_bbox(&BBox::UNIT);
        cam.parallel = parallel;
        let d = (cam.from - cam.at).length();
        // A slab through the middle of the volume.
        cam.hither = d - 0.15;
        cam.yon = d + 0.2;
        let view = View::new(cam, 200, 200);
        let s = trilinear();
        let abort = AtomicBool::new(false);
        let whole = ShearWarp::new()
            .render(
                &sv,
                &View::new(
                    Camera {
                        parallel,
                        ..Camera::for_bbox(&BBox::UNIT)
                    },
                    200,
                    200,
                ),
                &s,
                &abort,
            )
            .unwrap();
        let cut = ShearWarp::new().render(&sv, &view, &s, &abort).unwrap();
        assert_ne!(whole.image, cut.image, "the clip planes change the picture");
        let rc = render(&sv, &view, &s, &abort).unwrap();
        let (mean, p99) = rc.image.difference_mean_p99(&cut.image);
        println!("clipped, parallel {parallel}: mean {mean:.3}, 99th percentile {p99}");
        assert!(mean <= MEAN_BOUND && p99 <= P99_BOUND);
        // Everything beyond yon or before hither: nothing.
        let mut none = cam;
        none.hither = d + 5.0;
        none.yon = d + 6.0;
        let out = ShearWarp::new()
            .render(&sv, &View::new(none, 200, 200), &s, &abort)
            .unwrap();
        assert!(out.image.pixels.iter().all(|p| p.a() == 0));
    }
}

#[test]
fn views_from_inside_render_or_say_why_not() {
    let sv = demo_volume(64);
    let s = trilinear();
    let abort = AtomicBool::new(false);
    // Inside, looking along −z with the default fovea: every ray goes the same way.
    let cam = Camera {
        from: glam::Vec3::new(0.1, 0.05, 0.3),
        at: glam::Vec3::new(0.1, 0.05, -0.5),
        hither: 0.01,
        yon: 10.0,
        ..Camera::for_bbox(&BBox::UNIT)
    };
    let view = View::new(cam, 200, 200);
    let sw = ShearWarp::new().render(&sv, &view, &s, &abort).unwrap();
    let rc = render(&sv, &view, &s, &abort).unwrap();
    assert!(sw.image.pixels.iter().any(|p| p.a() > 0));
    let (mean, p99) = rc.image.difference_mean_p99(&sw.image);
    println!("inside view: mean {mean:.3}, 99th percentile {p99}");
    assert!(mean <= MEAN_BOUND, "inside view: mean {mean:.3}");
    // Inside, looking along a diagonal with a wide field: no axis works.
    let cam = Camera {
        from: glam::Vec3::ZERO,
        at: glam::Vec3::new(0.5, 0.0, -0.5),
        fovea_deg: 100.0,
        hither: 0.01,
        ..Camera::for_bbox(&BBox::UNIT)
    };
    let err = ShearWarp::new()
        .render(&sv, &View::new(cam, 100, 100), &s, &abort)
        .unwrap_err();
    assert_eq!(err, ShearWarpError::InsideView);
    assert!(err.to_string().contains("set_control renderer raycast"));
}

#[test]
fn encodings_stay_within_twice_the_sample_volume() {
    let sv = demo_volume(64);
    let abort = AtomicBool::new(false);
    let mut sw = ShearWarp::new();
    let s = RenderSettings::default();
    for model in [
        glam::Mat3::IDENTITY,
        glam::Mat3::from_rotation_y(1.3),
        glam::Mat3::from_rotation_x(1.3),
    ] {
        let mut v = View::new(Camera::for_bbox(&BBox::UNIT), 64, 64);
        v.model = model;
        sw.render(&sv, &v, &s, &abort).unwrap();
        assert!(sw.encoding_bytes() <= 2 * sv.cell_bytes());
    }
    // This volume is mostly transparent: all three encodings fit.
    assert_eq!(sw.encoded_axes(), vec![2, 0, 1]);
    println!(
        "sample volume {} bytes, three encodings {} bytes",
        sv.cell_bytes(),
        sw.encoding_bytes()
    );
}
