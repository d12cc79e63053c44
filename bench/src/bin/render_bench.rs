//! Ray-caster timings: median milliseconds per frame, cells integrated and visited per
//! second, cells visited per ray, the share of rays stopped by the Opacity Limit and a hash
//! of the image (to check that a change keeps the pictures bit-identical), single-threaded
//! and on all threads.
//!
//! Cases: vortices.hdf + sample.tfn at 300² and 512² (default options: lighting + fast
//! lighting; skipped with a note when the shared files are missing), and a 256³ synthetic
//! volume (the demo generator's mixed vortices, a ramp table plus BoundBox) at 512².
//!
//! Run with `cargo run -p vfleet-bench --release --bin render_bench [-- frames]`.

use std::sync::atomic::AtomicBool;
use std::time::Instant;
use vfleet::camera::Camera;
use vfleet::demo::{DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::render::{RayCaster, RenderSettings, RenderStats, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::EvalRegion;

use vfleet_bench::{cpu_seconds, median, synthetic_tfun};

fn bench(label: &str, sv: &SampleVolume, size: usize, frames: usize) -> anyhow::Result<()> {
    let view = View::new(Camera::for_bbox(&sv.grid.bbox), size, size);
    let settings = RenderSettings::default();
    let abort = AtomicBool::new(false);
    let all = rayon::current_num_threads();
    for threads in [1, all] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let mut rc = RayCaster::new();
        let mut times = Vec::with_capacity(frames);
        let mut cpu = Vec::with_capacity(frames);
        let mut stats = RenderStats::default();
        let mut hash = 0xcbf2_9ce4_8422_2325u64;
        pool.install(|| -> anyhow::Result<()> {
            rc.render(sv, &view, &settings, &abort)?; // warm-up
            for _ in 0..frames {
                let t = Instant::now();
                let c = cpu_seconds();
                let out = rc.render(sv, &view, &settings, &abort)?;
                times.push(t.elapsed().as_secs_f64() * 1e3);
                cpu.push((cpu_seconds() - c) * 1e3);
                stats = out.stats;
                hash = out
                    .image
                    .pixels
                    .iter()
                    .fold(0xcbf2_9ce4_8422_2325u64, |h, p| {
                        (h ^ u32::from_le_bytes(p.0) as u64).wrapping_mul(0x100_0000_01b3)
                    });
            }
            Ok(())
        })?;
        let ms = median(times);
        let cpu_ms = median(cpu);
        println!(
            "{label:<24} {size:>4}²  threads {threads:>2}  median {ms:7.2} ms/frame (cpu {cpu_ms:7.2} ms)  {:6.1} M cells integrated/s  {:8.1} M cells visited/s  {:5.1} visited/ray  rays {:>7}  ended early {:5.1}%  image {hash:016x}",
            stats.cells_integrated as f64 / ms / 1e3,
            stats.cells_visited as f64 / ms / 1e3,
            stats.cells_visited as f64 / stats.rays_traced.max(1) as f64,
            stats.rays_traced,
            100.0 * stats.rays_terminated as f64 / stats.rays_traced.max(1) as f64,
        );
        if threads == all {
            break;
        }
    }
    Ok(())
}

fn vortices() -> anyhow::Result<Option<SampleVolume>> {
    let (Some(hdf), Some(tfn)) = (
        vfleet::shared::shared_file("legacy/vortices.hdf"),
        vfleet::shared::shared_file("legacy/sample.tfn"),
    ) else {
        println!("vortices: skipped (shared files missing; set VFLEET_SHARED)");
        return Ok(None);
    };
    let (vol, _) = vfleet::volume::load(&hdf)?;
    let tf = vfleet::tfun::read_tfn(&tfn)?;
    Ok(Some(SampleVolume::build(
        &tf,
        &[&vol],
        &EvalRegion::whole(vol.dims()),
    )?))
}

fn synthetic(n: usize) -> anyhow::Result<SampleVolume> {
    let vol = vfleet::demo::volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT)
        .map_err(anyhow::Error::msg)?;
    let tf = synthetic_tfun();
    Ok(SampleVolume::build(
        &tf,
        &[&vol],
        &EvalRegion::whole(vol.dims()),
    )?)
}

fn main() -> anyhow::Result<()> {
    let frames: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(15);
    println!("render_bench: {frames} frames per case (median), default options (lighting + fast lighting)");
    if let Some(sv) = vortices()? {
        bench("vortices 48³ sample.tfn", &sv, 300, frames)?;
        bench("vortices 48³ sample.tfn", &sv, 512, frames)?;
    }
    let sv = synthetic(256)?;
    bench("synthetic 256³", &sv, 512, frames)?;
    Ok(())
}
