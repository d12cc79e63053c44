# $::name references
set g 5
proc p {} { puts $::g; puts [expr {$::g + 1}]; set ::g 7 }
p
puts $g
set s "a b"
puts [string length $s]
puts [lindex {a b c} 1]
puts [catch {p2} m]$m
puts "[set x 5][set y 6]"
set t [list a b]
puts "${t}x"
