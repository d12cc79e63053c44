//! The cost of the vector transfer functions in the sample-volume build:
//! `cargo run --release -p vfleet-bench --bin vector_tfun`.
//!
//! On the analytic velocity field of [`vfleet::demo::velocity`] (three component volumes,
//! `--size N`³, default 128), builds the sample volume with four transfer functions that
//! colour through the same 256-entry ramp table:
//!
//! * `Table` on the x component (one byte read per voxel: the baseline);
//! * `VectorMagnitude` (three bytes decoded, a square root);
//! * `CurlMagnitude` (twelve neighbour bytes decoded, six differences, a square root);
//! * `RgbDirect` (three bytes, an opacity lookup).
//!
//! The magnitude ranges are resolved over the whole volume first, as the session does.
//! Each round builds all four once, in turn, in a 1-thread rayon pool (so the figures do
//! not depend on what else the machine runs), after one warm-up round; the medians over
//! `--runs N` rounds (default 7) and each kind's ratio to the Table's median are printed.

use std::time::{Duration, Instant};
use vfleet::color::Rgba8;
use vfleet::sample::SampleVolume;
use vfleet::tfun::{EvalRegion, RgbDirect, Table, TransferFunction, VectorTable};
use vfleet::volume::DataVolume;

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// The ramp every kind colours with: clear below 40, then `(v, 255 − v, 128, v/4)`.
fn ramp() -> Vec<Rgba8> {
    (0..=255u8)
        .map(|v| {
            if v < 40 {
                Rgba8::CLEAR
            } else {
                Rgba8::new(v, 255 - v, 128, v / 4)
            }
        })
        .collect()
}

fn main() -> anyhow::Result<()> {
    let mut runs = 7usize;
    let mut size = 128usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| -> anyhow::Result<usize> {
            Ok(args
                .next()
                .ok_or_else(|| anyhow::anyhow!("{name} needs a value"))?
                .parse()?)
        };
        match a.as_str() {
            "--runs" => runs = value("--runs")?,
            "--size" => size = value("--size")?,
            _ => anyhow::bail!("unknown argument {a:?} (--runs N, --size N)"),
        }
    }
    let runs = runs.max(1);
    let comps = vfleet::demo::velocity::velocity_volumes([size; 3]).map_err(anyhow::Error::msg)?;
    let vols: Vec<&DataVolume> = comps.iter().collect();

    let table = TransferFunction::Table(Table {
        dvol: 0,
        entries: ramp(),
    });
    let mut mag = TransferFunction::VectorMagnitude(VectorTable {
        dvols: [0, 1, 2],
        range: [0.0, 0.0],
        entries: ramp(),
    });
    let mut curl = TransferFunction::CurlMagnitude(VectorTable {
        dvols: [0, 1, 2],
        range: [0.0, 0.0],
        entries: ramp(),
    });
    mag.resolve_ranges(&vols);
    curl.resolve_ranges(&vols);
    let mut rgb = RgbDirect::new([0, 1, 2]);
    rgb.alpha = ramp().iter().map(|c| c.a()).collect();
    let rgb = TransferFunction::RgbDirect(rgb);
    let kinds = [
        ("Table", &table),
        ("VectorMagnitude", &mag),
        ("CurlMagnitude", &curl),
        ("RgbDirect", &rgb),
    ];

    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let region = EvalRegion::whole(vols[0].dims());
    let times = pool.install(|| -> anyhow::Result<Vec<Vec<Duration>>> {
        let mut times = vec![Vec::with_capacity(runs); kinds.len()];
        for round in 0..=runs {
            for (t, (_, tf)) in times.iter_mut().zip(&kinds) {
                let start = Instant::now();
                let sv = SampleVolume::build(tf, &vols, &region)?;
                let took = start.elapsed();
                drop(sv);
                if round > 0 {
                    t.push(took);
                }
            }
        }
        Ok(times)
    })?;
    println!(
        "sample-volume build, velocity field {size}³, 1 thread, medians of {runs} alternating rounds:"
    );
    let base = median(times[0].clone()).as_secs_f64();
    for ((name, _), t) in kinds.iter().zip(times) {
        let m = median(t).as_secs_f64();
        println!("  {name:<16} {:8.1} ms   {:5.2}× Table", m * 1e3, m / base);
    }
    Ok(())
}
