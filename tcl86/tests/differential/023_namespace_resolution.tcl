# command and variable resolution between namespaces and the global namespace
proc helper {} { return "global helper" }
proc caller {} { return "global caller: [helper]" }
namespace eval mod {
    proc helper {} { return "mod helper" }
    proc run {} { return "[helper] / [caller] / [::helper]" }
    proc rec {n} { if {$n <= 0} { return [namespace current] }; return [rec [expr {$n - 1}]] }
}
puts [mod::run]
puts [helper]
puts [caller]
puts [mod::rec 50]
namespace eval mod { puts [helper] }
puts [helper]
# uplevel and upvar from a namespace proc reach the caller
proc mod::setter {name val} { upvar 1 $name v; set v $val }
proc mod::up {} { uplevel 1 {set made_by_up [namespace current]} }
proc user {} {
    mod::setter local 42
    mod::up
    return "$local $made_by_up"
}
puts [user]
mod::setter gv 7
puts $gv
# qualified variables in lists, arrays, appends, incr
namespace eval data {
    variable items {}
    variable tbl
    array set tbl {x 1}
}
lappend data::items a b
lappend ::data::items c
puts $data::items
puts [llength $::data::items]
set data::tbl(y) 2
set ::data::tbl(z) 3
puts [lsort [array names data::tbl]]
puts "$data::tbl(x) $::data::tbl(y)"
incr data::tbl(x) 10
puts $data::tbl(x)
append ::data::msg hello " world"
puts $data::msg
puts [info exists data::tbl(z)]
puts [array exists ::data::tbl]
puts [array size data::tbl]
unset data::tbl(z)
puts [lsort [array names ::data::tbl]]
namespace eval data { set tbl(w) 9; puts [lsort [array names tbl]] }
proc data::count {} { variable items; return [llength $items] }
puts [data::count]
# relative qualified names inside a namespace
namespace eval outer { namespace eval inner { variable v deep } }
namespace eval outer { puts $inner::v; set inner::v deeper }
puts $outer::inner::v
# variable in a global proc links the global
set gcount 1
proc gvar {} { variable gcount; incr gcount }
gvar
puts $gcount
# namespace eval joins its arguments
namespace eval multi puts {"joined words"}
# info procs and commands at global level do not list namespace procs
puts [lsort [concat [info procs c*] [info procs g*] [info procs h*]]]
puts [lsort [info procs ::mod::*]]
puts [lsort [info commands mod::*]]
# rename into and out of a namespace
proc tmp {} { return tmp }
rename tmp mod::tmp2
puts [mod::tmp2]
puts [namespace eval mod {tmp2}]
rename mod::tmp2 back
puts [back]
puts [info procs tmp*]|
rename mod::helper {}
puts [mod::run]
# braced qualified variable names
namespace eval bq { variable x 5; variable arr; set arr(k) 9 }
puts ${::bq::x}
puts ${bq::x}
puts ${bq::arr(k)}
proc bqp {} { return "${::bq::x} [set ::bq::arr(k)]" }
puts [bqp]
namespace eval nb { variable v 1 }
proc pbody {} {
  return "$::nb::v $nb::v ${::nb::v} [set ::nb::v]"
}
puts [info body pbody]
puts [pbody]
# qualified references in scripts built at run time (eval, uplevel, namespace eval)
namespace eval rt { variable v 42 }
set s "puts \$::rt::v"
eval $s
uplevel #0 $s
namespace eval rt {puts "$v $rt::v"}
namespace eval rt "puts \"\$v \$rt::v\""
set t "puts \${::rt::v}"
eval $t
proc prt {} { set c "return \$::rt::v"; eval $c }
puts [prt]
