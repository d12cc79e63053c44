# The guide's zoom script: the eye moves in along the z axis towards the volume.
load_data data/vortex.hdf
load_tfun data/vortex.tfn
set nsteps 10
set x_from 5.0
set x_to 2.5
set delta [expr ($x_to - $x_from) / $nsteps]
for {set i 0} {$i <= $nsteps} {incr i} {
    set z [expr $x_from + $i * $delta]
    camera set_from 0 0 $z
    camera set_hither_yon [expr 0.01 * $z] [expr 1.5 * $z]
    render
    save_image [format "zoom%03d.tiff" $i]
}
