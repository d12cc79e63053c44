# namespaces with lsort -command, namespace current in names and defaults, array access, return in namespace eval
namespace eval ns {
    variable arr
    array set arr {b 2 a 1 c 3}
    proc cmp {x y} { expr {$x < $y ? 1 : ($x > $y ? -1 : 0)} }
    proc sorted {} { return [lsort -command cmp {1 3 2}] }
    proc helper {} { return helped }
    proc full {} { return [[namespace current]::helper] }
}
puts [lsort -command ::ns::cmp {4 6 5}]
puts [ns::sorted]
puts [ns::full]
puts [info exists ::ns::arr(b)]
puts [array get ::ns::arr]
foreach {k v} [array get ns::arr] { puts "$k=$v" }
namespace eval ns [list proc p2 {} {return p2}]
puts [ns::p2]
namespace eval ns { proc [namespace current]::p3 {} { return p3 } }
puts [ns::p3]
puts [namespace eval x { return 5 }]
puts [catch {namespace eval x { return -code error boom }} m]
puts $m
puts [uplevel #0 [list ::ns::p2]]
set l {}
namespace eval ns { foreach i {1 2} { lappend ::l $i } }
puts $l
puts [string map [list NS [namespace current]] "in NS"]
puts [namespace eval ns {string map [list NS [namespace current]] "in NS"}]
namespace eval ns { set ::glob_from_ns [namespace current] }
puts $glob_from_ns
proc ::ns::argy {a {b [namespace current]}} { return "$a $b" }
puts [ns::argy 1]
