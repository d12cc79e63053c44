# renamed builtins keep their ::name
rename puts _p
_p a
::_p b
_p [catch {::puts c} m]
_p $m
rename _p puts
::puts d
proc ::q {} {return q}
rename q {}
puts [catch {::q}]
