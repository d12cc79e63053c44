# bignum sweep: pseudo-random integers up to 60 digits through every integer operator, incr and mixed doubles
set ::seed 987654
proc rnd {n} { set ::seed [expr {($::seed * 1103515245 + 12345) % 2147483648}]; return [expr {$::seed % $n}] }
proc bignum {} {
    set d [expr {[rnd 60] + 1}]
    set s [expr {[rnd 9] + 1}]
    for {set i 1} {$i < $d} {incr i} { append s [rnd 10] }
    if {[rnd 3] == 0} { set s -$s }
    return $s
}
for {set i 0} {$i < 300} {incr i} {
    set a [bignum]; set b [bignum]
    set r {}
    foreach op {+ - * / % < > == <= >=} {
        if {($op eq "/" || $op eq "%") && $b == 0} continue
        lappend r [expr "\$a $op \$b"]
    }
    lappend r [expr {$a << ([rnd 70])}] [expr {$a >> ([rnd 200])}] [expr {$a & $b}] [expr {$a | $b}] [expr {$a ^ $b}]
    lappend r [expr {$a ** [rnd 5]}] [expr {abs($a)}] [expr {-$a}] [expr {double($a) == double($b)}] [expr {$a + 0.5 > $b}]
    set x $a; incr x $b; lappend r $x
    puts $r
}
