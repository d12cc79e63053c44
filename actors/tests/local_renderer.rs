//! The local renderer tree driven through its messages: a real RayCaster actor on its own
//! thread, the Logger, and the pushed results.

use crossbeam_channel::{unbounded, Receiver};
use std::sync::Arc;
use std::time::Duration;
use vfleet::camera::Camera;
use vfleet::demo::{volume, DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::render::{RenderSettings, View};
use vfleet::tfun::{Table, TransferFunction};
use vfleet_actors::local::RenderError;
use vfleet_actors::{LocalRenderer, RendererConfig};

fn start() -> (LocalRenderer, Receiver<String>) {
    let (tx, rx) = unbounded();
    let r = LocalRenderer::start(RendererConfig {
        threads: 2,
        quiet: true,
        log_tap: Some(tx),
        ..Default::default()
    })
    .unwrap();
    (r, rx)
}

fn ramp_tfun() -> TransferFunction {
    let mut t = Table::new(0);
    for (v, e) in t.entries.iter_mut().enumerate() {
        *e = vfleet::color::Rgba8::new(
            v as u8,
            128,
            255 - v as u8,
            if v > 30 { v as u8 } else { 0 },
        );
    }
    TransferFunction::sum_of([TransferFunction::Table(t), TransferFunction::BoundBox])
}

fn demo(n: usize) -> Arc<vfleet::volume::DataVolume> {
    Arc::new(volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT).unwrap())
}

fn lines(rx: &Receiver<String>) -> Vec<String> {
    // Log lines are sent before the result is pushed, but through another mailbox.
    std::thread::sleep(Duration::from_millis(100));
    rx.try_iter().collect()
}

#[test]
fn renders_and_rebuilds_the_sample_volume_only_when_needed() {
    let (mut r, log) = start();
    let vol = demo(24);
    r.set_volume(0, vol.clone());
    r.set_transfer_function(ramp_tfun());
    r.set_settings(RenderSettings::default());
    r.set_view(View::new(Camera::for_bbox(&vol.grid.bbox), 64, 48));
    let first = r.render(Duration::from_secs(60), || false).unwrap();
    assert_eq!((first.image.width, first.image.height), (64, 48));
    assert!(first.image.pixels.iter().any(|p| p.a() > 0));
    assert!(!first.aborted);
    let l = lines(&log);
    assert_eq!(
        l.iter()
            .filter(|s| s.contains("Precalculations begin"))
            .count(),
        1,
        "{l:?}"
    );
    assert!(
        l.iter()
            .any(|s| s.starts_with("[raycaster 1/1] render complete: ")),
        "{l:?}"
    );

    // A new camera re-renders without rebuilding.
    let mut cam = Camera::for_bbox(&vol.grid.bbox);
    cam.from.x = 1.0;
    r.set_view(View::new(cam, 64, 48));
    let second = r.render(Duration::from_secs(60), || false).unwrap();
    assert_ne!(first.image, second.image);
    let l = lines(&log);
    assert!(!l.iter().any(|s| s.contains("Precalculations")), "{l:?}");

    // A new transfer function rebuilds once.
    r.set_transfer_function(TransferFunction::BoundBox);
    r.render(Duration::from_secs(60), || false).unwrap();
    let l = lines(&log);
    assert_eq!(
        l.iter()
            .filter(|s| s.contains("Precalculations begin"))
            .count(),
        1,
        "{l:?}"
    );
}

#[test]
fn errors_come_back_as_failures() {
    let (mut r, _log) = start();
    let err = r.render(Duration::from_secs(10), || false).unwrap_err();
    assert!(
        matches!(&err, RenderError::Failed { text, .. } if text.contains("no data volume")),
        "{err:?}"
    );
    r.set_volume(0, demo(8));
    let err = r.render(Duration::from_secs(10), || false).unwrap_err();
    assert!(err.to_string().contains("no transfer function"), "{err}");
    assert!(err.to_string().starts_with("raycaster 1/1: "), "{err}");
}

#[test]
fn abort_reaches_a_running_render_and_a_partial_image_comes_back() {
    let (mut r, _log) = start();
    let vol = demo(64);
    r.set_volume(0, vol.clone());
    r.set_transfer_function(ramp_tfun());
    // Warm up: build the sample volume first.
    r.set_view(View::new(Camera::for_bbox(&vol.grid.bbox), 8, 8));
    r.render(Duration::from_secs(60), || false).unwrap();
    // A large frame, aborted at the first poll.
    r.set_view(View::new(Camera::for_bbox(&vol.grid.bbox), 2048, 2048));
    let out = r.render(Duration::from_secs(60), || true).unwrap();
    assert!(out.aborted);
    assert_eq!(out.image.width, 2048);
    // The next frame renders normally.
    r.set_view(View::new(Camera::for_bbox(&vol.grid.bbox), 16, 16));
    let again = r.render(Duration::from_secs(60), || false).unwrap();
    assert!(!again.aborted);
}
