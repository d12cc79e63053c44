# info vars of a namespace in Tcl's hash-table order
namespace eval v { variable zz 1; variable aa 2; variable mm; set q 4; set b 5 }
puts [info vars ::v::*]
set ::v::new1 1
set v::new2 2
puts [info vars ::v::*]
unset ::v::aa
set ::v::aa again
puts [info vars ::v::*]
for {set i 0} {$i < 14} {incr i} { set ::v::x$i $i }
puts [info vars ::v::*]
