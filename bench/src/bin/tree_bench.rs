//! The actor tree of `-n N` against local mode: median frame time for N = 1, 2, 4, 8 ray
//! casters on the 256³ synthetic volume (the demo generator's mixed vortices) at 512²,
//! default options, the tree's ray casters sharing one pool of T threads; local mode (one
//! ray caster, no compositor, no ray states passed) with the same T, measured in the same
//! run, the cases taking turns frame by frame. The leaves of a tree trace their tiles at the same time (the pipeline of the
//! compositor module) on the one shared pool, so the same T is the same total threads
//! busy. The overhead column is the tree's extra time over local mode; the lines at
//! the end are each tree's pieces traced one after another, each over the whole view,
//! without actors, so the difference between the two lines is what the tiles, messages
//! and compositors cost, and the rest is the split itself (each ray's walk is handed from
//! piece to piece where it pauses; see `vfleet::render::WalkPoint`). The view turns 5°
//! between frames, as in an animation.
//!
//! CPU time (all threads of the process) is printed beside the wall time: on a shared
//! machine it is the steadier figure.
//!
//! `--profile local|chain|bands N [frames]`: no timing, one thread, `frames` frames (3
//! unless given) of local mode (`local`), or of the N pieces continued front to back each
//! over the whole view (`chain`) or band by band as the tree's leaves continue their tiles
//! (`bands`, [`PROFILE_ROWS`] rows a band, each band through every piece before the next),
//! all inside [`profiled_frames`], for `valgrind --tool=callgrind
//! --toggle-collect='*profiled_frames*'`, whose instruction counts are steady on a shared
//! machine, unlike its clocks.
//!
//! `--perf tree|chain N [frames] [T]`: no timing, `frames` frames (20 unless given) of the
//! tree of N through the actors (`tree`) or of its pieces one after another without
//! actors (`chain`), on T threads (2 unless given), after the sample volumes are built:
//! one case alone in its process, for `perf record`.
//!
//! Run with `cargo run -p vfleet-bench --release --bin tree_bench [-- frames [T]]`.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::{Duration, Instant};
use vfleet::camera::Camera;
use vfleet::composite::low_half_first;
use vfleet::demo::{DemoSpec, Kind};
use vfleet::grid::{BBox, Grid};
use vfleet::partition::{split_axis, split_procs, Brick, GHOST};
use vfleet::render::{RayCaster, RayStates, RenderSettings, View};
use vfleet::sample::SampleVolume;
use vfleet_bench::{
    cpu_seconds, max_channel_difference, median, synthetic_renderer, synthetic_tfun,
};

/// The leaves of a tree of `procs` over `brick`, in the order the rays of `view` meet them.
fn front_to_back(
    brick: Brick,
    procs: usize,
    depth: usize,
    view: &View,
    full: &Grid,
    out: &mut Vec<Brick>,
) {
    if procs <= 1 {
        out.push(brick);
        return;
    }
    let axis = split_axis(depth);
    let (lo, hi) = brick.split(axis);
    let (pl, ph) = split_procs(procs);
    let plane = lo.bbox(full).max[axis];
    let halves = if low_half_first(view, axis, plane) {
        [(lo, pl), (hi, ph)]
    } else {
        [(hi, ph), (lo, pl)]
    };
    for (b, p) in halves {
        front_to_back(b, p, depth + 1, view, full, out);
    }
}

/// The same split without actors: the pieces' sample volumes continued front to back on
/// one pool of `threads` threads; median wall and CPU milliseconds per frame.
fn core_chain(
    vol: &vfleet::volume::DataVolume,
    procs: usize,
    threads: usize,
    view: &View,
    frames: usize,
) -> anyhow::Result<(f64, f64)> {
    let full = Grid::new(vol.dims(), BBox::UNIT);
    let tf = synthetic_tfun();
    let bricks = vfleet::partition::leaf_bricks(Brick::whole(full.dims), procs)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    pool.install(|| -> anyhow::Result<(f64, f64)> {
        let mut svs = Vec::new();
        for b in &bricks {
            let data = b.grow(GHOST, full.dims);
            let part = vol.crop(&data)?;
            svs.push(SampleVolume::build_piece(&tf, &[&part], data, *b, full)?);
        }
        SampleVolume::share_straddling(&mut svs)?;
        let mut leaves: Vec<(Brick, SampleVolume, RayCaster)> = bricks
            .iter()
            .zip(svs)
            .map(|(b, sv)| (*b, sv, RayCaster::new()))
            .collect();
        let settings = RenderSettings::default();
        let abort = AtomicBool::new(false);
        let (mut wall, mut cpu) = (Vec::new(), Vec::new());
        for f in 0..frames + 1 {
            let view = turned(view, f);
            let mut order = Vec::new();
            front_to_back(Brick::whole(full.dims), procs, 0, &view, &full, &mut order);
            let t = Instant::now();
            let c = cpu_seconds();
            let mut states = RayStates::new(view.width, view.height);
            for b in &order {
                let (_, sv, rc) = leaves.iter_mut().find(|l| l.0 == *b).expect("a leaf");
                rc.render_continue(sv, &view, &settings, &abort, &mut states)?;
            }
            std::hint::black_box(states.to_image());
            wall.push(t.elapsed().as_secs_f64() * 1e3);
            cpu.push((cpu_seconds() - c) * 1e3);
        }
        wall.remove(0);
        cpu.remove(0);
        Ok((median(wall), median(cpu)))
    })
}

/// `view` turned by [`TURN_DEG`] per frame about the vertical axis, as an animation would.
fn turned(view: &View, frame: usize) -> View {
    let mut v = *view;
    v.model = glam::Mat3::from_rotation_y((TURN_DEG * frame as f32).to_radians());
    v
}

/// Degrees the view turns between frames.
const TURN_DEG: f32 = 5.0;

/// Rows per band of `--profile bands` at 512²: the tile height of a tree in one process
/// (an `IN_PROCESS_TILES`th of the view, at least `PIPELINE_ROWS` rows).
const PROFILE_ROWS: usize = {
    use vfleet_actors::compositor::{IN_PROCESS_TILES, PIPELINE_ROWS};
    let rows = 512usize.div_ceil(IN_PROCESS_TILES);
    if rows > PIPELINE_ROWS {
        rows
    } else {
        PIPELINE_ROWS
    }
};

/// What `--profile` renders.
#[derive(Copy, Clone, PartialEq)]
enum Profiled {
    /// Local mode: the whole volume, one render a frame.
    Local,
    /// The pieces continued front to back, each over the whole view.
    Chain,
    /// The pieces continued band by band.
    Bands,
}

/// `--profile`: builds the sample volumes (not collected), then renders `frames` turned
/// frames inside [`profiled_frames`] on one thread.
fn profile(
    vol: &vfleet::volume::DataVolume,
    what: Profiled,
    procs: usize,
    size: usize,
    frames: usize,
) -> anyhow::Result<()> {
    let full = Grid::new(vol.dims(), BBox::UNIT);
    let tf = synthetic_tfun();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    pool.install(|| -> anyhow::Result<()> {
        let mut leaves: Vec<(Brick, SampleVolume)> = Vec::new();
        if what == Profiled::Local {
            let region = vfleet::tfun::EvalRegion::whole(vol.dims());
            let sv = SampleVolume::build(&tf, &[vol], &region)?;
            leaves.push((Brick::whole(full.dims), sv));
        } else {
            let bricks = vfleet::partition::leaf_bricks(Brick::whole(full.dims), procs)?;
            let mut svs = Vec::new();
            for b in &bricks {
                let data = b.grow(GHOST, full.dims);
                let part = vol.crop(&data)?;
                svs.push(SampleVolume::build_piece(&tf, &[&part], data, *b, full)?);
            }
            SampleVolume::share_straddling(&mut svs)?;
            leaves = bricks.into_iter().zip(svs).collect();
        }
        let view = View::new(Camera::for_bbox(&BBox::UNIT), size, size);
        let sum = profiled_frames(&leaves, what, procs, &full, &view, frames)?;
        println!("profiled {frames} frames, checksum {sum}");
        Ok(())
    })
}

/// The frames `--profile` measures (kept out of line, so that callgrind can collect this
/// function alone): returns a checksum of the pictures.
#[inline(never)]
fn profiled_frames(
    leaves: &[(Brick, SampleVolume)],
    what: Profiled,
    procs: usize,
    full: &Grid,
    base: &View,
    frames: usize,
) -> anyhow::Result<u64> {
    let settings = RenderSettings::default();
    let abort = AtomicBool::new(false);
    let mut casters: Vec<RayCaster> = leaves.iter().map(|_| RayCaster::new()).collect();
    let mut sum = 0u64;
    let mut stats = vfleet::render::RenderStats::default();
    let mut add = |s: &vfleet::render::RenderStats| {
        stats.rays_traced += s.rays_traced;
        stats.cells_visited += s.cells_visited;
        stats.cells_integrated += s.cells_integrated;
    };
    for f in 0..frames {
        let view = turned(base, f + 1);
        let image = if what == Profiled::Local {
            let out = casters[0].render(&leaves[0].1, &view, &settings, &abort)?;
            add(&out.stats);
            out.image
        } else {
            let mut order = Vec::new();
            front_to_back(Brick::whole(full.dims), procs, 0, &view, full, &mut order);
            let at: Vec<usize> = order
                .iter()
                .map(|b| leaves.iter().position(|l| l.0 == *b).expect("a leaf"))
                .collect();
            let mut states = RayStates::new(view.width, view.height);
            let band = if what == Profiled::Bands {
                PROFILE_ROWS * view.width
            } else {
                states.states.len()
            };
            for (k, rows) in states.states.chunks_mut(band).enumerate() {
                for &l in &at {
                    let out = casters[l].render_continue_rows(
                        &leaves[l].1,
                        &view,
                        &settings,
                        &abort,
                        k * PROFILE_ROWS,
                        rows,
                    )?;
                    add(&out.stats);
                }
            }
            states.to_image()
        };
        sum = image.pixels.iter().fold(sum, |s, p| {
            s.wrapping_mul(31)
                .wrapping_add(u32::from_le_bytes(p.0) as u64)
        });
    }
    println!(
        "walks {} (rays, once per piece), cells visited {}, integrated {}",
        stats.rays_traced, stats.cells_visited, stats.cells_integrated
    );
    Ok(sum)
}

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1).peekable();
    if args.peek().map(String::as_str) == Some("--profile") {
        args.next();
        let what = match args.next().as_deref() {
            Some("local") => Profiled::Local,
            Some("chain") => Profiled::Chain,
            Some("bands") => Profiled::Bands,
            other => anyhow::bail!("--profile {other:?}: should be local, chain N or bands N"),
        };
        let procs: usize = if what == Profiled::Local {
            0
        } else {
            args.next()
                .and_then(|a| a.parse().ok())
                .ok_or_else(|| anyhow::anyhow!("--profile chain|bands needs N"))?
        };
        let frames: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(3);
        let vol = vfleet::demo::volume(&DemoSpec::cube(256, Kind::Mixed), BBox::UNIT)
            .map_err(anyhow::Error::msg)?;
        return profile(&vol, what, procs, 512, frames);
    }
    if args.peek().map(String::as_str) == Some("--perf") {
        args.next();
        let tree = match args.next().as_deref() {
            Some("tree") => true,
            Some("chain") => false,
            other => anyhow::bail!("--perf {other:?}: should be tree N or chain N"),
        };
        let procs: usize = args
            .next()
            .and_then(|a| a.parse().ok())
            .ok_or_else(|| anyhow::anyhow!("--perf tree|chain needs N"))?;
        let frames: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(20);
        let threads: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(2);
        let vol = Arc::new(
            vfleet::demo::volume(&DemoSpec::cube(256, Kind::Mixed), BBox::UNIT)
                .map_err(anyhow::Error::msg)?,
        );
        let base = View::new(Camera::for_bbox(&BBox::UNIT), 512, 512);
        let t = Instant::now();
        if tree {
            let (tap, lines) = crossbeam_channel::unbounded();
            let mut r =
                vfleet_bench::synthetic_renderer_logged(&vol, procs, threads, 512, Some(tap))?;
            let wait = Duration::from_secs(600);
            r.render(wait, || false)?; // builds the sample volumes
            let t = Instant::now();
            for f in 0..frames {
                r.set_view(turned(&base, f + 1));
                r.render(wait, || false)?;
            }
            println!(
                "{frames} frames in {:.1} ms",
                t.elapsed().as_secs_f64() * 1e3
            );
            let log: Vec<String> = lines.try_iter().collect();
            let p = vfleet_bench::PipelineLog::read(log.iter().map(String::as_str));
            // A leaf's line: `T tiles traced, busy 0.123WC`.
            let traced: usize = log
                .iter()
                .filter_map(|l| l.split("] pipeline: ").nth(1))
                .filter(|r| r.ends_with("WC"))
                .filter_map(|r| r.split(' ').next()?.parse::<usize>().ok())
                .sum();
            println!(
                "over {} frames: {} tiles entered compositors, {} stopped early, {} child visits passed by, {traced} tiles traced by leaves",
                frames + 1,
                p.tiles,
                p.stopped,
                p.passed_by
            );
        } else {
            let (w, _) = core_chain(&vol, procs, threads, &base, frames)?;
            println!("median {w:.2} ms/frame");
        }
        println!("{:.1} ms in all", t.elapsed().as_secs_f64() * 1e3);
        return Ok(());
    }
    let frames: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(15);
    let threads: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(2);
    let n = 256;
    let size = 512;
    let vol = Arc::new(
        vfleet::demo::volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT)
            .map_err(anyhow::Error::msg)?,
    );
    println!("tree_bench: synthetic {n}³ at {size}², {frames} frames per case (median), turning {TURN_DEG}° a frame, T = {threads} threads per ray caster");
    let (steal0, run0) = (vfleet_bench::steal_seconds(), Instant::now());
    // Every renderer is built first; then the frames take turns, renderer after
    // renderer (the first of each round moving on by one), so that the drift of a shared
    // machine hits every case alike.
    let cases = [0usize, 1, 2, 4, 8];
    let wait = Duration::from_secs(600);
    let base = View::new(Camera::for_bbox(&BBox::UNIT), size, size);
    let mut renderers = Vec::new();
    let mut firsts = Vec::new();
    for procs in cases {
        let mut r = synthetic_renderer(&vol, procs, threads, size)?;
        let t = Instant::now();
        let first = r.render(wait, || false)?; // builds the sample volumes
        firsts.push((first.image, t.elapsed().as_secs_f64() * 1e3));
        renderers.push(r);
    }
    let mut times = vec![Vec::with_capacity(frames); cases.len()];
    let mut cpu = vec![Vec::with_capacity(frames); cases.len()];
    for f in 0..frames {
        for k in 0..cases.len() {
            let c = (f + k) % cases.len();
            let r = &mut renderers[c];
            r.set_view(turned(&base, f + 1));
            let t = Instant::now();
            let c0 = cpu_seconds();
            r.render(wait, || false)?;
            times[c].push(t.elapsed().as_secs_f64() * 1e3);
            cpu[c].push((cpu_seconds() - c0) * 1e3);
        }
    }
    drop(renderers);
    let local_ms = (median(times[0].clone()), median(cpu[0].clone()));
    for (c, &procs) in cases.iter().enumerate() {
        let ms = median(times[c].clone());
        let cpu_ms = median(cpu[c].clone());
        let build_ms = firsts[c].1;
        let (label, overhead, same) = if procs == 0 {
            ("local mode".to_string(), String::new(), String::new())
        } else {
            let (l, lc) = local_ms;
            (
                format!("-n {procs}"),
                format!(
                    "  overhead {:+5.1}% wall, {:+5.1}% cpu",
                    100.0 * (ms / l - 1.0),
                    100.0 * (cpu_ms / lc - 1.0)
                ),
                format!(
                    "  worst pixel difference from local mode {}",
                    max_channel_difference(&firsts[0].0, &firsts[c].0)
                ),
            )
        };
        println!(
            "{label:<11} median {ms:7.2} ms/frame, cpu {cpu_ms:7.2} ms  (first frame with sample-volume build {build_ms:7.1} ms){overhead}{same}"
        );
    }
    for procs in [1, 2, 4, 8] {
        let (w, c) = core_chain(&vol, procs, threads, &base, frames)?;
        println!(
            "{:<11} median {w:7.2} ms/frame, cpu {c:7.2} ms  (-n {procs}: the same pieces without actors)",
            ""
        );
    }
    let skip = skip_ended(&vol, threads, size, frames)?;
    println!(
        "skipping ended rays: a piece continues {size}² rays that have all ended in {skip:6.3} ms (median)"
    );
    let steal = vfleet_bench::steal_line(steal0, run0.elapsed().as_secs_f64());
    if !steal.is_empty() {
        println!("{steal}");
    }
    Ok(())
}

/// What a part behind pays for rays that have ended: the median milliseconds to continue
/// a whole view of rays, all stopped by the Opacity Limit, through the front half of the
/// volume (each is one flag test: nothing is traced).
fn skip_ended(
    vol: &vfleet::volume::DataVolume,
    threads: usize,
    size: usize,
    frames: usize,
) -> anyhow::Result<f64> {
    let full = Grid::new(vol.dims(), BBox::UNIT);
    let view = View::new(Camera::for_bbox(&BBox::UNIT), size, size);
    let (lo, _) = Brick::whole(full.dims).split(split_axis(0));
    let data = lo.grow(GHOST, full.dims);
    let part = vol.crop(&data)?;
    let sv = SampleVolume::build_piece(&synthetic_tfun(), &[&part], data, lo, full)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let settings = RenderSettings::default();
    let abort = AtomicBool::new(false);
    let mut rc = RayCaster::new();
    let mut times = Vec::new();
    for _ in 0..frames.max(1) {
        let mut states = RayStates::new(size, size);
        for s in &mut states.states {
            s.rgba = [0.5, 0.5, 0.5, 1.0];
            s.terminated = true;
        }
        let t = Instant::now();
        pool.install(|| {
            rc.render_continue_rows(&sv, &view, &settings, &abort, 0, &mut states.states[..])
        })?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    Ok(median(times))
}
