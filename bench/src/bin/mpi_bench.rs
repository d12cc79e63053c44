//! The renderer tree over MPI: frame time and bytes sent per frame for the ranks of one
//! `mpirun -np K` job, on the 256³ and 512³ synthetic volumes (the demo generator's mixed
//! vortices) at 512², `-n N` ray casters (4 by default) with T threads each. Rank 0 is the
//! user interface; with K = 1 the whole tree runs in rank 0's process (no bytes sent).
//! Bytes are the serialised packets every rank posted, counted by each rank's transport
//! and summed: the renderer messages apart from the log lines, pings and statistics;
//! setting up (volume, transfer function, the first frame) is not counted.
//!
//! For a split tree it also prints each ray caster's busy time (the wall time its engine
//! spent tracing tiles, median per frame, from the `pipeline:` log lines) and the share of
//! tiles the compositors stopped early by occlusion (not sent to the part behind). With
//! the pipeline (see the compositor module of vfleet-actors) the parts of a frame trace at
//! the same time, so with one part per rank the frame time approaches the busier part's
//! busy time.
//!
//! Run with `bench/mpi_bench.sh` (by default `-n 2`, T = 1, 256³ at 512², for K = 2 —
//! both parts on one rank — and K = 3 — one part per rank — and their ratio), or by hand:
//! `mpirun -np K target/release/mpi_bench [N [frames [T [sizes [image]]]]]`, sizes like
//! `256,512`, image the width and height in pixels (512).

use std::sync::Arc;
use std::time::{Duration, Instant};
use vfleet::demo::{DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet_actors::mpi::{self, Role, Traffic};
use vfleet_bench::{median, synthetic_renderer_logged, PipelineLog};

fn main() -> anyhow::Result<()> {
    let role = mpi::start(true)?;
    let k = match role {
        Role::Alone => 1,
        Role::Host { size } => size,
    };
    let mut args = std::env::args().skip(1);
    let procs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(4);
    let frames: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let threads: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let sizes: Vec<usize> = args
        .next()
        .unwrap_or_else(|| "256,512".into())
        .split(',')
        .filter_map(|s| s.parse().ok())
        .collect();
    let image: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(512);
    let wait = Duration::from_secs(1200);
    let traffic = || -> anyhow::Result<Traffic> {
        Ok(match mpi::transport() {
            Some(t) => t
                .traffic(Duration::from_secs(60))?
                .into_iter()
                .fold(Traffic::default(), |a, b| a + b),
            None => Traffic::default(),
        })
    };
    for n in sizes {
        let vol = Arc::new(
            vfleet::demo::volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT)
                .map_err(anyhow::Error::msg)?,
        );
        let (tap, log) = crossbeam_channel::unbounded();
        let mut r = synthetic_renderer_logged(&vol, procs, threads, image, Some(tap))?;
        let t = Instant::now();
        r.render(wait, || false)?; // ships the parts and builds the sample volumes
        let first_ms = t.elapsed().as_secs_f64() * 1e3;
        // The lines of the first frame (other ranks' may still be on their way).
        std::thread::sleep(Duration::from_millis(300));
        r.flush_log(Duration::from_secs(5));
        let _: Vec<String> = log.try_iter().collect();
        let before = traffic()?;
        let mut times = Vec::with_capacity(frames);
        for _ in 0..frames {
            let t = Instant::now();
            r.render(wait, || false)?;
            times.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let d = traffic()? - before;
        std::thread::sleep(Duration::from_millis(500));
        r.flush_log(Duration::from_secs(5));
        let lines: Vec<String> = log.try_iter().collect();
        let pipe = PipelineLog::read(lines.iter().map(String::as_str));
        let f = frames.max(1) as f64;
        println!(
            "mpi_bench: K = {k}, -n {procs}, T = {threads}, {n}³ at {image}²: median {:7.1} ms/frame; per frame {:9.0} bytes in {:4.1} renderer messages, {:6.0} bytes in {:4.1} log/ping messages (first frame {first_ms:6.0} ms)",
            median(times),
            d.bytes as f64 / f,
            d.messages as f64 / f,
            d.other_bytes as f64 / f,
            d.other_messages as f64 / f
        );
        if procs > 1 {
            let parts: Vec<String> = pipe
                .busy
                .iter()
                .map(|(who, v)| format!("{who} {:7.1} ms", median(v.clone()) * 1e3))
                .collect();
            let busiest = pipe
                .busy
                .iter()
                .map(|(_, v)| median(v.clone()) * 1e3)
                .fold(0.0, f64::max);
            let cpu: Vec<String> = pipe
                .cpu
                .iter()
                .map(|(who, v)| format!("{who} {:7.1} ms", median(v.clone()) * 1e3))
                .collect();
            println!(
                "mpi_bench: K = {k}, -n {procs}: busy per frame: {}; busiest {busiest:7.1} ms; its process's CPU while tracing: {}; tiles stopped early by occlusion: {} of {} ({:.1} %)",
                parts.join(", "),
                cpu.join(", "),
                pipe.stopped,
                pipe.tiles,
                100.0 * pipe.stopped as f64 / pipe.tiles.max(1) as f64
            );
        }
        drop(r);
    }
    mpi::finish();
    Ok(())
}
