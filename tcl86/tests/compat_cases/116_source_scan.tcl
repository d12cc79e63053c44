# source, info script, glob + gets, regexp/scan over a frame list
source data/common.tcl
puts $common_loaded
puts [frame_name 3]|[frame_name 12 ps]
puts [deg2rad 90]
puts [file tail [info script]]
foreach f [lsort [glob data/*_volume.txt]] {
    set ch [open $f]
    gets $ch line
    close $ch
    puts "[file tail $f]: $line"
}
set f [open data/notes.dat]
while {![eof $f]} {
    set n [gets $f l]
    puts "$n <$l>"
}
close $f
puts [regexp {^(\w+)_volume} p_volume.txt -> name]|$name
set fl [open data/framelist.txt]
set n 0
while {[gets $fl line] >= 0} {
    if {[regexp {^#} $line]} continue
    if {[scan $line "%s %f" file t] == 2} { incr n; puts [format "%-20s %6.2f" $file $t] }
}
close $fl
puts "n=$n"
puts $argc|$argv|[file tail $argv0]
puts [info exists env(HOME)]
