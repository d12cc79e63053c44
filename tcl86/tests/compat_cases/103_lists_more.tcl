# list commands
set l {a b c d e}
puts [lrange $l 1 3]|[lrange $l end-1 end]|[lrange $l 3 1]|[lrange $l -5 1]
puts [lreplace $l 1 2 X Y Z]|[lreplace $l 0 0]|[linsert $l 2 new]|[linsert $l end last]
puts [lsearch $l c]|[lsearch $l z]|[lsearch -all {a b a c a} a]|[lsearch -inline {apple banana} b*]
puts [lsearch -exact {a* b} a*]|[lsearch -not {a a b a} a]|[lsearch -regexp {foo bar baz} {^ba}]
puts [lsearch -all -inline -not {a b c} b]|[lsearch -start 2 {a b a b} a]
puts [lindex {{a b} {c d}} 1 0]|[lindex {{a b} {c d}} {1 1}]|[lindex {a b c} end-2]
lassign {1 2 3 4} p q
puts "$p $q [lassign {1 2 3} x]"
puts [lrepeat 3 a b]|[lreverse {1 2 3}]|[concat {a b} {} { c d }]|[concat]
puts [split "a,b,,c" ,]|[split "abc" {}]|[split " a b "]|[llength [split "" ,]]
puts [join {a {b c} d} -]|[list a {b c} "" {d\}}]
set m {1 2 3}
lset m 1 X
puts $m
puts [lsort -integer -unique {3 1 3 2 1}]|[lsort -nocase {B a C}]|[lsort -real -decreasing {1.5 10 2}]
puts [lsort -dictionary {a10 a9 A1 b2 a01}]
puts [catch {lsort -integer {a 1}} msg]$msg
puts [catch {lrange} msg]$msg
puts [catch {lindex {a b} x} msg]$msg
puts [llength {a {b c} "d e" f}]
