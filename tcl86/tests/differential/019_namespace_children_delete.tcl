# children, parent, delete, exists, which, qualifiers/tail, info commands/procs with patterns
namespace eval geo {
    namespace eval vec { proc add {a b} { expr {$a + $b} } ; proc neg {a} { expr {-$a} } }
    namespace eval mat { variable dim 3 }
    proc norm {x} { return [vec::neg $x] }
}
puts [lsort [namespace children geo]]
puts [lsort [namespace children ::geo]]
puts [namespace children ::geo v*]
puts [namespace children ::geo ::geo::m*]
puts [namespace parent geo::vec]
puts [namespace eval geo::vec {namespace parent}]
puts [lsort [info commands ::geo::vec::*]]
puts [info commands ::geo::vec::a*]
puts [lsort [info procs ::geo::*]]
puts [info commands geo::norm]
puts [namespace eval geo {info commands norm}]
puts [namespace eval geo {info procs n*}]
puts [geo::norm 5]
puts [namespace which -command geo::vec::add]
puts [namespace eval geo {namespace which -command vec::add}]
puts [namespace eval geo::vec {namespace which add}]
puts [namespace eval geo::vec {namespace which set}]|
puts [namespace which -variable geo::mat::dim]
puts [namespace eval geo::mat {namespace which -variable dim}]
puts [namespace which -variable nosuch]|
foreach n {::a::b::c a::b ::a :: a:::b::c ::a::b:: {}} {
    puts "[list $n] -> [list [namespace qualifiers $n]] [list [namespace tail $n]]"
}
puts [namespace exists geo::mat]
puts [namespace exists ::geo::nope]
puts [namespace exists ::]
namespace delete geo::mat
puts [namespace exists geo::mat]
puts [info exists ::geo::mat::dim]
puts [namespace children ::geo]
namespace delete ::geo
puts [namespace exists geo]
puts [catch {geo::norm 1} m]
puts $m
puts [info commands ::geo::*]|
# errors
foreach cmd {
    {namespace delete nosuch}
    {namespace children nosuch}
    {namespace parent nosuch}
    {proc ::nons::p {} {}}
    {namespace bogus}
    {namespace qualifiers}
    {namespace which -foo x}
    {namespace eval}
} {
    catch $cmd msg
    puts $msg
}
