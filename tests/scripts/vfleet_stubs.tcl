# VFleet commands as no-ops, so that tclsh 8.6 can run the animation scripts of this
# folder and print what the .expected files hold:
#     tclsh vfleet_stubs.tcl orbit.tcl > orbit.expected
# (run from a folder holding data/, as tests/e2e_scripts.rs lays it out).
foreach cmd {load_data replace_data load_tfun render save_image rotate orient
             resize_image set_control camera} {
    proc $cmd args {}
}
set argv0 [lindex $argv 0]
set argv [lrange $argv 1 end]
set argc [llength $argv]
source $argv0
