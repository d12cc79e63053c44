# regexp -start
puts [regexp -start 3 {a} "abcabc"]
puts [regexp -start 3 -indices {a} "abcabc" m]; puts $m
puts [regexp -start 4 {a} "abcabc"]
puts [regexp -start 2 -inline {\w+} "hello world"]
puts [regexp -start 0 {^a} "abc"]
puts [regexp -start 1 {^b} "abc"]
puts [regexp -start 1 -all {b} "bbb"]
puts [regexp -start 1 -all -inline {b} "bbbb"]
puts [regexp -start -5 {a} "abc"]
puts [regexp -start 99 {a} "abc"]
puts [regexp -start 99 {$} "abc"]
puts [regexp -start end {c} "abc"]
puts [regexp -start end-1 -inline {.*} "abcd"]
puts [regexp -start 2 {(b)(c)} "abcbc" all x y]; puts "$all $x $y"
puts [regexp -start 2 -indices {(b)(c)} "abcbc" all x y]; puts "$all $x $y"
puts [catch {regexp -start} m]; puts $m
puts [catch {regexp -start x {a} abc} m]; puts $m
