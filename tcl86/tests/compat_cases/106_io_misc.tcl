# file I/O round trip, puts to channels, clock format, info script
set fn tmp_out_106.txt
set f [open $fn w]
puts $f "line one"
puts -nonewline $f "line two"
close $f
set f [open $fn a]
puts $f "\nline three"
close $f
set f [open $fn r]
set count 0
while {[gets $f line] >= 0} { incr count; puts "got: $line" }
puts "eof [eof $f]"
close $f
puts "count $count"
set f [open $fn]
puts [string length [read $f]]
close $f
file delete $fn
puts [file exists $fn]
puts [clock format 0 -format "%Y-%m-%d %H:%M:%S" -gmt 1]
puts [clock format 1700000000 -format "%Y/%m/%d %H:%M" -gmt 1]
puts [string is integer [clock seconds]]
puts [file tail [info script]]
puts [file extension [info script]]
puts [llength [glob -nocomplain data/*.txt]]
puts [lsort [glob data/*_volume.txt]]
puts [catch {glob nomatch*} m]$m
puts [file rootname a/b.c/d]|[file extension a.b/c]|[file dirname /]|[file join a b/ c]
puts [file split a/b/c]|[file tail dir/]
set e [array exists env]
puts $e
array set cfg {a 1 b 2}
puts [lsort [array names cfg]]|[array size cfg]
puts [info exists tcl_version]|$tcl_version
