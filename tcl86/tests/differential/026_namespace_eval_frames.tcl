# namespace eval frames: global is a no-op, info locals, variable links, info level
set g1 1
namespace eval vv { variable a 1; set c 3 }
namespace eval vv { puts [lsort [info vars {[ac]}]]; puts [info locals]|; puts [info globals g*] }
proc vv::p {} { variable a; set loc 1; puts [lsort [info vars {[al]*}]]; puts [info locals] }
vv::p
namespace eval vv { global g1; incr g1; puts $a }
puts "$g1 $vv::a"
namespace eval vv { variable a; global a; set a 5 }
puts "[info exists ::a] $vv::a"
proc q {} { namespace eval vv { set a } }
puts [q]
proc lv {} { return [info level] }
namespace eval vv { puts [lv] }
namespace eval vv { namespace eval inner { puts [info level] } }
proc up1 {} { upvar 1 c cc; return $cc }
namespace eval vv { puts [up1] }
proc up2 {} { uplevel 1 {set c} }
namespace eval vv { puts [up2] }
proc up3 {} { uplevel 1 {namespace current} }
namespace eval vv { puts [up3] }
puts [up3]
# a namespace variable changed by a proc while a namespace eval body holds it
proc vv::bump {} { variable a; incr a 100 }
namespace eval vv { bump; puts $a; set a 7 }
puts $vv::a
# variables a namespace eval body creates are namespace variables at once
namespace eval cfg {
    set width 640
    proc w {} { return $::cfg::width }
    proc w2 {} { variable width; incr width; return $width }
    puts [w]
    puts [info exists ::cfg::width]
    puts [w2]
    puts $width
    set width 5
    puts [w]
    lappend items a b
    puts [llength $::cfg::items]
}
puts $cfg::width
puts [lsort [info vars ::cfg::*]]
