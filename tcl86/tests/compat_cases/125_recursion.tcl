# deep recursion and the nesting limit message
proc r {n} { if {$n > 0} { return [r [expr {$n - 1}]] }; return done }
puts [r 900]
proc inf {} { inf }
puts [catch {inf} m]|$m
