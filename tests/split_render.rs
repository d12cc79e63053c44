//! The recursive split of semantics §7.3 in the core, without actors: vortices.hdf with
//! sample.tfn cut into N bricks (ghost layers included), each rendered on its own and
//! composited back to front, against the picture of the whole volume.

use glam::{Mat3, Vec3};
use std::sync::atomic::AtomicBool;
use vfleet::camera::Camera;
use vfleet::composite::{high_half_in_front, low_half_first, over_in_place};
use vfleet::grid::{BBox, Grid};
use vfleet::image::Image;
use vfleet::partition::{leaf_bricks, split_axis, split_procs, Brick, GHOST};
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

/// The leaves of a tree of `procs` over `brick`, in the order the rays of `view` meet them.
fn front_to_back(
    s: &Scene,
    brick: Brick,
    procs: usize,
    depth: usize,
    view: &View,
    out: &mut Vec<Brick>,
) {
    if procs <= 1 {
        out.push(brick);
        return;
    }
    let axis = split_axis(depth);
    let (lo, hi) = brick.split(axis);
    let (pl, ph) = split_procs(procs);
    let plane = lo.bbox(&s.full).max[axis];
    let halves = if low_half_first(view, axis, plane) {
        [(lo, pl), (hi, ph)]
    } else {
        [(hi, ph), (lo, pl)]
    };
    for (b, p) in halves {
        front_to_back(s, b, p, depth + 1, view, out);
    }
}

/// The pieces of a tree of `n` leaves, with their straddling cells exchanged.
fn pieces(s: &Scene, n: usize) -> Vec<(Brick, SampleVolume)> {
    let bricks = leaf_bricks(Brick::whole(s.full.dims), n).expect("split");
    let mut svs: Vec<SampleVolume> = bricks.iter().map(|&b| piece(s, b)).collect();
    if std::env::var_os("NO_SHARE").is_none() {
        SampleVolume::share_straddling(&mut svs).expect("straddling cells");
    }
    bricks.into_iter().zip(svs).collect()
}

/// Front to back through the tree: each piece continues the rays where the pieces in
/// front of it left them; also the walks the pieces made (one per piece a ray's walk was
/// started or taken up in).
fn continue_pieces(
    s: &Scene,
    pieces: &[(Brick, SampleVolume)],
    view: &View,
    settings: &RenderSettings,
) -> (RayStates, u64) {
    let mut casters: Vec<RayCaster> = pieces.iter().map(|_| RayCaster::new()).collect();
    continue_pieces_with(s, pieces, &mut casters, view, settings)
}

/// [`continue_pieces`] with a ray caster of its own for each piece (`casters[k]` for
/// `pieces[k]`), kept by the caller from one render to the next.
fn continue_pieces_with(
    s: &Scene,
    pieces: &[(Brick, SampleVolume)],
    casters: &mut [RayCaster],
    view: &View,
    settings: &RenderSettings,
) -> (RayStates, u64) {
    let mut order = Vec::new();
    front_to_back(
        s,
        Brick::whole(s.full.dims),
        pieces.len(),
        0,
        view,
        &mut order,
    );
    let mut states = RayStates::new(view.width, view.height);
    let mut walks = 0;
    for b in order {
        let k = pieces.iter().position(|(p, _)| *p == b).expect("piece");
        let sv = &pieces[k].1;
        walks += casters[k]
            .render_continue(sv, view, settings, &AtomicBool::new(false), &mut states)
            .expect("render")
            .stats
            .rays_traced;
    }
    (states, walks)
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

/// The views every split is checked at: the default, two rotations, parallel projection,
/// trilinear mode and a view from inside the volume.
fn views(size: usize) -> Vec<(String, View, RenderSettings)> {
    let mut out = Vec::new();
    let cam = Camera::for_bbox(&BBox::UNIT);
    let plain = RenderSettings::default();
    out.push(("default".into(), View::new(cam, size, size), plain));
    for (axis, angle) in [
        (Vec3::new(1.0, 2.0, 0.5), 0.7f32),
        (Vec3::new(0.3, 1.0, 0.2), 2.3),
    ] {
        let mut v = View::new(cam, size, size);
        v.model = Mat3::from_axis_angle(axis.normalize(), angle);
        out.push((format!("rotated {angle}"), v, plain));
    }
    let mut par = cam;
    par.parallel = true;
    out.push(("parallel".into(), View::new(par, size, size), plain));
    let mut tri = plain;
    tri.options.trilinear = true;
    let mut v = View::new(cam, size, size);
    v.model = Mat3::from_axis_angle(Vec3::new(0.0, 1.0, 0.0), 0.5);
    out.push(("trilinear".into(), v, tri));
    let mut inside = cam;
    inside.from = Vec3::new(0.45, 0.55, 0.6);
    inside.at = Vec3::new(0.2, 0.3, -0.4);
    inside.hither = 0.0;
    out.push(("inside".into(), View::new(inside, size, size), plain));
    out
}

/// Every N of the tree against the whole volume, at every view of [`views`]: the rays
/// continued front to back give the whole volume's picture, 0 channel values apart.
fn check_exact(s: &Scene, label: &str, size: usize) {
    let sv = SampleVolume::build(&s.tf, &[&s.vol], &EvalRegion::whole(s.vol.dims())).unwrap();
    let views = views(size);
    let wholes: Vec<Image> = views
        .iter()
        .map(|(_, v, st)| render(&sv, v, st, &AtomicBool::new(false)).unwrap().image)
        .collect();
    for n in [1, 2, 3, 5, 8, 16] {
        let ps = pieces(s, n);
        for ((name, view, st), whole) in views.iter().zip(&wholes) {
            let img = continue_pieces(s, &ps, view, st).0.to_image();
            let differing = img
                .pixels
                .iter()
                .zip(&whole.pixels)
                .filter(|(a, b)| a != b)
                .count();
            let (worst, _, _) = differences(&img, whole);
            assert_eq!(
                differing, 0,
                "{label} {name} N={n}: {differing} pixels differ (by up to {worst} levels)"
            );
        }
    }
}

/// A piece's walk passes the cells behind its brick that the unsplit walk passes by
/// itself (the whole volume's coarse cells, shared with the straddling ones), so far
/// fewer walks are taken up in the pieces behind, and the picture is the same as without
/// that (and as the whole volume's, [`check_exact`]). Fails when the pieces' walks pause
/// where they leave their bricks, as they did before.
#[test]
fn pieces_pass_the_empty_cells_behind_them_themselves() {
    let s = demo_scene();
    for n in [3, 8] {
        let with = pieces(&s, n);
        let mut without = pieces(&s, n);
        for (_, sv) in &mut without {
            assert!(sv.coarse.is_some(), "every piece holds the coarse cells");
            sv.coarse = None;
        }
        for (name, view, st) in views(96) {
            let (a, walks_with) = continue_pieces(&s, &with, &view, &st);
            let (b, walks_without) = continue_pieces(&s, &without, &view, &st);
            assert_eq!(a.to_image(), b.to_image(), "{name} N={n}");
            if st.options.trilinear {
                continue; // the trilinear walk takes every walk up, as before
            }
            assert!(
                (walks_with as f64) < 0.9 * walks_without as f64,
                "{name} N={n}: {walks_with} walks, {walks_without} without the coarse cells"
            );
        }
    }
}

/// A volume of odd dims (so splits cut coarse cells) under a table that makes every voxel
/// the same colour, plus the bounding box: its coarse cells are uniform, so the whole
/// volume's walk accepts cells that straddle the split faces whole.
fn uniform_scene() -> Scene {
    let dims = [61, 50, 47];
    let mut spec = vfleet::demo::DemoSpec::cube(61, vfleet::demo::Kind::Mixed);
    spec.dims = dims;
    let vol = vfleet::demo::volume(&spec, BBox::UNIT).expect("demo volume");
    let mut table = vfleet::tfun::Table::new(0);
    table
        .entries
        .fill(vfleet::color::Rgba8::new(200, 120, 60, 3));
    let tf = TransferFunction::sum_of(vec![
        TransferFunction::Table(table),
        TransferFunction::BoundBox,
    ]);
    let full = Grid::new(vol.dims(), BBox::UNIT);
    Scene { vol, tf, full }
}

/// The pieces' walks (the basic walk, the pass behind the brick, the resumed walk) give
/// the same ray states in the baseline instruction set as in the x86-64-v3 copy (on a
/// processor without that set both runs take the baseline code).
#[test]
fn split_walks_agree_in_both_instruction_sets() {
    let s = demo_scene();
    let ps = pieces(&s, 8);
    for (name, view, st) in views(96) {
        vfleet::render::use_wide_instructions(true);
        let (wide, walks_wide) = continue_pieces(&s, &ps, &view, &st);
        vfleet::render::use_wide_instructions(false);
        let (base, walks_base) = continue_pieces(&s, &ps, &view, &st);
        vfleet::render::use_wide_instructions(true);
        assert_eq!(walks_wide, walks_base, "{name}");
        assert!(wide.states == base.states, "{name}: the ray states differ");
    }
}

/// A ray caster keeps the classes of the whole volume's coarse cells the beyond pass reads
/// from one render to the next only while the settings they depend on (the accuracy and
/// the Opacity Minimum) stay the same: renders with other settings after it give the
/// states fresh ray casters give.
#[test]
fn kept_coarse_classes_follow_the_settings() {
    let s = demo_scene();
    let ps = pieces(&s, 8);
    let (_, view, _) = views(96).into_iter().nth(1).expect("a rotated view");
    let mut casters: Vec<RayCaster> = ps.iter().map(|_| RayCaster::new()).collect();
    let mut settings = vec![RenderSettings::default()];
    for (om, err) in [(40, 8), (1, 0), (120, 30)] {
        let mut st = RenderSettings::default();
        st.quality.opacity_min = om;
        st.quality.color_comp_error = err;
        settings.push(st);
    }
    settings.push(RenderSettings::default());
    let mut pictures = Vec::new();
    for st in &settings {
        let (kept, walks_kept) = continue_pieces_with(&s, &ps, &mut casters, &view, st);
        let (fresh, walks_fresh) = continue_pieces(&s, &ps, &view, st);
        assert_eq!(walks_kept, walks_fresh);
        assert!(kept.states == fresh.states, "{:?}", st.quality);
        pictures.push(kept.to_image());
    }
    // The settings change the picture (else the test would not tell kept classes apart).
    assert_ne!(pictures[0], pictures[1]);
    assert_ne!(pictures[0], pictures[3]);
    assert_eq!(pictures[0], pictures[4]);
}

#[test]
fn split_uniform_volume_is_exact() {
    check_exact(&uniform_scene(), "uniform", 120);
}

#[test]
fn split_vortices_is_exact() {
    // `shared_file` has printed the skip note.
    let Some(s) = scene() else { return };
    check_exact(&s, "vortices", 160);
}

#[test]
fn split_demo_volume_is_exact() {
    check_exact(&demo_scene(), "demo", 160);
}

/// The original's way, every piece rendered on its own and composited with "over", is
/// close to the whole picture but not equal to it (it loses the opacity in front).
#[test]
fn split_composited_with_over_is_close() {
    let Some(s) = scene() else { return };
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 200, 200);
    let settings = RenderSettings::default();
    let sv = SampleVolume::build(&s.tf, &[&s.vol], &EvalRegion::whole(s.vol.dims())).unwrap();
    let whole = render(&sv, &view, &settings, &AtomicBool::new(false)).unwrap();
    let npix = whole.image.pixels.len();
    for n in [2, 3, 8] {
        let (img, _) = render_tree(&s, Brick::whole(s.full.dims), n, 0, &view, &settings);
        let (worst, off, _) = differences(&img, &whole.image);
        eprintln!("N={n} over: worst {worst}, {off} of {npix} pixels off by more than 1");
        assert!(
            off * 100 <= npix * 3,
            "N={n}: composited with over, {off} pixels off"
        );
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

/// [`vfleet::render::screen_rows`] bounds the rows a piece changes: at every view of
/// [`views`], for each leaf of a tree of 8, continuing the rays of the pieces in front
/// through it changes no ray outside the rows its brick's screen rows give (with its
/// grid box, and with the box of its brick grown by the ghost layer, as a compositor
/// computes it), and the rows of a box hold those of a box inside it.
#[test]
fn pieces_change_no_ray_outside_their_screen_rows() {
    let s = demo_scene();
    let pieces = pieces(&s, 8);
    let mut narrowed = 0;
    for (label, view, settings) in views(64) {
        let mut order = Vec::new();
        front_to_back(&s, Brick::whole(s.full.dims), 8, 0, &view, &mut order);
        let mut states = RayStates::new(view.width, view.height);
        for b in order {
            let sv = &pieces.iter().find(|(p, _)| *p == b).expect("piece").1;
            let before = states.clone();
            RayCaster::new()
                .render_continue(sv, &view, &settings, &AtomicBool::new(false), &mut states)
                .expect("render");
            let grown = b.grow(GHOST, s.full.dims).bbox(&s.full);
            let own = vfleet::render::screen_rows(&view, &sv.grid.bbox, 0);
            let theirs = vfleet::render::screen_rows(&view, &grown, 0);
            let whole = vfleet::render::screen_rows(&view, &BBox::UNIT, 0);
            for rows in [own, theirs] {
                let Some((y0, y1)) = rows else { continue };
                assert!(y0 <= y1 && y1 <= view.height, "{label}: {rows:?}");
                if y1 - y0 < view.height {
                    narrowed += 1;
                }
                for y in (0..y0).chain(y1..view.height) {
                    let at = y * view.width..(y + 1) * view.width;
                    assert!(
                        states.states[at.clone()] == before.states[at],
                        "{label}: piece {b:?} changed row {y} outside rows {y0}..{y1}"
                    );
                }
            }
            if let (Some(o), Some(w)) = (own, whole) {
                assert!(w.0 <= o.0 && o.1 <= w.1, "{label}: {o:?} not inside {w:?}");
            }
        }
    }
    // The bound is not every row for most pieces (else the test shows nothing).
    assert!(narrowed > 20, "{narrowed}");
}
