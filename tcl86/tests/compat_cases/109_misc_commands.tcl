# arrays, dict basics, unset, misc command behaviour
set x 5
puts "x is $x"
puts [set x]
set a(1) one
set a(2) two
puts [array get a 1]
foreach k [lsort [array names a]] { puts "$k=$a($k)" }
puts [array exists a]|[array exists x]
array unset a 1
puts [array names a]
unset a
puts [info exists a]
puts [catch {unset nosuch} m]$m
set l [list 1 2 3]
puts [lindex $l end]
puts [string is true yes]
proc p1 {} {}
puts [info procs p1]
set d [dict create a 1 b 2]
puts [dict get $d b]
dict set d c 3
puts $d
puts [dict keys $d]
puts [dict exists $d a]
foreach {k v} $d { puts "$k->$v" }
puts [dict size $d]
set s [format "%-10s|%5d|%8.3f" name 42 3.14159]
puts $s
puts [expr {[string length "abc"] == 3 ? "three" : "other"}]
set i 0
while {$i < 3} { puts "i=$i"; incr i }
puts [catch {error "a" "b" "c"}]
puts $errorInfo
puts [catch {expr {1 +}} m]
puts $m
set v 3.0
puts [expr {$v}]|[expr $v]|[expr {$v + 0}]
puts [expr {"abc"}]|[expr {010 + 0}]
puts [expr 1 + 2]
set list {}
for {set i 0} {$i < 5} {incr i} { lappend list [expr {$i * $i}] }
puts $list
puts [lsort -integer -decreasing $list]
puts [join [lsort -command {apply_cmp} {}] ,]
puts [string map {"\n" " "} "a\nb"]
puts "tab:\t|"
puts {brace $x [no]}
puts [llength "a b {c d} e"]
puts [lindex "a b {c d} e" 2]
set str "hello"
puts [string index $str end-1]
puts [string range $str 1 end-1]
puts [expr {$x > 3 && $x < 10}]
puts [expr {!($x == 5)}]
puts [expr {$x % 2 == 1 ? "odd" : "even"}]
puts [expr {int($x / 2)}]
puts [expr {double($x) / 2}]
puts [expr {$x ** 2}]
puts [expr 0.1*3]
puts [expr 1/3.]
puts [expr 100.0]
puts [expr 1e6]|[expr 1.0e15]|[expr 123.456e2]
puts [expr -0.5]|[expr 3-5.5]
puts [format %.2f [expr 2/3.0]]
puts [expr {sqrt(2)}]
puts [expr {atan2(1,1)}]
puts [expr {exp(1)}]
puts [expr round(3.7)]|[expr floor(-3.5)]|[expr ceil(-3.5)]
