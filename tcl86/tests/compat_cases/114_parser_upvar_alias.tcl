# parser continuations, escapes, renamed upvar aliases seen by callees
set a [list 1 \
    2 3]
puts $a ;# comment
# comment line
puts "\x41\u00e9\t|\101"
set arr(b) 5
set k b
puts $arr($k)|$arr(b)
puts [llength {a\ b c}]|[lindex {a\ b c} 0]
puts "a{b}c|[list x"y]"
set x 0
proc q {} { global x; return $x }
proc p {} { upvar x y; set y 5; return [q] }
puts [p]
puts [string length "\\n"]
puts {a\nb}
set s {$nothing}
puts $s
puts [expr {"a\tb" eq "a\tb"}]
puts "nested [list [list a b] c]"
set i 0; while {$i < 3} {incr i}; puts $i
puts [set {weird name} 3]|${weird name}
