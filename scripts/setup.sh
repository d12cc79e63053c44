#!/usr/bin/env bash
# Installs what building VFleet needs on Debian (12 or later), when it is missing:
# a C compiler, pkg-config, the HDF5 and HDF4 development libraries, and tclsh 8.6
# (the reference the Tcl layer's differential tests compare against). Run as root
# (or with sudo available). The Rust toolchain itself comes from rustup.
set -euo pipefail

need=()
have_pkg() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
for p in gcc pkg-config libhdf5-dev tcl; do
    have_pkg "$p" || need+=("$p")
done
# HDF4: the "alt" build (no netCDF clash) or the plain one.
if ! have_pkg libhdf4-alt-dev && ! have_pkg libhdf4-dev; then
    need+=(libhdf4-alt-dev)
fi
if [ ${#need[@]} -gt 0 ]; then
    echo "setup: installing ${need[*]}" >&2
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}" >/dev/null
fi
if ! command -v cargo >/dev/null 2>&1; then
    if [ -x "$HOME/.cargo/bin/cargo" ]; then
        export PATH="$HOME/.cargo/bin:$PATH"
    else
        echo "setup: cargo not found. Install Rust with rustup (https://rustup.rs), then rerun." >&2
        exit 1
    fi
fi
# The manual page: `man vfleet`.
source "$(dirname "${BASH_SOURCE[0]}")/man_setup.sh"
