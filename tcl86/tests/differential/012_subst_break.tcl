# subst where a substituted command does break / continue / return
puts [subst {a[break]b}]
puts [subst {a[continue]b}]
puts [subst {x[set y 1][break]z}]
puts [subst {1[continue]2[continue]3}]
puts [subst {a$tcl_version[return -code break]c}]
puts [subst {p[return fromreturn]q}]
puts [subst -nocommands {a[break]b}]
set i 0
foreach x {1 2 3} { append out [subst {<$x[if {$x == 2} break]>}] }
puts $out
puts [catch {subst {a[error boom]b}} m]; puts $m
puts [subst {a[return -code continue x]b}]
puts [catch {subst {a[return -code error oops]b}} m]; puts $m
proc ps {} { return [subst {in[return -level 2 out]side}] }
proc caller {} { set r [ps]; return "caller:$r" }
puts [caller]
