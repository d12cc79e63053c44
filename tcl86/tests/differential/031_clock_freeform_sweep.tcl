# free-form clock scan sweep: formatted instants with relative items, weekdays with dates, two-digit years
set ::seed 31337
proc rnd {n} { set ::seed [expr {($::seed * 1103515245 + 12345) % 2147483648}]; return [expr {$::seed % $n}] }
set fmts {
    "%Y-%m-%d %H:%M:%S" "%Y-%m-%d" "%Y%m%d" "%Y%m%dT%H%M%S" "%Y-%m-%dT%H:%M:%S" "%m/%d/%Y" "%m/%d/%y"
    "%b %d, %Y" "%d %b %Y" "%d %B %Y %H:%M" "%a %b %d %H:%M:%S %Y" "%a, %d %b %Y %H:%M:%S GMT" "%d-%b-%Y"
    "%I:%M %p" "%H:%M:%S" "%B %d" "%d %b" "%m/%d"
}
set rels {"" " +1 day" " -3 weeks" " 2 months ago" " +5 hours" " next week" " last month" " +1 year"}
for {set i 0} {$i < 150} {incr i} {
    set t [expr {[rnd 2147483647] * 2 - 1000000000}]
    set f [lindex $fmts [rnd [llength $fmts]]]
    set s [clock format $t -format $f -gmt 1][lindex $rels [rnd [llength $rels]]]
    if {[catch {clock scan $s -base 1700000000 -gmt 1} r]} { set r "error: $r" }
    puts "[list $s] -> $r"
}
foreach s {"tomorrow" "yesterday" "today" "now" "monday" "next friday" "last sunday" "+3 fortnights" "1 week ago" "noon"
           "2024-02-29 +1 year" "2024-01-31 +1 month" "12:00 am" "12:30 pm" "23:59:59" "1 jan 2000 00:00:01"
           "Jan 1 2000" "Feb 29, 2023" "2023-11-14 10:00 EST" "2023-11-14 10:00 PDT" "2023-11-14 10:00 +0930"} {
    if {[catch {clock scan $s -base 1700000000 -gmt 1} r]} { set r "error: $r" }
    puts "[list $s] -> $r"
}
foreach s {"12/02/68" "12/02/69" "12/02/38" "12/02/39" "12/02/00" "12 Sep 2" "12 Sep 99" "Sep 12, 05" "12 Sep 0002" "12-Sep-69" "12-Sep-70" "0050-01-01"} { puts "$s [clock format [clock scan $s -gmt 1] -gmt 1 -format %Y-%m-%d]" }
