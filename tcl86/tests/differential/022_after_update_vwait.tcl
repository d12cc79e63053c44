# after / update / vwait: ordering, cancel, info, errors
set log {}
set a [after 200 {lappend log slow}]
set b [after idle {lappend log idle-1}]
set c [after 0 lappend log timer-0]
set d [after 0 {lappend log cancelled}]
after idle [list lappend log idle-2]
puts "ids differ: [expr {[llength [lsort -unique [list $a $b $c $d]]] == 4}]"
puts "pending [llength [after info]]"
puts [after info $b]
puts [lindex [after info $a] 1]
after cancel $d
after cancel {lappend log idle-2}
after cancel no-such-script
puts "pending [llength [after info]] log <$log>"
update idletasks
puts "after idletasks: $log"
update
puts "after update: $log"
puts "pending [llength [after info]]"
after cancel $a
puts "pending [llength [after info]]"
# timers fire in due order, ties in creation order; callbacks run at global level
set order {}
after 30 {lappend order t30}
after 10 {lappend order t10a}
after 10 {lappend order t10b}
after 0 {lappend order t0}
proc sched {} { set local 1; after 0 {lappend order from-proc-[info level]} }
sched
after 60 {set finished 1}
vwait finished
puts $order
# callbacks scheduling callbacks
proc chain {n} {
    global chain
    lappend chain $n
    if {$n < 4} { after 0 [list chain [expr {$n + 1}]] }
}
set chain {}
after 0 chain 1
update
puts "chain: $chain"
after idle {lappend nested outer; after idle {lappend nested inner}}
update
puts "nested: $nested"
# vwait on an array element's array and with an already-existing variable
set flag 0
after 10 {set flag 1}
vwait flag
puts "flag $flag"
after 5 {set arr(x) 1}
vwait arr
puts [array get arr]
# an error in a callback does not stop the loop
set after_err {}
after 0 {error "callback failed"}
after 0 {lappend after_err ran}
update
puts "after error: $after_err"
# after ms with no script sleeps
set t [clock milliseconds]
after 30
puts [expr {[clock milliseconds] - $t >= 25}]
# errors
foreach cmd {
    {after}
    {after bogus}
    {after cancel}
    {after idle}
    {after info foo}
    {after info after#999999}
    {update bogus}
    {update idletasks extra}
    {vwait}
} {
    puts "[catch $cmd msg] $msg"
}
puts [llength [after info]]
