# expr corner cases
puts [expr 010]|[expr 0x10+0b11+0o17]|[expr 1<<3]|[expr -8>>1]|[expr ~5]|[expr !0]
puts [expr 3&5]|[expr 3|5]|[expr 3^5]|[expr {"abc" eq "abc"}]|[expr {1 in {1 2}}]|[expr {3 ni {1 2}}]
puts [expr 2**10]|[expr 2**3**2]|[expr -2**2]|[expr 2**-1]|[expr 2**0.5]
puts [expr {min(3,1.5,2)}]|[expr max(1,2)]|[expr fmod(7,3)]|[expr hypot(3,4)]|[expr pow(2,3)]
puts [expr exp(0)]|[expr log(1)]|[expr log10(100)]|[expr floor(2.5)]|[expr ceil(2.1)]
puts [expr entier(3.9)]|[expr wide(3.9)]|[expr isqrt(17)]|[expr bool(3)]|[expr double(1)/3]
puts [expr round(2.5)]|[expr int(-2.5)]|[expr round(-2.5)]|[expr abs(-3)]|[expr abs(-2.5)]
puts [expr {"0x10" == 16}]|[expr {"1.0" == 1}]|[expr {"" == ""}]|[expr {true && 1}]|[expr {"yes" || 0}]
puts [expr 1e17]|[expr 12345678901234567890]|[expr 9223372036854775807+1]|[expr 2**64]
puts [expr 5/0.0]|[expr -5/0.0]|[expr 1e300*1e300]|[expr 1.2345e16]|[expr 1e-4*1.5]
puts [expr 7 / 2.]|[expr .5]|[expr 1.e2]|[expr 1E3]|[expr {2 ** 62}]
puts [expr 5 > 3 ? "yes" : "no"]|[expr 0 ? 2 : 3.0]|[expr {1 ? 2 : [error boom]}]
puts [expr {0 && [error boom]}]|[expr {1 || [error boom]}]
set a(x) 4
set i x
puts [expr {$a($i) * 2}]|[expr {[llength {a b c}] + 1}]|[expr {"[string length abc]" + 1}]
foreach e {{1 / 0} {1 % 0} {"abc" + 1} {-"abc"} {1.5 % 2} {1.5 << 2} {foo(1)} {sqrt(-1)} {0/0.0} {"abc" && 1} {$nosuch + 1}} {
    catch {expr $e} m
    puts [lindex [split $m \n] 0]
}
set tcl_precision 6
puts [expr 1/3.0]
set tcl_precision 0
puts [expr 1/3.0]
puts [catch {incr x 1.5} m]$m
set y 1.5
puts [catch {incr y} m]$m
set z 5
incr z -2
puts $z
puts [incr newvar]
