#!/usr/bin/env bash
# Sourced by scripts/test.sh and bench/mpi_bench.sh: installs OpenMPI and what the `mpi`
# crate's build needs (libclang for bindgen) on Debian when missing, and sets
#   VFLEET_MPI=1 when mpirun and mpicc are usable (else VFLEET_MPI=0, with a note), and
#   VFLEET_MPIRUN_FLAGS: the mpirun options for this machine's loopback (--oversubscribe,
#   --bind-to none, and --allow-run-as-root when root).
have_pkg() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
mpi_need=()
if command -v dpkg-query >/dev/null 2>&1; then
    for p in openmpi-bin libopenmpi-dev libclang-dev clang; do
        have_pkg "$p" || mpi_need+=("$p")
    done
fi
if [ ${#mpi_need[@]} -gt 0 ]; then
    echo "mpi_setup: installing ${mpi_need[*]}" >&2
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    { $SUDO apt-get update -qq &&
      DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${mpi_need[@]}" >/dev/null; } ||
        echo "mpi_setup: could not install ${mpi_need[*]}" >&2
fi
VFLEET_MPIRUN_FLAGS="--oversubscribe --bind-to none"
[ "$(id -u)" -eq 0 ] && VFLEET_MPIRUN_FLAGS="$VFLEET_MPIRUN_FLAGS --allow-run-as-root"
export VFLEET_MPIRUN_FLAGS
if command -v mpirun >/dev/null 2>&1 && command -v mpicc >/dev/null 2>&1; then
    export VFLEET_MPI=1
else
    export VFLEET_MPI=0
    echo "mpi_setup: OpenMPI is not available; the MPI tests and benchmark are skipped" >&2
fi
