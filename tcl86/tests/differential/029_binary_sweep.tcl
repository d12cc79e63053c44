# binary sweep: pseudo-random values through every integer and float type, counts, signedness and bit/hex fields
set ::seed 4242
proc rnd {n} { set ::seed [expr {($::seed * 1103515245 + 12345) % 2147483648}]; return [expr {$::seed % $n}] }
set types {c s S i I w W t n m}
set widths {c 1 s 2 S 2 i 4 I 4 w 8 W 8 t 2 n 4 m 8}
for {set i 0} {$i < 200} {incr i} {
    set t [lindex $types [rnd [llength $types]]]
    set n [expr {[rnd 4] + 1}]
    set vals {}
    for {set k 0} {$k < $n} {incr k} { lappend vals [expr {[rnd 2147483647] * ([rnd 2] ? 1 : -1) * [rnd 70000]}] }
    set data [binary format $t$n $vals]
    binary scan $data H* hex
    binary scan $data $t$n back
    binary scan $data ${t}u$n uback
    set f [lindex {f d r R q Q} [rnd 6]]
    set dv [expr {([rnd 2000000] - 1000000) / 1024.0 * [rnd 1000]}]
    binary scan [binary format $f $dv] $f dback
    binary scan [binary format a[rnd 6]A[rnd 6]b[rnd 12]H[rnd 9] xyzzy "ab c" 101101110110 deadbeef0] a*x0 str
    binary scan $str h*@1B10 h1 b1
    puts "$t$n [string length $data] $hex | $back | $uback | $f $dback | $h1 $b1"
}
