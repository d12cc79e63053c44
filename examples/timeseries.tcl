# The guide's time-series script: the same view of every time step, replacing the
# data volume in place so that the transfer function and camera stay as they are.
set nsteps 4
load_data [format "data/series_%03d.hdf" 0]
load_tfun data/vortex.tfn
rotate 30 1 0 0
for {set t 0} {$t < $nsteps} {incr t} {
    if {$t > 0} {
        replace_data 1 [format "data/series_%03d.hdf" $t]
    }
    render
    save_image [format "series%03d.tiff" $t]
}
