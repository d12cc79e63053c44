# clock format: every % code, -gmt, -timezone offsets and names, errors
set stamps {0 -1 -86400 951782400 1709251200 1735603200 1704067200 1700000000 -2208988800 1234567890 2147483647 4102444800}
set codes {%a %A %b %B %c %C %d %D %e %g %G %h %H %I %j %J %k %l %m %M %N %p %P %Q %r %R %s %S %T %u %U %V %w %W %x %X %y %Y %z %Z %% %+ %EE %Ey %EY %Od %OH %Om %OM %OS %Oy}
foreach c $codes {
    set row {}
    foreach t $stamps { lappend row [clock format $t -format $c -gmt 1] }
    puts "$c: $row"
}
puts [clock format 1700000000 -gmt 1]
puts [clock format 1700000000 -format "week %V of %G, day %j, %A" -gmt true]
puts [clock format 1700000000 -format "%Y-%m-%dT%H:%M:%S%z" -timezone +0530]
puts [clock format 1700000000 -format "%Y-%m-%dT%H:%M:%S %z %Z" -timezone -08:00]
puts [clock format 1700000000 -format "%H:%M %z %Z" -timezone +01]
puts [clock format 1700000000 -format "%H:%M %z %Z" -timezone :UTC]
puts [clock format 1700000000 -format "%H:%M %z %Z" -timezone UTC]
puts [clock format 1700000000 -format "%H:%M %z %Z" -timezone :GMT]
puts [clock format 1700000000 -format "literal text, no codes" -gmt 1]
puts [clock format 1700000000 -format "" -gmt 1]|
puts [clock format 1700000000 -format "%q %i trailing %" -gmt 1]
# named zones, across daylight saving changes
foreach t {1700000000 1689000000 1710054000 1710057600 1699164000 1699167600} {
    puts [clock format $t -format "%Y-%m-%d %H:%M:%S %Z %z" -timezone :America/New_York]
    puts [clock format $t -format "%Y-%m-%d %H:%M:%S %Z %z" -timezone :Europe/Berlin]
}
puts [clock format 1700000000 -format "%H:%M %Z" -timezone :Asia/Kolkata]
puts [clock format 1700000000 -format "%H:%M %Z" -timezone :Australia/Sydney]
# errors
foreach cmd {
    {clock format abc}
    {clock format}
    {clock format 0 -format}
    {clock format 0 -foo 1}
    {clock format 0 -gmt maybe}
    {clock format 0 -timezone bogus}
    {clock format 0 -timezone :No/Such_Zone}
    {clock format 0 -gmt 1 -timezone +0100}
    {clock bogus}
    {clock}
} {
    puts "[catch $cmd msg] $msg"
}
puts [string is integer [clock seconds]]
puts [expr {[clock milliseconds] / 1000 - [clock seconds] <= 1}]
# named zones beyond the last transition of the zone file (POSIX rule), up to and past 2099
foreach z {:America/New_York :Europe/Berlin :Australia/Sydney :America/Sao_Paulo :Asia/Kolkata :Europe/London :America/Los_Angeles} {
  foreach t {4102444800 4118083200 4133980800 4149619200 2240524800 2246572800 2256000000 1700000000 3000000000 2500000000} {
    lappend o [clock format $t -format "%Y-%m-%d %H:%M %Z" -timezone $z]
  }
  puts "$z: [join $o {, }]"; set o {}
}
puts [clock scan "2100-07-04 12:00" -format "%Y-%m-%d %H:%M" -timezone :America/New_York]
puts [clock add 4102444800 6 months -timezone :Europe/Berlin]
