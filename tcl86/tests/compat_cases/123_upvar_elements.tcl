# upvar to array elements and arrays passed through two levels
proc p {} {upvar a(1) v; set v 5}
set a(1) 0; p; puts $a(1)
proc q {} {upvar a(new) w; set w fresh}
q; puts $a(new)
proc r {name} {upvar $name arr; set arr(x) 1; s arr}
proc s {n} {upvar $n aa; set aa(y) 2}
r zz
puts [lsort [array names zz]]
