# info commands/procs of a namespace in Tcl's hash-table order; info procs is the current namespace's
namespace eval t { proc c {} {}; proc a {} {}; proc b {} {}; proc zed {} {}; proc m1 {} {}; proc m2 {} {}; proc q {} {} }
puts [info commands ::t::*]
puts [info procs ::t::*]
namespace eval t { puts [info procs] }
rename t::a t::aa
puts [info commands ::t::*]
for {set i 0} {$i < 15} {incr i} { proc t::p$i {} {} }
puts [info commands ::t::*]
rename t::p3 {}
proc t::c {} {return again}
puts [info commands ::t::*]
proc gp {} {}
namespace eval t2 { proc x {} {}; puts [info procs]; puts [info procs g*]|; puts [lsort [info commands g*]] }
