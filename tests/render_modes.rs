//! Every rendering option against analytic or hand-checked expectations, on tiny volumes
//! built through the real pipeline (DataVolume → Table transfer function → SampleVolume):
//!
//! * trilinear interpolation (§5.9) with its acceptance test (quirk C-35 kept), 3D
//!   mipmapping (§5.7, both starts of the blend factor, quirk C-2), both together;
//! * a gradient ramp under diffuse lighting, specular highlights (which add opacity, C-6);
//! * parallel projection (width from fovea and viewing distance) and parallel versus
//!   perspective at a large distance;
//! * yon per cell (C-34), views from inside the volume, hither cut-aways (spheres in
//!   perspective), the opacity scale.

use glam::Vec3;
use std::sync::atomic::AtomicBool;
use vfleet::camera::Camera;
use vfleet::color::{trn8, Rgba8};
use vfleet::demo::{DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::render::{
    render, AccuracyRule, MipmapBlend, Quality, RenderOptions, RenderOutput, RenderSettings, View,
};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{EvalRegion, Table, TransferFunction};
use vfleet::volume::DataVolume;

/// A volume of `dims` voxels in `bbox` whose byte is `f(i, j, k)`, coloured by a table with
/// the given entries (every other byte transparent black).
fn volume_in(
    dims: [usize; 3],
    bbox: BBox,
    table: &[(u8, Rgba8)],
    f: impl Fn(usize, usize, usize) -> u8,
) -> SampleVolume {
    let mut data = vec![0u8; dims[0] * dims[1] * dims[2]];
    for i in 0..dims[0] {
        for j in 0..dims[1] {
            for k in 0..dims[2] {
                data[(i * dims[1] + j) * dims[2] + k] = f(i, j, k);
            }
        }
    }
    let vol = DataVolume::from_bytes("t", dims, bbox, data).unwrap();
    let mut t = Table::new(0);
    for &(b, c) in table {
        t.entries[b as usize] = c;
    }
    let tf = TransferFunction::Table(t);
    SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(dims)).unwrap()
}

/// An `n³` unit cube, byte 1 coloured `c`.
fn volume(n: usize, c: Rgba8, f: impl Fn(usize, usize, usize) -> u8) -> SampleVolume {
    volume_in([n; 3], BBox::UNIT, &[(1, c)], f)
}

/// The single ray of a 1×1 parallel view from `from` towards `at` (its origin is `from`).
fn ray_from(
    sv: &SampleVolume,
    from: Vec3,
    at: Vec3,
    up: Vec3,
    fovea_deg: f32,
    settings: &RenderSettings,
) -> RenderOutput {
    let cam = Camera {
        from,
        at,
        up,
        fovea_deg,
        hither: 0.05,
        yon: 20.0,
        parallel: true,
    };
    render(sv, &View::new(cam, 1, 1), settings, &AtomicBool::new(false)).unwrap()
}

/// One parallel ray along −z at world `(x, y)`, hither 0.05 and the given yon.
fn ray_z(sv: &SampleVolume, x: f32, y: f32, yon: f32, settings: &RenderSettings) -> RenderOutput {
    let cam = Camera {
        from: Vec3::new(x, y, 5.0),
        at: Vec3::new(x, y, 0.0),
        up: Vec3::Y,
        fovea_deg: 15.0,
        hither: 0.05,
        yon,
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

fn with(options: RenderOptions) -> RenderSettings {
    RenderSettings {
        options,
        ..Default::default()
    }
}

fn opts(trilinear: bool, mipmap: bool) -> RenderOptions {
    RenderOptions {
        trilinear,
        mipmap,
        ..RenderOptions::NONE
    }
}

/// Every channel within `tol` levels of `trn8(want)`.
fn near(got: Rgba8, want: [f32; 4], tol: i32) {
    for c in 0..4 {
        let w = trn8(want[c]) as i32;
        assert!(
            (got.0[c] as i32 - w).abs() <= tol,
            "channel {c}: got {got:?}, want {:?} ({want:?})",
            want.map(trn8)
        );
    }
}

/// The slab formula: a homogeneous medium of straight colour `c`, extinction `a` per unit
/// of optical length, crossed over optical length `tau`.
fn slab(c: [f32; 3], a: f32, tau: f32) -> [f32; 4] {
    let alpha = 1.0 - (-a * tau).exp();
    [c[0] * alpha, c[1] * alpha, c[2] * alpha, alpha]
}

// ---------------------------------------------------------------- trilinear (§5.9)

#[test]
fn trilinear_keeps_constant_cells_that_pass_the_accuracy_test() {
    // Quirk C-35 kept: a uniform volume has error 0 everywhere, so every cell passes and is
    // integrated as a constant cell — the picture is the basic one, bit for bit.
    // The ray spacing 0.2 (a 1×1 parallel view, 2·5·tan(φ/2)) lies between one and two
    // voxels, so mipmapping is active for it (see `mipmap_blends_…`).
    let sv = volume(8, Rgba8::new(200, 100, 50, 20), |_, _, _| 1);
    let fovea = 2.0 * (0.02f32).atan().to_degrees();
    let (from, at) = (Vec3::new(0.01, 0.02, 5.0), Vec3::new(0.01, 0.02, 0.0));
    let basic = ray_from(&sv, from, at, Vec3::Y, fovea, &unlit());
    for (t, m) in [(true, false), (false, true), (true, true)] {
        let out = ray_from(&sv, from, at, Vec3::Y, fovea, &with(opts(t, m)));
        assert_eq!(out.image, basic.image, "trilinear {t} mipmap {m}");
    }
    near(
        basic.image.pixels[0],
        slab(
            [200.0 / 255.0, 100.0 / 255.0, 50.0 / 255.0],
            20.0 / 255.0,
            8.0,
        ),
        1,
    );
}

#[test]
fn trilinear_interpolates_a_single_opaque_voxel_as_a_tent() {
    // Voxel (4,4,4) of 8³ opaque white. The leaves around it fail the accuracy test (error
    // 255), so they are interpolated between cell centres: along z the opacity is a tent of
    // unit area (in voxels), across x a ray 1/4 voxel off the centre sees 3/4 of it. Optical
    // length per voxel = size_scale · dz = 8 · 1/8 = 1.
    let sv = volume(8, Rgba8::new(255, 255, 255, 255), |i, j, k| {
        (i == 4 && j == 4 && k == 4) as u8
    });
    let centre = -0.5 + 4.5 / 8.0;
    let tri = with(opts(true, false));
    for (dx, weight) in [(0.0f32, 1.0f32), (0.25, 0.75), (-0.375, 0.625)] {
        let x = centre + dx / 8.0;
        let out = ray_z(&sv, x, centre, 10.0, &tri);
        let a = 1.0 - (-weight).exp();
        near(out.image.pixels[0], [a, a, a, a], 2);
        // The basic walk sees the whole voxel whatever the offset.
        let basic = ray_z(&sv, x, centre, 10.0, &unlit());
        let b = 1.0 - (-1.0f32).exp();
        near(basic.image.pixels[0], [b, b, b, b], 1);
    }
    // Half a voxel beside the voxel (on the centre of the neighbouring column) the
    // interpolated opacity is zero; a quarter voxel into the neighbour it is 1/4.
    let out = ray_z(&sv, centre + 1.0 / 8.0, centre, 10.0, &tri);
    assert_eq!(out.image.pixels[0], Rgba8::CLEAR);
    let out = ray_z(&sv, centre + 0.75 / 8.0, centre, 10.0, &tri);
    let a = 1.0 - (-0.25f32).exp();
    near(out.image.pixels[0], [a, a, a, a], 2);
    // The basic walk sees nothing there.
    let basic = ray_z(&sv, centre + 0.75 / 8.0, centre, 10.0, &unlit());
    assert_eq!(basic.image.pixels[0], Rgba8::CLEAR);
}

#[test]
fn trilinear_with_every_cell_accepted_is_the_basic_picture() {
    // The accuracy test alone decides what is interpolated (C-35): with the loosened rule
    // and E = 255 every cell passes, so trilinear mode is the basic walk.
    let sv = demo_volume(24);
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 48, 40);
    let s = RenderSettings {
        options: RenderOptions::default(),
        quality: Quality {
            color_comp_error: 255,
            ..Quality::default()
        },
        accuracy: AccuracyRule::Loosen,
        ..Default::default()
    };
    let basic = render(&sv, &view, &s, &AtomicBool::new(false)).unwrap();
    let mut t = s;
    t.options.trilinear = true;
    let tri = render(&sv, &view, &t, &AtomicBool::new(false)).unwrap();
    assert_eq!(tri.image, basic.image);
    // With the default error, failing leaves are interpolated: the picture changes.
    let d = RenderSettings::default();
    let mut dt = d;
    dt.options.trilinear = true;
    let a = render(&sv, &view, &d, &AtomicBool::new(false)).unwrap();
    let b = render(&sv, &view, &dt, &AtomicBool::new(false)).unwrap();
    assert_ne!(a.image, b.image);
    assert_eq!(a.stats.rays_traced, b.stats.rays_traced);
}

// ---------------------------------------------------------------- mipmapping (§5.7)

/// 8³, slabs along z: even k opaque-ish white (alpha 200), odd k empty. Every coarse cell
/// has error 255, so the walk descends to the leaves.
fn z_slabs() -> SampleVolume {
    volume_in(
        [8; 3],
        BBox::UNIT,
        &[(1, Rgba8::new(255, 255, 255, 200)), (2, Rgba8::CLEAR)],
        |_, _, k| if k % 2 == 0 { 1 } else { 2 },
    )
}

/// Front-to-back constant-cell integration (§5.6) of straight colours over `len` each,
/// with `size_scale` 8 and no Opacity Limit.
fn integrate(cells: &[[f32; 4]], len: f32) -> [f32; 4] {
    let mut acc = [0.0f32; 4];
    for c in cells {
        let seg = 1.0 - (-c[3] * 8.0 * len).exp();
        let w = 1.0 - acc[3];
        for ch in 0..3 {
            acc[ch] += w * (c[ch] * seg).min(1.0);
        }
        acc[3] = acc[3] + seg - acc[3] * seg;
    }
    acc
}

#[test]
fn mipmap_blends_the_two_levels_around_the_ray_spacing() {
    let sv = z_slabs();
    // The level-2 cells (2³ voxels): rgb (4·255) >> 3 = 127, alpha (4·200) >> 3 = 100.
    let up = [127.0 / 255.0, 127.0 / 255.0, 127.0 / 255.0, 100.0 / 255.0];
    assert_eq!(
        sv.levels[2].get(0, 0, 0).unwrap().rgba,
        Rgba8::new(127, 127, 127, 100)
    );
    // A 1×1 parallel view has ray spacing s = 2·D·tan(φ/2) = 0.2 for D = 5: S₀ = 1/8 <
    // s ≤ 2·S₀, so m_min = 2, m_max = 3 (the leaves); φ = 2(1 − s/S) = 0.4 as the
    // original starts it, 2s/S − 1 = 0.6 consistently (C-2); parallel rays keep φ.
    let fovea = 2.0 * (0.02f32).atan().to_degrees();
    let no_limit = Quality {
        opacity_limit: 255,
        ..Quality::default()
    };
    for (blend, phi) in [
        (MipmapBlend::Original, 0.4f32),
        (MipmapBlend::Consistent, 0.6),
    ] {
        let s = RenderSettings {
            options: opts(false, true),
            quality: no_limit,
            mipmap_blend: blend,
            ..Default::default()
        };
        let out = ray_from(
            &sv,
            Vec3::new(0.01, 0.02, 5.0),
            Vec3::new(0.01, 0.02, 0.0),
            Vec3::Y,
            fovea,
            &s,
        );
        // Front to back: k = 7 (empty: its own term fails the Opacity Minimum), 6, …, 0.
        let cells: Vec<[f32; 4]> = (0..8)
            .rev()
            .map(|k| {
                let own = if k % 2 == 0 {
                    [1.0, 1.0, 1.0, 200.0 / 255.0]
                } else {
                    [0.0; 4]
                };
                [0, 1, 2, 3].map(|c| phi * up[c] + (1.0 - phi) * own[c])
            })
            .collect();
        near(out.image.pixels[0], integrate(&cells, 1.0 / 8.0), 1);
        // The basic picture is white (colour = alpha); mipmapping greys it.
        let basic = ray_from(
            &sv,
            Vec3::new(0.01, 0.02, 5.0),
            Vec3::new(0.01, 0.02, 0.0),
            Vec3::Y,
            fovea,
            &RenderSettings {
                quality: no_limit,
                ..unlit()
            },
        );
        let p = basic.image.pixels[0];
        assert!((p.r() as i32 - p.a() as i32).abs() <= 1, "{p:?}");
        assert!(out.image.pixels[0].r() < out.image.pixels[0].a());
    }
}

#[test]
fn mipmap_is_off_while_rays_are_closer_than_voxels() {
    // Default camera, 64² on 40³: the spacing at the entry, 4.5 · (15°/64) ≈ 0.018, is
    // below the voxel size 0.025, so the whole picture is the basic one.
    let sv = demo_volume(40);
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 64, 64);
    let basic = render(
        &sv,
        &view,
        &RenderSettings::default(),
        &AtomicBool::new(false),
    )
    .unwrap();
    let mut s = RenderSettings::default();
    s.options.mipmap = true;
    let mip = render(&sv, &view, &s, &AtomicBool::new(false)).unwrap();
    assert_eq!(mip.image, basic.image);
    // At 24² the spacing (≈ 0.049) is twice the voxel size: mipmapping changes it.
    let small = View::new(Camera::for_bbox(&BBox::UNIT), 24, 24);
    let basic = render(
        &sv,
        &small,
        &RenderSettings::default(),
        &AtomicBool::new(false),
    )
    .unwrap();
    let mip = render(&sv, &small, &s, &AtomicBool::new(false)).unwrap();
    assert_ne!(mip.image, basic.image);
    assert_eq!(mip.stats.rays_traced, basic.stats.rays_traced);
}

#[test]
fn modes_are_deterministic_and_thread_independent() {
    let sv = demo_volume(40);
    let mut view = View::new(Camera::for_bbox(&BBox::UNIT), 37, 29);
    view.model = vfleet::camera::Orientation::rotation(30.0, Vec3::new(1.0, 1.0, 0.0)).0;
    for (t, m) in [(true, false), (false, true), (true, true)] {
        for spec in [false, true] {
            let mut s = RenderSettings::default();
            s.options.trilinear = t;
            s.options.mipmap = m;
            s.options.specular = spec;
            let run = |threads: usize| {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                pool.install(|| render(&sv, &view, &s, &AtomicBool::new(false)).unwrap())
            };
            let one = run(1);
            assert_eq!(one, run(3), "trilinear {t} mipmap {m} specular {spec}");
            assert!(one.image.pixels.iter().any(|p| p.a() > 0));
            // Premultiplied: no colour channel above alpha.
            assert!(one
                .image
                .pixels
                .iter()
                .all(|p| p.r() <= p.a() && p.g() <= p.a() && p.b() <= p.a()));
        }
    }
}

fn demo_volume(n: usize) -> SampleVolume {
    let vol = vfleet::demo::volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT).unwrap();
    let tf = TransferFunction::sum_of([
        TransferFunction::Table(vfleet::demo::ramp_table(60, 128, 3)),
        TransferFunction::BoundBox,
    ]);
    SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims())).unwrap()
}

// ---------------------------------------------------------------- lighting (§5.8)

/// The one gradient every leaf of `sv` has.
fn uniform_gradient(sv: &SampleVolume) -> Vec3 {
    let g = sv.leaves().get(0, 0, 0).unwrap().grad;
    assert!(sv.leaves().iter().all(|(_, c)| c.grad == g));
    Vec3::new(g[0] as f32, g[1] as f32, g[2] as f32)
}

/// The quantised light direction of travel for the identity model: `(0, −89, −89)/127`.
fn light_dir() -> Vec3 {
    Vec3::new(0.0, -89.0, -89.0) / 127.0
}

#[test]
fn gradient_ramp_under_diffuse_lighting() {
    // Alpha falls along z (bytes 8 − k, alpha 10·byte): the opacity gradient points to −z,
    // towards the light's source side, so the light factor is the ambient 0.6 plus
    // (n/127)·l/√3. Colour is uniform, so the lit pixel is the unlit one times that factor.
    let c = [200.0 / 255.0, 100.0 / 255.0, 50.0 / 255.0];
    let table: Vec<(u8, Rgba8)> = (1..=8u8)
        .map(|b| (b, Rgba8::new(200, 100, 50, 10 * b)))
        .collect();
    let sv = volume_in([8; 3], BBox::UNIT, &table, |_, _, k| 8 - k as u8);
    let n = uniform_gradient(&sv);
    assert!(n.x == 0.0 && n.y == 0.0 && n.z < 0.0, "{n}");
    let f = (0.6 + ((n / 127.0).dot(light_dir()) / 3f32.sqrt()).max(0.0)).min(1.0);
    assert!(f > 0.62 && f < 0.64, "{f}");
    // E = 0: every coarse cell fails, the ray crosses the 8 leaves, optical length 1 each.
    let exact = Quality {
        color_comp_error: 0,
        ..Quality::default()
    };
    let tau: f32 = (1..=8).map(|b| 10.0 * b as f32 / 255.0).sum();
    let a = 1.0 - (-tau).exp();
    let unlit_px = ray_z(
        &sv,
        0.01,
        0.02,
        10.0,
        &RenderSettings {
            quality: exact,
            ..unlit()
        },
    );
    near(
        unlit_px.image.pixels[0],
        [c[0] * a, c[1] * a, c[2] * a, a],
        1,
    );
    let lit = RenderSettings {
        options: RenderOptions {
            fast_light: false,
            ..RenderOptions::default()
        },
        quality: exact,
        ..Default::default()
    };
    let px = ray_z(&sv, 0.01, 0.02, 10.0, &lit);
    near(
        px.image.pixels[0],
        [f * c[0] * a, f * c[1] * a, f * c[2] * a, a],
        1,
    );
    // Fast lighting stores the factor as a byte.
    let fq = trn8(f) as f32 / 255.0;
    let fast = RenderSettings {
        quality: exact,
        ..Default::default()
    };
    let px = ray_z(&sv, 0.01, 0.02, 10.0, &fast);
    near(
        px.image.pixels[0],
        [fq * c[0] * a, fq * c[1] * a, fq * c[2] * a, a],
        1,
    );
    // The same ramp facing away from the light (alpha rising along z) gets ambient only.
    let away = volume_in([8; 3], BBox::UNIT, &table, |_, _, k| k as u8 + 1);
    assert!(uniform_gradient(&away).z > 0.0);
    let px = ray_z(&away, 0.01, 0.02, 10.0, &lit);
    near(
        px.image.pixels[0],
        [0.6 * c[0] * a, 0.6 * c[1] * a, 0.6 * c[2] * a, a],
        1,
    );
}

#[test]
fn specular_highlight_adds_colour_and_opacity() {
    // Alpha rises along x (bytes i + 1, alpha 10·byte), so every leaf has gradient
    // (g, 0, 0): perpendicular to the light (n·l = 0, diffuse = ambient 0.6), reflecting
    // it unchanged (r = l). A ray travelling against the light, v = (0, 1, 1)/√2, sees
    // cos β = −v·l ≈ 0.991 > 0.75. Along the ray (fixed x) the medium is homogeneous when
    // E = 0 makes the walk take leaves only.
    let table: Vec<(u8, Rgba8)> = (1..=8u8)
        .map(|b| (b, Rgba8::new(200, 100, 50, 10 * b)))
        .collect();
    let sv = volume_in([8; 3], BBox::UNIT, &table, |i, _, _| i as u8 + 1);
    let n = uniform_gradient(&sv);
    assert!(n.x > 0.0 && n.y == 0.0 && n.z == 0.0, "{n}");
    let v = Vec3::new(0.0, 1.0, 1.0).normalize();
    let l = light_dir();
    let cos_b = -v.dot(l);
    let idx = (255.0 * cos_b) as usize;
    assert_eq!(idx, 252);
    let mut x = 0.0f32;
    for _ in 0..idx {
        x = (x + 1.0 / 255.0).min(1.0);
    }
    let k = 2.0 * x.powf(20.0);
    let mu = n.length() / 127.0 / 3f32.sqrt();
    let spec = (mu * k).min(1.0);
    assert!(spec > 0.05 && spec < 0.1, "{spec}");
    // Leaf i = 3 (alpha 40), crossed along the y–z diagonal: length √2 world units.
    let x0 = -0.5 + 3.5 / 8.0;
    let at = Vec3::new(x0, 0.0, 0.0);
    let from = at - v * 5.0;
    // No Opacity Limit: the highlight takes the ray past 0.9.
    let q = Quality {
        color_comp_error: 0,
        opacity_limit: 255,
        ..Quality::default()
    };
    let tau = 8.0 * 2f32.sqrt();
    let c = [200.0 / 255.0, 100.0 / 255.0, 50.0 / 255.0];
    for specular in [false, true] {
        let s = RenderSettings {
            options: RenderOptions {
                fast_light: false,
                specular,
                ..RenderOptions::default()
            },
            quality: q,
            ..Default::default()
        };
        let out = ray_from(&sv, from, at, Vec3::X, 15.0, &s);
        let add = if specular { spec } else { 0.0 };
        let lit = c.map(|ch| (0.6 * ch + add).min(1.0));
        let a = (40.0 / 255.0 + add).min(1.0);
        near(out.image.pixels[0], slab(lit, a, tau), 1);
    }
    // Seen along the light (v = l) the highlight is gone.
    let s = RenderSettings {
        options: RenderOptions {
            fast_light: false,
            specular: true,
            ..RenderOptions::default()
        },
        quality: q,
        ..Default::default()
    };
    let out = ray_from(&sv, at + v * 5.0, at, Vec3::X, 15.0, &s);
    near(
        out.image.pixels[0],
        slab(c.map(|ch| 0.6 * ch), 40.0 / 255.0, tau),
        1,
    );
}

// ---------------------------------------------------------------- projection (§6.2)

/// Columns of the middle row (and rows of the middle column) with any opacity.
fn covered(out: &RenderOutput) -> (usize, usize) {
    let img = &out.image;
    let row = (0..img.width)
        .filter(|&x| img.get(x, img.height / 2).a() > 0)
        .count();
    let col = (0..img.height)
        .filter(|&y| img.get(img.width / 2, y).a() > 0)
        .count();
    (row, col)
}

#[test]
fn parallel_view_width_is_set_by_fovea_and_distance() {
    let sv = volume(8, Rgba8::new(255, 255, 255, 100), |_, _, _| 1);
    let view = |from: Vec3, at: Vec3, parallel: bool| {
        let cam = Camera {
            from,
            at,
            up: Vec3::Y,
            fovea_deg: 15.0,
            hither: 0.05,
            yon: 30.0,
            parallel,
        };
        render(
            &sv,
            &View::new(cam, 100, 100),
            &unlit(),
            &AtomicBool::new(false),
        )
        .unwrap()
    };
    // Width 2·D·tan(7.5°): pixel pitch 0.013165 at D = 5, so the unit box covers the pixel
    // centres with |i − 49.5|·pitch ≤ 0.5: columns 12..=87, 76 of them; at D = 10, 38.
    let near5 = view(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, true);
    assert_eq!(covered(&near5), (76, 76));
    let far10 = view(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, true);
    assert_eq!(covered(&far10), (38, 38));
    // Only the from–at distance matters, not where the box lies along the view.
    let shifted = view(Vec3::new(0.0, 0.0, 7.0), Vec3::new(0.0, 0.0, 2.0), true);
    assert_eq!(covered(&shifted), (76, 76));
    for (a, b) in shifted.image.pixels.iter().zip(&near5.image.pixels) {
        assert!((0..4).all(|c| (a.0[c] as i32 - b.0[c] as i32).abs() <= 1));
    }
    // In perspective the front face at distance 4.5 looks larger: 0.5·5/4.5 = 0.556 half
    // width, |i − 49.5| ≤ 42.2: 84 columns.
    let persp = view(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, false);
    assert_eq!(covered(&persp), (84, 84));
    // Parallel rays cross the whole unit depth: opacity of a unit slab everywhere inside.
    let a = trn8(1.0 - (-(100.0f32 / 255.0) * 8.0).exp());
    assert!((near5.image.get(50, 50).a() as i32 - a as i32).abs() <= 1);
    assert!((near5.image.get(13, 80).a() as i32 - a as i32).abs() <= 1);
}

#[test]
fn perspective_tends_to_parallel_at_a_large_distance() {
    let sv = demo_volume(24);
    // At D = 1000 with a 0.06875° fovea the picture is 1.2 world units wide; rays diverge
    // by at most 3·10⁻⁴ world units over the box's depth (1/140 of a voxel).
    let fovea = 2.0 * (0.6f32 / 1000.0).atan().to_degrees();
    let mut cam = Camera {
        from: Vec3::new(0.0, 0.0, 1000.0),
        at: Vec3::ZERO,
        up: Vec3::Y,
        fovea_deg: fovea,
        hither: 990.0,
        yon: 1010.0,
        parallel: false,
    };
    let persp = render(
        &sv,
        &View::new(cam, 48, 48),
        &unlit(),
        &AtomicBool::new(false),
    )
    .unwrap();
    cam.parallel = true;
    let par = render(
        &sv,
        &View::new(cam, 48, 48),
        &unlit(),
        &AtomicBool::new(false),
    )
    .unwrap();
    let within = persp
        .image
        .pixels
        .iter()
        .zip(&par.image.pixels)
        .filter(|(a, b)| (0..4).all(|c| (a.0[c] as i32 - b.0[c] as i32).abs() <= 2))
        .count();
    assert!(within * 100 >= 99 * 48 * 48, "{within} of {}", 48 * 48);
    let visible = par.image.pixels.iter().filter(|p| p.a() > 0).count();
    assert!(visible > 400, "{visible}");
    // Up close they differ.
    let near_p = View::new(Camera::for_bbox(&BBox::UNIT), 48, 48);
    let mut near_c = Camera::for_bbox(&BBox::UNIT);
    near_c.parallel = true;
    let a = render(&sv, &near_p, &unlit(), &AtomicBool::new(false)).unwrap();
    let b = render(
        &sv,
        &View::new(near_c, 48, 48),
        &unlit(),
        &AtomicBool::new(false),
    )
    .unwrap();
    assert_ne!(a.image, b.image);
}

// ---------------------------------------------------------------- clipping (§5.3)

#[test]
fn yon_is_checked_per_cell() {
    // Uniform 8³: the walk accepts the two level-1 cells along the ray (0.5 world units
    // each). The ray enters at distance 4.5. Yon 4.6 falls inside the first cell, which
    // is still integrated whole (C-34 kept); the second is not.
    let sv = volume(8, Rgba8::new(255, 255, 255, 20), |_, _, _| 1);
    let a = 20.0 / 255.0;
    let w = [1.0f32; 3];
    near(
        ray_z(&sv, 0.01, 0.02, 4.6, &unlit()).image.pixels[0],
        slab(w, a, 4.0),
        1,
    );
    near(
        ray_z(&sv, 0.01, 0.02, 5.2, &unlit()).image.pixels[0],
        slab(w, a, 8.0),
        1,
    );
    // Yon before the box: the ray is not traced.
    let out = ray_z(&sv, 0.01, 0.02, 4.4, &unlit());
    assert_eq!(out.stats.rays_traced, 0);
    assert_eq!(out.image.pixels[0], Rgba8::CLEAR);
}

#[test]
fn yon_counts_the_empty_space_before_it() {
    // The ray meets an empty half (alpha 0, passed whole) before a filled one. Yon inside
    // the empty half: the walk reaches the filled voxels beyond yon, so nothing is added.
    let sv = volume(8, Rgba8::new(255, 255, 255, 40), |_, _, k| (k < 4) as u8);
    let before = ray_z(&sv, 0.01, 0.02, 4.9, &unlit());
    assert_eq!(before.stats.rays_traced, 1);
    assert_eq!(before.image.pixels[0], Rgba8::CLEAR);
    // Yon inside the filled half: part of it is integrated.
    let inside = ray_z(&sv, 0.01, 0.02, 5.2, &unlit());
    assert!(
        inside.image.pixels[0].a() > 0,
        "{:?}",
        inside.image.pixels[0]
    );
}

#[test]
fn view_from_inside_the_volume() {
    // The eye at the centre of a uniform cube, hither 0: every pixel is traced and each ray
    // integrates from the eye to where it leaves the box.
    let sv = volume(8, Rgba8::new(255, 255, 255, 20), |_, _, _| 1);
    let cam = Camera {
        from: Vec3::ZERO,
        at: Vec3::new(0.0, 0.0, -1.0),
        up: Vec3::Y,
        fovea_deg: 60.0,
        hither: 0.0,
        yon: 10.0,
        parallel: false,
    };
    let out = render(
        &sv,
        &View::new(cam, 9, 9),
        &unlit(),
        &AtomicBool::new(false),
    )
    .unwrap();
    assert_eq!(out.stats.rays_traced, 81);
    let rays = cam.rays(9, 9).unwrap();
    let a = 20.0 / 255.0;
    for (i, j) in [(4usize, 4usize), (0, 0), (8, 3), (2, 7)] {
        let (_, d) = rays.ray(i, j);
        let exit = (0..3)
            .filter(|&c| d[c] != 0.0)
            .map(|c| 0.5 / d[c].abs())
            .fold(f32::INFINITY, f32::min);
        near(out.image.get(i, 8 - j), slab([1.0; 3], a, 8.0 * exit), 1);
    }
    assert!((out.image.get(4, 4).a() as i32 - trn8(1.0 - (-a * 4.0).exp()) as i32).abs() <= 1);
}

#[test]
fn hither_cut_away_is_a_sphere_in_perspective() {
    // A wide slab (x, y in [−2, 2], z in [−0.5, 0.5]; optical unit 1/8), eye at z = 5,
    // hither 5: the cut surface is the sphere of radius 5 about the eye, so a ray at angle θ
    // starts at distance 5 and leaves the back face at 5.5/cos θ.
    let sv = volume_in(
        [8, 8, 8],
        BBox::new(Vec3::new(-2.0, -2.0, -0.5), Vec3::new(2.0, 2.0, 0.5)),
        &[(1, Rgba8::new(255, 255, 255, 20))],
        |_, _, _| 1,
    );
    let cam = Camera {
        from: Vec3::new(0.0, 0.0, 5.0),
        at: Vec3::ZERO,
        up: Vec3::Y,
        fovea_deg: 40.0,
        hither: 5.0,
        yon: 20.0,
        parallel: false,
    };
    let out = render(
        &sv,
        &View::new(cam, 21, 21),
        &unlit(),
        &AtomicBool::new(false),
    )
    .unwrap();
    let rays = cam.rays(21, 21).unwrap();
    let a = 20.0 / 255.0;
    for i in [10usize, 15, 20] {
        let (_, d) = rays.ray(i, 10);
        let len = 5.5 / d.z.abs() - 5.0;
        near(out.image.get(i, 10), slab([1.0; 3], a, 8.0 * len), 1);
    }
    // A plane cut at z = 0 would give the edge ray 0.5/cos θ: clearly less.
    let (_, d) = rays.ray(20, 10);
    let plane = trn8(1.0 - (-a * 8.0 * 0.5 / d.z.abs()).exp());
    assert!(out.image.get(20, 10).a() > plane + 10);
}

#[test]
fn opacity_scale_multiplies_the_optical_length() {
    let sv = volume(8, Rgba8::new(200, 100, 50, 20), |_, _, _| 1);
    let c = [200.0 / 255.0, 100.0 / 255.0, 50.0 / 255.0];
    for scale in [0.5f32, 1.0, 2.5] {
        let s = RenderSettings {
            opacity_scale: scale,
            ..unlit()
        };
        near(
            ray_z(&sv, 0.01, 0.02, 10.0, &s).image.pixels[0],
            slab(c, 20.0 / 255.0, 8.0 * scale),
            1,
        );
    }
}

// ---------------------------------------------------------------- split volumes

#[test]
fn trilinear_pieces_composite_to_the_whole_picture() {
    // Two bricks split along y, each with its ghost layer: leaves interpolate across the
    // split face through the piece's halo, so the composited picture is the whole one.
    use vfleet::composite::{high_half_in_front, over_in_place};
    use vfleet::partition::{leaf_bricks, Brick, GHOST};
    let dims = [24, 26, 22];
    let mut spec = DemoSpec::cube(24, Kind::Mixed);
    spec.dims = dims;
    let vol = vfleet::demo::volume(&spec, BBox::UNIT).unwrap();
    let tf = TransferFunction::Table(vfleet::demo::ramp_table(60, 128, 2));
    let whole = SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(dims)).unwrap();
    let bricks = leaf_bricks(Brick::whole(dims), 2).unwrap();
    let pieces: Vec<SampleVolume> = bricks
        .iter()
        .map(|owned| {
            let data = owned.grow(GHOST, dims);
            let part = vol.crop(&data).unwrap();
            SampleVolume::build_piece(&tf, &[&part], data, *owned, vol.grid).unwrap()
        })
        .collect();
    let mut cam = Camera::for_bbox(&BBox::UNIT);
    cam.from = Vec3::new(0.8, 1.5, 4.5);
    let view = View::new(cam, 64, 64);
    let abort = AtomicBool::new(false);
    for lit in [false, true] {
        let mut s = if lit {
            RenderSettings::default()
        } else {
            unlit()
        };
        s.options.trilinear = true;
        let want = render(&whole, &view, &s, &abort).unwrap().image;
        let lo = render(&pieces[0], &view, &s, &abort).unwrap();
        let hi = render(&pieces[1], &view, &s, &abort).unwrap();
        let centre = |sv: &SampleVolume| sv.grid.bbox.center();
        let (front, mut back) =
            if high_half_in_front(cam.from, centre(&pieces[0]), centre(&pieces[1])) {
                (hi, lo)
            } else {
                (lo, hi)
            };
        let rect = vfleet::render::ScreenRect::union(front.rect, back.rect);
        over_in_place(&front.image, &mut back.image, rect);
        let n = want.pixels.len();
        let within = want
            .pixels
            .iter()
            .zip(&back.image.pixels)
            .filter(|(a, b)| (0..4).all(|c| (a.0[c] as i32 - b.0[c] as i32).abs() <= 2))
            .count();
        assert!(
            within * 100 >= 99 * n,
            "lit {lit}: {within} of {n} within 2 levels"
        );
        assert!(want.pixels.iter().filter(|p| p.a() > 0).count() > 500);
    }
}

/// Front-to-back constant-cell integration of `(straight colour, length)` pairs, with
/// `size_scale` 8 and no Opacity Limit.
fn integrate_lens(cells: &[([f32; 4], f32)]) -> [f32; 4] {
    let mut acc = [0.0f32; 4];
    for (c, len) in cells {
        let c = c.map(|x| x.clamp(0.0, 1.0));
        acc = {
            let seg = 1.0 - (-c[3] * 8.0 * len).exp();
            let w = 1.0 - acc[3];
            [
                acc[0] + w * (c[0] * seg).min(1.0),
                acc[1] + w * (c[1] * seg).min(1.0),
                acc[2] + w * (c[2] * seg).min(1.0),
                acc[3] + seg - acc[3] * seg,
            ]
        };
    }
    acc
}

#[test]
fn mipmap_blend_grows_along_diverging_rays_and_steps_up() {
    // One perspective ray along −z (a 1×1 image) whose spacing is 0.24 where it enters the
    // z-slab volume at distance 4.5: divergence = fovea in radians = 0.24/4.5. As above
    // m_min = 2, m_max = 3, now with δφ = 2·divergence/S = 0.4267 per world unit.
    let sv = z_slabs();
    let div = 0.24f32 / 4.5;
    let cam = Camera {
        from: Vec3::new(0.01, 0.02, 5.0),
        at: Vec3::new(0.01, 0.02, 0.0),
        up: Vec3::Y,
        fovea_deg: div.to_degrees(),
        hither: 0.05,
        yon: 20.0,
        parallel: false,
    };
    let dphi = 2.0 * div / 0.25;
    let up = [127.0 / 255.0, 127.0 / 255.0, 127.0 / 255.0, 100.0 / 255.0];
    let white = [1.0, 1.0, 1.0, 200.0 / 255.0];
    let mix = |phi: f32, own: [f32; 4]| [0, 1, 2, 3].map(|c| phi * up[c] + (1.0 - phi) * own[c]);
    let run = |blend: MipmapBlend| {
        let s = RenderSettings {
            options: opts(false, true),
            quality: Quality {
                opacity_limit: 255,
                ..Quality::default()
            },
            mipmap_blend: blend,
            ..Default::default()
        };
        render(&sv, &View::new(cam, 1, 1), &s, &AtomicBool::new(false))
            .unwrap()
            .image
            .pixels[0]
    };
    // The original's start φ = 2(1 − 0.24/0.25) = 0.08 grows by δφ·(1/8) per leaf and
    // stays below 1: every leaf blends with its level-2 parent.
    let leaves: Vec<([f32; 4], f32)> = (0..8)
        .map(|n| {
            let k = 7 - n;
            let phi = 0.08 + (n + 1) as f32 / 8.0 * dphi;
            let own = if k % 2 == 0 { white } else { [0.0; 4] };
            (mix(phi, own), 1.0 / 8.0)
        })
        .collect();
    near(run(MipmapBlend::Original), integrate_lens(&leaves), 1);
    // The consistent start φ = 2·0.96 − 1 = 0.92 passes 1 in the second leaf. Leaving that
    // leaf's parent, the blend steps up a level: φ ← (φ − 1)/2, δφ ← δφ/2, c_up ← 0, and
    // the level-2 cells become the finest the walk visits. The next one blends the
    // (reset) c_up with its own colour; the two after it have the level-1 parent (the same
    // colour) as c_up.
    let phi1 = 0.92 + dphi / 8.0;
    let phi2 = 0.92 + dphi / 4.0;
    assert!(phi1 < 1.0 && phi2 > 1.0);
    let phi3 = (phi2 - 1.0) / 2.0 + 0.25 * dphi / 2.0;
    let cells = [
        (mix(phi1, [0.0; 4]), 0.125),
        (mix(phi2, white), 0.125),
        (up.map(|c| (1.0 - phi3) * c), 0.25),
        (up, 0.25),
        (up, 0.25),
    ];
    near(run(MipmapBlend::Consistent), integrate_lens(&cells), 1);
}

#[test]
fn trilinear_mipmap_blends_increments_of_the_two_levels() {
    // A hand-filled 8³ pyramid, uniform per level but not averaged: leaves white alpha 40,
    // coarser cells white alpha 120, every error byte 255 (so every cell fails the
    // accuracy test). On a parallel ray with spacing 0.2 (φ = 0.4, m_min = 2, m_max = 3):
    // each level-2 parent is integrated trilinearly over its length (increment P from the
    // state at its entry), and each of its two leaves adds φ·P·½ + (1 − φ)·(its own
    // increment). Uniform levels interpolate to constants, so the increments are slab
    // increments (up to the adaptive midpoint rule's error).
    use vfleet::grid::Grid;
    use vfleet::sample::{Cell, Level};
    let dims = [8; 3];
    let (_, widths) = SampleVolume::level_dims(dims);
    let levels: Vec<Level> = widths
        .iter()
        .enumerate()
        .map(|(l, &w)| {
            let mut lv = Level::new(w);
            let a = if l == 3 { 40 } else { 120 };
            for i in 0..w[0] {
                for j in 0..w[1] {
                    for k in 0..w[2] {
                        *lv.get_mut(i, j, k).unwrap() = Cell {
                            rgba: Rgba8::new(255, 255, 255, a),
                            grad: [0; 3],
                            err: 255,
                        };
                    }
                }
            }
            lv
        })
        .collect();
    let mut sv = SampleVolume::from_levels(Grid::new(dims, BBox::UNIT), levels);
    sv.update_max_alpha();
    let (ac, ap) = (40.0f32 / 255.0, 120.0f32 / 255.0);
    let fovea = 2.0 * (0.02f32).atan().to_degrees();
    let (from, at) = (Vec3::new(0.01, 0.02, 5.0), Vec3::new(0.01, 0.02, 0.0));
    let no_limit = Quality {
        opacity_limit: 255,
        ..Quality::default()
    };
    let run = |trilinear: bool, mipmap: bool| {
        let s = RenderSettings {
            options: opts(trilinear, mipmap),
            quality: no_limit,
            ..Default::default()
        };
        ray_from(&sv, from, at, Vec3::Y, fovea, &s).image.pixels[0]
    };
    let phi = 0.4f32;
    let slab_inc = |a: f32, tau: f32, acc: f32| (1.0 - acc) * (1.0 - (-a * tau).exp());
    // Trilinear + mipmap: 4 parents (optical length 2) of 2 leaves (1) each.
    let mut acc = 0.0f32;
    for _ in 0..4 {
        let p = slab_inc(ap, 2.0, acc);
        for _ in 0..2 {
            acc += phi * p * 0.5 + (1.0 - phi) * slab_inc(ac, 1.0, acc);
        }
    }
    near(run(true, true), [acc; 4], 2);
    // Trilinear alone: the leaves, a homogeneous slab of optical length 8.
    let leaves = 1.0 - (-ac * 8.0).exp();
    near(run(true, false), [leaves; 4], 2);
    // Mipmap alone: constant cells of the blended colour φ·c_up + (1 − φ)·c_leaf.
    let blended = 1.0 - (-(phi * ap + (1.0 - phi) * ac) * 8.0).exp();
    near(run(false, true), [blended; 4], 1);
    // The basic walk: the leaves as constant cells.
    near(run(false, false), [leaves; 4], 1);
    assert!(trn8(acc) > trn8(leaves) + 20);
}
