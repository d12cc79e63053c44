//! `bytestohdf`: converts raw bytes into an HDF4 (or HDF5) uint8 dataset (semantics §3.7). Reads standard input in C order (x
//! slowest, z fastest); see [`vfleet::volume::cli`] for the command line and the
//! deviations from the original.

fn main() {
    vfleet::volume::cli::main_for(vfleet::volume::cli::Tool::Bytes)
}
