# uplevel/upvar chains, ::globals, return levels, proc argument errors
proc a {} { set x 1; b; return $x }
proc b {} { uplevel 1 {incr x 10}; upvar 1 x y; incr y 100 }
puts [a]
proc c {} { set lst {}; d lst; return $lst }
proc d {name} { upvar $name l; lappend l 1 2; e l }
proc e {name} { upvar $name m; lappend m 3 }
puts [c]
proc f {} { uplevel #0 {set gg 9} }
f
puts $gg
set arr(k) 1
proc g {} { upvar arr(k) v; return $v }
puts [g]
proc h {} { incr ::counter }
set counter 5
h
puts $counter
proc lev2 {} { return [uplevel 1 {info level}] }
proc lev1 {} { return [lev2] }
puts [lev1]
puts [catch {proc_missing_args} m]
proc x2 {a b} {}
for {set i 0} {$i < 3} {incr i} { catch {x2 1} }
puts [info level]
set r [catch {x2 1} m]
puts "$r $m"
proc deep {} { return -level 2 "deep ret" }
proc mid {} { deep; return "mid" }
puts [mid]
proc kk {args} { return [llength $args] }
puts [kk {*}{a b c}]
set code [catch {return -code 5 val} m]
puts "$code $m"
puts [catch {unknowncmd} m]$m
proc errp {} { error "inner problem" }
catch {errp} m
puts $m
puts [string compare abc abd]
set i 0
foreach {a b} {1 2 3 4} { incr i [expr {$a*$b}] }
puts $i
set s ""
foreach x {a b c} { if {$x eq "b"} continue; append s $x }
puts $s
puts [expr {"1e1" + 0}]
set arr2(a) 1
incr arr2(a) 5
puts $arr2(a)
puts [lsort -command {string compare} {c a b}]
puts [eval [list puts hi]]
puts [switch -regexp -- abc123 {[0-9]+$} {set r digits} default {set r none}]
set x 0
switch -- $x {0 {puts zero} default {puts nz}}
puts [expr {[info procs a] eq "a"}]
proc defs {{a 1} {b {x y}}} { return "$a|$b" }
puts [defs]
puts [catch {defs 1 2 3} m]$m
proc va {a args} {}
puts [catch {va} m]$m
