# apply (anonymous procedures), int()/wide() keeping 64 bits, invalid octal words and
# barewords glued to numbers
puts [apply {{a b} {expr {$a+$b}}} 1 2]
puts [apply {{a {b 5}} {expr {$a*$b}}} 3]
puts [apply {args {llength $args}} x y z]
puts [catch {apply {{a b} {expr {$a+$b}}} 1} m]; puts $m
puts [catch {apply {{a b} {error boom}} 1 2} m]; puts $m
puts $::errorInfo
puts [catch {apply} m]; puts $m
puts [catch {apply {a b c d}} m]; puts $m
set x 10
puts [apply {{} {set x 1}}]
puts $x
puts [apply {{} {upvar 1 x y; incr y}}]
puts [lsort -command {apply {{a b} {expr {$b - $a}}}} {3 1 2}]
foreach e {{int(1e19)} {int(-1e19)} {int(2**70)} {wide(9.3e18)} {entier(1e19)} {int(-2.5)} {round(-2.5)}} {
    puts "$e = [expr $e]"
}
foreach v {08 019 -09 08.5 08e1 007 0} {
    puts "$v: double [string is double $v] int [string is integer $v] [catch {expr {$v + 1}} m] $m"
}
puts [catch {format %f 08} m]; puts $m
foreach e {1_000 1abc 2x 0x1g 1e 009 3a+1} {
    catch {expr $e} m
    puts "$e => $m"
}
