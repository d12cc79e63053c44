# listing order after deletions (Tcl's hash tables never shrink)
for {set i 0} {$i < 14} {incr i} { namespace eval kids::c$i {} ; proc kids::p$i {} {}; set kids::v$i $i }
puts [namespace children kids]
puts [info commands ::kids::*]
puts [info vars ::kids::*]
for {set i 0} {$i < 10} {incr i} { namespace delete kids::c$i; rename kids::p$i {}; unset kids::v$i }
puts [namespace children kids]
puts [info commands ::kids::*]
puts [info vars ::kids::*]
namespace eval kids::c3 {}; proc kids::p3 {} {}; set kids::v3 3
puts [namespace children kids]
puts [info commands ::kids::*]
puts [info vars ::kids::*]
