# coroutine / yield / info coroutine
proc gen {n} {
    yield [info coroutine]
    for {set i 1} {$i <= $n} {incr i} { yield [expr {$i * $i}] }
    return "end"
}
puts [coroutine squares gen 4]
set out {}
while {[set v [squares]] ne "end"} { lappend out $v }
puts $out
puts [info commands squares]
puts [catch {squares} msg]
puts $msg
puts "outside: <[info coroutine]>"
# values passed into resume come back from yield
proc summer {} {
    set total 0
    while {1} {
        set x [yield $total]
        if {$x eq ""} { return "total $total" }
        incr total $x
    }
}
coroutine sum summer
foreach v {5 10 20} { puts "sum $v -> [sum $v]" }
puts [sum]
# info level inside a coroutine, whoever resumes it
proc lv {} { while 1 { yield [info level] } }
proc resumer {} { return "[lv_c] at caller level [info level]" }
coroutine lv_c lv
puts [resumer]
puts [lv_c]
# two independent generators interleaved; locals survive across yields
proc counter {start step} {
    set n $start
    while 1 { yield $n; incr n $step }
}
coroutine c1 counter 0 1
coroutine c2 counter 100 10
set l {}
for {set i 0} {$i < 4} {incr i} { lappend l [c1] [c2] }
puts $l
# yield deep inside nested procedure calls
proc leaf {x} { return "leaf [yield "in leaf $x"]" }
proc mid {x} { return "mid([leaf $x])" }
proc top {} { return "top([mid 7])" }
puts [coroutine deepc top]
puts [deepc resumed]
puts [llength [info commands deepc]]
# a coroutine resuming another one
proc producer {} { foreach w {alpha beta gamma} { yield $w }; return {} }
proc consumer {} {
    set got {}
    while {[set w [prod]] ne ""} { lappend got [string toupper $w] }
    return $got
}
coroutine prod producer
puts [coroutine cons consumer]
# globals and upvar in a coroutine
set hits 0
proc tick {} { global hits; while 1 { incr hits; yield $hits } }
coroutine ticker tick
ticker; ticker
proc ticklocal {} { set mine 1; ticker; return "$mine $::hits" }
puts [ticklocal]
puts $hits
proc upv {} { upvar 1 shared s; set s [yield "s=$s"]; return "now $s" }
set shared old
puts [coroutine up_c upv]
puts [up_c new]
puts $shared
# apply as the coroutine command
puts [coroutine lam apply {{a} { set b [yield [expr {$a + 1}]]; return [expr {$a * $b}] }} 5]
puts [lam 3]
# errors
puts [catch {yield} msg]
puts $msg
puts [catch {coroutine onlyname} msg]
puts $msg
proc twice {} { yield 1; yield 2; yield 3 }
coroutine tw twice
puts [catch {tw a b} msg]
puts $msg
proc selfcall {} { yield; self_c }
coroutine self_c selfcall
puts [catch {self_c} msg]
puts $msg
proc failer {} { set x [yield ready]; error "failed with $x" }
coroutine fl failer
puts [catch {fl boom} msg]
puts $msg
puts [llength [info commands fl]]
puts [catch {info coroutine extra} msg]
puts $msg
# a coroutine that finishes at once; deleting a suspended one
puts [coroutine quick list a b]
puts [llength [info commands quick]]
coroutine del_me twice
rename del_me ""
puts [llength [info commands del_me]]
# re-creating a coroutine under an existing name replaces it
coroutine again counter 1 1
again; again
coroutine again counter 50 5
puts [again]
# recursion inside a coroutine, many resumes, many coroutines created and deleted
proc rec {n} { if {$n == 0} { return [yield bottom] }; return [expr {[rec [expr {$n-1}]] + 1}] }
puts [coroutine r1 rec 300]
puts [r1 5]
proc loop {} { set i 0; while 1 { incr i; yield $i } }
coroutine lp loop
for {set k 0} {$k < 20000} {incr k} { set v [lp] }
puts $v
for {set k 0} {$k < 300} {incr k} { coroutine tmp$k loop; tmp$k; rename tmp$k "" }
puts [llength [info commands tmp*]]
# deleting a suspended coroutine runs none of its catch handlers
proc catcher {} { while 1 { if {[catch {yield x} m]} { puts "caught: $m" } } }
coroutine cc catcher
rename cc ""
puts [llength [info commands cc]]
proc deep {n} { if {$n == 0} { return 0 }; return [expr {[deep [expr {$n - 1}]] + 1}] }
puts [deep 900]
# tailcall inside a coroutine
proc tcy {} { yield a; tailcall tcy2 }
proc tcy2 {} { yield b; return "c at [info level]" }
coroutine t1 tcy
puts "[t1] [t1]"
puts [llength [info commands t1]]
# a coroutine created inside another one
proc mk {} { coroutine inner loop; return [inner] }
puts [coroutine outer mk]
puts [inner]
# errors inside a coroutine reach the resumer
proc errc {} { yield; error "inside" }
coroutine ec errc
puts "[catch {ec} m] $m [llength [info commands ec]]"
# upvar links, globals and arrays of coroutine frames survive yields; levels and uplevel
proc helper {} { upvar 1 acc a; lappend a [yield "helper sees $a"]; return [llength $a] }
proc body {} {
    set acc {start}
    set n [helper]
    set n2 [helper]
    global gl
    set gl "set by coroutine"
    yield "acc=$acc n=$n n2=$n2"
    array set arr {k1 v1 k2 v2}
    yield [lsort [array names arr]]
    set arr(k3) v3
    return [lsort [array get arr]]
}
puts [coroutine b1 body]
puts [b1 one]
puts [b1 two]
puts $gl
puts [b1]
puts [b1]
proc lvl2 {} { return [list [info level] [info level 0] [info level -1]] }
proc lvlc {} { yield [lvl2]; yield [uplevel 1 {info level}]; return done }
proc wrap {} { coroutine lc lvlc }
puts [wrap]
proc wrap2 {} { return [lc] }
puts [wrap2]
puts [lc]
set ::v 1
proc upl {} { yield [uplevel #0 {set v}]; uplevel 1 {set v 2}; yield ok }
coroutine u upl
puts [u]
puts $v
# yieldto
proc gen {} {
    set got [yieldto list hello world]
    puts "gen got: $got"
    set got [yieldto string toupper abc]
    puts "gen got: $got"
    set x [yield plain]
    return "end $x"
}
puts [coroutine g gen]
puts [g a b c]
puts [g]
puts [catch {g 1 2} m]; puts $m
puts [g last]
puts [catch {yieldto list} m]; puts $m
proc r {} { yieldto return -level 0 "via return" ; return fin }
puts [coroutine rr r]
puts [rr]
# a thousand suspended coroutines do not use up the nesting limit
proc loop2 {} { set i 0; while 1 { incr i; yield [list [incr i] [info level]] } }
for {set k 0} {$k < 1000} {incr k} { coroutine many$k loop2 }
puts [many999]
puts [deep 500]
for {set k 0} {$k < 1000} {incr k} { rename many$k "" }
puts [llength [info commands many*]]
# a command that is no procedure runs at the global level, wherever the coroutine is made
set x global
proc mk {} { set x local; coroutine cev eval {set r [yield $x]; set ::evgot $r; yield "again [info level]"; return done} }
puts [mk]
puts [cev val]
puts $evgot
