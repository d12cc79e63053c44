# dict keys / dict values with a glob pattern
set d {apple 1 banana 2 avocado 3 cherry a*}
puts [dict keys $d]
puts [dict keys $d a*]
puts [dict keys $d {[bc]*}]
puts [dict keys $d zz*]
puts [dict values $d]
puts [dict values $d a*]
puts [dict values $d {[0-9]}]
puts [dict keys {}]
puts [dict keys {a 1 a 2}]
puts [catch {dict keys} m]; puts $m
puts [catch {dict keys $d a b} m]; puts $m
puts [catch {dict values} m]; puts $m
puts [catch {dict values $d a b} m]; puts $m
puts [catch {dict keys {a 1 b}} m]; puts $m
puts [catch {dict values {a}} m]; puts $m
