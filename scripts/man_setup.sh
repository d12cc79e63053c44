#!/usr/bin/env bash
# Installs the manual page vfleet(1) (docs/man/vfleet.1) so that `man vfleet` works:
# man-db when missing (Debian), the page under /usr/local/share/man/man1, then mandb.
# Sourced by scripts/setup.sh; can also be run alone. Run as root (or with sudo).
set -euo pipefail

man_setup() {
    local here page dest sudo=""
    here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
    page="$here/docs/man/vfleet.1"
    dest=/usr/local/share/man/man1
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    if ! command -v man >/dev/null 2>&1 || ! command -v mandb >/dev/null 2>&1; then
        echo "setup: installing man-db" >&2
        $sudo apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq man-db >/dev/null
    fi
    $sudo mkdir -p "$dest"
    $sudo install -m 644 "$page" "$dest/vfleet.1"
    $sudo mandb -q >/dev/null 2>&1 || true
}
man_setup
