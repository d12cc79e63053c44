//! The actor tree of `-n N` (ServiceManager, Compositors, RayCasters, Logger) against
//! local mode: the same pictures, the log lines of every renderer, abort, and failures.

use crossbeam_channel::{unbounded, Receiver};
use glam::{Mat3, Vec3};
use std::sync::Arc;
use std::time::{Duration, Instant};
use vfleet::camera::Camera;
use vfleet::demo::{volume, DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::image::Image;
use vfleet::render::{RenderSettings, View};
use vfleet::tfun::{read_tfn, TransferFunction};
use vfleet::volume::DataVolume;
use vfleet_actors::fault::{Fault, FaultKind};
use vfleet_actors::local::RenderError;
use vfleet_actors::{LocalRenderer, RendererConfig};

const WAIT: Duration = Duration::from_secs(120);

fn start(procs: usize, fault: Option<Fault>) -> (LocalRenderer, Receiver<String>) {
    let (tx, rx) = unbounded();
    let r = LocalRenderer::start(RendererConfig {
        threads: 2,
        quiet: true,
        log_tap: Some(tx),
        procs,
        fault,
    })
    .unwrap();
    (r, rx)
}

fn vortices() -> Option<(Arc<DataVolume>, TransferFunction)> {
    let hdf = vfleet::shared::shared_file("legacy/vortices.hdf")?;
    let tfn = vfleet::shared::shared_file("legacy/sample.tfn")?;
    let (vol, _) = vfleet::volume::load(&hdf).expect("load vortices.hdf");
    Some((Arc::new(vol), read_tfn(&tfn).expect("read sample.tfn")))
}

fn render_with(
    procs: usize,
    vol: &Arc<DataVolume>,
    tf: &TransferFunction,
    view: View,
    settings: &RenderSettings,
) -> Image {
    let (mut r, _log) = start(procs, None);
    r.set_volume(0, vol.clone());
    r.set_transfer_function(tf.clone());
    r.set_settings(*settings);
    r.set_view(view);
    let out = r.render(WAIT, || false).expect("render");
    assert!(!out.aborted);
    out.image
}

/// Pixels off by more than one level, and how many of those differ only by the
/// Opacity-Limit rescale (one opaque, the other not).
fn off_pixels(a: &Image, b: &Image) -> (usize, usize) {
    let (mut off, mut rescaled) = (0, 0);
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        let d = (0..4)
            .map(|c| (p.0[c] as i32 - q.0[c] as i32).abs())
            .max()
            .unwrap();
        if d > 1 {
            off += 1;
            rescaled += ((p.a() == 255) != (q.a() == 255)) as usize;
        }
    }
    (off, rescaled)
}

fn same_as_local(label: &str, view: View, settings: RenderSettings) {
    let Some((vol, tf)) = vortices() else { return };
    let local = render_with(0, &vol, &tf, view, &settings);
    assert!(local.pixels.iter().any(|p| p.a() > 0));
    for n in [1, 2, 3, 4, 5, 8, 16] {
        let img = render_with(n, &vol, &tf, view, &settings);
        let (off, rescaled) = off_pixels(&img, &local);
        eprintln!("{label} -n {n}: {off} pixels off by more than 1 ({rescaled} rescaled)");
        // See tests/split_render.rs: within one level except, at most 1 pixel in 5000,
        // a ray that ends right after the Opacity Limit (the rescale) or that met a coarse
        // cell across a split face (the unsplit walk may accept it whole).
        assert!(
            off * 5_000 <= img.pixels.len(),
            "{label} -n {n}: {off} pixels off"
        );
    }
}

fn view() -> View {
    View::new(Camera::for_bbox(&BBox::UNIT), 200, 200)
}

#[test]
fn default_view_matches_local_mode() {
    same_as_local("default", view(), RenderSettings::default());
}

#[test]
fn unlit_matches_local_mode() {
    let mut s = RenderSettings::default();
    s.options.use_light = false;
    same_as_local("unlit", view(), s);
}

#[test]
fn rotated_matches_local_mode() {
    let mut v = view();
    v.model = Mat3::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
    same_as_local("rotated", v, RenderSettings::default());
}

#[test]
fn trilinear_matches_local_mode() {
    let mut s = RenderSettings::default();
    s.options.trilinear = true;
    same_as_local("trilinear", view(), s);
}

#[test]
fn parallel_matches_local_mode() {
    let mut v = view();
    v.camera.parallel = true;
    same_as_local("parallel", v, RenderSettings::default());
}

fn demo_scene(r: &mut LocalRenderer, n: usize, size: usize) {
    let vol = Arc::new(volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT).unwrap());
    r.set_volume(0, vol);
    let tfn = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    r.set_transfer_function(read_tfn(&tfn).expect("examples/data/vortex.tfn"));
    r.set_settings(RenderSettings::default());
    r.set_view(View::new(Camera::for_bbox(&BBox::UNIT), size, size));
}

#[test]
fn the_logger_hears_every_renderer_once_per_frame() {
    let (mut r, log) = start(5, None);
    demo_scene(&mut r, 24, 48);
    for _ in 0..2 {
        r.render(WAIT, || false).expect("render");
    }
    std::thread::sleep(Duration::from_millis(200));
    let lines: Vec<String> = log.try_iter().collect();
    for i in 1..=5 {
        let tag = format!("[raycaster {i}/5] render complete: ");
        let n = lines.iter().filter(|l| l.starts_with(&tag)).count();
        assert_eq!(n, 2, "{tag}: {lines:#?}");
    }
    for i in 1..=4 {
        let tag = format!("[compositor {i}/4] Compositing done; ");
        let done: Vec<&String> = lines.iter().filter(|l| l.starts_with(&tag)).collect();
        assert_eq!(done.len(), 2, "{tag}: {lines:#?}");
        assert!(done[0].ends_with("WC") && done[0].contains("u ") && done[0].contains("s "));
    }
}

#[test]
fn abort_reaches_every_leaf_and_a_partial_image_comes_back() {
    let (mut r, _log) = start(4, None);
    demo_scene(&mut r, 96, 512);
    // Warm up (builds the sample volumes), then abort the next frame at once.
    r.render(WAIT, || false).expect("render");
    let frame = r.next_frame();
    r.abort(frame);
    let out = r.render(WAIT, || false).expect("aborted render");
    assert!(out.aborted);
    // The tree still works.
    let out = r.render(WAIT, || false).expect("render after abort");
    assert!(!out.aborted);
}

#[test]
fn a_leaf_that_panics_is_named_and_the_tree_is_rebuilt() {
    let fault = Fault {
        leaf: 3,
        frame: 2,
        kind: FaultKind::Panic,
    };
    let (mut r, _log) = start(4, Some(fault));
    demo_scene(&mut r, 32, 64);
    let good = r.render(WAIT, || false).expect("frame 1");
    match r.render(WAIT, || false) {
        Err(RenderError::Failed { from, text }) => {
            assert_eq!(from.to_string(), "raycaster 3/4");
            assert!(text.contains("crashed"), "{text}");
        }
        other => panic!("expected a failure, got {other:?}"),
    }
    let again = r
        .render(WAIT, || false)
        .expect("frame 3, on a rebuilt tree");
    assert_eq!(again.image, good.image);
}

#[test]
fn a_leaf_that_never_answers_costs_one_bounded_wait() {
    let fault = Fault {
        leaf: 2,
        frame: 2,
        kind: FaultKind::Hang(Duration::from_secs(20)),
    };
    let (mut r, _log) = start(3, Some(fault));
    demo_scene(&mut r, 32, 64);
    let good = r.render(WAIT, || false).expect("frame 1");
    let t = Instant::now();
    let bound = Duration::from_secs(2);
    match r.render(bound, || false) {
        Err(RenderError::Timeout(b)) => assert_eq!(b, bound),
        other => panic!("expected a timeout, got {other:?}"),
    }
    assert!(t.elapsed() < bound + Duration::from_secs(5));
    let again = r
        .render(WAIT, || false)
        .expect("frame 3, on a rebuilt tree");
    assert_eq!(again.image, good.image);
}
