# tailcall: frame replacement, deep tail recursion, caller context, errors
proc count {n acc} {
    if {$n == 0} { return $acc }
    tailcall count [expr {$n - 1}] [expr {$acc + $n}]
}
puts [count 10 0]
puts [count 30000 0]
proc lvl {n} {
    if {$n == 0} { return "level [info level] call [info level 0]" }
    tailcall lvl [expr {$n - 1}]
}
puts [lvl 100]
proc wrapper {} { return [lvl 3] }
puts [wrapper]
# the tail-called command runs in the caller's scope
proc setter {} { set x local; tailcall set x caller-value }
set x global
puts [setter]
puts $x
proc reader {} { set y inner; tailcall set y }
proc outer {} { set y outer-local; return [reader] }
puts [outer]
# builtins and lambdas as tail targets; tailcall with no words
proc tl {} { tailcall list 1 {2 3} 4; puts never }
puts [tl]
proc none {} { tailcall; return no }
puts "<[none]>"
proc lam {} { tailcall apply {{a b} {expr {$a * $b}}} 6 7 }
puts [lam]
puts [apply {{n} { if {$n > 0} { tailcall string repeat ab $n } }} 3]
# mutual tail recursion
proc even {n} { if {$n == 0} { return yes }; tailcall odd [expr {$n - 1}] }
proc odd {n} { if {$n == 0} { return no }; tailcall even [expr {$n - 1}] }
puts "[even 10001] [odd 10001] [even 5000]"
# errors
puts [catch {tailcall list a} msg]
puts $msg
proc bad {} { tailcall nosuchcommand 1 }
puts [catch {bad} msg]
puts $msg
proc argerr {a} { return $a }
proc callsbad {} { tailcall argerr }
puts [catch {callsbad} msg]
puts $msg
proc thrower {} { tailcall error "from tail" }
puts [catch {thrower} msg]
puts $msg
# the result of the tail call is the proc's result, also in expressions
proc sq {v} { tailcall expr "$v * $v" }
puts [expr {[sq 12] + 1}]
