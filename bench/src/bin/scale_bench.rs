//! Memory and time at scale: for the demo volume (mixed vortex tubes and rings) at 256³,
//! 512³ and 1024³, each in a fresh process so that its peak is its own: the time to make
//! the data, to build the sample volume (all threads) and to render 512² (default options,
//! median of 3 after a warm-up), the pyramid's bytes per voxel, and the process's peak
//! resident memory, in all and beyond the data's one byte per voxel.
//!
//! The bench's transfer function ([`synthetic_tfun`]) leaves the space between the tubes
//! transparent, which the bricked pyramid does not store. For the worst case, sizes up to
//! 512³ are also measured *dense*: a table with no transparent entry, so that every brick
//! holds something.
//!
//! Run with `cargo run -p vfleet-bench --release --bin scale_bench [-- SIZES...]`
//! (default `256 512 1024`).

use std::process::Command;
use std::sync::atomic::AtomicBool;
use std::time::Instant;
use vfleet::camera::Camera;
use vfleet::demo::{DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::render::{RayCaster, RenderSettings, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::EvalRegion;
use vfleet_bench::{median, synthetic_tfun};

/// Peak resident memory of this process so far, in bytes.
fn peak_rss() -> u64 {
    // SAFETY: getrusage only writes into the zeroed struct we pass.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    u.ru_maxrss as u64 * 1024 // kilobytes on Linux
}

/// The bench's ramp with no transparent entry (every voxel coloured), plus BoundBox.
fn dense_tfun() -> vfleet::tfun::TransferFunction {
    use vfleet::tfun::TransferFunction;
    let t = vfleet::demo::ramp_table(0, 160, 4);
    TransferFunction::sum_of([TransferFunction::Table(t), TransferFunction::BoundBox])
}

/// Measures one size in this process and prints one line.
fn one(n: usize, dense: bool) -> anyhow::Result<()> {
    let t = Instant::now();
    let vol = vfleet::demo::volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT)
        .map_err(anyhow::Error::msg)?;
    let data_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let tf = if dense {
        dense_tfun()
    } else {
        synthetic_tfun()
    };
    let sv = SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims()))?;
    let build_s = t.elapsed().as_secs_f64();
    let view = View::new(Camera::for_bbox(&BBox::UNIT), 512, 512);
    let mut rc = RayCaster::new();
    let abort = AtomicBool::new(false);
    let settings = RenderSettings::default();
    rc.render(&sv, &view, &settings, &abort)?; // warm-up: first touch of the pyramid
    let mut times = Vec::new();
    for _ in 0..3 {
        let t = Instant::now();
        rc.render(&sv, &view, &settings, &abort)?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let voxels = (n * n * n) as f64;
    let peak = peak_rss() as f64;
    println!(
        "{n:>5}³ {}  data {data_s:6.1} s  sample volume {build_s:6.1} s  render 512² {:8.1} ms  pyramid {:5.2} B/voxel  peak RSS {:7.0} MiB = {:5.2} B/voxel beyond the data",
        if dense { "dense " } else { "tubes " },
        median(times),
        sv.cell_bytes() as f64 / voxels,
        peak / (1 << 20) as f64,
        (peak - voxels) / voxels,
    );
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--one") {
        let n = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(256);
        return one(n, args.get(2).map(String::as_str) == Some("dense"));
    }
    let sizes: Vec<usize> = if args.is_empty() {
        vec![256, 512, 1024]
    } else {
        args.iter().filter_map(|a| a.parse().ok()).collect()
    };
    println!("scale_bench: demo volume, all threads, each size in a fresh process");
    let me = std::env::current_exe()?;
    for n in sizes {
        for kind in ["tubes", "dense"] {
            if kind == "dense" && n > 512 {
                continue;
            }
            let status = Command::new(&me)
                .args(["--one", &n.to_string(), kind])
                .status()?;
            if !status.success() {
                println!("{n:>5}³ {kind}  failed ({status})");
            }
        }
    }
    Ok(())
}
