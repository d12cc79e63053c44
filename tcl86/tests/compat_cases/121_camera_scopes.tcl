# camera arrays through upvar/global, uplevel-driven frame loops
array set cam {from {10 0 0} at {0 0 0} up {0 1 0} fov 30}
proc orbit {camName angle} {
    upvar $camName c
    set r [lindex $c(from) 0]
    set a [expr {$angle * 3.14159265358979 / 180.0}]
    set c(from) [list [format %.3f [expr {$r * cos($a)}]] 0 [format %.3f [expr {$r * sin($a)}]]]
    return $c(from)
}
for {set k 0} {$k <= 90} {incr k 45} { puts "$k: [orbit cam $k]" }
puts [array get cam fov]
proc setup {} {
    global cam settings
    set settings(frames) 10
    set cam(fov) 45
}
setup
puts "$settings(frames) $cam(fov)"
proc each_frame {n script} {
    for {set f 0} {$f < $n} {incr f} {
        uplevel 1 [list set frame $f]
        uplevel 1 $script
    }
}
set out {}
each_frame 3 { lappend out "f$frame" }
puts $out
proc wrapper {} {
    set local 1
    each_frame 2 { incr local 10 }
    return $local
}
puts [wrapper]
proc modify_list {lname} {
    upvar 1 $lname l
    set l [lsort -decreasing $l]
    lappend l end
}
set nums {3 1 2}
modify_list nums
puts $nums
proc counter_init {} { upvar #0 ctr c; set c 100 }
counter_init
puts $ctr
proc nested_upvar {} { set v 1; level2 v; return $v }
proc level2 {name} { upvar $name x; level3 x }
proc level3 {name} { upvar 1 $name y; set y 99 }
puts [nested_upvar]
