# integers beyond 64 and 128 bits: expr arithmetic, comparisons, incr, printing
puts [expr {2**200}]
puts "[expr {2**64}] [expr {2**127}] [expr {2**128}] [expr {-2**128}]"
proc fact {n} { set r 1; for {set i 2} {$i <= $n} {incr i} { set r [expr {$r * $i}] }; return $r }
foreach n {20 21 25 30 50 100} { puts "$n! = [fact $n]" }
puts "digits of 100!: [string length [fact 100]]"
puts "digits of 2**1000: [string length [expr {2**1000}]]"
proc fib {n} { set a 0; set b 1; for {set i 0} {$i < $n} {incr i} { set t [expr {$a + $b}]; set a $b; set b $t }; return $a }
puts "fib(200) = [fib 200]"
set big [expr {2**100}]
puts [expr {$big + 1}]
puts [expr {$big - 1}]
puts [expr {$big * $big}]
puts [expr {$big / 3}]
puts [expr {$big % 7}]
puts [expr {-$big / 3}]
puts [expr {-$big % 3}]
puts [expr {$big / -7}]
puts [expr {$big % -7}]
puts [expr {(2**200) / (2**190)}]
puts [expr {(2**200) % (2**64 + 13)}]
puts [expr {(2**200) - (2**200) + 5}]
puts [expr {170141183460469231731687303715884105727 + 1}]
puts [expr {-170141183460469231731687303715884105728 - 1}]
puts [expr {18446744073709551615 * 18446744073709551615}]
# comparisons
puts "[expr {(2**200) > (2**199)}] [expr {(2**200) < 0}] [expr {(2**200) == 2**200}] [expr {-(2**200) < -(2**199)}]"
puts "[expr {(2**200) != (2**200 + 1)}] [expr {(2**130) > 1e39}] [expr {(2**130) < 1e40}]"
puts [expr {[fact 30] == 265252859812191058636308480000000}]
# mixed with doubles
puts [expr {double(2**70)}]
puts [expr {2**70 + 0.5}]
puts [expr {(2**200) * 1.0}]
puts [expr {(2**100) / 2.0}]
# shifts and bits
puts "[expr {1 << 100}] [expr {(1 << 100) >> 98}] [expr {-(1 << 100) >> 99}] [expr {(2**200) >> 300}]"
puts "[expr {(2**100 + 255) & 0xff}] [expr {(2**100) | 1}] [expr {(2**100) ^ (2**100 + 6)}]"
puts [expr {0x10000000000000000000000000000000000}]
puts "[expr {abs(-(2**80))}] [expr {abs(-5)}]"
puts [expr {-(2**200)}]
puts [expr {(-2)**129}]
puts "[expr {1**100000}] [expr {(-1)**100001}] [expr {0**5}] [expr {2**-1}]"
# incr on big values
set x 123456789012345678901234567890123456789012345
incr x
puts $x
incr x -123456789012345678901234567890123456789012346
puts $x
set y 170141183460469231731687303715884105727
incr y
puts $y
incr y 100000000000000000000000000000000000000000
puts $y
# big values as strings
set s [expr {3**100}]
puts "$s [string length $s] [string index $s 0]"
puts [format %s [expr {7**50}]]
puts "[catch {expr {1 / (2**200 - 2**200)}} msg] $msg"
puts "[expr {1e400 > 2**2000}] [expr {2**2000 == 2**2000.0}] [expr {-(2**2000) < -1e300}] [expr {2**70 > 1.5}]"
puts "[expr {170141183460469231731687303715884105728}] [expr {int(2**70)}] [expr {max(2**70, 3)}] [expr {isqrt(2**100)}]"
puts [expr {(2**64) eq "18446744073709551616"}]
# string is integer/wide/entier ranges and bignums in other commands
foreach v {2147483647 2147483648 -2147483649 4294967295 4294967296 9223372036854775807 9223372036854775808 18446744073709551615 0xffffffff 0x100000000} { puts "$v [string is integer $v] [string is wide $v] [string is entier $v]" }
puts "[string is integer -4294967295] [string is integer -4294967296] [string is wide -18446744073709551615] [string is wide -18446744073709551616] [string is entier [expr 2**300]] [string is double [expr 2**300]] [string is integer " 12 "] [string is entier 0x[string repeat f 40]]"
set b [expr {2**70}]
puts "[string is integer $b] [string is wide $b] [string is entier $b] [string is double $b]"
puts [format %s $b]
puts [expr {$b eq 1180591620717411303424}]
puts [lsort -decreasing [list $b 3 [expr {2**69}]]]
puts [expr {max($b, 2**71)}]
puts [expr {!$b}]
puts [expr {$b ? "yes" : "no"}]
puts [expr {$b && 1}]
# int/wide/entier/round/double on bignums and huge doubles
puts "[expr {entier(1e50)}] [expr {round(1e50)}] [expr {int(1e50)}] [expr {wide(1e50)}] [expr {entier(-1.5e40)}] [expr {round(2.5e38)}] [expr {entier(2**200)}] [expr {round(2**200)}] [expr {double(2**1100)}] [expr {int(2**70+5)}] [expr {wide(-(2**70)-3)}]"
# format conversions of bignums
set b [expr {2**70+5}]; foreach f {%d %x %lld %llx %ld %5d %o %u %e %f %g} { puts "$f [catch {format $f $b} m] $m" }; puts [format %d 170141183460469231731687303715884105728]
puts [format "%d %x %ld" 170141183460469231731687303715884105728 [expr {2**200+17}] [expr {-(2**150)-1}]]
