//! The pipelined renderer tree (tiles of rows passed part to part, see the compositor
//! module): its picture bit for bit against the same pieces continued one after another
//! over the whole view (the tree's picture before tiles), and against local mode, and
//! tiles stopped early by occlusion, which never reach the parts behind.
//!
//! A split tree's picture differs from local mode's on a few pixels whatever the transport
//! (a ray meeting a coarse cell across a split face: see tests/split_render.rs); the
//! pipeline adds no difference of its own, so these tests hold it to the exact picture of
//! the whole-view chain, and count (print) the split's differences from local mode.

use crossbeam_channel::{unbounded, Receiver};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;
use vfleet::camera::Camera;
use vfleet::color::Rgba8;
use vfleet::composite::low_half_first;
use vfleet::demo::{volume, DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::grid::Grid;
use vfleet::image::Image;
use vfleet::partition::{split_axis, split_procs, Brick, GHOST};
use vfleet::render::{RayCaster, RayStates, RenderSettings, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{read_tfn, Block, TransferFunction};
use vfleet::volume::DataVolume;
use vfleet_actors::compositor::{IN_PROCESS_TILES, PIPELINE_ROWS};
use vfleet_actors::{LocalRenderer, RendererConfig};

const WAIT: Duration = Duration::from_secs(120);

fn start(procs: usize, threads: usize) -> (LocalRenderer, Receiver<String>) {
    let (tx, rx) = unbounded();
    let r = LocalRenderer::start(RendererConfig {
        threads,
        quiet: true,
        log_tap: Some(tx),
        procs,
        fault: None,
    })
    .unwrap();
    (r, rx)
}

fn demo() -> (Arc<DataVolume>, TransferFunction) {
    let vol = Arc::new(volume(&DemoSpec::cube(48, Kind::Mixed), BBox::UNIT).unwrap());
    let tfn = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    (vol, read_tfn(&tfn).expect("examples/data/vortex.tfn"))
}

/// Renders `frames` frames with `procs` ray casters; the last image and the log lines.
fn render(
    procs: usize,
    threads: usize,
    vol: &Arc<DataVolume>,
    tf: &TransferFunction,
    view: View,
    frames: usize,
) -> (Image, Vec<String>) {
    let (mut r, log) = start(procs, threads);
    r.set_volume(0, vol.clone());
    r.set_transfer_function(tf.clone());
    r.set_settings(RenderSettings::default());
    r.set_view(view);
    let mut img = None;
    for _ in 0..frames {
        let out = r.render(WAIT, || false).expect("render");
        assert!(!out.aborted);
        img = Some(out.image);
    }
    r.flush_log(Duration::from_secs(5));
    (img.expect("a frame"), log.try_iter().collect())
}

/// The leaves of a tree of `procs` over `brick`, in the order the rays of `view` meet them
/// (the service manager's and compositors' split).
fn front_to_back(b: Brick, procs: usize, depth: usize, view: &View, full: &Grid) -> Vec<Brick> {
    if procs <= 1 {
        return vec![b];
    }
    let axis = split_axis(depth);
    let (lo, hi) = b.split(axis);
    let (pl, ph) = split_procs(procs);
    let halves = if low_half_first(view, axis, lo.bbox(full).max[axis]) {
        [(lo, pl), (hi, ph)]
    } else {
        [(hi, ph), (lo, pl)]
    };
    halves
        .into_iter()
        .flat_map(|(b, p)| front_to_back(b, p, depth + 1, view, full))
        .collect()
}

/// The picture of `procs` pieces (their straddling cells shared) continued one after
/// another, each over the whole view (`render_continue`), without actors: what the tree
/// gave before tiles.
fn chain(procs: usize, vol: &DataVolume, tf: &TransferFunction, view: &View) -> Image {
    let full = Grid::new(vol.dims(), vol.grid.bbox);
    let mut states = RayStates::new(view.width, view.height);
    let order = front_to_back(Brick::whole(full.dims), procs, 0, view, &full);
    let mut svs: Vec<SampleVolume> = order
        .iter()
        .map(|&b| {
            let data = b.grow(GHOST, full.dims);
            let part = vol.crop(&data).unwrap();
            SampleVolume::build_piece(tf, &[&part], data, b, full).unwrap()
        })
        .collect();
    SampleVolume::share_straddling(&mut svs).unwrap();
    for sv in svs {
        RayCaster::new()
            .render_continue(
                &sv,
                view,
                &RenderSettings::default(),
                &AtomicBool::new(false),
                &mut states,
            )
            .unwrap();
    }
    states.to_image()
}

/// Channel values that differ between two images of one size.
fn differing_channels(a: &Image, b: &Image) -> usize {
    assert_eq!((a.width, a.height), (b.width, b.height));
    a.pixels
        .iter()
        .zip(&b.pixels)
        .map(|(p, q)| (0..4).filter(|&c| p.0[c] != q.0[c]).count())
        .sum()
}

/// The numbers of a `[who] pipeline: …` line: the first two integers after the tag.
fn pipeline_numbers(lines: &[String], who: &str) -> Vec<(usize, usize)> {
    pipeline_integers(lines, who)
        .into_iter()
        .map(|nums| (nums[0], nums.get(1).copied().unwrap_or(0)))
        .collect()
}

/// The integers of each `[who] pipeline: …` line, in order (a compositor's: tiles,
/// stopped early, child visits passed by; a leaf's: tiles traced, then the busy time's).
fn pipeline_integers(lines: &[String], who: &str) -> Vec<Vec<usize>> {
    let tag = format!("[{who}] pipeline: ");
    lines
        .iter()
        .filter_map(|l| l.strip_prefix(&tag))
        .map(|rest| {
            rest.split(|c: char| !c.is_ascii_digit())
                .filter(|s| !s.is_empty())
                .filter_map(|s| s.parse().ok())
                .collect()
        })
        .collect()
}

/// A view (101 × 70: the last tile is short) that the demo volume does not
/// fill, at an angle, so that the parts' shares differ.
fn odd_view() -> View {
    let mut v = View::new(Camera::for_bbox(&BBox::UNIT), 101, 70);
    v.model = glam::Mat3::from_axis_angle(glam::Vec3::new(0.4, 1.0, 0.1).normalize(), 0.6);
    v
}

#[test]
fn a_pipelined_tree_renders_local_modes_picture_bit_for_bit() {
    let (vol, tf) = demo();
    let (local, _) = render(0, 2, &vol, &tf, odd_view(), 1);
    assert!(local.pixels.iter().any(|p| p.a() > 0));
    for n in [1, 2, 3, 5, 8] {
        // Two frames: the second reuses the root's buffers.
        let (img, lines) = render(n, 2, &vol, &tf, odd_view(), 2);
        let want = chain(n, &vol, &tf, &odd_view());
        let off = differing_channels(&img, &want);
        let split = differing_channels(&img, &local);
        eprintln!(
            "-n {n}: {off} channel values differ from the whole-view chain, \
             {split} (the split's) from local mode"
        );
        assert_eq!(off, 0, "-n {n}: {off} channel values differ from the chain");
        assert_eq!(
            split, 0,
            "-n {n}: {split} channel values differ from local mode"
        );
        if n > 1 {
            // The root cut the 70 rows into tiles each frame.
            let root = pipeline_numbers(&lines, &format!("compositor 1/{}", n - 1));
            assert_eq!(root.len(), 2, "{lines:#?}");
            assert_eq!(root[0].0, in_process_tiles(70), "{root:?}");
            // Every tile a compositor received went to each child, stopped early
            // (not to the second) or passed a child by (outside its rows); each leaf
            // traced what its parent sent it.
            let (mut sent, mut traced, mut passed) = (0, 0, 0);
            for c in 1..n {
                for nums in pipeline_integers(&lines, &format!("compositor {c}/{}", n - 1)) {
                    let (tiles, stopped, by) = (nums[0], nums[1], nums[2]);
                    sent += 2 * tiles - stopped - by;
                    passed += by;
                }
            }
            for l in 1..=n {
                for nums in pipeline_integers(&lines, &format!("raycaster {l}/{n}")) {
                    traced += nums[0];
                }
            }
            // What went to compositor children came back as their own tiles.
            let inner: usize = (2..n)
                .flat_map(|c| pipeline_integers(&lines, &format!("compositor {c}/{}", n - 1)))
                .map(|nums| nums[0])
                .sum();
            assert_eq!(sent, traced + inner, "-n {n}: {lines:#?}");
            if n >= 3 {
                // The parts split across y see only their rows of this view.
                assert!(passed > 0, "-n {n}: no tile passed a child by");
            }
        }
    }
}

/// With one thread and with several, and the pool shared by eight leaves tracing at the
/// same time, the tree's pictures are the same, frame after frame.
#[test]
fn a_pipelined_tree_is_deterministic() {
    let (vol, tf) = demo();
    let (first, _) = render(8, 1, &vol, &tf, odd_view(), 1);
    let (again, _) = render(8, 3, &vol, &tf, odd_view(), 3);
    assert_eq!(differing_channels(&first, &again), 0);
}

/// A volume opaque everywhere, filling the view: every ray ends in the first part it
/// meets, so a tile whose rays all met the front part is returned up by the compositor
/// without going to the part behind, which traces only the others (and logs its frame as
/// usual), and the picture is the exact one.
#[test]
fn tiles_stopped_by_occlusion_are_not_sent_to_the_part_behind() {
    let (vol, _) = demo();
    let opaque = TransferFunction::Block(Block {
        min: [0.0; 3],
        max: [1.0; 3],
        color: Rgba8::new(200, 120, 40, 255),
        inside: true,
    });
    let mut cam = Camera::for_bbox(&BBox::UNIT);
    cam.fovea_deg = 6.0; // the box fills the view
    let view = View::new(cam, 64, 64);
    let (local, _) = render(0, 2, &vol, &opaque, view, 1);
    assert!(
        local.pixels.iter().all(|p| p.a() == 255),
        "the box fills the view"
    );
    let (img, lines) = render(2, 2, &vol, &opaque, view, 2);
    assert_eq!(differing_channels(&img, &chain(2, &vol, &opaque, &view)), 0);
    // 64 rows a frame, in tiles. The split is across y, the view along z: the rows of one
    // half of the image meet the front part only (they end there, opaque: stopped early),
    // the others go through it without meeting anything (on to the part behind).
    // A tile outside a part's rows passes it by (it would change none of its rays).
    let root = pipeline_integers(&lines, "compositor 1/1");
    assert_eq!(root.len(), 2, "{lines:#?}");
    assert_eq!(root[0], root[1]);
    let (tiles, stopped, passed) = (root[0][0], root[0][1], root[0][2]);
    assert_eq!(tiles, in_process_tiles(64));
    assert!(stopped >= 1, "{root:?}");
    let traced: Vec<usize> = ["raycaster 1/2", "raycaster 2/2"]
        .iter()
        .map(|who| {
            let per_frame = pipeline_numbers(&lines, who);
            assert_eq!(per_frame.len(), 2, "{who}: {lines:#?}");
            assert_eq!(per_frame[0].0, per_frame[1].0);
            per_frame[0].0
        })
        .collect();
    assert_eq!(
        traced.iter().sum::<usize>(),
        2 * tiles - stopped - passed,
        "each tile through both parts, less those stopped early and those passing a part by"
    );
    for who in ["raycaster 1/2", "raycaster 2/2"] {
        let tag = format!("[{who}] render complete: ");
        assert_eq!(lines.iter().filter(|l| l.starts_with(&tag)).count(), 2);
    }
    // With the volume's own transfer function most tiles go through both parts.
    let (vol, tf) = demo();
    let (_, lines) = render(2, 2, &vol, &tf, odd_view(), 1);
    let root = pipeline_numbers(&lines, "compositor 1/1");
    assert_eq!(root.len(), 1);
    assert!(root[0].1 < root[0].0, "{root:?}");
}

/// The tiles a tree in one process cuts a view of `height` rows into: an
/// [`IN_PROCESS_TILES`]th of the view each, at least [`PIPELINE_ROWS`] rows.
fn in_process_tiles(height: usize) -> usize {
    height.div_ceil(height.div_ceil(IN_PROCESS_TILES).max(PIPELINE_ROWS))
}
