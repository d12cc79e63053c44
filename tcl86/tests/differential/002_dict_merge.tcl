# dict merge
puts [dict merge]
puts [dict merge {a 1 b 2}]
puts [dict merge {a 1 b 2} {b 3 c 4}]
puts [dict merge {a 1} {} {a 5 d {x y}}]
puts [dict merge {a 1 a 2}]
puts [catch {dict merge {a 1} {b}} m]; puts $m
puts [catch {dict merge {a}} m]; puts $m
