# string subcommands
set s "Hello, World"
puts [string length $s]|[string index $s 0]|[string index $s end]|[string range $s 7 end]
puts [string first o $s]|[string last o $s]|[string first xyz $s]|[string first o $s 5]
puts [string toupper $s]|[string tolower $s]|[string totitle "hELLO"]
puts [string trim "  x  "]|[string trimleft "xxabcxx" x]|[string trimright "abc\n"]|
puts [string repeat ab 3]|[string reverse abc]|[string replace abcdef 1 3 X]|[string cat a b c]
puts [string map {a 1 b 2} abcab]|[string map -nocase {A x} aAa]
puts [string match *.tiff f.tiff]|[string match {[a-c]*} dog]|[string match -nocase A* abc]|[string match a?c abc]
puts [string compare a b]|[string compare b a]|[string compare a a]|[string equal -nocase A a]
puts [string is integer 12]|[string is integer 1.5]|[string is double 1.5]|[string is digit 123]
puts [string is alpha abc]|[string is space "  "]|[string is integer ""]|[string is integer -strict ""]
puts [expr {"10" eq "10.0"}]|[expr {"10" == "10.0"}]
set x abc
append x def ghi
puts $x
puts [regexp {(\d+)-(\d+)} "range 10-20 here" all a b]|$all|$a|$b
puts [regexp -nocase {HELLO} "hello there"]|[regexp -all {o} "foo boo"]|[regexp -inline {(a)(b)} xabx]
puts [regsub -all {o} "foo boo" 0]|[regsub {(\w+) (\w+)} "hello world" {\2 \1}]|[regsub -all {l} hello {[&]}]
regsub -all {\s+} "a   b    c" " " out
puts $out
puts [scan "12 3.5 abc" "%d %f %s" i f w]|$i|$f|$w
puts [scan "ff" %x]|[scan "10,20" "%d,%d"]|[scan "A" %c]
puts [subst {a $x [string length abc] \t|}]
