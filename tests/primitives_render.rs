//! Geometric primitives drawn with the volume (`vfleet::primitives`): an opaque sphere
//! in front of the volume hides exactly the pixels it covers (checked against the camera's
//! own maths), translucent primitives blend in depth order with the volume's samples, and
//! a split volume's pieces continued front to back give the whole volume's picture with
//! primitives, bit for bit.

use glam::{Mat3, Vec3};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use vfleet::camera::Camera;
use vfleet::color::Rgba8;
use vfleet::composite::low_half_first;
use vfleet::grid::{BBox, Grid};
use vfleet::image::Image;
use vfleet::partition::{leaf_bricks, split_axis, split_procs, Brick, GHOST};
use vfleet::primitives::{Primitive, Primitives};
use vfleet::render::{RayCaster, RayStates, RenderOptions, RenderSettings, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{read_tfn, EvalRegion, TransferFunction};
use vfleet::volume::DataVolume;

fn demo() -> (DataVolume, TransferFunction, Grid) {
    let vol = vfleet::demo::volume(
        &vfleet::demo::DemoSpec::cube(48, vfleet::demo::Kind::Mixed),
        BBox::UNIT,
    )
    .expect("demo volume");
    let tfn = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data/vortex.tfn");
    let tf = read_tfn(&tfn).expect("read vortex.tfn");
    let full = Grid::new(vol.dims(), BBox::UNIT);
    (vol, tf, full)
}

/// A volume whose every voxel has the same colour and opacity (coarse cells are accepted
/// whole, so hits inside them must split them).
fn uniform(rgba: Rgba8) -> (DataVolume, TransferFunction, Grid) {
    let vol = vfleet::demo::volume(
        &vfleet::demo::DemoSpec::cube(32, vfleet::demo::Kind::Mixed),
        BBox::UNIT,
    )
    .expect("demo volume");
    let mut table = vfleet::tfun::Table::new(0);
    table.entries.fill(rgba);
    let full = Grid::new(vol.dims(), BBox::UNIT);
    (vol, TransferFunction::Table(table), full)
}

fn whole(vol: &DataVolume, tf: &TransferFunction) -> SampleVolume {
    SampleVolume::build(tf, &[vol], &EvalRegion::whole(vol.dims())).unwrap()
}

fn render_with(sv: &SampleVolume, view: &View, s: &RenderSettings, set: &Primitives) -> Image {
    let mut rc = RayCaster::new();
    rc.set_primitives(Arc::new(set.clone()));
    rc.render(sv, view, s, &AtomicBool::new(false))
        .unwrap()
        .image
}

fn unlit() -> RenderSettings {
    RenderSettings {
        options: RenderOptions::NONE,
        ..RenderSettings::default()
    }
}

fn one(p: Primitive) -> Primitives {
    let mut s = Primitives::new();
    s.add(p).unwrap();
    s
}

/// An opaque sphere between the eye and the volume: every pixel whose ray passes through
/// it (by the camera's geometry: the angle between the pixel's ray and the direction to
/// the centre is below `asin(r/distance)`) shows the sphere's own colour, opaque, and
/// every other pixel is the volume's picture unchanged. Yon just in front of the sphere's
/// nearest point removes it; just behind, it is there.
#[test]
fn an_opaque_sphere_hides_exactly_the_pixels_it_covers() {
    let (vol, tf, _) = demo();
    let sv = whole(&vol, &tf);
    let cam = Camera::for_bbox(&BBox::UNIT);
    for (name, model) in [
        ("front", Mat3::IDENTITY),
        (
            "turned",
            Mat3::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7),
        ),
    ] {
        let mut view = View::new(cam, 96, 80);
        view.model = model;
        // The sphere's centre in object space: in world space between the eye and the box.
        let centre_w = cam.from * 0.25 + Vec3::new(0.05, -0.03, 0.0);
        let centre = model.transpose() * centre_w;
        let radius = 0.12;
        let colour = [0.25, 0.5, 0.75, 1.0];
        let set = one(Primitive::Sphere {
            centre,
            radius,
            rgba: colour,
        });
        let bare = render_with(&sv, &view, &unlit(), &Primitives::new());
        let img = render_with(&sv, &view, &unlit(), &set);
        let rays = view.camera.rays(view.width, view.height).unwrap();
        let to_c = centre_w - cam.from;
        let half_angle = (radius / to_c.length()).asin();
        let want = Rgba8([63, 127, 191, 255]);
        let (mut covered, mut borderline) = (0, 0);
        for j in 0..view.height {
            for i in 0..view.width {
                let (_, d) = rays.ray(i, j);
                let angle = d.angle_between(to_c);
                let px = img.pixels[(view.height - 1 - j) * view.width + i];
                let bare_px = bare.pixels[(view.height - 1 - j) * view.width + i];
                if (angle - half_angle).abs() < 1e-4 {
                    borderline += 1;
                } else if angle < half_angle {
                    covered += 1;
                    assert_eq!(px, want, "{name}: pixel ({i}, {j}) inside the sphere");
                } else {
                    assert_eq!(px, bare_px, "{name}: pixel ({i}, {j}) outside the sphere");
                }
            }
        }
        assert!(covered > 200, "{name}: only {covered} pixels covered");
        assert!(borderline < 20, "{name}: {borderline} pixels on the rim");
        // Depth: the hit on the central ray is at |c − eye| − r.
        let near = to_c.length() - radius;
        let centre_px = |img: &Image| {
            let d = to_c.normalize();
            // The pixel whose ray is closest to the centre's direction.
            let mut best = (f32::MAX, 0);
            for j in 0..view.height {
                for i in 0..view.width {
                    let a = rays.ray(i, j).1.angle_between(d);
                    if a < best.0 {
                        best = (a, (view.height - 1 - j) * view.width + i);
                    }
                }
            }
            img.pixels[best.1]
        };
        for (yon, drawn) in [(near - 0.01, false), (near + 0.01, true)] {
            let mut v = view;
            v.camera.yon = yon;
            let with = centre_px(&render_with(&sv, &v, &unlit(), &set));
            let without = centre_px(&render_with(&sv, &v, &unlit(), &Primitives::new()));
            if drawn {
                assert_eq!(with, want, "{name}: yon {yon} behind the sphere's front");
            } else {
                assert_eq!(with, without, "{name}: yon {yon} in front of the sphere");
            }
        }
    }
}

/// A translucent red square across the middle of a uniform blue volume, seen head-on:
/// the volume in front of it, then the square, then the volume behind, composited in that
/// order, although the uniform volume's walk accepts its coarse cells whole. Checked on the
/// central ray against the medium's own law: a uniform medium of alpha `α` over length
/// `L` has `A(L) = 1 − exp(−α·N·L)` (`N` leaf voxels per unit length) and colour
/// `c·A(L)`, so `C = c·A_f + (1 − A_f)·(a·red + (1 − a)·c·A_b)`. The square moved nearer
/// makes the pixel redder.
#[test]
fn a_translucent_polygon_inside_the_volume_blends_in_order() {
    let (vol, tf, full) = uniform(Rgba8::new(40, 60, 220, 6));
    let sv = whole(&vol, &tf);
    let cam = Camera::for_bbox(&BBox::UNIT);
    assert_eq!(
        (cam.from.x, cam.from.y),
        (0.0, 0.0),
        "the camera looks along −z"
    );
    let view = View::new(cam, 31, 31);
    let square = |z: f32| {
        one(Primitive::Polygon {
            rgba: [1.0, 0.0, 0.0, 0.5],
            vertices: vec![
                Vec3::new(-0.6, -0.6, z),
                Vec3::new(0.6, -0.6, z),
                Vec3::new(0.6, 0.6, z),
                Vec3::new(-0.6, 0.6, z),
            ],
        })
    };
    let n = 1.0 / full.spacing().max_element();
    let alpha = 6.0 / 255.0;
    let law = |len: f32| 1.0 - (-alpha * n * len).exp();
    let c = [40.0 / 255.0, 60.0 / 255.0, 220.0 / 255.0];
    let mut reds = Vec::new();
    for z in [0.3f32, 0.0, -0.3] {
        let img = render_with(&sv, &view, &unlit(), &square(z));
        let got = img.pixels[15 * 31 + 15].0.map(|x| x as f32 / 255.0);
        let (af, ab) = (law(0.5 - z), law(0.5 + z));
        let red = [1.0, 0.0, 0.0];
        let want: Vec<f32> = (0..3)
            .map(|k| c[k] * af + (1.0 - af) * (0.5 * red[k] + 0.5 * c[k] * ab))
            .collect();
        let want_a = af + (1.0 - af) * (0.5 + 0.5 * ab);
        for k in 0..3 {
            assert!(
                (got[k] - want[k]).abs() < 2.0 / 255.0,
                "z {z}: channel {k}: {} against {}",
                got[k],
                want[k]
            );
        }
        assert!(
            (got[3] - want_a).abs() < 2.0 / 255.0,
            "z {z}: alpha {} against {want_a}",
            got[3]
        );
        reds.push(got[0]);
    }
    assert!(
        reds[0] > reds[1] + 0.02 && reds[1] > reds[2] + 0.02,
        "nearer is redder: {reds:?}"
    );
}

/// The leaves of a tree of `procs` over `brick`, in the order the rays of `view` meet them.
fn front_to_back(full: &Grid, brick: Brick, procs: usize, depth: usize, view: &View) -> Vec<Brick> {
    if procs <= 1 {
        return vec![brick];
    }
    let axis = split_axis(depth);
    let (lo, hi) = brick.split(axis);
    let (pl, ph) = split_procs(procs);
    let plane = lo.bbox(full).max[axis];
    let halves = if low_half_first(view, axis, plane) {
        [(lo, pl), (hi, ph)]
    } else {
        [(hi, ph), (lo, pl)]
    };
    halves
        .into_iter()
        .flat_map(|(b, p)| front_to_back(full, b, p, depth + 1, view))
        .collect()
}

/// A scene of every kind of primitive, inside, across, in front of and beside the box.
fn scene_set() -> Primitives {
    let mut s = Primitives::new();
    let add = |s: &mut Primitives, p| {
        s.add(p).unwrap();
    };
    add(
        &mut s,
        Primitive::Sphere {
            centre: Vec3::new(0.1, 0.05, 0.0),
            radius: 0.2,
            rgba: [1.0, 0.8, 0.2, 0.4],
        },
    );
    add(
        &mut s,
        Primitive::Sphere {
            centre: Vec3::new(-0.3, -0.25, 0.45),
            radius: 0.12,
            rgba: [0.2, 1.0, 0.3, 1.0],
        },
    );
    add(
        &mut s,
        Primitive::Sphere {
            centre: Vec3::new(0.75, 0.6, 0.0),
            radius: 0.1,
            rgba: [1.0, 1.0, 1.0, 1.0],
        },
    );
    add(
        &mut s,
        Primitive::Polygon {
            rgba: [0.9, 0.1, 0.1, 0.35],
            // A concave pentagon in the plane z = 0.4·x + 0.1·y.
            vertices: [
                (-0.6, -0.4),
                (0.5, -0.5),
                (0.55, 0.5),
                (-0.1, 0.1),
                (-0.55, 0.45),
            ]
            .iter()
            .map(|&(x, y)| Vec3::new(x, y, 0.4 * x + 0.1 * y))
            .collect(),
        },
    );
    add(
        &mut s,
        Primitive::Line {
            width: 3.0,
            rgba: [0.1, 0.3, 1.0, 0.8],
            a: Vec3::new(-0.7, 0.3, -0.4),
            b: Vec3::new(0.7, -0.3, 0.4),
        },
    );
    s
}

/// `-n 1, 2, 5, 8`: the pieces continued front to back give the whole volume's picture
/// with primitives bit for bit, at several views (rotated, parallel, trilinear, lit with
/// specular, hither inside the volume).
#[test]
fn split_pictures_with_primitives_are_exact() {
    let (vol, tf, full) = demo();
    let sv = whole(&vol, &tf);
    let set = Arc::new(scene_set());
    let cam = Camera::for_bbox(&BBox::UNIT);
    let mut views: Vec<(&str, View, RenderSettings)> = Vec::new();
    let plain = RenderSettings::default();
    views.push(("default", View::new(cam, 90, 90), plain));
    let mut v = View::new(cam, 90, 90);
    v.model = Mat3::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
    views.push(("rotated", v, plain));
    let mut par = cam;
    par.parallel = true;
    views.push(("parallel", View::new(par, 90, 90), plain));
    let mut tri = plain;
    tri.options.trilinear = true;
    tri.options.specular = true;
    let mut v = View::new(cam, 90, 90);
    v.model = Mat3::from_axis_angle(Vec3::Y, 0.5);
    views.push(("trilinear specular", v, tri));
    let mut near = cam;
    near.hither = cam.from.length() - 0.2;
    views.push(("hither inside", View::new(near, 90, 90), plain));
    let mut rc = RayCaster::new();
    rc.set_primitives(set.clone());
    for (name, view, st) in &views {
        let want = rc
            .render(&sv, view, st, &AtomicBool::new(false))
            .unwrap()
            .image;
        let bare = RayCaster::new()
            .render(&sv, view, st, &AtomicBool::new(false))
            .unwrap()
            .image;
        let changed = want
            .pixels
            .iter()
            .zip(&bare.pixels)
            .filter(|(a, b)| a != b)
            .count();
        assert!(
            changed > 300,
            "{name}: the primitives changed only {changed} pixels"
        );
        for n in [1, 2, 5, 8] {
            let bricks = leaf_bricks(Brick::whole(full.dims), n).unwrap();
            let mut svs: Vec<SampleVolume> = bricks
                .iter()
                .map(|b| {
                    let data = b.grow(GHOST, full.dims);
                    let part = vol.crop(&data).unwrap();
                    SampleVolume::build_piece(&tf, &[&part], data, *b, full).unwrap()
                })
                .collect();
            SampleVolume::share_straddling(&mut svs).unwrap();
            let mut states = RayStates::new(view.width, view.height);
            for b in front_to_back(&full, Brick::whole(full.dims), n, 0, view) {
                let k = bricks.iter().position(|x| *x == b).unwrap();
                rc.render_continue(&svs[k], view, st, &AtomicBool::new(false), &mut states)
                    .unwrap();
            }
            let img = states.to_image();
            let differing = img
                .pixels
                .iter()
                .zip(&want.pixels)
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(differing, 0, "{name}, N={n}: {differing} pixels differ");
        }
    }
}

/// Without primitives the picture is the one the ray caster always gave, and an empty set
/// set explicitly changes nothing.
#[test]
fn no_primitives_no_change() {
    let (vol, tf, _) = demo();
    let sv = whole(&vol, &tf);
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 64, 64);
    let s = RenderSettings::default();
    let a = vfleet::render::render(&sv, &view, &s, &AtomicBool::new(false)).unwrap();
    let b = render_with(&sv, &view, &s, &Primitives::new());
    assert_eq!(a.image, b);
}
