//! Ray-caster timings: median milliseconds per frame, cells integrated and visited per
//! second, cells visited per ray, the share of rays stopped by the Opacity Limit and a hash
//! of the image (to check that a change keeps the pictures bit-identical), single-threaded
//! and on all threads.
//!
//! Cases: vortices.hdf + sample.tfn at 300² and 512² (default options: lighting + fast
//! lighting; skipped with a note when the shared files are missing), and a 256³ synthetic
//! volume and a 512³ one (the demo generator's mixed vortices, a ramp table plus BoundBox)
//! at 512².
//!
//! Run with `cargo run -p vfleet-bench --release --bin render_bench [-- OPTIONS] [frames]`.
//! Options select the rendering modes timed (default: lighting + fast lighting only):
//!
//! * `--trilinear` — trilinear interpolation of failing leaves (semantics §5.9);
//! * `--mipmap` — 3D mipmapping (§5.7); it only changes rays that are farther apart than
//!   voxels where they meet the volume, so the bench prints the ray spacing against the
//!   voxel size of each case;
//! * `--far K` — the eye `K` times the default distance from the volume, hither and yon
//!   scaled with it (e.g. `--far 4` makes 512² rays sparser than the 256³ voxels);
//! * `--modes` — each case with the default options, then trilinear, mipmap and both;
//! * `--sizes A,B,…` — the synthetic volumes timed (edge in voxels; default `256,512`,
//!   `none` for none);
//! * `--image P` — the synthetic cases' image edge in pixels (default 512);
//! * `--no-vortices` — skip the vortices cases;
//! * `--threads T` — time with `T` threads only (default: 1, then all);
//! * `--baseline` — trace with the baseline x86-64 loop even where the processor has the
//!   x86-64-v3 set (the pictures are the same; see `vfleet::render::use_wide_instructions`);
//! * `--cache first|gradient|centre` — the fast-lighting cache
//!   (`vfleet::render::FastLightCache`; default: the renderer's default).

use std::sync::atomic::AtomicBool;
use std::time::Instant;
use vfleet::camera::Camera;
use vfleet::demo::{DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::render::{RayCaster, RenderSettings, RenderStats, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::EvalRegion;

use vfleet_bench::{cpu_seconds, median, synthetic_tfun};

/// What to time.
#[derive(Copy, Clone)]
struct Config {
    frames: usize,
    /// Eye distance as a multiple of the default camera's.
    far: f32,
    /// Render option sets, with a label each.
    modes: &'static [(&'static str, bool, bool)],
    /// Thread counts timed.
    threads: Option<usize>,
    /// The fast-lighting cache (`--cache`; default: the renderer's default).
    cache: Option<vfleet::render::FastLightCache>,
}

/// The default camera for `sv`, moved `far` times as far from the volume centre.
fn camera(sv: &SampleVolume, far: f32) -> Camera {
    let mut cam = Camera::for_bbox(&sv.grid.bbox);
    cam.from = cam.at + (cam.from - cam.at) * far;
    cam.hither *= far;
    cam.yon *= far;
    cam
}

fn bench(label: &str, sv: &SampleVolume, size: usize, cfg: Config) -> anyhow::Result<()> {
    let cam = camera(sv, cfg.far);
    let view = View::new(cam, size, size);
    // Ray spacing where the rays reach the volume's front, against the mean voxel edge.
    let rays = cam.rays(size, size)?;
    let front = (cam.from - cam.at).length() - sv.grid.bbox.extent().z / 2.0;
    let spacing = rays.initial_separation + front * rays.divergence;
    let s = sv.grid.spacing();
    let voxel = (s.x + s.y + s.z) / 3.0;
    for &(mode, trilinear, mipmap) in cfg.modes {
        let mut settings = RenderSettings::default();
        if let Some(c) = cfg.cache {
            settings.fast_light_cache = c;
        }
        settings.options.trilinear = trilinear;
        settings.options.mipmap = mipmap;
        let note = if mipmap {
            format!(
                " (ray spacing {spacing:.4} vs voxel {voxel:.4}: {})",
                if spacing > voxel {
                    "mipmapping applies"
                } else {
                    "no effect at this distance"
                }
            )
        } else {
            String::new()
        };
        println!("  {label}, {size}², {mode}{note}");
        bench_settings(label, sv, &view, &settings, cfg)?;
    }
    Ok(())
}

fn bench_settings(
    label: &str,
    sv: &SampleVolume,
    view: &View,
    settings: &RenderSettings,
    cfg: Config,
) -> anyhow::Result<()> {
    let frames = cfg.frames;
    let size = view.width;
    let view = *view;
    let settings = *settings;
    let abort = AtomicBool::new(false);
    let all = rayon::current_num_threads();
    let counts = match cfg.threads {
        Some(t) => vec![t],
        None if all > 1 => vec![1, all],
        None => vec![1],
    };
    for threads in counts {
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

const DEFAULT: &[(&str, bool, bool)] = &[("default options", false, false)];
const TRILINEAR: &[(&str, bool, bool)] = &[("trilinear", true, false)];
const MIPMAP: &[(&str, bool, bool)] = &[("mipmap", false, true)];
const BOTH: &[(&str, bool, bool)] = &[("trilinear + mipmap", true, true)];
const ALL: &[(&str, bool, bool)] = &[
    ("default options", false, false),
    ("trilinear", true, false),
    ("mipmap", false, true),
    ("trilinear + mipmap", true, true),
];

fn main() -> anyhow::Result<()> {
    let mut frames = 15usize;
    let (mut trilinear, mut mipmap, mut all, mut far) = (false, false, false, 1.0f32);
    let (mut sizes, mut image, mut vort, mut threads) = (vec![256usize, 512], 512usize, true, None);
    let mut cache = None;
    let usage = "usage: render_bench [--trilinear] [--mipmap] [--modes] [--far K] [--sizes A,B,…|none] [--image P] [--no-vortices] [--threads T] [--baseline] [--cache first|gradient|centre] [frames]";
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--trilinear" => trilinear = true,
            "--mipmap" => mipmap = true,
            "--modes" => all = true,
            "--no-vortices" => vort = false,
            "--baseline" => vfleet::render::use_wide_instructions(false),
            "--cache" => {
                use vfleet::render::FastLightCache as C;
                cache = Some(match args.next().as_deref() {
                    Some("first") => C::FirstCome,
                    Some("gradient") => C::PerGradient,
                    Some("centre") => C::BinCentre,
                    _ => anyhow::bail!("--cache needs first, gradient or centre"),
                })
            }
            "--sizes" => {
                let v = args.next().unwrap_or_default();
                sizes = if v == "none" {
                    Vec::new()
                } else {
                    v.split(',')
                        .map(|x| x.parse().ok().filter(|&n: &usize| n > 0))
                        .collect::<Option<_>>()
                        .ok_or_else(|| anyhow::anyhow!("--sizes needs edges like 256,512"))?
                };
            }
            "--image" => {
                image = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .filter(|&p: &usize| p > 0)
                    .ok_or_else(|| anyhow::anyhow!("--image needs a positive pixel count"))?
            }
            "--threads" => {
                threads = Some(
                    args.next()
                        .and_then(|v| v.parse().ok())
                        .filter(|&t: &usize| t > 0)
                        .ok_or_else(|| anyhow::anyhow!("--threads needs a positive count"))?,
                )
            }
            "--far" => {
                far = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .filter(|k: &f32| k.is_finite() && *k > 0.0)
                    .ok_or_else(|| anyhow::anyhow!("--far needs a positive number"))?
            }
            n => {
                frames = n
                    .parse()
                    .ok()
                    .filter(|&f: &usize| f > 0)
                    .ok_or_else(|| anyhow::anyhow!(usage))?
            }
        }
    }
    let modes = match (all, trilinear, mipmap) {
        (true, _, _) => ALL,
        (_, true, true) => BOTH,
        (_, true, false) => TRILINEAR,
        (_, false, true) => MIPMAP,
        _ => DEFAULT,
    };
    let cfg = Config {
        frames,
        far,
        modes,
        threads,
        cache,
    };
    println!(
        "render_bench: {frames} frames per case (median), lighting + fast lighting, eye at {far}× the default distance, tracing loop {}",
        vfleet::render::tracing_instruction_set()
    );
    if vort {
        if let Some(sv) = vortices()? {
            bench("vortices 48³ sample.tfn", &sv, 300, cfg)?;
            bench("vortices 48³ sample.tfn", &sv, 512, cfg)?;
        }
    }
    for n in sizes {
        let sv = synthetic(n)?;
        bench(&format!("synthetic {n}³"), &sv, image, cfg)?;
    }
    Ok(())
}
