# tell / seek on file channels (text and binary), errors
set fn 024_tell_seek.tmp
set f [open $fn w]
puts "tell new: [tell $f]"
puts $f "line one"
puts $f "second line"
puts -nonewline $f "tail"
puts "tell after writes: [tell $f]"
seek $f 5
puts -nonewline $f "ONE"
seek $f 0 end
puts $f "!"
puts "tell at end: [tell $f]"
close $f
set f [open $fn r]
puts "tell start: [tell $f]"
gets $f l1
puts "$l1 -> [tell $f]"
seek $f 4 current
puts "[gets $f] -> [tell $f]"
seek $f -6 end
puts "<[read $f]> eof [eof $f] tell [tell $f]"
seek $f 0
puts "eof after seek [eof $f]; [read $f 4] [tell $f]"
puts [catch {seek $f 0 middle} m]; puts $m
puts [catch {seek $f -1} m]; puts $m
puts [catch {seek $f abc} m]; puts $m
puts [catch {tell nosuch} m]; puts $m
puts [catch {seek nosuch 0} m]; puts $m
puts [catch {tell} m]; puts $m
puts [catch {seek $f} m]; puts $m
close $f
# utf-8 text: offsets count bytes
set f [open $fn w]
puts $f "é360°"
close $f
set f [open $fn r]
puts "[read $f 2] at [tell $f]"
seek $f 2
puts "[read -nonewline $f] [tell $f]"
close $f
# binary files
set f [open $fn w]
fconfigure $f -translation binary
puts -nonewline $f [binary format cSIa4d 200 65535 3000000000 abcd 2.5]
puts "binary tell [tell $f]"
close $f
puts "size [file size $fn]"
set f [open $fn r]
fconfigure $f -translation binary
set data [read $f]
puts "read [string length $data] bytes, tell [tell $f]"
binary scan $data cuSIua4d a b c d e
puts "$a $b $c $d $e"
seek $f 3
binary scan [read $f 4] Iu v
puts "at 3: $v"
seek $f -8 end
binary scan [read $f 8] d v
puts "last: $v [eof $f]"
close $f
file delete $fn
# binary output on stdout
fconfigure stdout -translation binary
puts [binary format a3c "ab\xe9" 65]
