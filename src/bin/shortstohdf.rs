//! `shortstohdf`: converts native-endian uint16 values into an HDF4 (or HDF5) uint16 dataset, rescaled to 0 … 65535 (semantics §3.7). Reads standard input in C order (x
//! slowest, z fastest); see [`vfleet::volume::cli`] for the command line and the
//! deviations from the original.

fn main() {
    vfleet::volume::cli::main_for(vfleet::volume::cli::Tool::Shorts)
}
