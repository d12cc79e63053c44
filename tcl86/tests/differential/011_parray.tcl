# parray
array set a {x 1 yy 22 zzz {3 4}}
parray a
parray a y*
array set e {}
parray e
set b(only) 1
parray b
proc p {} { array set loc {k1 v1 k22 v2}; parray loc }
p
proc q {} { global a; parray a x }
q
puts [catch {parray nosuch} m]; puts $m
set s 1
puts [catch {parray s} m]; puts $m
puts [catch {parray} m]; puts $m
puts [catch {parray a b c} m]; puts $m
