#!/usr/bin/env bash
# Frame time and bytes sent per frame of the renderer tree over MPI for K = 1, 2, 3 ranks
# on the 256³ and 512³ synthetic volumes (see bench/src/bin/mpi_bench.rs).
# Usage: bench/mpi_bench.sh [N [frames [T [sizes [image]]]]]   (defaults: 4 5 1 256,512 512)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
source scripts/mpi_setup.sh
cargo build --release -p vfleet-bench --features mpi --bin mpi_bench
for k in 1 2 3; do
    mpirun $VFLEET_MPIRUN_FLAGS -np "$k" target/release/mpi_bench "$@"
done
