#!/usr/bin/env bash
# Every figure of the README's "Figures" section, in one run, from the named benches:
#
#   sample_build            the sample volume (vortices, 256³ demo), 1 and all threads
#   render_bench            the ray caster (vortices 300², 512²; 256³ and 512³ demo, 512²)
#   render_bench --baseline the same with the baseline x86-64 tile loop only
#   tree_bench 15 2         the renderer tree in one process, local against -n 1, 2, 4, 8
#   gui_bench 21            the GUI's drag preview and Go!-to-picture times
#   scale_bench 256 512     memory and time at scale (FIGURES_1024=1 adds 1024³: minutes,
#                           about 3 GiB)
#
# Not here, because they need more than this repository: bench/vtk_compare.sh (VTK from
# PyPI) and bench/mpi_bench.sh (OpenMPI). Usage: bench/figures.sh [OUT] (default
# target/figures.txt); the output is also printed. Wall times on a shared 2-core virtual
# machine vary by ±30 % from run to run: compare figures from one run only.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
out=${1:-target/figures.txt}
cargo build --release -p vfleet-bench --bins
bin=target/release
sizes="256 512"
if [ "${FIGURES_1024:-0}" = 1 ]; then sizes="$sizes 1024"; fi
{
    echo "# bench/figures.sh, $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
    for cmd in "sample_build" "render_bench" "render_bench --baseline" "tree_bench 15 2" \
        "gui_bench 21" "scale_bench $sizes"; do
        echo
        echo "\$ $cmd"
        # shellcheck disable=SC2086
        "$bin"/$cmd 2>&1
    done
} | tee "$out"
