# clock scan -format sweep: instants formatted with many formats and zones, scanned back; partial dates take the rest from -base as Tcl does
set ::seed 777
proc rnd {n} { set ::seed [expr {($::seed * 1103515245 + 12345) % 2147483648}]; return [expr {$::seed % $n}] }
set fmts {
    "%Y-%m-%d %H:%M:%S" "%d/%m/%Y" "%m/%d/%y %I:%M %p" "%b %d %Y" "%A %B %e %Y %T" "%Y%m%dT%H%M%S"
    "%Y-%j" "%G-W%V-%u" "%s" "%J" "%D %R" "%a, %d %b %Y %H:%M:%S %z" "%y%m%d" "%e-%h-%Y %k:%M"
    "%Y-%m-%d %l:%M:%S %P" "%H:%M" "%Y %b" "%B %Y %d"
}
for {set i 0} {$i < 150} {incr i} {
    set t [expr {-2208988800 + [rnd 2147483647] * 3}]
    set f [lindex $fmts [rnd [llength $fmts]]]
    set z [lindex {:UTC :America/New_York +0330 :Asia/Tokyo} [rnd 4]]
    set s [clock format $t -format $f -timezone $z]
    if {[catch {clock scan $s -format $f -timezone $z -base 1700000000} r]} { set r "error: $r" }
    puts "[list $f $z $s] -> $r"
}
foreach d {Mon Tue Wed Sun Sat} { puts "$d [clock format [clock scan $d -format %a -base 1700000000 -gmt 1] -gmt 1]" }
puts [clock format [clock scan "3" -format %u -base 1700000000 -gmt 1] -gmt 1]
puts [clock format [clock scan "10 3" -format "%V %u" -base 1700000000 -gmt 1] -gmt 1]
puts [clock format [clock scan "100" -format "%j" -base 1700000000 -gmt 1] -gmt 1]
puts [clock format [clock scan "12 25" -format "%m %d" -base 1700000000 -gmt 1] -gmt 1]
puts [clock format [clock scan "12" -format "%m" -base 1700000000 -gmt 1] -gmt 1]
puts [clock format [clock scan "2020 12" -format "%Y %d" -base 1700000000 -gmt 1] -gmt 1]
puts [clock format [clock scan "20 12" -format "%C %d" -base 1700000000 -gmt 1] -gmt 1]
puts [clock format [clock scan "Mon 2020-03-04" -format "%a %Y-%m-%d" -base 1700000000 -gmt 1] -gmt 1]
puts [clock format [clock scan "10:30 Fri" -format "%H:%M %a" -base 1700000000 -gmt 1] -gmt 1]
