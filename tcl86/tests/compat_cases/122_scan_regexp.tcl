# scan, regexp/regsub details, clock format fields
puts [scan "  42abc" "%d%s" a b]|$a|$b
puts [scan "3.14e2 x" "%e %c" f c]|$f|$c
puts [scan "0x1f" "%x"]|[scan "17" "%o"]|[scan "-5" "%u"]
puts [scan "abc" "%d"]|[scan "" "%d"]|[scan "12" "%d %d"]
puts [scan "frame_0042.tiff" "frame_%d.tiff"]
puts [scan "a=1,b=2" "a=%d,b=%d" x y]|$x|$y
puts [scan "hello world" "%5s%s"]
puts [scan "12:34:56" "%d:%d:%d"]
puts [scan "1.5 2.5" "%f %f"]|[scan "10 20" "%*d %d"]
puts [scan "abc123" {%[a-z]%d}]
puts [regexp -indices {b+} abbbc r]|$r
puts [regexp {(a)(x)?} a all g1 g2]|<$g2>
puts [regsub -all {[aeiou]} "hello world" {<&>}]
puts [regsub -all -nocase {L} "Hello" "_"]
puts [regexp -all -inline {\d+} "a1b22c333"]
puts [regexp {^\s*(\S+)\s+(\S+)} "  key   value  " -> k v]|$k|$v
puts [clock format 86399 -format "%j %a %A %b %B %y %e" -gmt 1]
