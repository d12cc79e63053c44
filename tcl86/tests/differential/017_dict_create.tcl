# dict create
puts [dict create]
puts [dict create a 1 b 2 a 3]
puts [dict create {a b} {c d}]
puts [catch {dict create a} m]; puts $m
puts [catch {dict create a 1 b} m]; puts $m
