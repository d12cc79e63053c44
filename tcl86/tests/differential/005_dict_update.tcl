# dict update
set d {a 1 b 2 c 3}
puts [dict update d a x b y { incr x 10; set y [expr {$y * 2}]; set r done }]
puts $d
dict update d a x { unset x }
puts $d
dict update d z w { set w new }
puts $d
dict update d q w { }
puts $d
puts [catch {dict update d c x { error boom }} m]; puts $m
puts $d
puts [catch {dict update d c} m]; puts $m
puts [catch {dict update d c x} m]; puts $m
puts [catch {dict update} m]; puts $m
puts [catch {dict update nosuch a x { set x 1 }} m]; puts $m
set bad {a 1 b}
puts [catch {dict update bad a x { set x 1 }} m]; puts $m
proc p {} { set e {k 5}; dict update e k v { incr v }; return $e }
puts [p]
set d {a 1}
puts [dict update d a x { unset d; set x 7 }]
puts [info exists d]
set d {a 1}
foreach i {1 2} { dict update d a x { incr x; if {$i == 1} continue } }
puts $d
puts [dict update d a x {list $x}]
foreach i {1 2 3} { dict update d a x { if {$i == 2} break; incr x } }
puts $d
proc q {} { set d {a 1}; dict update d a x { set x 5; return early }; return late }
puts [q]
set d {a 1 b 2}
dict update d a a { set a 9 }
puts $d
