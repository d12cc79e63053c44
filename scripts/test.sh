#!/usr/bin/env bash
# Runs every test of the workspace (unit tests, end-to-end tests on real files,
# the Tcl compatibility suite). Tests that need ../shared skip with a note when it
# is absent, unless VFLEET_REQUIRE_SHARED=1 (as .ci/run sets).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --workspace --bins
cargo test --workspace
