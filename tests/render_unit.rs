//! Analytic checks of the ray caster on tiny volumes built through the real pipeline
//! (DataVolume → Table transfer function → SampleVolume): slab transmittance, a single
//! opaque voxel, the Opacity Limit with its rescale rule, hither clipping mid-cell, the
//! untraced background, thread-count independence and abort.

use glam::Vec3;
use std::sync::atomic::AtomicBool;
use vfleet::camera::Camera;
use vfleet::color::{trn8, Rgba8};
use vfleet::demo::{DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::render::{render, Quality, RenderOptions, RenderOutput, RenderSettings, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{EvalRegion, Table, TransferFunction};
use vfleet::volume::DataVolume;

/// An `n³` unit-cube volume whose byte is `f(i, j, k)`, coloured by a table that maps byte
/// 1 to `c` and everything else to transparent black.
fn volume(n: usize, c: Rgba8, f: impl Fn(usize, usize, usize) -> u8) -> SampleVolume {
    let mut data = vec![0u8; n * n * n];
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                data[(i * n + j) * n + k] = f(i, j, k);
            }
        }
    }
    let vol = DataVolume::from_bytes("t", [n; 3], BBox::UNIT, data).unwrap();
    let mut t = Table::new(0);
    t.entries[1] = c;
    let tf = TransferFunction::Table(t);
    SampleVolume::build(&tf, &[&vol], &EvalRegion::whole([n; 3])).unwrap()
}

/// One parallel ray along −z at world `(x, y)`: a 1×1 parallel view's only ray starts at
/// `from`.
fn one_ray(
    sv: &SampleVolume,
    x: f32,
    y: f32,
    hither: f32,
    settings: &RenderSettings,
) -> RenderOutput {
    let cam = Camera {
        from: Vec3::new(x, y, 5.0),
        at: Vec3::new(x, y, 0.0),
        up: Vec3::Y,
        fovea_deg: 15.0,
        hither,
        yon: 10.0,
        parallel: true,
    };
    render(sv, &View::new(cam, 1, 1), settings, &AtomicBool::new(false)).unwrap()
}

fn unlit() -> RenderSettings {
    RenderSettings {
        options: RenderOptions::NONE,
        ..Default::default()
    }
}

fn close(got: Rgba8, want: [f32; 4]) {
    for c in 0..4 {
        let w = trn8(want[c]) as i32;
        assert!(
            (got.0[c] as i32 - w).abs() <= 1,
            "channel {c}: got {got:?}, want {want:?}"
        );
    }
}

#[test]
fn homogeneous_slab_transmittance() {
    // Alpha byte 20 throughout; the ray crosses 1 world unit = 8 voxels; size_scale = 8.
    let c = Rgba8::new(200, 100, 50, 20);
    let sv = volume(8, c, |_, _, _| 1);
    let out = one_ray(&sv, 0.01, 0.02, 0.05, &unlit());
    let a = 1.0 - (-(20.0f32 / 255.0) * 8.0 * 1.0).exp();
    close(
        out.image.pixels[0],
        [200.0 / 255.0 * a, 100.0 / 255.0 * a, 50.0 / 255.0 * a, a],
    );
    assert_eq!(out.stats.rays_traced, 1);
    assert_eq!(out.stats.rays_terminated, 0);
    // A uniform volume has zero error: one coarse level-1 cell per octant is accepted.
    assert!(out.stats.cells_integrated <= 2, "{:?}", out.stats);
}

#[test]
fn single_opaque_voxel() {
    // Voxel (4, 4, 4) of 8³, alpha 255, white: crossed along z over dz = 1/8, so
    // α = 1 − exp(−1·8·(1/8)) = 1 − 1/e.
    let sv = volume(8, Rgba8::new(255, 255, 255, 255), |i, j, k| {
        (i == 4 && j == 4 && k == 4) as u8
    });
    let centre = -0.5 + 4.5 / 8.0;
    let out = one_ray(&sv, centre, centre, 0.05, &unlit());
    let a = 1.0 - (-1.0f32).exp();
    close(out.image.pixels[0], [a, a, a, a]);
    assert_eq!(out.image.pixels[0].a(), 161);
    // A ray beside it sees nothing.
    let miss = one_ray(&sv, centre + 0.125, centre, 0.05, &unlit());
    assert_eq!(miss.image.pixels[0], Rgba8::CLEAR);
    assert_eq!(miss.stats.rays_traced, 1);
}

#[test]
fn opacity_limit_terminates_and_rescales() {
    // Uniform, so each octant is one accepted level-1 cell of length 0.5: after the first
    // A = 1 − exp(−(160/255)·8·0.5) ≈ 0.919, which rounds to 234 ≥ 230 before the second.
    let c = Rgba8::new(200, 100, 50, 160);
    let sv = volume(8, c, |_, _, _| 1);
    let out = one_ray(&sv, 0.01, 0.02, 0.05, &unlit());
    assert_eq!(out.stats.rays_terminated, 1);
    // Rescaled to full opacity: the colour of a uniform medium is its own colour.
    close(
        out.image.pixels[0],
        [200.0 / 255.0, 100.0 / 255.0, 50.0 / 255.0, 1.0],
    );
    assert_eq!(out.image.pixels[0].a(), 255);
    // With the limit at 255 nothing is rescaled: A = 1 − exp(−(160/255)·8) < 1.
    let mut s = unlit();
    s.quality = Quality {
        opacity_limit: 255,
        ..Quality::default()
    };
    let out = one_ray(&sv, 0.01, 0.02, 0.05, &s);
    assert_eq!(out.stats.rays_terminated, 0);
    let a = 1.0 - (-(160.0f32 / 255.0) * 8.0).exp();
    close(
        out.image.pixels[0],
        [200.0 / 255.0 * a, 100.0 / 255.0 * a, 50.0 / 255.0 * a, a],
    );
}

#[test]
fn crossing_the_limit_in_the_last_cell_is_not_rescaled() {
    // One opaque voxel on the back face at opacity scale 10: α = 1 − e^(−10) crosses the
    // limit inside the ray's last cell, so no later cell triggers the rescale (C-40).
    let sv = volume(8, Rgba8::new(255, 0, 0, 255), |i, j, k| {
        (i == 4 && j == 4 && k == 0) as u8
    });
    let centre = -0.5 + 4.5 / 8.0;
    let s = RenderSettings {
        opacity_scale: 10.0,
        ..unlit()
    };
    let out = one_ray(&sv, centre, centre, 0.05, &s);
    assert_eq!(out.stats.rays_terminated, 0);
    let a = 1.0 - (-10.0f32).exp();
    close(out.image.pixels[0], [a, 0.0, 0.0, a]);
    assert!(out.image.pixels[0].a() < 255);
}

#[test]
fn hither_clipping_starts_mid_cell() {
    // The box spans z ∈ [−0.5, 0.5], the eye is at z = 5: hither 4.8 starts at z = 0.2,
    // 2.4 voxels into the 8, leaving 0.7 world units.
    let c = Rgba8::new(255, 255, 255, 20);
    let sv = volume(8, c, |_, _, _| 1);
    let out = one_ray(&sv, 0.01, 0.02, 4.8, &unlit());
    let a = 1.0 - (-(20.0f32 / 255.0) * 8.0 * 0.7).exp();
    close(out.image.pixels[0], [a, a, a, a]);
    // Hither beyond the box: nothing traced.
    let out = one_ray(&sv, 0.01, 0.02, 5.6, &unlit());
    assert_eq!(out.stats.rays_traced, 0);
    assert_eq!(out.image.pixels[0], Rgba8::CLEAR);
}

#[test]
fn opacity_minimum_skips_faint_cells() {
    let sv = volume(8, Rgba8::new(255, 255, 255, 2), |_, _, _| 1);
    let out = one_ray(&sv, 0.01, 0.02, 0.05, &unlit());
    assert_eq!(out.image.pixels[0], Rgba8::CLEAR);
    let s = RenderSettings {
        quality: Quality {
            opacity_min: 1,
            ..Quality::default()
        },
        ..unlit()
    };
    assert!(one_ray(&sv, 0.01, 0.02, 0.05, &s).image.pixels[0].a() > 0);
}

fn demo_volume() -> SampleVolume {
    let vol = vfleet::demo::volume(&DemoSpec::cube(40, Kind::Mixed), BBox::UNIT).unwrap();
    let tf = TransferFunction::sum_of([
        TransferFunction::Table(vfleet::demo::ramp_table(0, 128, 3)),
        TransferFunction::BoundBox,
    ]);
    SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims())).unwrap()
}

#[test]
fn image_is_identical_for_any_thread_count() {
    let sv = demo_volume();
    let mut view = View::new(Camera::for_bbox(&BBox::UNIT), 123, 97);
    view.model = vfleet::camera::Orientation::rotation(30.0, Vec3::new(1.0, 1.0, 0.0)).0;
    for settings in [
        RenderSettings::default(),
        RenderSettings {
            options: RenderOptions {
                specular: true,
                ..Default::default()
            },
            ..Default::default()
        },
        unlit(),
    ] {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| render(&sv, &view, &settings, &AtomicBool::new(false)).unwrap())
        };
        let one = run(1);
        let four = run(4);
        assert_eq!(one, four);
        assert!(one.stats.rays_traced > 0 && one.image.pixels.iter().any(|p| p.a() > 0));
        // Every traced pixel lies inside the reported rectangle.
        let r = one.rect.unwrap();
        for y in 0..view.height {
            for x in 0..view.width {
                if one.image.get(x, y).a() > 0 {
                    assert!(x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1);
                }
            }
        }
    }
}

#[test]
fn abort_returns_the_partial_image() {
    let sv = demo_volume();
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 64, 64);
    let out = render(
        &sv,
        &view,
        &RenderSettings::default(),
        &AtomicBool::new(true),
    )
    .unwrap();
    assert!(out.aborted);
    assert_eq!(out.image.pixels.len(), 64 * 64);
    assert!(out.image.pixels.iter().all(|p| *p == Rgba8::CLEAR));
    assert_eq!(out.stats.rays_traced, 0);
}

#[test]
fn bad_inputs_are_errors() {
    let sv = demo_volume();
    let mut cam = Camera::for_bbox(&BBox::UNIT);
    cam.at = cam.from;
    assert!(render(
        &sv,
        &View::new(cam, 8, 8),
        &RenderSettings::default(),
        &AtomicBool::new(false)
    )
    .is_err());
    let s = RenderSettings {
        opacity_scale: f32::NAN,
        ..Default::default()
    };
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 8, 8);
    assert!(render(&sv, &view, &s, &AtomicBool::new(false)).is_err());
    // An empty image is fine.
    let out = render(
        &sv,
        &View::new(Camera::for_bbox(&BBox::UNIT), 0, 5),
        &RenderSettings::default(),
        &AtomicBool::new(false),
    )
    .unwrap();
    assert!(out.image.pixels.is_empty() && out.rect.is_none());
}
