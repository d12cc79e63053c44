# namespace eval nesting, variable, qualified names, current inside procs
namespace eval ::app {
    variable count 0
    variable names {}
    namespace eval util {
        variable sep -
        proc join2 {a b} {
            variable sep
            return "$a$sep$b"
        }
    }
    proc add {name} {
        variable count
        variable names
        incr count
        lappend names $name
        return [util::join2 $count $name]
    }
    proc where {} { return [namespace current] }
}
puts [app::add alpha]
puts [app::add beta]
puts $app::count
puts $::app::names
puts [app::where]
puts [app::util::join2 x y]
set ::app::util::sep +
puts [app::util::join2 x y]
namespace eval app { puts [util::join2 p q] }
namespace eval app::util { puts [join2 r s]; puts [namespace current] }
puts [namespace current]
puts [namespace eval app {namespace current}]
puts [namespace eval app::util {namespace parent}]
# a variable created inside namespace eval goes to the namespace
namespace eval app { set fresh 1 }
puts [info exists ::app::fresh]
puts [info exists ::fresh]
# an existing global is updated instead
set shared 1
namespace eval app { set shared 2 }
puts "$shared [info exists ::app::shared]"
# variable with several name value pairs
namespace eval cfg { variable w 640 h 480 }
puts "$cfg::w x $cfg::h"
puts [lsort [info vars ::cfg::*]]
puts [info vars ::cfg::w*]
# expr sees namespace variables
puts [expr {$cfg::w * $::cfg::h}]
# namespace variable array
namespace eval cfg { variable opts; array set opts {a 1 b 2} }
puts [lsort [array names cfg::opts]]
puts $cfg::opts(b)
proc cfg::get {k} { variable opts; return $opts($k) }
puts [cfg::get a]
# info level inside namespace eval
namespace eval cfg { puts [info level] }
proc lev {} { namespace eval cfg { return [info level] } }
puts [lev]
