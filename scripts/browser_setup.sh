#!/usr/bin/env bash
# Sourced by scripts/test.sh: installs Debian's Chromium and its WebDriver
# (chromium, chromium-driver) when missing, for the GUI's end-to-end test
# (tests/e2e_gui.rs), and sets
#   VFLEET_BROWSER=1 when /usr/bin/chromium and /usr/bin/chromedriver are there
#   (else VFLEET_BROWSER=0, with a note: the GUI test then skips, unless
#   VFLEET_REQUIRE_BROWSER=1 makes that a failure).
have_pkg() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
browser_need=()
if command -v dpkg-query >/dev/null 2>&1; then
    for p in chromium chromium-driver; do
        have_pkg "$p" || browser_need+=("$p")
    done
fi
if [ ${#browser_need[@]} -gt 0 ]; then
    echo "browser_setup: installing ${browser_need[*]}" >&2
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    { $SUDO apt-get update -qq &&
      DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
          "${browser_need[@]}" >/dev/null; } ||
        echo "browser_setup: could not install ${browser_need[*]}" >&2
fi
if [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ]; then
    export VFLEET_BROWSER=1
else
    export VFLEET_BROWSER=0
    echo "browser_setup: chromium or chromedriver is not available; the GUI test is skipped" >&2
fi
