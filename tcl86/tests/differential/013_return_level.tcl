# return -level N
proc inner {} { return -level 2 fromInner }
proc outer {} { inner; return fromOuter }
puts [outer]
proc z {} { return -level 0 zero }
puts [z]
puts [return -level 0 direct]
proc a3 {} { b3; return a3 }
proc b3 {} { c3; return b3 }
proc c3 {} { return -level 3 deep }
proc top {} { a3; return top }
puts [top]
proc brk {} { return -level 2 -code break }
proc lp {} { foreach i {1 2 3} { puts i=$i; brk }; return after }
puts [catch {lp} m]; puts "$m"
proc cnt {} { return -level 1 -code continue }
proc lp2 {} { set r {}; foreach i {1 2 3} { if {$i == 2} { cnt }; lappend r $i }; return $r }
puts [catch lp2 m]; puts $m
proc err2 {} { return -level 2 -code error -errorcode {MY CODE} oops }
proc mid {} { err2; return notreached }
puts [catch {mid} m o]; puts $m; puts [dict get $o -errorcode]
puts [catch {return -level 1 x} m o]; puts "$m [dict get $o -level] [dict get $o -code]"
puts [catch {return -level 2 -code 5 x} m o]; puts "$m [dict get $o -level] [dict get $o -code]"
puts [catch {return -level -1 x} m]; puts $m
puts [catch {return -level x y} m]; puts $m
