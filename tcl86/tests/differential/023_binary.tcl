# binary format / binary scan / binary encode|decode
proc hex {s} { binary scan $s H* h; return $h }
puts [hex [binary format a5A5a* ab cd efgh]]
puts [hex [binary format a0 abc]][hex [binary format A2 xyz]]
puts [hex [binary format b10B*h3H* 1100101101 10110 abc 12f]]
puts [hex [binary format b* 1]][hex [binary format B3 111]]
puts [hex [binary format c3sSiIwW {1 -1 300} -2 258 -3 16909060 -4 72623859790382856]]
puts [hex [binary format fd 1.5 -2.25]]
puts [hex [binary format rRqQ 1.5 1.5 0.1 0.1]]
puts [hex [binary format a3x2a1X2a1@8a1 abc d e f]]
puts [hex [binary format c* {1 2 3}]][hex [binary format s2 {1 2 3}]]
puts [hex [binary format nt 1 2]]
puts "[hex [binary format s 70000]] [hex [binary format c 0x1ff]] [hex [binary format H3 abcd]]"
puts "[hex [binary format @3]] [hex [binary format x3]] [hex [binary format a*X*a2 hello AB]]"
puts "[hex [binary format i 0xffffffff]] [catch {binary format c 1.9} m] $m"
puts [string length [binary format x10]]
foreach f {{c} {c2 1} {z 1} {x* } {c abc} {f abc} {a} {c3 {1 2}} {@ } {b3 102} {H2 zz}} {
    puts "[catch {binary format {*}$f} m] $m"
}
set data [binary format c3sS* {1 -1 200} -2 {258 65535}]
puts "[binary scan $data c3sS* a b c] $a | $b | $c"
puts "[binary scan $data cu3 a] $a"
puts "[binary scan $data su* a] $a"
foreach {fmt val} {d 3.14 f 3.14 f 0.1 d 1e100 d 100 d -0.5 R 2.0 Q 1e-5 q 123456789.125} {
    binary scan [binary format $fmt $val] $fmt x
    puts "$fmt $val -> $x"
}
puts "[binary scan "abc  \0\0" A* x] <$x>"
puts "[binary scan "abc  \0\0" a* x] [string length $x]"
puts "[binary scan "hello world" a5x1a* p q] $p|$q"
puts "[binary scan hello a10 p] [info exists p]"
puts "[binary scan hello a2X1a2@4a1 p q r] $p $q $r"
puts "[binary scan hello a2x*a1 p q] $p"
puts "[binary scan \x01\x02\x03\x04 I v] $v"
puts "[binary scan \x01\x02\x03\x04 i v] $v"
puts "[binary scan \x01\x02\x03\x04 S2 v] $v"
puts "[binary scan \xff\xff\xff\xff i v] $v"
puts "[binary scan \xff\xff\xff\xff iu v] $v"
puts "[binary scan \xff\xff\xff\xff\xff\xff\xff\xff w v] $v"
puts "[binary scan \xff\xff\xff\xff\xff\xff\xff\xff wu v] $v"
puts "[binary scan \x80\x00\x00\x00\x00\x00\x00\x00 W v] $v"
puts "[binary scan \x05 b* v] $v"
puts "[binary scan \x05 B* v] $v"
puts "[binary scan \x5a h* v] $v"
puts "[binary scan \x5a\x12 H3 v] $v"
puts "[binary scan \x5a\x12 b12 v] $v"
puts "[binary scan abc c0 v] <$v>"
puts "[binary scan abcdefg s* v] $v"
puts "[binary scan abc c5 v] [info exists v]"
puts [catch {binary scan abc z v} m]; puts $m
puts [catch {binary scan abc c} m]; puts $m
puts [catch {binary scan abc} m]; puts $m
puts "[binary scan abc c v w] $v"
# round trip of a header record
set rec [binary format a8Iuf3 "VOLUME\0\0" 4096 {1.0 0.5 0.25}]
puts "record [string length $rec] bytes"
binary scan $rec a8Iuf3 magic size spacing
puts "[string trimright $magic \0] $size $spacing"
# encode / decode
puts [binary encode hex "AB\xff"]
puts [binary decode hex 41425a]
foreach s {"" a ab abc abcd "hello world!?"} {
    set e [binary encode base64 $s]
    puts "<$e> <[binary decode base64 $e]>"
}
puts [catch {binary bogus} m]; puts $m
puts [catch {binary} m]; puts $m
puts [catch {binary decode hex 41x2} m]; puts $m
puts "[hex [binary decode hex "41 42\n43"]] [hex [binary decode hex 414]]"
puts [hex [binary decode base64 "ab!c"]]
