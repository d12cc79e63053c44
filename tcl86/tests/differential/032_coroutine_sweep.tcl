# coroutine sweep: generators with nested yields and array state resumed in pseudo-random order from different levels
set ::seed 2468
proc rnd {n} { set ::seed [expr {($::seed * 1103515245 + 12345) % 2147483648}]; return [expr {$::seed % $n}] }
proc leaf {tag v} { set got [yield "$tag:$v:[info level]"]; return [expr {$v + [string length $got]}] }
proc worker {tag depth} {
    set total 0
    set local(hits) 0
    for {set i 0} {$i < 6} {incr i} {
        if {$depth > 0 && $i % 2} {
            incr total [nest $tag [expr {$depth - 1}] $i]
        } else {
            set in [yield "$tag step $i total $total"]
            incr total [llength $in]
        }
        incr local(hits)
    }
    return "$tag done $total $local(hits)"
}
proc nest {tag depth i} { if {$depth == 0} { return [leaf $tag $i] }; return [nest $tag [expr {$depth - 1}] $i] }
set live {}
for {set k 0} {$k < 8} {incr k} {
    puts [coroutine co$k worker w$k [rnd 4]]
    lappend live co$k
}
proc resumer {c arg} { return [$c $arg] }
while {[llength $live]} {
    set idx [rnd [llength $live]]
    set c [lindex $live $idx]
    set arg [string repeat x [rnd 5]]
    if {[rnd 2]} { set r [resumer $c $arg] } else { set r [$c $arg] }
    puts "$c -> $r"
    if {[llength [info commands $c]] == 0} { set live [lreplace $live $idx $idx] }
}
