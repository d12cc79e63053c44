# dict with
set d {a 1 b 2}
puts [dict with d { incr a; set b [expr {$b + 40}]; set c "$a $b" }]
puts $d
puts "$a $b"
set info {name Ann addr {city Oslo zip 0150}}
dict with info addr { set city Bergen }
puts $info
dict with info { unset name }
puts $info
puts [dict with info {}]
puts [catch {dict with info { error boom }} m]; puts $m
puts [catch {dict with} m]; puts $m
puts [catch {dict with info} m]; puts $m
puts [catch {dict with nosuch { }} m]; puts $m
puts [catch {dict with info nosuchkey { }} m]; puts $m
set bad {a 1 b}
puts [catch {dict with bad { }} m]; puts $m
proc p {} { set r {x 1 y 2}; dict with r { set x [expr {$x + $y}] }; return $r }
puts [p]
