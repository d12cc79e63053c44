# dict map
set d {a 1 b 2 c 3}
puts [dict map {k v} $d {expr {$v * 10}}]
puts [dict map {k v} $d {set k}]
puts [dict map {k v} $d {if {$k eq "b"} continue; string toupper $k}]
puts [dict map {k v} $d {if {$k eq "b"} break; list $k $v}]
puts "$k $v"
puts [dict map {k v} {} {error never}]
puts [catch {dict map {k v} $d {error boom}} m]; puts $m
puts [catch {dict map {k} $d {set k}} m]; puts $m
puts [catch {dict map {k v} {a} {set k}} m]; puts $m
puts [catch {dict map {k v} $d} m]; puts $m
puts [catch {dict map} m]; puts $m
proc g {d} { dict map {k v} $d { incr v } }
puts [g {x 1 y 2}]
