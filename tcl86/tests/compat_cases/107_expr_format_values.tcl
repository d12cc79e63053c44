# expr result normalisation, operators, math functions and format conversions
set x 0x10
puts [expr {$x}]|[expr {$x + 0}]|[expr $x]
set y 010
puts [expr {$y}]|[expr {$y + 0}]
set z " 5 "
puts [expr {$z}]|[expr {$z + 1}]
set w 1e1
puts [expr {$w}]|[expr {$w * 1}]
set n -3
puts [expr -$n]|[expr {-$n}]
puts [expr {3 * "2"}]|[expr 5 == 5.0]|[expr {"abc" < "abd"}]|[expr {int(3.7)}]
puts [expr {1.0}]|[expr {1.}]|[expr {100}]|[expr {-0}]|[expr {+5}]
puts [expr {3 > 2 > 1}]|[expr {1 == 1 == 1}]
puts [expr {(1 + 2) * 3}]|[expr {1 + 2 * 3}]|[expr {10 - 2 - 3}]|[expr {2 * 3 % 4}]
puts [expr {1 < 2 ? "a" : 1 < 3 ? "b" : "c"}]
puts [expr {"a" eq "a" && "b" ne "c"}]
puts [expr {wide(1) << 40}]|[expr {1 << 63}]|[expr {-1 >> 5}]
puts [expr {0.1 * 3 == 0.3}]|[expr {abs(-0.0)}]
puts [expr {double(3)}]|[expr {int(-0.5)}]|[expr {round(0.5)}]|[expr {round(1.5)}]
puts [expr {10 / 3.0}]|[expr {2.0 / 3}]|[expr {1e-10}]|[expr {1.5e-7 * 2}]
puts [expr {123456789 * 1000000}]|[expr {1.0 * 123456789012}]
puts [expr {sin(0)}]|[expr {cos(0)}]|[expr {tan(0.5)}]|[expr {asin(1)}]|[expr {acos(0.5)}]
puts [expr {sinh(1)}]|[expr {cosh(1)}]|[expr {tanh(1)}]|[expr {log(10)}]
puts [expr {max(1, 2.5, -1)}]|[expr {min(4, 2)}]|[expr {max("3", 2)}]
puts [expr {true}]|[expr {!true}]|[expr {yes || no}]
puts [expr {1 ? "x" : "y"}]
puts [expr "1 + 1"]|[expr 1 + 1]|[expr {[expr 1 + 1] * 2}]
puts [expr {"" eq ""}]|[expr {[string length ""] == 0}]
set v 3
puts [expr {$v ** 2 ** 0}]|[expr {2 ** 0.5 * 2 ** 0.5}]
puts [format "%6.2f%%" 45.678]|[format "%-5d|" 3]|[format "%05.1f" 2.25]|[format "%x" 3735928559]
puts [format "%s" {a b}]|[format "%10.4f|" 3.14159265]|[format "%-10.2e|" 1234.5]
puts [format "%o" 8]|[format "%X" 48879]|[format "%#X" 48879]|[format "%e" 0]|[format "%g" 0]
puts [format "%g" 1e-4]|[format "%g" 123456]|[format "%g" 1234567]|[format "%G" 1.5e-20]|[format "%.3g" 3.14159]
puts [format "%.0f" 0.5]|[format "%.0f" 1.5]|[format "%.1f" 0.05]|[format "%.2f" 1.005]|[format "%d" -0]
puts [format "%5s|%-5s|%.1s" abc abc abc]|[format "%c%c" 72 105]|[format "%3d|%-3d|%03d" 7 7 7]
puts [format "%+.3f" 0]|[format "% .3f" 1]|[format "%+d" -3]|[format "%.3d" 7]|[format "%8.3e" 1]
