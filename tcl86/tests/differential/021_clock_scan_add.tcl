# clock scan (with -format and free-form) and clock add
set t0 1700000000
proc show {t} { clock format $t -format "%Y-%m-%d %H:%M:%S" -gmt 1 }
foreach {text fmt} {
    "2024-03-15 12:30:45" "%Y-%m-%d %H:%M:%S"
    "15/03/2024" "%d/%m/%Y"
    "2024-03-15T12:30:45Z" "%Y-%m-%dT%H:%M:%SZ"
    "2024-075" "%Y-%j"
    "Nov 14 2023" "%b %d %Y"
    "Friday March 15 2024" "%A %B %d %Y"
    "15-mar-2024" "%d-%b-%Y"
    "23-11-14" "%y-%m-%d"
    "12/31/99" "%m/%d/%y"
    "01/01/68" "%m/%d/%y"
    "1700000000" "%s"
    "10:13 PM" "%I:%M %p"
    "12:00" "%H:%M"
    "5" "%e"
    "2024-W11-5" "%G-W%V-%u"
    "2460263" "%J"
    "2024-03-15 10%" "%Y-%m-%d %H%%"
    " 2024-03-15 " "%Y-%m-%d"
    "2024-02-30" "%Y-%m-%d"
    "2024-13-01" "%Y-%m-%d"
    "11/14/2023 22:13:20" "%D %T"
    "2023-11-14 +0530" "%Y-%m-%d %z"
    "2024-03-15x" "%Y-%m-%d"
    "not a date" "%Y-%m-%d"
    "2024-03" "%Y-%m-%d"
    "12:61" "%H:%M"
} {
    if {[catch {clock scan $text -format $fmt -base $t0 -gmt 1} r]} {
        puts "[list $text $fmt] -> error: $r"
    } else {
        puts "[list $text $fmt] -> $r [show $r]"
    }
}
puts [clock scan "2024-03-15" -format "%Y-%m-%d" -timezone +0200]
puts [clock scan "2024-03-15 12:00" -format "%Y-%m-%d %H:%M" -timezone :America/New_York]
puts [clock scan "2024-07-15 12:00" -format "%Y-%m-%d %H:%M" -timezone :America/New_York]
# free-form
foreach s {
    "2024-03-15 12:30:45" "2024-03-15" "20240315" "20240315T123045" "2024-03-15T12:30:45"
    "03/15/2024" "11/14" "Mar 15, 2024" "15 Mar 2024" "14 Nov" "Nov 14" "15-Mar-2024"
    "Fri Mar 15 12:30:45 2024" "Tue, 14 Nov 2023 22:13:20 GMT" "2023-11-14 22:13:20 EST"
    "22:13 +0100" "12:30" "12:30:15" "3:15 pm" "10am" "10 am" "1030" "12:00 am" "12:00 pm"
    "tomorrow" "yesterday" "today" "now" "tomorrow 9:00" "+2 weeks" "2 weeks ago" "-1 day"
    "+1 day +2 hours" "1 hour" "4 days" "-4 hours" "1 year ago" "last month" "next month"
    "next week" "week" "3 fortnights" "monday" "Tuesday" "next tuesday" "last tuesday"
    "next monday" "2024-03-15 +3 days" "March 15 2024" "Mar 15 2024 12:00:00" "garbage words"
    "noon" "2023-11"
} {
    if {[catch {clock scan $s -base $t0 -gmt 1} r]} {
        puts "$s => error: $r"
    } else {
        puts "$s => $r [show $r]"
    }
}
puts [clock scan "2024-03-15 12:30:45 UTC"]
puts [clock scan "1 Jan 1970" -gmt 1]
puts [clock scan "2024-03-15 12:00:00" -timezone -0500]
# clock add
puts [clock add $t0 3 days 4 hours -gmt 1]
set jan31 [clock scan 2024-01-31 -format %Y-%m-%d -gmt 1]
foreach n {1 2 3 12 13 -1 -2 25} {
    puts "jan31 + $n months: [show [clock add $jan31 $n months -gmt 1]]"
}
puts [show [clock add 1709164800 1 year -gmt 1]]
puts [show [clock add 1709164800 -4 years -gmt 1]]
puts [show [clock add $jan31 1 month 1 day -gmt 1]]
puts [show [clock add $jan31 1 day 1 month -gmt 1]]
puts [clock add $t0 1 week 2 minutes 5 seconds -gmt 1]
puts [clock add $t0 1 hours 1 minute 1 second 1 weeks -gmt true]
puts [clock add $t0 -1 months -gmt 1]
puts [clock add $t0 1 day -timezone +0100]
puts [clock add $t0]
puts [clock add 1710000000 1 day -timezone :America/New_York]
puts [clock add 1710000000 24 hours -timezone :America/New_York]
foreach cmd {
    {clock add $t0 3 fortnights}
    {clock add $t0 3}
    {clock add $t0 x days}
    {clock add abc 1 day}
    {clock scan}
    {clock scan 2024 -bogus 1}
    {clock scan 2024-01-01 -base xyz}
} {
    puts "[catch $cmd msg] $msg"
}
