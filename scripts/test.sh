#!/usr/bin/env bash
# Runs every test of the workspace (unit tests, end-to-end tests on real files,
# the Tcl compatibility suite). Tests that need ../shared skip with a note when it
# is absent, unless VFLEET_REQUIRE_SHARED=1 (as .ci/run sets).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --workspace --bins
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
status=0
cargo test --workspace 2>&1 | tee "$log" || status=$?
# One closing line over all test binaries (cargo prints one per binary).
awk '/^test result:/ { for (i = 1; i <= NF; i++) { if ($i ~ /^passed/) p += $(i-1); if ($i ~ /^failed/) f += $(i-1) } }
     END { printf "vfleet: %d passed, %d failed\n", p, f }' "$log"
exit "$status"
