# The guide's rotation script: a full turn of the volume about the vertical axis,
# one frame every few degrees. Run from a directory holding data/vortex.hdf and
# data/vortex.tfn (scripts/demo.sh makes them).
load_data data/vortex.hdf
load_tfun data/vortex.tfn
set nframes 36
set step [expr 360.0 / $nframes]
for {set i 0} {$i < $nframes} {incr i} {
    render
    save_image [format "rotate%03d.tiff" $i]
    rotate $step 0 1 0
}
