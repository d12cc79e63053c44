# procs defined inside namespace procs, apply with a namespace, introspection, forget
namespace eval gen {
    proc make {name} {
        proc $name {} { return "made in [namespace current]" }
        return [namespace which -command $name]
    }
}
puts [gen::make hello]
puts [gen::hello]
puts [info commands ::gen::h*]
puts [apply {{x} {return "[namespace current] $x"}} 1]
puts [apply {{x} {return "[namespace current] $x"} ::gen} 2]
puts [apply {{} {hello} gen}]
proc gen::args_of {a {b 2} args} { return [info level 0] }
puts [gen::args_of 1]
puts [info args gen::args_of]
puts [info body ::gen::hello]
puts [namespace eval gen {info args args_of}]
puts [info default gen::args_of b d]$d
# variable at the global level and global inside namespace eval
variable topvar 5
puts $topvar
set gl 1
namespace eval gen { global gl; incr gl }
puts $gl
puts [namespace eval gen { set v 1; expr {$v + 41} }]
# upvar to a namespace variable
namespace eval store { variable cnt 1 }
proc bumpit {} { upvar #0 ::store::cnt c; incr c 2 }
bumpit
puts $store::cnt
proc bump2 {} { upvar #0 store::cnt c; incr c 3 }
bump2
puts $::store::cnt
# ensemble with -subcommands, and one whose namespace gains commands later
namespace eval tools {
    proc alpha {} { return A }
    proc beta {} { return B }
    namespace ensemble create -subcommands {alpha beta}
}
puts "[tools alpha] [tools beta] [tools al]"
namespace eval later {
    namespace export *
    namespace ensemble create
}
proc later::first {} { return first }
proc later::second {x} { return "second $x" }
puts "[later first] [later second 2]"
puts [catch {later third} m]
puts $m
# namespace forget removes an imported command
namespace eval src { namespace export pub; proc pub {} { return pub } }
namespace import src::pub
puts [pub]
namespace forget src::pub
puts [info commands pub]|
# namespace which for an imported command, origin
namespace eval dst { namespace import ::src::pub; puts [namespace which pub]; puts [namespace origin pub] }
# setting a variable in a missing namespace
puts [catch {set nons::x 1} m]
puts $m
puts [catch {set ::nons::x} m]
puts $m
# namespace eval returns the script's result; errors keep their message
puts [namespace eval gen {format %03d 7}]
puts [catch {namespace eval gen {error oops}} m]
puts $m
# a namespace deleting commands via rename
rename gen::hello gen::hi
puts [lsort [info commands ::gen::*]]
puts [gen::hi]
# global commands called by their qualified names from inside namespaces
namespace eval qb {
    proc set {args} { return "qb set" }
    proc run {} {
        ::set x 1
        ::incr x
        ::lappend l a b
        ::foreach i {1 2 3} { if {$i == 2} { ::continue }; if {$i == 3} { ::break }; ::lappend l $i }
        ::append s [::string toupper $l]
        return "[set x] $x [::dict get {k v} k] $s [::llength [::info commands ::qb::*]]"
    }
}
puts [qb::run]
puts [catch {::throw {MY CODE} "thrown"} m]
puts "$m $::errorCode"
rename ::qb::set {}
puts [namespace eval qb { set y 3 }]
