#!/usr/bin/env bash
# The main job: builds VFleet, generates the built-in demo data and renders the
# guide's 360-degree rotation of it. Frames land in out/demo/, with an animated PNG of
# them (rotate.png) and a contact sheet (rotate_sheet.png) beside them.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --workspace --bins
bin=target/release
out=out/demo
mkdir -p "$out/data"
"$bin/vfleet-demo-data" --size 96 --kind mixed "$out/data/vortex.hdf"
cp examples/data/vortex.tfn "$out/data/vortex.tfn"
"$bin/hdftobytes" "$out/data/vortex.hdf" 2>"$out/data/vortex.info" >/dev/null
echo "demo data: $out/data/vortex.hdf ($(grep -i dims "$out/data/vortex.info" | head -1))"
(cd "$out" && "../../$bin/vfleet" -q ../../examples/rotate.tcl)
n=$(ls "$out"/rotate*.tiff | wc -l)
echo "rendered $n frames of a 360-degree rotation: $out/rotate000.tiff ... $(ls "$out"/rotate*.tiff | tail -1)"
"$bin/vfleet-montage" --animation "$out/rotate.png" --sheet "$out/rotate_sheet.png" "$out"/rotate[0-9]*.tiff
"$bin/vfleet-demo-data" --velocity --size 96 "$out/data/velocity.hdf" >/dev/null
cp examples/data/curl.tfn "$out/data/curl.tfn"
(cd "$out" && "../../$bin/vfleet" -q ../../examples/curl.tcl)
"$bin/vfleet-montage" --sheet "$out/curl_sheet.png" "$out"/curl[0-9]*.tiff
echo "rendered the curl magnitude of a velocity field with a seed sphere and axes: $out/curl_sheet.png"
echo "to look at: $out/rotate.png (animated PNG: open it in a web browser) and $out/rotate_sheet.png (every frame in a grid)"
