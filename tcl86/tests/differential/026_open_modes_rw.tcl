# open access modes (b suffix, POSIX flag lists), read-write channels with seek/tell/eof
set fn 026_open_modes.tmp
set f [open $fn w]; puts -nonewline $f "abcdef\nline2\nline3"; close $f
foreach m {r rb {RDONLY BINARY} r+ a a+} {
    set f [open $fn $m]
    puts "$m: [fconfigure $f -translation] [fconfigure $f -encoding]"
    close $f
}
foreach m {rw x {RDONLY FOO} {CREAT} ab+} {
    set code [catch {open $fn $m} msg]
    if {$code == 0} { close $msg }
    puts "$m: $code $msg"
}
# r+: read, overwrite in place, read back
set f [open $fn r+]
puts "gets: [gets $f] tell [tell $f]"
seek $f 2 current
puts -nonewline $f "XY"
seek $f 0
puts "all: [string map {\n |} [read $f]] eof [eof $f]"
seek $f -5 end
puts "eof after seek: [eof $f] [gets $f] [eof $f]"
puts "at end: [gets $f line] <$line> [eof $f]"
close $f
# w+: truncate, write, read back
set f [open $fn w+]
puts $f "first"
puts $f "second"
seek $f 0
puts "[gets $f]/[gets $f]/[gets $f]/[eof $f] tell [tell $f]"
close $f
# a+: writes go to the end, reads from where seek puts them
set f [open $fn a+]
puts -nonewline $f "third"
seek $f 6
puts "[read $f 6] then [read $f]"
close $f
puts [file size $fn]
# binary read-write
set f [open $fn {RDWR CREAT TRUNC BINARY}]
puts -nonewline $f [binary format Iu2 {1 4294967295}]
seek $f 4
binary scan [read $f 4] Iu v
puts "binary rw: $v [tell $f] [fconfigure $f -translation]"
seek $f 0
puts -nonewline $f [binary format I 7]
seek $f 0
binary scan [read $f] I2 both
puts $both
close $f
# utf-8 text: characters, not bytes, in read counts
set f [open $fn w+]
puts -nonewline $f "é°x"
seek $f 0
puts "[read $f 2] [tell $f] [read $f 1]"
close $f
# reading a write-only channel
set f [open $fn w]
puts "[catch {gets $f} msg] $msg"
close $f
file delete $fn
