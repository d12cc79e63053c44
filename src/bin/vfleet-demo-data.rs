//! `vfleet-demo-data`: writes deterministic synthetic vortex data (see [`vfleet::demo`]) as
//! float32 with `valid_range` 0 … 1: HDF4 by default, HDF5 for `.h5`/`.hdf5` names. With
//! `--frames K > 1` it writes a time series `OUT_000.ext`, `OUT_001.ext`, …. With
//! `--velocity` it writes instead the three float32 components `OUT_vx.ext`,
//! `OUT_vy.ext`, `OUT_vz.ext` of an analytic Burgers vortex (valid_range −1 … 1; see
//! [`vfleet::demo::velocity`]), for the vector transfer functions.

use anyhow::Context;
use clap::Parser;
use std::path::PathBuf;
use vfleet::demo::{frame_path, write, DemoSpec, Kind};

/// Writes synthetic vortex-tube / vortex-ring volumes.
#[derive(Parser, Debug)]
#[command(name = "vfleet-demo-data", version)]
struct Args {
    /// Edge length in voxels of the cubic volume (1 … 1024).
    #[arg(long, default_value_t = 64)]
    size: usize,
    /// Explicit dimensions, as three words or one `NX,NY,NZ` (overrides --size).
    #[arg(long, num_args = 3, value_names = ["NX", "NY", "NZ"])]
    dims: Option<Vec<usize>>,
    /// Number of frames of a time series.
    #[arg(long, default_value_t = 1)]
    frames: usize,
    /// First frame number.
    #[arg(long, default_value_t = 0)]
    first: usize,
    /// Structures: tubes, rings or mixed.
    #[arg(long, default_value = "mixed")]
    kind: Kind,
    /// Write the three velocity components of an analytic vortex (`OUT_vx.ext`,
    /// `OUT_vy.ext`, `OUT_vz.ext`) instead of the scalar field.
    #[arg(long, conflicts_with_all = ["frames", "first", "kind"])]
    velocity: bool,
    /// Output file (`.hdf` → HDF4, `.h5`/`.hdf5` → HDF5).
    out: PathBuf,
}

fn main() -> anyhow::Result<()> {
    let a = Args::parse_from(split_dims(std::env::args()));
    let dims = match &a.dims {
        Some(d) => [d[0], d[1], d[2]],
        None => [a.size; 3],
    };
    if a.velocity {
        let paths = vfleet::demo::velocity::write_velocity(dims, &a.out)
            .context("writing the velocity components")?;
        for p in paths {
            eprintln!(
                "wrote {} ({}x{}x{}, velocity)",
                p.display(),
                dims[0],
                dims[1],
                dims[2]
            );
        }
        return Ok(());
    }
    anyhow::ensure!(a.frames >= 1, "--frames must be at least 1");
    for t in 0..a.frames {
        let spec = DemoSpec {
            dims,
            kind: a.kind,
            frame: a.first + t,
        };
        let path = frame_path(&a.out, t, a.frames);
        write(&spec, &path).with_context(|| format!("writing frame {}", spec.frame))?;
        eprintln!(
            "wrote {} ({}x{}x{}, frame {})",
            path.display(),
            dims[0],
            dims[1],
            dims[2],
            spec.frame
        );
    }
    Ok(())
}

/// `--dims NX,NY,NZ` and `--dims=NX,NY,NZ` as `--dims NX NY NZ`, the form clap reads.
fn split_dims(args: impl Iterator<Item = String>) -> Vec<String> {
    let mut out = Vec::new();
    let mut after_dims = false;
    for a in args {
        let value = match a.strip_prefix("--dims=") {
            Some(v) => {
                out.push("--dims".to_string());
                Some(v.to_string())
            }
            None if after_dims => Some(a.clone()),
            None => None,
        };
        after_dims = a == "--dims";
        match value {
            Some(v) if v.contains(',') => out.extend(v.split(',').map(String::from)),
            Some(v) => out.push(v),
            None => out.push(a),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn dims_with_commas_become_three_words() {
        let s = |v: &[&str]| super::split_dims(v.iter().map(|s| s.to_string()));
        assert_eq!(
            s(&["p", "--dims", "4,5,6", "o"]),
            ["p", "--dims", "4", "5", "6", "o"]
        );
        assert_eq!(
            s(&["p", "--dims=4,5,6", "o"]),
            ["p", "--dims", "4", "5", "6", "o"]
        );
        assert_eq!(
            s(&["p", "--dims", "4", "5", "6", "o"]),
            ["p", "--dims", "4", "5", "6", "o"]
        );
        assert_eq!(s(&["p", "a,b"]), ["p", "a,b"]);
    }
}
