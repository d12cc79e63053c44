# scan with %n
puts [scan "hello world" "%s%n" w n]
puts "$w $n"
puts [scan "12 34" "%d %n%d" a n b]
puts "$a $n $b"
puts [scan "abc" "%n"]
puts [scan "  42xyz" "%d%n%s" a n r]
puts "$a $n $r"
puts [scan "3.5 go" "%f %n%s"]
puts [scan "" "%n" e]
puts $e
puts [scan "ab" "%c%n%c%n" c1 n1 c2 n2]
puts "$c1 $n1 $c2 $n2"
puts [catch {scan "a" "%*n"} m]; puts $m
puts [scan "12abc" "%d%n"]
puts [catch {scan "12abc" "%d%n" x} m]; puts $m
puts [catch {scan "12 3" "%d %d %n" x y} m]; puts $m
puts [scan "50% 7" "%d%% %d%n" p q r]; puts "$p $q $r"
puts [scan "ab" "%*c%n" k]; puts $k
