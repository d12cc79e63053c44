//! The recursive split of semantics §7.3 in the core, without actors: vortices.hdf with
//! sample.tfn cut into N bricks (ghost layers included), each rendered on its own and
//! composited back to front, against the picture of the whole volume.

use glam::{Mat3, Vec3};
use std::sync::atomic::AtomicBool;
use vfleet::camera::Camera;
use vfleet::composite::{high_half_in_front, low_half_first, over_in_place};
use vfleet::grid::{BBox, Grid};
use vfleet::image::Image;
use vfleet::partition::{split_axis, split_procs, Brick, GHOST};
use vfleet::render::{render, RayCaster, RayStates, RenderSettings, ScreenRect, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{read_tfn, EvalRegion, TransferFunction};
use vfleet::volume::DataVolume;

struct Scene {
    vol: DataVolume,
    tf: TransferFunction,
    full: Grid,
}

/// The project's own demo volume (96³ mixed tubes and rings) with examples/data/vortex.tfn.
fn demo_scene() -> Scene {
    let vol = vfleet::demo::volume(
        &vfleet::demo::DemoSpec::cube(96, vfleet::demo::Kind::Mixed),
        BBox::UNIT,
    )
    .expect("demo volume");
    let tfn = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data/vortex.tfn");
    let tf = read_tfn(&tfn).expect("read vortex.tfn");
    let full = Grid::new(vol.dims(), BBox::UNIT);
    Scene { vol, tf, full }
}

fn scene() -> Option<Scene> {
    let hdf = vfleet::shared::shared_file("legacy/vortices.hdf")?;
    let tfn = vfleet::shared::shared_file("legacy/sample.tfn")?;
    let (vol, _) = vfleet::volume::load(&hdf).expect("load vortices.hdf");
    let tf = read_tfn(&tfn).expect("read sample.tfn");
    let full = Grid::new(vol.dims(), BBox::UNIT);
    Some(Scene { vol, tf, full })
}

/// The sample volume of `brick`, built from its data with the ghost layer.
fn piece(s: &Scene, brick: Brick) -> SampleVolume {
    let data = brick.grow(GHOST, s.full.dims);
    let vol = s.vol.crop(&data).expect("crop");
    SampleVolume::build_piece(&s.tf, &[&vol], data, brick, s.full).expect("build piece")
}

fn render_tree(
    s: &Scene,
    brick: Brick,
    procs: usize,
    depth: usize,
    view: &View,
    settings: &RenderSettings,
) -> (Image, Option<ScreenRect>) {
    if procs <= 1 {
        let sv = piece(s, brick);
        let out = render(&sv, view, settings, &AtomicBool::new(false)).expect("render");
        return (out.image, out.rect);
    }
    let axis = split_axis(depth);
    let (lo, hi) = brick.split(axis);
    let (pl, ph) = split_procs(procs);
    let (img_lo, r_lo) = render_tree(s, lo, pl, depth + 1, view, settings);
    let (mut img_hi, r_hi) = render_tree(s, hi, ph, depth + 1, view, settings);
    let eye = view.model.transpose() * view.camera.from;
    let c_lo = lo.bbox(&s.full).center();
    let c_hi = hi.bbox(&s.full).center();
    let rect = ScreenRect::union(r_lo, r_hi);
    if high_half_in_front(eye, c_lo, c_hi) {
        // Result in the low image.
        let mut img_lo = img_lo;
        let front = img_hi;
        over_in_place(&front, &mut img_lo, rect);
        (img_lo, rect)
    } else {
        over_in_place(&img_lo, &mut img_hi, rect);
        (img_hi, rect)
    }
}

/// Front to back through the tree: each piece continues the rays where the pieces in
/// front of it left them.
fn continue_tree(
    s: &Scene,
    brick: Brick,
    procs: usize,
    depth: usize,
    view: &View,
    settings: &RenderSettings,
    states: &mut RayStates,
) {
    if procs <= 1 {
        let sv = piece(s, brick);
        RayCaster::new()
            .render_continue(&sv, view, settings, &AtomicBool::new(false), states)
            .expect("render");
        return;
    }
    let axis = split_axis(depth);
    let (lo, hi) = brick.split(axis);
    let (pl, ph) = split_procs(procs);
    let plane = lo.bbox(&s.full).max[axis];
    if low_half_first(view, axis, plane) {
        continue_tree(s, lo, pl, depth + 1, view, settings, states);
        continue_tree(s, hi, ph, depth + 1, view, settings, states);
    } else {
        continue_tree(s, hi, ph, depth + 1, view, settings, states);
        continue_tree(s, lo, pl, depth + 1, view, settings, states);
    }
}

/// The largest channel difference, the pixels off by more than one level, and how many of
/// those differ only because one of the two rays was rescaled by the Opacity Limit (one is
/// opaque, the other not).
fn differences(a: &Image, b: &Image) -> (i32, usize, usize) {
    let mut worst = 0;
    let (mut off, mut rescaled) = (0, 0);
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        let d = (0..4)
            .map(|c| (p.0[c] as i32 - q.0[c] as i32).abs())
            .max()
            .unwrap();
        worst = worst.max(d);
        if d > 1 {
            off += 1;
            rescaled += ((p.a() == 255) != (q.a() == 255)) as usize;
        }
    }
    (worst, off, rescaled)
}

fn check(label: &str, view: &View, settings: &RenderSettings) {
    // `shared_file` has printed the skip note.
    let Some(s) = scene() else { return };
    check_scene(&s, label, view, settings);
}

/// Checks every N of the tree against the whole volume: once the rays are continued front
/// to back, no pixel may be off by more than one level.
fn check_scene(s: &Scene, label: &str, view: &View, settings: &RenderSettings) {
    check_scene_within(s, label, view, settings, 0)
}

fn check_scene_within(s: &Scene, label: &str, view: &View, settings: &RenderSettings, per: usize) {
    let sv = SampleVolume::build(&s.tf, &[&s.vol], &EvalRegion::whole(s.vol.dims())).unwrap();
    let whole = render(&sv, view, settings, &AtomicBool::new(false)).unwrap();
    let npix = whole.image.pixels.len();
    for n in [1, 2, 3, 4, 5, 8, 16] {
        let whole_brick = Brick::whole(s.full.dims);
        // The original's way: every piece on its own, composited with "over".
        let (img, _) = render_tree(s, whole_brick, n, 0, view, settings);
        let (worst, off, _) = differences(&img, &whole.image);
        eprintln!("{label} N={n} over: worst {worst}, {off} of {npix} pixels off by more than 1");
        assert!(
            off * 100 <= npix * 3,
            "{label} N={n}: composited with over, {off} pixels off"
        );
        // Front to back, each piece continuing the rays of the pieces in front.
        let mut states = RayStates::new(view.width, view.height);
        continue_tree(s, whole_brick, n, 0, view, settings, &mut states);
        let (worst, off, rescaled) = differences(&states.to_image(), &whole.image);
        eprintln!(
            "{label} N={n} continued: worst {worst}, {off} pixels off by more than 1 \
             ({rescaled} by the Opacity-Limit rescale)"
        );
        // `per == 0`: within one level on every pixel. Otherwise at most one pixel in
        // `per` may differ more: a ray that meets a coarse cell across a split face, which
        // the unsplit walk may accept whole while a piece, lacking the far side, descends.
        if per == 0 {
            assert_eq!(off, 0, "{label} N={n}: {off} pixels off by more than 1");
        } else {
            assert!(off * per <= npix, "{label} N={n}: {off} pixels differ");
        }
    }
}

#[test]
fn split_default() {
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 300, 300);
    check("default", &view, &RenderSettings::default());
}

#[test]
fn split_unlit() {
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 300, 300);
    let mut st = RenderSettings::default();
    st.options.use_light = false;
    check("unlit", &view, &st);
}

#[test]
fn split_rotated() {
    let mut view = View::new(Camera::for_bbox(&BBox::UNIT), 300, 300);
    view.model = Mat3::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
    check("rotated", &view, &RenderSettings::default());
}

#[test]
fn split_parallel() {
    let mut cam = Camera::for_bbox(&BBox::UNIT);
    cam.parallel = true;
    let view = View::new(cam, 300, 300);
    check("parallel", &view, &RenderSettings::default());
}

#[test]
fn split_trilinear() {
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 300, 300);
    let mut st = RenderSettings::default();
    st.options.trilinear = true;
    check("trilinear", &view, &st);
}

#[test]
fn split_demo_volume_rotated() {
    let s = demo_scene();
    for deg in [0.0f32, 50.0, 130.0] {
        let mut view = View::new(Camera::for_bbox(&BBox::UNIT), 240, 240);
        view.model = Mat3::from_axis_angle(Vec3::new(0.3, 1.0, 0.2).normalize(), deg.to_radians());
        // Denser than vortices, so more rays meet a coarse cell across a split face.
        let label = format!("demo {deg}°");
        check_scene_within(&s, &label, &view, &RenderSettings::default(), 1_000);
    }
}

/// [`RayCaster::render_continue_rows`]: continuing a piece's rays band by band (bands of
/// 8 rows, aligned with the engine's tiles, and of 5, not aligned; in reverse order) leaves
/// bit for bit the states one `render_continue` of the whole view leaves, for every
/// lighting-cache mode but first-come (whose bins depend on the whole image's order).
#[test]
fn continuing_rows_band_by_band_equals_the_whole_view() {
    use vfleet::render::FastLightCache;
    let s = demo_scene();
    let mut view = View::new(Camera::for_bbox(&BBox::UNIT), 123, 97);
    view.model = Mat3::from_axis_angle(Vec3::new(0.3, 1.0, 0.2).normalize(), 0.9);
    let (front, back) = Brick::whole(s.full.dims).split(0);
    let pieces = [piece(&s, front), piece(&s, back)];
    for cache in [FastLightCache::PerGradient, FastLightCache::BinCentre] {
        let settings = RenderSettings {
            fast_light_cache: cache,
            ..Default::default()
        };
        let abort = AtomicBool::new(false);
        let mut whole = RayStates::new(view.width, view.height);
        for sv in &pieces {
            RayCaster::new()
                .render_continue(sv, &view, &settings, &abort, &mut whole)
                .unwrap();
        }
        for rows in [8usize, 5] {
            let mut banded = RayStates::new(view.width, view.height);
            let w = view.width;
            for sv in &pieces {
                let bands: Vec<(usize, &mut [vfleet::render::RayState])> = banded
                    .states
                    .chunks_mut(w * rows)
                    .enumerate()
                    .map(|(b, st)| (b * rows, st))
                    .collect();
                for (y0, st) in bands.into_iter().rev() {
                    RayCaster::new()
                        .render_continue_rows(sv, &view, &settings, &abort, y0, st)
                        .unwrap();
                }
            }
            assert!(banded == whole, "{cache:?}, bands of {rows} rows");
            assert_eq!(banded.to_image(), whole.to_image());
        }
        // A band that is not whole rows of the view is refused.
        let mut odd = vec![vfleet::render::RayState::CLEAR; view.width + 1];
        assert!(RayCaster::new()
            .render_continue_rows(&pieces[0], &view, &settings, &abort, 0, &mut odd)
            .is_err());
    }
}
