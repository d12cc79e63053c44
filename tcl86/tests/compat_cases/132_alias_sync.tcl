# renamed upvar aliases vs direct ::access and uplevel
set x 0
proc p {} { upvar x y; set y 5; set r [set ::x]; uplevel 1 {incr x}; return "$r $y" }
puts [p]
puts $x
