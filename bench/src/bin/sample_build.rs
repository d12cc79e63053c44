//! Sample-volume build time: `cargo run --release -p vfleet-bench --bin sample_build`.
//!
//! Prints, for `vortices.hdf` with `sample.tfn` (skipped with a note when the shared files
//! are missing) and for a 256³ demo volume (`vfleet::demo`, mixed tubes and rings) with the
//! same transfer function, the median build time of several runs in a 1-thread rayon pool
//! (wall clock and the builder thread's CPU time) and in a pool of all threads, the median
//! time of `regenerate` (which frees the old pyramid and builds a new one), and the pyramid's bytes per
//! voxel (cells of all levels over voxels).
//!
//! Options: `--runs N` (default 7), `--size N` (edge of the demo cube, default 256).

use std::time::{Duration, Instant};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{EvalRegion, TransferFunction};
use vfleet::volume::DataVolume;

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// CPU time consumed so far by the calling thread.
fn thread_cpu_time() -> Duration {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

/// Median wall-clock build time over `runs` builds in a pool of `threads` threads (after
/// one warm-up), and the median CPU time of the calling pool thread (the whole build when
/// `threads == 1`; unaffected by other processes sharing the machine).
fn time_builds(
    tf: &TransferFunction,
    vols: &[&DataVolume],
    threads: usize,
    runs: usize,
) -> anyhow::Result<(Duration, Duration)> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let region = EvalRegion::whole(vols[0].dims());
    pool.install(|| -> anyhow::Result<(Duration, Duration)> {
        drop(SampleVolume::build(tf, vols, &region)?);
        let mut wall = Vec::with_capacity(runs);
        let mut cpu = Vec::with_capacity(runs);
        for _ in 0..runs {
            let (t, c) = (Instant::now(), thread_cpu_time());
            let sv = SampleVolume::build(tf, vols, &region)?;
            wall.push(t.elapsed());
            cpu.push(thread_cpu_time() - c);
            drop(sv);
        }
        Ok((median(wall), median(cpu)))
    })
}

/// Median wall-clock time of `regenerate` in a pool of `threads` threads.
fn time_regenerate(
    tf: &TransferFunction,
    vols: &[&DataVolume],
    threads: usize,
    runs: usize,
) -> anyhow::Result<Duration> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let region = EvalRegion::whole(vols[0].dims());
    pool.install(|| -> anyhow::Result<Duration> {
        let mut sv = SampleVolume::build(tf, vols, &region)?;
        let mut wall = Vec::with_capacity(runs);
        for _ in 0..runs {
            let t = Instant::now();
            sv.regenerate(tf, vols, &region)?;
            wall.push(t.elapsed());
        }
        Ok(median(wall))
    })
}

fn report(label: &str, tf: &TransferFunction, vol: &DataVolume, runs: usize) -> anyhow::Result<()> {
    let vols: Vec<&DataVolume> = vec![vol; tf.ndata().max(1)];
    let all = rayon::current_num_threads();
    let (one, one_cpu) = time_builds(tf, &vols, 1, runs)?;
    let (many, _) = time_builds(tf, &vols, all, runs)?;
    let regen_one = time_regenerate(tf, &vols, 1, runs)?;
    let regen_many = time_regenerate(tf, &vols, all, runs)?;
    let sv = SampleVolume::build(tf, &vols, &EvalRegion::whole(vol.dims()))?;
    let voxels = vol.grid.len() as f64;
    println!(
        "{label}: dims {:?}, {} levels: 1 thread {:.1} ms (CPU {:.1} ms), {all} threads {:.1} ms \
         (medians of {runs}), {:.3} bytes/voxel ({:.1} MiB of cells)",
        vol.dims(),
        sv.levels.len(),
        one.as_secs_f64() * 1e3,
        one_cpu.as_secs_f64() * 1e3,
        many.as_secs_f64() * 1e3,
        sv.cell_bytes() as f64 / voxels,
        sv.cell_bytes() as f64 / (1024.0 * 1024.0),
    );
    println!(
        "{label}: regenerate (the old pyramid freed first): 1 thread {:.1} ms, {all} threads {:.1} ms",
        regen_one.as_secs_f64() * 1e3,
        regen_many.as_secs_f64() * 1e3,
    );
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let mut runs = 7usize;
    let mut size = 256usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--runs" => {
                runs = args
                    .next()
                    .ok_or_else(|| anyhow::anyhow!("--runs needs a value"))?
                    .parse()?
            }
            "--size" => {
                size = args
                    .next()
                    .ok_or_else(|| anyhow::anyhow!("--size needs a value"))?
                    .parse()?
            }
            _ => anyhow::bail!("unknown argument {a:?} (--runs N, --size N)"),
        }
    }
    let runs = runs.max(1);

    let tfn = vfleet::shared::shared_file("legacy/sample.tfn");
    let hdf = vfleet::shared::shared_file("legacy/vortices.hdf");
    let tf = match &tfn {
        Some(p) => vfleet::tfun::read_tfn(p)?,
        None => {
            println!("note: sample.tfn not found; using a Table ramp + BoundBox instead");
            fallback_tf()
        }
    };
    match &hdf {
        Some(p) => {
            let (vol, _) = vfleet::volume::load(p)?;
            report("vortices.hdf + sample.tfn", &tf, &vol, runs)?;
        }
        None => println!("note: vortices.hdf not found; skipping the vortices figures"),
    }
    let spec = vfleet::demo::DemoSpec::cube(size, vfleet::demo::Kind::Mixed);
    let vol = vfleet::demo::volume(&spec, vfleet::grid::BBox::UNIT).map_err(anyhow::Error::msg)?;
    report(
        &format!("demo {size}³ (mixed) + sample.tfn"),
        &tf,
        &vol,
        runs,
    )?;
    Ok(())
}

/// Sum(Table ramp, BoundBox), shaped like `sample.tfn`.
fn fallback_tf() -> TransferFunction {
    use vfleet::color::Rgba8;
    use vfleet::tfun::Table;
    let mut t = Table::new(0);
    for (v, e) in t.entries.iter_mut().enumerate() {
        *e = Rgba8::new(
            v as u8,
            0,
            255 - v as u8,
            v.saturating_sub(74).min(255) as u8,
        );
    }
    TransferFunction::sum_of([TransferFunction::Table(t), TransferFunction::BoundBox])
}
