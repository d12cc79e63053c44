#!/usr/bin/env bash
# The renderer tree over MPI (see bench/src/bin/mpi_bench.rs): frame time, bytes sent per
# frame, each part's busy time and the share of tiles stopped early, for each K of
# $MPI_BENCH_K (default "2 3": with -n 2, K = 2 puts both parts on one rank, K = 3 one part
# per rank), then the K = 3 frame time against K = 2's and against K = 3's busiest part.
# Usage: bench/mpi_bench.sh [N [frames [T [sizes [image]]]]]   (defaults: 2 7 1 256 512)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
source scripts/mpi_setup.sh
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}"
cargo build --release -p vfleet-bench --features mpi --bin mpi_bench
args=("${1:-2}" "${2:-7}" "${3:-1}" "${4:-256}" "${5:-512}")
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
# The hypervisor's steal (`/proc/stat`, clock ticks summed over the processors) around the
# runs: on a shared virtual machine a busy host makes the times below worthless.
steal() { awk '/^cpu / { print $9 }' /proc/stat 2>/dev/null || echo 0; }
steal0="$(steal)"
start="$(date +%s.%N)"
for k in ${MPI_BENCH_K:-2 3}; do
    mpirun $VFLEET_MPIRUN_FLAGS -np "$k" "$CARGO_TARGET_DIR/release/mpi_bench" "${args[@]}" | tee -a "$out"
done
# The first size's figures: K = 3 against K = 2.
awk '/ms\/frame/ { for (i = 1; i <= NF; i++) if ($i == "median") { k = $4; sub(",", "", k); if (!(k in m)) m[k] = $(i + 1) } }
     /busiest/ { k = $4; sub(",", "", k); for (i = 1; i <= NF; i++) if ($i == "busiest") { if (!(k in b)) b[k] = $(i + 1) } }
     END { if ((2 in m) && (3 in m))
               printf "mpi_bench: K = 3 frame time / K = 2 frame time = %.2f (target <= 0.6); K = 3 frame time / its busiest part = %.2f (target <= 1.1)\n",
                      m[3] / m[2], (3 in b) ? m[3] / b[3] : 0 }' "$out"
awk -v s0="$steal0" -v s1="$(steal)" -v t0="$start" -v t1="$(date +%s.%N)" -v hz="$(getconf CLK_TCK)" -v n="$(nproc --all)" \
    'BEGIN { share = 100 * (s1 - s0) / hz / ((t1 - t0) * n)
             printf "mpi_bench: host steal during the runs %.1f %% of the processors'"'"' time%s\n", share,
                    (share >= 5 ? " (the host was busy: these times are not worth comparing)" : "") }'
