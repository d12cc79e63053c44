//! Shared helpers for the VFleet benchmark binaries.

use vfleet::tfun::TransferFunction;

/// CPU seconds (user + system) used by the whole process so far.
pub fn cpu_seconds() -> f64 {
    // SAFETY: getrusage only writes into the zeroed struct we pass.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(u.ru_utime) + tv(u.ru_stime)
}

/// The median of `v` (the upper one for an even count); `v` must not be empty.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// The transfer function of the synthetic benchmark volumes: a ramp table (values below
/// 40 clear) plus a BoundBox.
pub fn synthetic_tfun() -> TransferFunction {
    let t = vfleet::demo::ramp_table(40, 160, 4);
    TransferFunction::sum_of([TransferFunction::Table(t), TransferFunction::BoundBox])
}

/// The largest difference of any channel of any pixel between two images of one size.
pub fn max_channel_difference(a: &vfleet::image::Image, b: &vfleet::image::Image) -> u8 {
    a.pixels
        .iter()
        .zip(&b.pixels)
        .flat_map(|(p, q)| (0..4).map(move |c| p.0[c].abs_diff(q.0[c])))
        .max()
        .unwrap_or(0)
}

/// A renderer tree of `procs` ray casters (0: local mode) on `threads` threads, quiet,
/// holding `vol` with [`synthetic_tfun`], default settings and the default camera at
/// `size × size` pixels.
pub fn synthetic_renderer(
    vol: &std::sync::Arc<vfleet::volume::DataVolume>,
    procs: usize,
    threads: usize,
    size: usize,
) -> std::io::Result<vfleet_actors::LocalRenderer> {
    let mut r = vfleet_actors::LocalRenderer::start(vfleet_actors::RendererConfig {
        threads,
        quiet: true,
        procs,
        ..Default::default()
    })?;
    r.set_volume(0, vol.clone());
    r.set_transfer_function(synthetic_tfun());
    r.set_settings(vfleet::render::RenderSettings::default());
    let camera = vfleet::camera::Camera::for_bbox(&vfleet::grid::BBox::UNIT);
    r.set_view(vfleet::render::View::new(camera, size, size));
    Ok(r)
}
