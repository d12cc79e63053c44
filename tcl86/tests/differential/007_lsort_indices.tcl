# lsort -indices
puts [lsort -indices {c a b}]
puts [lsort -indices -decreasing {c a b}]
puts [lsort -indices -integer {10 9 100 1}]
puts [lsort -indices -real {2.5 -1 1e3 0}]
puts [lsort -indices -nocase {B a C}]
puts [lsort -indices -unique {b a b c a}]
puts [lsort -indices -index 1 {{x 3} {y 1} {z 2}}]
puts [lsort -indices -stride 2 {b 1 a 2 c 3}]
puts [lsort -indices -stride 2 -index 1 -integer -decreasing {b 1 a 2 c 3}]
puts [lsort -indices {}]
puts [lsort -indices -dictionary {a10 a9 A2}]
puts [lsort -indices -command {apply {{a b} {expr {[string length $a] - [string length $b]}}}} {ccc a bb}]
puts [lsort -indices {b a b}]
puts [catch {lsort -indices} m]; puts $m
puts [catch {lsort -indices -integer {1 x}} m]; puts $m
