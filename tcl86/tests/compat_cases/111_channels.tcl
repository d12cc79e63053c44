# channel reads, eof, stdin, puts forms
set f [open data/in111.dat]
puts [read $f 5]|[eof $f]
puts [gets $f]|[eof $f]
puts [gets $f x]|$x|[eof $f]
puts [gets $f x]|$x|[eof $f]
puts [gets $f x]|$x|[eof $f]
close $f
while {[gets stdin line] >= 0} { puts "stdin: $line" }
puts [eof stdin]
puts -nonewline "no newline"
puts ""
puts stdout "to stdout"
puts stderr "to stderr"
set f [open data/out111.tmp w]
puts -nonewline $f "abc"
close $f
set f [open data/out111.tmp r]
puts [read -nonewline $f]
close $f
puts [catch {puts nosuchchan hi} m]$m
puts [catch {close nosuch} m]$m
puts [catch {open /nonexistent/x w} m]$m
file delete data/out111.tmp
