# string is classes, toupper ranges, lsearch -index, lsort -stride
foreach c {integer double digit alpha alnum space upper lower xdigit boolean true false wordchar punct list} {
    set r {}
    foreach v {12 -3 1.5 abc ABC a1 "" " " ff yes no 0x1F  "a b"} { lappend r [string is $c $v] }
    puts "$c: $r"
}
puts [string is integer -strict ""]|[string is double -strict " "]
puts [string first ab xxabxxab 3]|[string last ab xxabxxab 5]|[string last ab xxabxxab]
puts [string range abc -1 10]|[string range abc 2 1]|[string index abc 5]|[string index abc -1]
puts [string map {abc X ab Y} abcab]|[string map {} abc]
puts [string trim "xxhixx" x]|[string trim "\t hi \n"]|[string trimleft "  a  "]|
puts [string toupper abc 1 1]
puts [string compare -nocase ABC abd]|[string compare -length 2 abc abd]|[string equal -length 2 abc abd]
puts [string repeat - 10]
puts [split "a::b::c" ::]|[split "a b  c"]|[split "x" ""]
puts [join {{a b} c} ", "]|[join {} -]|[join a]
puts [lsort -index end {{a 3} {b 1}}]|[lsearch -index 1 {{a 3} {b 1}} 1]|[lsort -stride 2 {b 1 a 2}]
