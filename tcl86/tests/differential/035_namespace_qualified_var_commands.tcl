# dict, foreach and lassign on qualified variables
namespace eval app { variable state {} }
dict set ::app::state k v
dict set app::state a b
dict lappend ::app::state l 1 2
dict incr ::app::state n
puts $::app::state
dict unset ::app::state a
puts [dict get $app::state k]
puts $app::state
proc p {} { dict set ::app::state z 9; return [dict size $::app::state] }
puts [p]
foreach ::app::it {x y} {}
puts $::app::it
lassign {1 2} ::app::l1 ::app::l2
puts "$app::l1 $app::l2"
