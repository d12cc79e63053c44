# dict basics and the subcommands molt lacks
set d [dict create a 1 b 2]
dict for {k v} $d { puts "$k=$v" }
dict incr d a 5
dict incr d c
dict append d s foo bar
dict lappend d l x y
puts $d
puts [dict merge {a 1 b 2} {b 3 c 4}]
puts [dict replace $d a 100]
puts [dict get $d a]|[dict exists $d zz]|[dict size $d]|[dict keys $d]|[dict values {x 1 y 2}]
dict set d b 20
dict unset d s
puts $d
puts [dict get {a {b c}} a]
puts [dict get {k1 {n1 v1}} k1 n1]
puts [catch {dict get $d nokey} m]$m
