# export/import, ensembles, namespace code/inscope, namespace upvar, namespace path, origin
namespace eval shapes {
    namespace export area perim
    proc area {w h} { return [expr {$w * $h}] }
    proc perim {w h} { return [expr {2 * ($w + $h)}] }
    proc hidden {} { return secret }
}
puts [namespace eval shapes {namespace export}]
namespace import shapes::*
puts [area 3 4]
puts [perim 3 4]
puts [catch {hidden} m]
puts $m
puts [namespace origin area]
puts [namespace which area]
puts [lsort [namespace import]]
namespace eval other {
    namespace import ::shapes::area
    puts [area 2 5]
}
puts [catch {namespace import shapes::area} m]
puts [catch {proc area {} {}; namespace import shapes::area} m]
puts $m
namespace import -force shapes::area
puts [area 1 1]
# ensembles
namespace eval counter {
    namespace export incr2 get reset
    variable n 0
    proc incr2 {{by 1}} { variable n; incr n $by }
    proc get {} { variable n; return $n }
    proc reset {} { variable n; set n 0 }
    namespace ensemble create
}
counter incr2
counter incr2 5
puts [counter get]
puts [counter g]
counter reset
puts [counter get]
puts [catch {counter bogus} m]
puts $m
puts [catch {counter} m]
puts $m
puts [namespace ensemble exists counter]
puts [namespace ensemble exists puts]
namespace eval tool {
    proc do_a {x} { return "a:$x" }
    proc do_b {x} { return "b:$x" }
    namespace ensemble create -command ::tl -map {a do_a b do_b}
}
puts [tl a 1]
puts [tl b 2]
puts [catch {tl c 3} m]
puts $m
# namespace code and inscope
namespace eval cb {
    variable hits 0
    proc hit {args} { variable hits; incr hits; return "hit $args" }
}
set script [namespace eval cb {namespace code {hit one}}]
puts $script
puts [eval $script]
puts [eval [list {*}$script two]]
puts $cb::hits
puts [namespace inscope ::cb {hit} three]
# namespace upvar
namespace eval st { variable level 5 }
proc bump {} {
    namespace upvar ::st level lv
    incr lv 10
    return $lv
}
puts [bump]
puts $st::level
# namespace path
namespace eval base { proc helper {} { return "from base" } }
namespace eval user {
    namespace path ::base
    proc run {} { return [helper] }
}
puts [user::run]
puts [namespace eval user {namespace path}]
