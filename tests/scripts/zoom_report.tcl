# The guide's zoom arithmetic, unbraced and multi-word, with the doubles printed as Tcl
# prints them, then again at a lower tcl_precision.
load_data data/vortex.hdf
load_tfun data/vortex.tfn
resize_image 16 16
set nsteps 4
set x_from 5.0
set x_to 2.5
set x_delta [expr ($x_from - $x_to) / $nsteps ]
puts "delta $x_delta"
set i 0
while { $i <= $nsteps } {
    set z [expr $x_from - $i * $x_delta]
    camera set_from 0 0 $z
    camera set_hither_yon [expr 0.01 * $z] [expr 1.5*$z]
    render
    save_image [format zoom%02d.png $i]
    puts "step $i: from $z hither [expr 0.01 * $z] yon [expr 1.5*$z] ratio [expr $z / 3]"
    incr i
}
set tcl_precision 6
puts "at 6 digits: [expr 1.0 / 3] [expr 2.0 / 3 * 10] [expr 1e-5 * 3]"
set tcl_precision 0
puts "integers: [expr 7 / 2] [expr -7 / 2] [expr -7 % 3] [expr 2**40] [expr 9223372036854775807 + 1]"
puts "doubles: [expr 4 / 2.0] [expr 1e20] [expr 1e-5] [expr 1.0 / 3] [expr 0.1 + 0.2] [expr 100 * 1.1]"
puts "functions: [expr {round(2.5)}] [expr {int(-3.7)}] [expr {fmod(7.5, 2)}] [expr {hypot(3, 4)}] [expr {pow(2, 0.5)}]"
puts "strings: [expr {"frame10" < "frame9"}] [expr {"10" == "10.0"}] [expr {"10" eq "10.0"}] [expr {"b" in {a b c}}]"
