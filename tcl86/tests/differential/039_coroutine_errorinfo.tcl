# errorInfo of errors out of coroutine bodies (the resuming and creating commands are logged), tailcall in a namespace, after + vwait
proc body {} { yield 1; error "inside" }
coroutine ec body
catch {ec} m; puts $::errorInfo
proc b2 {x} { set y [yield $x]; error "got $y" }
coroutine c2 b2 5
catch {c2 7} m; puts $::errorInfo
proc b3 {} { error "at start" }
catch {coroutine c3 b3} m; puts $::errorInfo
proc body {} { yield 1; error "inside" }
coroutine ec body
puts [catch {ec} m]
puts $m
puts $::errorInfo
namespace eval a { proc f {} { tailcall g } ; proc g {} { return "g in [namespace current]" } }
puts [a::f]
after 0 [list set ::done 1]
vwait ::done
puts done
