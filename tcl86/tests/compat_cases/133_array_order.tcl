# array iteration order (Tcl hash-table order)
array set cam {from {10 0 0} at {0 0 0} up {0 1 0} fov 30}
puts [array names cam]
set p(opacity) 1; set p(specular) 0; set p(use_light) 1; set p(a) 2
puts [array names p]
foreach i {1 2 3 4 5 6 7 8 9 10 11 12 13 14} { set q($i) x }
puts [array names q]
foreach {g item} {fruit apple veg carrot fruit pear nut almond veg pea grain rice} { lappend groups($g) $item }
puts [array names groups]
foreach {k v} [array get groups] { puts "$k: $v" }
foreach w {the cat the dog a cat} { incr count($w) }
puts [array get count]
