# proc, return codes, catch options, errors
proc f {a {b 2} args} { return [list $a $b $args] }
puts [f 1]|[f 1 3]|[f 1 3 4 5]
puts [catch {f} m]$m
proc g {} { return -code error -errorcode {MY CODE} "custom failure" }
puts [catch {g} m opts]$m|[dict get $opts -code]|[dict get $opts -errorcode]
puts $errorCode
proc h {} { return -code break }
set n 0
foreach i {1 2 3} { incr n; h }
puts "n=$n"
proc inner {} { return -code return "from inner" }
proc outer {} { inner; return "not reached" }
puts [outer]
puts [catch {return -code continue} m]
puts [catch {break}]|[catch {continue}]|[catch {error x}]|[catch {return hi} m]$m
proc lvl {} { return [info level] }
puts [lvl]|[info level]
proc caller {} { return [info level 0] }
puts [caller]
puts [catch {error "msg" "my info" {A B}} m]|$m|$errorCode
proc rec {n} { if {$n <= 0} {return 0}; return [expr {$n + [rec [expr {$n-1}]]}] }
puts [rec 10]
proc usesglobal {} { global gv; set gv 7 }
usesglobal
puts $gv
puts [info exists gv]|[info exists nothere]
puts [lsort [info args f]]
puts [info body lvl]
proc counter {} { upvar 1 cnt c; incr c }
set cnt 0
counter; counter
puts $cnt
set res [catch {needsarg} m]
puts "$res $m"
proc needs {x} { return $x }
catch {needs}
puts [info level]
puts [eval list a b {c d}]|[eval {set q 5}]
switch -glob -- abc { a* - b* { puts glob-ok } }
switch xyz { abc {puts no} default {puts dflt} }
puts [catch {switch} m]
set k 0
while 1 { incr k; if {$k > 4} break; if {$k == 2} continue }
puts "k=$k"
for {set i 0} {$i < 10} {incr i 3} { puts -nonewline "$i " }
puts ""
