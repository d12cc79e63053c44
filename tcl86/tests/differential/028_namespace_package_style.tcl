# a package-style namespace: state arrays, callbacks, ensembles, errors from inside
namespace eval ::queue {
    namespace export create push pop size
    variable seq 0
    variable data
    proc create {} {
        variable seq
        variable data
        set id q[incr seq]
        set data($id) {}
        return $id
    }
    proc push {id args} {
        variable data
        if {![info exists data($id)]} {
            error "no such queue \"$id\""
        }
        foreach item $args { lappend data($id) $item }
        return [llength $data($id)]
    }
    proc pop {id} {
        variable data
        set items $data($id)
        if {[llength $items] == 0} { return -code error "queue $id is empty" }
        set data($id) [lrange $items 1 end]
        return [lindex $items 0]
    }
    proc size {id} { variable data; llength $data($id) }
    namespace ensemble create
}
set q [queue create]
puts $q
puts [queue push $q a b c]
puts [queue pop $q]
puts [queue size $q]
puts [lsort [array names ::queue::data]]
puts [catch {queue push q9 x} m]
puts $m
puts $::errorInfo
queue pop $q; queue pop $q
puts [catch {queue pop $q} m]
puts $m
# callbacks built with namespace code run in their namespace
namespace eval ::events {
    variable log {}
    proc record {what} { variable log; lappend log $what }
    proc handler {} { return [namespace code {record fired}] }
}
set cb [events::handler]
eval $cb
eval $cb
puts $events::log
proc run_later {script} { uplevel #0 $script }
run_later $cb
puts [llength $events::log]
# a namespace with the same proc names as globals
proc size {x} { return "global size $x" }
namespace eval queue { puts [size $::q] }
puts [size 1]
namespace import queue::create
puts [create]
puts [namespace origin create]
# nested namespaces created on the fly and counted
foreach n {alpha beta gamma} {
    namespace eval ::reg::$n [list variable name $n]
    proc ::reg::${n}::hello {} { variable name; return "hello from $name" }
}
foreach c [lsort [namespace children ::reg]] { puts [${c}::hello] }
namespace delete ::reg::beta
puts [lsort [namespace children ::reg]]
