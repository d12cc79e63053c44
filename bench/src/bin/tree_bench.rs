//! The actor tree of `-n N` against local mode: median frame time for N = 1, 2, 4, 8 ray
//! casters on the 256³ synthetic volume (the demo generator's mixed vortices) at 512²,
//! default options, each ray caster with T threads; local mode (one ray caster, no
//! compositor, no ray states passed) with the same T, measured in the same run. The
//! overhead column is the tree's extra time over local mode: messages, compositors and
//! every leaf's pass over its screen window. A leaf of a tree traces after the leaves in
//! front of it (see the compositor module), so the same T is the same total threads busy.
//!
//! CPU time (all threads of the process) is printed beside the wall time: on a shared
//! machine it is the steadier figure.
//!
//! Run with `cargo run -p vfleet-bench --release --bin tree_bench [-- frames [T]]`.

use std::sync::Arc;
use std::time::{Duration, Instant};
use vfleet::camera::Camera;
use vfleet::demo::{DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::render::{RenderSettings, View};
use vfleet_actors::{LocalRenderer, RendererConfig};
use vfleet_bench::{cpu_seconds, max_channel_difference, median, synthetic_tfun};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let frames: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(15);
    let threads: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(2);
    let n = 256;
    let size = 512;
    let vol = Arc::new(
        vfleet::demo::volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT)
            .map_err(anyhow::Error::msg)?,
    );
    println!("tree_bench: synthetic {n}³ at {size}², {frames} frames per case (median), T = {threads} threads per ray caster");
    let mut local_ms = None;
    let mut local_image = None;
    for procs in [0, 1, 2, 4, 8] {
        let mut r = LocalRenderer::start(RendererConfig {
            threads,
            quiet: true,
            procs,
            ..Default::default()
        })?;
        r.set_volume(0, vol.clone());
        r.set_transfer_function(synthetic_tfun());
        r.set_settings(RenderSettings::default());
        r.set_view(View::new(Camera::for_bbox(&BBox::UNIT), size, size));
        let wait = Duration::from_secs(600);
        let t = Instant::now();
        let first = r.render(wait, || false)?; // builds the sample volumes
        let build_ms = t.elapsed().as_secs_f64() * 1e3;
        let mut times = Vec::with_capacity(frames);
        let mut cpu = Vec::with_capacity(frames);
        for _ in 0..frames {
            let t = Instant::now();
            let c = cpu_seconds();
            r.render(wait, || false)?;
            times.push(t.elapsed().as_secs_f64() * 1e3);
            cpu.push((cpu_seconds() - c) * 1e3);
        }
        let ms = median(times);
        let cpu_ms = median(cpu);
        let label = if procs == 0 {
            "local mode".to_string()
        } else {
            format!("-n {procs}")
        };
        let same = match &local_image {
            None => {
                local_image = Some(first.image.clone());
                String::new()
            }
            Some(img) => {
                let worst = max_channel_difference(img, &first.image);
                format!("  worst pixel difference from local mode {worst}")
            }
        };
        let overhead = match local_ms {
            None => {
                local_ms = Some((ms, cpu_ms));
                String::new()
            }
            Some((l, lc)) => format!(
                "  overhead {:+5.1}% wall, {:+5.1}% cpu",
                100.0 * (ms / l - 1.0),
                100.0 * (cpu_ms / lc - 1.0)
            ),
        };
        println!(
            "{label:<11} median {ms:7.2} ms/frame, cpu {cpu_ms:7.2} ms  (first frame with sample-volume build {build_ms:7.1} ms){overhead}{same}"
        );
    }
    Ok(())
}
