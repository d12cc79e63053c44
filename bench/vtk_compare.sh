#!/usr/bin/env bash
# VTK's CPU ray caster (vtkFixedPointVolumeRayCastMapper) against VFleet's, in one run.
#
# Usage (from anywhere): bench/vtk_compare.sh [frames]        (default 15 frames per case)
#   VTK_FIND_LINKS=/tmp/vtkdl bench/vtk_compare.sh            use a local wheel folder too
#
# 1. a venv in target/vtk-venv with vtk + numpy (pip, only when missing);
# 2. release builds of vfleet-bench and vfleet bins, the 256³ and 512³ demo volumes
#    (target/vtk-bench/demo{256,512}.h5) and raw bytes of them and of vortices.hdf
#    (hdftobytes);
# 3. bench/vtk_compare.py: VTK medians at 512², 1 and 2 threads (vortices: sample.tfn-like
#    table; demo 256³ and 512³: render_bench's synthetic ramp table);
# 4. target/release/render_bench (VFleet), then a table of the 2-thread medians.
# Outputs: target/vtk-bench/{vtk,vfleet}.txt. VFleet's 256³ and 512³ cases are
# render_bench's own synthetic volumes; the demo files are the same generator
# (DemoSpec::cube(N, Mixed)). VTK_SIZES="256 512" picks the synthetic sizes.
# Offscreen: VTK 9.x wheels render through EGL without X; when that fails, xvfb-run is used
# (apt-get install -y xvfb when missing). vortices is skipped with a note when the shared
# folder ($VFLEET_SHARED, else ../shared from the repo root) lacks legacy/vortices.hdf.
set -euo pipefail
frames=${1:-15}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
venv=target/vtk-venv
work=target/vtk-bench
mkdir -p "$work"

if ! "$venv/bin/python" -c 'import vtk, numpy' 2>/dev/null; then
    python3 -m venv "$venv"
    links=()
    [ -n "${VTK_FIND_LINKS:-}" ] && links=(--find-links "$VTK_FIND_LINKS")
    "$venv/bin/pip" install -q "${links[@]}" vtk numpy
fi
py="$venv/bin/python"

# Offscreen probe: EGL without X first (no "bad X server" warning), xvfb-run when that fails.
probe='import vtk; w=vtk.vtkRenderWindow(); w.SetOffScreenRendering(1); w.SetSize(8,8); w.AddRenderer(vtk.vtkRenderer()); w.Render()'
run=()
export VTK_DEFAULT_OPENGL_WINDOW=${VTK_DEFAULT_OPENGL_WINDOW:-vtkEGLRenderWindow}
if ! "$py" -c "$probe" >/dev/null 2>&1; then
    unset VTK_DEFAULT_OPENGL_WINDOW
    if ! command -v xvfb-run >/dev/null; then
        apt-get install -y xvfb >/dev/null || sudo apt-get install -y xvfb >/dev/null
    fi
    run=(xvfb-run -a)
fi

cargo build --release -q -p vfleet-bench --bins
cargo build --release -q -p vfleet --bins
rel=target/release

# Raw bytes + dims ("dims: X Y Z" on hdftobytes' standard error).
to_raw() { # FILE RAW -> prints "NX NY NZ"
    "$rel/hdftobytes" "$1" >"$2" 2>"$2.info"
    sed -n 's/^dims: //p' "$2.info"
}

vtk_out=$work/vtk.txt
: >"$vtk_out"
shared=${VFLEET_SHARED:-$root/../shared}
vort=$shared/legacy/vortices.hdf
if [ -f "$vort" ]; then
    read -r nx ny nz < <(to_raw "$vort" "$work/vortices.raw")
    "${run[@]}" "$py" bench/vtk_compare.py "$work/vortices.raw" "$nx" "$ny" "$nz" \
        vortices sample "$frames" | tee -a "$vtk_out"
else
    echo "vortices: skipped ($vort missing; set VFLEET_SHARED)"
fi
sizes=${VTK_SIZES:-256 512}
for n in $sizes; do
    [ -f "$work/demo$n.h5" ] || "$rel/vfleet-demo-data" --size "$n" --kind mixed "$work/demo$n.h5"
    read -r nx ny nz < <(to_raw "$work/demo$n.h5" "$work/demo$n.raw")
    "${run[@]}" "$py" bench/vtk_compare.py "$work/demo$n.raw" "$nx" "$ny" "$nz" \
        "synthetic$n" ramp "$frames" | tee -a "$vtk_out"
    rm -f "$work/demo$n.raw"
done

vf_out=$work/vfleet.txt
VFLEET_SHARED=$shared "$rel/render_bench" --sizes "$(echo $sizes | tr ' ' ,)" "$frames" | tee "$vf_out"

# Table: 2-thread medians at 512².
vtk_ms() { awk -v l="$1" '$1=="VTK" && $2==l && $4==2 {print $6}' "$vtk_out"; }
vf_ms() { grep -F "$1" "$vf_out" | grep ' 512²' | awk '$0 ~ /threads +2 / {for(i=1;i<=NF;i++) if($i=="median") print $(i+1)}'; }
echo
printf '%-28s %14s %16s %8s\n' case "VTK 2 thr ms" "VFleet 2 thr ms" VTK/VF
cases=("vortices|vortices 48³")
for n in $sizes; do cases+=("synthetic$n|synthetic $n³"); done
for c in "${cases[@]}"; do
    v=$(vtk_ms "${c%%|*}"); f=$(vf_ms "${c#*|}")
    [ -n "$v" ] && [ -n "$f" ] || continue
    printf '%-28s %14s %16s %8s\n' "${c#*|} 512²" "$v" "$f" "$(awk -v a="$v" -v b="$f" 'BEGIN{printf "%.2f", a/b}')"
done
