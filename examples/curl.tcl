# The vorticity of a flow: the curl magnitude of a velocity field (a Burgers vortex about
# a tilted axis), with a seed sphere beside the core and the three axes drawn as lines,
# turned a quarter of the way round. Run from a directory holding data/velocity_vx.hdf,
# data/velocity_vy.hdf, data/velocity_vz.hdf and data/curl.tfn (scripts/demo.sh makes
# them).
load_data data/velocity_vx.hdf
load_data data/velocity_vy.hdf
load_data data/velocity_vz.hdf
load_tfun data/curl.tfn
# A seed point for a streamline, opaque yellow, beside the vortex core.
geometry sphere 0.28 0.06 -0.18 0.045 1 0.85 0.1 1
# The axes from the volume's minimum corner: x red, y green, z blue, 2 pixels wide.
geometry line 2 1 0.2 0.2 1 -0.5 -0.5 -0.5 0.5 -0.5 -0.5
geometry line 2 0.2 1 0.2 1 -0.5 -0.5 -0.5 -0.5 0.5 -0.5
geometry line 2 0.3 0.5 1 1 -0.5 -0.5 -0.5 -0.5 -0.5 0.5
# Back off a little so the turned box stays in view, tip it towards the eye and turn it.
camera dolly -1.5
rotate 20 1 0 0
rotate -35 0 1 0
set nframes 10
for {set i 0} {$i < $nframes} {incr i} {
    render
    save_image [format "curl%03d.tiff" $i]
    rotate 9 0 1 0
}
