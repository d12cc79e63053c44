//! `hdftobytes FILE`: writes to standard output exactly the bytes VFleet loads from an HDF4
//! or HDF5 volume file (one byte per voxel by the rule of semantics §3.2, x-plane by
//! x-plane, z fastest) and describes the file on standard error: valid flag, label, units,
//! coordinate system, format, dimensions, number type and range.
//!
//! `FILE` may name an HDF5 dataset as `file.h5:/group/dataset`. Errors name the file and
//! exit with status 1; a wrong command line prints the usage line and exits with 255.

use std::io::Write;
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if vfleet::cli::help_or_version(command(), &args) {
        std::process::exit(0);
    }
    if args.len() != 1 || args[0].starts_with('-') && args[0].len() > 1 {
        eprintln!("usage: hdftobytes file");
        std::process::exit(255);
    }
    if let Err(e) = run(Path::new(&args[0])) {
        eprintln!("hdftobytes: {e:#}");
        std::process::exit(1);
    }
}

/// The program described for `--help` and `--version`.
fn command() -> clap::Command {
    clap::Command::new("hdftobytes")
        .version(env!("CARGO_PKG_VERSION"))
        .about("Writes the bytes VFleet loads from an HDF4 or HDF5 volume file")
        .after_help(
            "Writes to standard output exactly the bytes VFleet loads from the file, one per \
             voxel, x slowest, z fastest, and describes the file on standard error: valid \
             flag, label, units, coordinate system, format, dimensions, number type and \
             range.",
        )
        .override_usage("hdftobytes file")
        .arg(vfleet::cli::operand(
            "file",
            "The volume file; FILE.h5:/group/dataset names one HDF5 dataset",
        ))
}

fn run(path: &Path) -> anyhow::Result<()> {
    let (bytes, info) = vfleet::volume::read_bytes(path)?;
    let s = |o: &Option<String>| o.clone().unwrap_or_default();
    let range_src = if info.range_is_stored() {
        "stored"
    } else {
        "computed from data"
    };
    eprintln!("valid: 1");
    eprintln!("label: <{}>", s(&info.label));
    eprintln!("units: <{}>", s(&info.units));
    eprintln!("coordsys: <{}>", s(&info.coordsys));
    eprintln!("format: <{}>", s(&info.format_string));
    eprintln!("dataset: <{}>", info.dataset);
    eprintln!("dims: {} {} {}", info.dims[0], info.dims[1], info.dims[2]);
    eprintln!("type: {}", info.source_type);
    eprintln!(
        "range: min {} max {} ({range_src})",
        info.range.min, info.range.max
    );
    let mut out = std::io::stdout().lock();
    out.write_all(&bytes)
        .map_err(|e| anyhow::anyhow!("writing standard output: {e}"))?;
    out.flush()
        .map_err(|e| anyhow::anyhow!("writing standard output: {e}"))?;
    Ok(())
}
