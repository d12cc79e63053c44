# parser corner cases: array keys with commas, escapes, {*}, comments
set i 1; set j 2
set m($i,$j) 12
puts $m(1,2)|[array names m]
set str "quote\"inside"
puts $str
puts "semi;colon"
set y [expr {1 +
   2}]
puts $y
if {1} {
    # comment inside body
    puts "in body" ;# trailing
}
set lst [list a b]
puts [llength [list {*}$lst c]]
puts "bracket [string length {[x]}]"
puts [string length "a\\b"]
set n 3
puts "value: [expr {$n * 2}]items"
puts {}
puts "\$notvar"
puts "a$"
puts "${n}x"
proc p {args} { return $args }
puts [p "a b" {c d} e]
set big [string repeat x 3]
puts $big
puts [expr {"abc" in {abc def}}]
puts [info exists m(1,2)]|[info exists m(9)]
puts [lindex [list "a b" c] 0]
