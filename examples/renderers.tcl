# The same rotation drawn by both renderers: the ray caster (the original's renderer)
# and the shear-warp renderer (fast previews). A quarter turn of the volume about the
# vertical axis, in perspective, one frame every 10 degrees, saved as
# turn_raycast_NNN.tiff and turn_shearwarp_NNN.tiff, with the time each renderer took.
# Run from a directory holding data/vortex.hdf and data/vortex.tfn (scripts/demo.sh
# makes them). Set `renderers` before sourcing this file to draw with only one of them,
# e.g. `set renderers shearwarp`.
load_data data/vortex.hdf
load_tfun data/vortex.tfn
# Trilinear interpolation, so that the ray caster's picture is as smooth as shear-warp's
# (whose slices are always resampled bilinearly).
set_control trilin 1
if {![info exists renderers]} {
    set renderers {raycast shearwarp}
}
set nframes 10
set step [expr 90.0 / $nframes]
foreach r $renderers {
    set_control renderer $r
    set start [clock milliseconds]
    for {set i 0} {$i < $nframes} {incr i} {
        render
        save_image [format "turn_%s_%03d.tiff" $r $i]
        rotate $step 0 1 0
    }
    puts "$r: $nframes frames in [expr {[clock milliseconds] - $start}] ms"
    # Back to the start of the turn for the next renderer.
    rotate [expr {-90.0}] 0 1 0
}
