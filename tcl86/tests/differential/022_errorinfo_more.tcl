# errorInfo through apply, try, switch, while, return -code error, namespaced procs
proc sw {v} {
    switch -- $v {
        a { return ok }
        default {
            error "no case for $v"
        }
    }
}
catch {sw b}
puts $::errorInfo
puts ---
set n 0
catch {
    while {$n < 5} {
        incr n
        if {$n == 3} { error "stopped at $n" }
    }
}
puts $::errorInfo
puts ---
proc retcode {x} {
    return -code error "ret $x"
}
proc calls_retcode {} {
    set v [retcode 4]
}
catch calls_retcode
puts $::errorInfo
puts ---
catch {apply {{a b} {
    set s [expr {$a + $b}]
    error "sum $s"
}} 1 2}
puts $::errorInfo
puts ---
namespace eval ::lib {
    proc check {val} {
        if {![string is integer -strict $val]} {
            error "expected integer but got \"$val\""
        }
        return $val
    }
}
proc use_lib {} { ::lib::check abc }
catch use_lib
puts $::errorInfo
puts ---
catch {namespace eval lib { check xyz }}
puts $::errorInfo
puts ---
catch {namespace eval lib {
    set z 1
    nonexistent_cmd $z
}}
puts $::errorInfo
puts ---
proc twice {} {
    set a 1
    set b [expr {$a / 0}]
}
catch twice
puts $::errorInfo
puts ---
set r [catch {
    try {
        error "inside try"
    } finally {
        set cleaned 1
    }
} m]
puts "$r $m $cleaned"
puts $::errorInfo
