# lsort -index with a nested index path; lsearch -bisect
set cams {{cam1 {pos {0 0 9}}} {cam2 {pos {0 0 3}}} {cam3 {pos {0 0 6}}}}
puts [lsort -index {1 1 2} -real $cams]
puts [lsort -index {1 1 end} -real -decreasing $cams]
puts [lsort -indices -index {1 1 2} -integer $cams]
puts [catch {lsort -index {1 5} $cams} m]; puts $m
set k {0 12 24 48 96 192}
foreach p {-5 0 11 12 50 192 500} { puts "$p [lsearch -bisect -integer $k $p]" }
puts [lsearch -bisect -decreasing -integer {9 7 5 3} 6]
puts [lsearch -bisect -decreasing -integer {9 7 5 3} 10]
puts [lsearch -bisect {apple banana cherry} blueberry]
puts [lsearch -bisect -dictionary {a1 a2 a10 a20} a11]
puts [lsearch -bisect -real {0.5 1.5 2.5} 2]
puts [lsearch -bisect -index 1 -integer {{a 1} {b 5} {c 9}} 6]
puts [lsearch -bisect -inline -integer $k 50]
puts [catch {lsearch -bisect -integer {1 x 3} 2} m]; puts $m
