# dict filter key / value / script
set d {alpha 1 beta 22 gamma 3 delta 44 epsilon x}
puts [dict filter $d key a*]
puts [dict filter $d key *a* *on]
puts [dict filter $d key]
puts [dict filter $d value ??]
puts [dict filter $d value 1 3]
puts [dict filter $d script {k v} {expr {[string length $k] > 4}}]
puts [dict filter $d script {k v} {string is integer $v}]
set n 0
puts [dict filter $d script {k v} {incr n; if {$n == 3} break; expr 1}]
set n 0
puts [dict filter $d script {k v} {incr n; if {$n % 2} continue; expr 1}]
puts "$k $v"
puts [catch {dict filter $d script {k v} {error oops}} m]; puts $m
puts [catch {dict filter $d script {k} {expr 1}} m]; puts $m
puts [catch {dict filter $d script {k v} {list a}} m]; puts $m
puts [catch {dict filter $d bogus x} m]; puts $m
puts [catch {dict filter $d} m]; puts $m
puts [catch {dict filter} m]; puts $m
puts [catch {dict filter $d script {k v}} m]; puts $m
puts [catch {dict filter {a} key *} m]; puts $m
proc f {d} { dict filter $d script {key val} { expr {$val > 10} } }
puts [f {a 5 b 50 c 500}]
