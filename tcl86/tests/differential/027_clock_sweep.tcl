# clock sweep: pseudo-random instants 1900-2099 in several zones: every format code, a scan round trip, clock add
set ::seed 12345
proc rnd {} { set ::seed [expr {($::seed * 1103515245 + 12345) % 2147483648}]; return [expr {$::seed / 2147483648.0}] }
set codes "%a %A %b %B %c %C %d %D %e %g %G %h %H %I %j %J %k %l %m %M %N %p %P %Q %r %R %s %S %T %u %U %V %w %W %x %X %y %Y %z %Z"
for {set i 0} {$i < 150} {incr i} {
  set t [expr {int(-2208988800 + [rnd] * (4102444800 + 2208988800))}]
  foreach z {:UTC :America/New_York :Europe/Berlin :Australia/Sydney +0545 -1130} {
    set s [clock format $t -format $codes -timezone $z]
    puts $s
    set back [clock scan [clock format $t -format "%Y-%m-%d %H:%M:%S" -timezone $z] -format "%Y-%m-%d %H:%M:%S" -timezone $z]
    if {$back != $t} { puts "roundtrip $t $z -> $back" }
    puts [clock add $t [expr {int([rnd]*40)-20}] months [expr {int([rnd]*100)-50}] days 7 hours -timezone $z]
  }
}
