#!/usr/bin/env bash
# Runs every test of the workspace (unit tests, end-to-end tests on real files,
# the Tcl compatibility suite), then the MPI tests under mpirun. Tests that need
# ../shared skip with a note when it is absent, unless VFLEET_REQUIRE_SHARED=1 (as
# .ci/run sets).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
# Chromium and chromedriver for the GUI's end-to-end test (skipped, with a note, without).
source scripts/browser_setup.sh
cargo build --workspace --bins
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
status=0
cargo test --workspace 2>&1 | tee "$log" || status=$?
# The MPI transport (cargo feature `mpi`): OpenMPI is installed when missing, and the
# tests run under `mpirun` on this machine's loopback. Skipped, with a note, where OpenMPI
# cannot be had (VFLEET_REQUIRE_MPI=1 makes that a failure).
source scripts/mpi_setup.sh
if [ "$VFLEET_MPI" = 1 ]; then
    VFLEET_REQUIRE_MPI=1 cargo test -p vfleet-actors -p vfleet-tcl --features mpi \
        --lib --test e2e_mpi 2>&1 | tee -a "$log" || status=$?
elif [ "${VFLEET_REQUIRE_MPI:-0}" = 1 ]; then
    echo "test: VFLEET_REQUIRE_MPI=1 but OpenMPI is not available" >&2
    status=1
fi
# One closing line over all test binaries (cargo prints one per binary).
awk '/^test result:/ { for (i = 1; i <= NF; i++) { if ($i ~ /^passed/) p += $(i-1); if ($i ~ /^failed/) f += $(i-1) } }
     END { printf "vfleet: %d passed, %d failed\n", p, f }' "$log"
exit "$status"
