# lsearch -subindices
set l {{a 1} {b 2} {c 3} {b 4}}
puts [lsearch -index 0 -subindices $l b]
puts [lsearch -index 0 -subindices -all $l b]
puts [lsearch -index 1 -subindices -all -inline $l {[24]}]
puts [lsearch -index 0 -subindices -inline $l c]
puts [lsearch -index 0 -subindices $l z]
puts [lsearch -index 0 -subindices -all $l z]
set m {{x {p q}} {y {r s}}}
puts [lsearch -index {1 0} -subindices $m r]
puts [lsearch -index {1 0} -subindices -all $m *]
puts [lsearch -index end -subindices -exact $l 3]
puts [catch {lsearch -subindices $l b} m]; puts $m
