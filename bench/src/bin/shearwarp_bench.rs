//! Shear-warp timings against the ray caster (and VolPack): median milliseconds per frame
//! at 512² (`--image P` to change), measured in one run, the renderers taking turns frame
//! by frame so that the machine's drift hits them alike.
//!
//! Cases: the reference's synthetic 256³ volume (`shared/reference/make_synth256.py`)
//! under `legacy/sample.tfn` (skipped when the shared files are missing), and the demo
//! generator's 256³ and 512³ volumes under the benches' ramp table plus BoundBox; each in
//! parallel projection and in perspective (the start-up camera), default settings
//! (lighting, fast lighting).
//!
//! Wall time is what counts; the process's CPU time per frame is printed beside it, as a
//! check on a shared machine (on one thread it is the wall time the frame would take on
//! an idle one).
//!
//! Timed: our shear-warp renderer on 1 and 2 threads (its encoding built before timing,
//! as it is kept between frames), our ray caster on 1 and 2 threads, and — with
//! `--features volpack` (Debian's `libvolpack1-dev`) — VolPack's classified-volume
//! renderer (one thread; parallel projection only) on the same classified volume. Also
//! printed: each picture's error against our trilinear ray-cast picture (mean and 99th
//! percentile of the per-pixel largest channel difference) and the encodings' bytes per
//! voxel against the sample volume's.
//!
//! `--profile`: only our shear-warp renderer, one thread (`--threads T`: T), `--frames`
//! frames per case (`--projection parallel|perspective`: one projection only) and no comparison (for `valgrind --tool=callgrind`, whose instruction counts are steady
//! on a shared machine, unlike its clocks).
//!
//! Run with `cargo run -p vfleet-bench --release [--features volpack] --bin
//! shearwarp_bench [-- --frames N] [--sizes 256,512] [--no-synth] [--image P]`.

use std::sync::atomic::AtomicBool;
use std::time::Instant;
use vfleet::camera::Camera;
use vfleet::demo::{DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::image::Image;
use vfleet::render::{RayCaster, RenderOptions, RenderSettings, ShearWarp, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::EvalRegion;
use vfleet_bench::{cpu_seconds, median, synthetic_tfun};

/// One timed renderer: a label and a frame function returning the picture.
type Runner<'a> = (String, Box<dyn FnMut() -> anyhow::Result<Image> + 'a>);

fn pool(threads: usize) -> anyhow::Result<rayon::ThreadPool> {
    Ok(rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?)
}

/// `--profile`: `frames` frames of our shear-warp renderer on one thread, per projection.
fn profile(label: &str, sv: &SampleVolume, size: usize, frames: usize) -> anyhow::Result<()> {
    for parallel in [true, false] {
        let only = PROJECTION.load(std::sync::atomic::Ordering::Relaxed);
        if (only == 1 && !parallel) || (only == 2 && parallel) {
            continue;
        }
        let mut cam = Camera::for_bbox(&sv.grid.bbox);
        cam.parallel = parallel;
        let view = View::new(cam, size, size);
        let settings = RenderSettings::default();
        let abort = AtomicBool::new(false);
        let threads = THREADS.load(std::sync::atomic::Ordering::Relaxed);
        let p = pool(threads)?;
        let mut sw = ShearWarp::new();
        p.install(|| sw.render(sv, &view, &settings, &abort))?;
        let mut ms = Vec::new();
        let mut hash = 0xcbf2_9ce4_8422_2325u64;
        let mut stats = vfleet::render::RenderStats::default();
        for _ in 0..frames {
            let t = Instant::now();
            let out = p.install(|| sw.render(sv, &view, &settings, &abort))?;
            ms.push(t.elapsed().as_secs_f64() * 1e3);
            stats = out.stats;
            // FNV-1a of the last picture's bytes: the same picture, bit for bit, as
            // another build's when equal.
            hash = 0xcbf2_9ce4_8422_2325;
            for b in out.image.pixels.iter().flat_map(|p| p.0) {
                hash = (hash ^ b as u64).wrapping_mul(0x100_0000_01b3);
            }
        }
        println!(
            "{label}, {size}², {}: shear-warp {threads} thread{} median {:.2} ms/frame, picture hash {hash:016x}",
            if parallel { "parallel" } else { "perspective" },
            if threads == 1 { "" } else { "s" },
            median(ms)
        );
        println!(
            "  per frame: {} samples, {} voxels shaded, {} pixels hit, {} stopped by the Opacity Limit",
            stats.cells_integrated, stats.cells_visited, stats.rays_traced, stats.rays_terminated
        );
    }
    Ok(())
}

fn case(label: &str, sv: &SampleVolume, size: usize, frames: usize) -> anyhow::Result<()> {
    if PROFILE.load(std::sync::atomic::Ordering::Relaxed) {
        return profile(label, sv, size, frames);
    }
    let n = sv.grid.dims.iter().product::<usize>() as f64;
    for parallel in [true, false] {
        let mut cam = Camera::for_bbox(&sv.grid.bbox);
        cam.parallel = parallel;
        let view = View::new(cam, size, size);
        let settings = RenderSettings::default();
        let abort = AtomicBool::new(false);
        let proj = if parallel { "parallel" } else { "perspective" };
        println!("{label}, {size}², {proj}");
        let reference = {
            let tri = RenderSettings {
                options: RenderOptions {
                    trilinear: true,
                    ..RenderOptions::default()
                },
                ..settings
            };
            RayCaster::new().render(sv, &view, &tri, &abort)?.image
        };
        let pools = [pool(1)?, pool(2)?];
        let mut sws = [ShearWarp::new(), ShearWarp::new()];
        let mut rcs = [RayCaster::new(), RayCaster::new()];
        #[cfg(feature = "volpack")]
        let mut vp = if parallel {
            Some(vfleet_bench::volpack::Volpack::new(sv, &view, &settings)?)
        } else {
            None
        };
        let mut runners: Vec<Runner> = Vec::new();
        for (t, (sw, p)) in sws.iter_mut().zip(&pools).enumerate() {
            let (view, abort) = (&view, &abort);
            let build = Instant::now();
            p.install(|| sw.render(sv, view, &settings, abort))?;
            if t == 0 {
                println!(
                    "  encoding: built in {:.0} ms (with a first frame), {:.2} bytes/voxel; sample volume {:.2} bytes/voxel",
                    build.elapsed().as_secs_f64() * 1e3,
                    sw.encoding_bytes() as f64 / n,
                    sv.cell_bytes() as f64 / n
                );
            }
            runners.push((
                format!(
                    "shear-warp, {} thread{}",
                    t + 1,
                    if t == 0 { "" } else { "s" }
                ),
                Box::new(move || Ok(p.install(|| sw.render(sv, view, &settings, abort))?.image)),
            ));
        }
        for (t, (rc, p)) in rcs.iter_mut().zip(&pools).enumerate() {
            let (view, abort) = (&view, &abort);
            runners.push((
                format!(
                    "ray caster, {} thread{}",
                    t + 1,
                    if t == 0 { "" } else { "s" }
                ),
                Box::new(move || Ok(p.install(|| rc.render(sv, view, &settings, abort))?.image)),
            ));
        }
        #[cfg(feature = "volpack")]
        if let Some(vp) = vp.as_mut() {
            runners.push((
                "VolPack, 1 thread".into(),
                Box::new(move || {
                    vp.render()?;
                    Ok(vp.image(true))
                }),
            ));
        }
        let mut times = vec![Vec::new(); runners.len()];
        let mut cpu = vec![Vec::new(); runners.len()];
        let mut last = vec![None; runners.len()];
        for _ in 0..frames + 1 {
            for (r, (_, run)) in runners.iter_mut().enumerate() {
                let t = Instant::now();
                let c = cpu_seconds();
                let img = run()?;
                times[r].push(t.elapsed().as_secs_f64() * 1e3);
                cpu[r].push((cpu_seconds() - c) * 1e3);
                last[r] = Some(img);
            }
        }
        let med = |v: Vec<Vec<f64>>| -> Vec<f64> {
            v.into_iter()
                .map(|mut t| {
                    t.remove(0); // warm-up
                    median(t)
                })
                .collect()
        };
        let (ms, cpu_ms) = (med(times), med(cpu));
        for (r, (name, _)) in runners.iter().enumerate() {
            let (mean, p99) = reference.difference_mean_p99(last[r].as_ref().expect("rendered"));
            println!(
                "  {name:<22} median {:8.2} ms/frame (cpu {:8.2} ms)   error vs trilinear ray cast: mean {mean:6.3}, p99 {p99:3}",
                ms[r], cpu_ms[r]
            );
        }
        let sw1 = ms[0];
        println!(
            "  ratios: ray caster 1 thread / shear-warp 1 thread {:.2}×; ray caster 2 / shear-warp 2 {:.2}×",
            ms[2] / sw1,
            ms[3] / ms[1]
        );
        if ms.len() > 4 {
            println!(
                "  ratios: shear-warp 1 thread / VolPack {:.2}×; shear-warp 2 threads / VolPack {:.2}×",
                sw1 / ms[4],
                ms[1] / ms[4]
            );
        }
    }
    Ok(())
}

/// Set by `--profile`.
static PROFILE: AtomicBool = AtomicBool::new(false);

/// `--threads T` (with `--profile`): the profiled renderer's threads.
static THREADS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(1);

/// `--projection parallel|perspective` (with `--profile`): 1 or 2; 0 for both.
static PROJECTION: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(0);

fn synth256(size: usize, frames: usize) -> anyhow::Result<()> {
    let Some(tfn) = vfleet::shared::shared_file("legacy/sample.tfn") else {
        println!("synth256: skipped (shared files missing; set VFLEET_SHARED)");
        return Ok(());
    };
    let vol = vfleet_bench::synth256();
    let tf = vfleet::tfun::read_tfn(&tfn)?;
    let sv = SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims()))?;
    case("synth256 + sample.tfn", &sv, size, frames)
}

fn demo(n: usize, size: usize, frames: usize) -> anyhow::Result<()> {
    let vol = vfleet::demo::volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT)
        .map_err(anyhow::Error::msg)?;
    let sv = SampleVolume::build(&synthetic_tfun(), &[&vol], &EvalRegion::whole(vol.dims()))?;
    drop(vol);
    case(&format!("demo {n}³ + ramp/BoundBox"), &sv, size, frames)
}

/// The arguments `shearwarp_bench` takes.
const USAGE: &str = "[--frames N] [--image P] [--sizes A,B|none] [--no-synth] [--profile] [--threads T] [--projection parallel|perspective]";

fn main() -> anyhow::Result<()> {
    let mut frames = 7usize;
    let mut sizes = vec![256usize, 512];
    let mut synth = true;
    let mut image = 512usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| {
            args.next()
                .ok_or_else(|| anyhow::anyhow!("{name} needs a value"))
        };
        match a.as_str() {
            "--frames" => frames = value("--frames")?.parse()?,
            "--image" => image = value("--image")?.parse()?,
            "--no-synth" => synth = false,
            "--profile" => PROFILE.store(true, std::sync::atomic::Ordering::Relaxed),
            "--threads" => {
                let t: usize = value("--threads")?.parse()?;
                anyhow::ensure!(t >= 1, "--threads takes at least 1, not {t}");
                THREADS.store(t, std::sync::atomic::Ordering::Relaxed);
            }
            "--projection" => {
                let p = match value("--projection")?.as_str() {
                    "parallel" => 1,
                    "perspective" => 2,
                    other => anyhow::bail!("--projection parallel|perspective, not {other:?}"),
                };
                PROJECTION.store(p, std::sync::atomic::Ordering::Relaxed);
            }
            "--sizes" => {
                let v = value("--sizes")?;
                sizes = if v == "none" {
                    Vec::new()
                } else {
                    v.split(',').map(|s| s.parse()).collect::<Result<_, _>>()?
                };
            }
            "--help" | "-h" => {
                println!("usage: shearwarp_bench {USAGE}");
                return Ok(());
            }
            other => anyhow::bail!("unknown argument {other:?} ({USAGE})"),
        }
    }
    if synth {
        synth256(image, frames)?;
    }
    for n in sizes {
        demo(n, image, frames)?;
    }
    Ok(())
}
