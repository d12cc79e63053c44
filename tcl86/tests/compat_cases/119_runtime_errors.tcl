# runtime error messages
set a(1) 1
set s 5
foreach cmd {
    {lrange {a b} x 1} {lindex {a b} 1.5} {string range abc a 1} {lsort -integer {1 x}} {lsort -real {1 x}}
    {incr s 1.0} {set s2 abc; incr s2} {expr {$a + 1}} {set a} {set a(2)} {set s(1) x} {set a 5} {array set s {x 1}}
    {expr {sqrt("x")}} {expr {1 / 0.0}} {expr {0 % 0}} {expr {int("a")}} {expr {2 ** -1.5}} {expr {-1 ** 0.5}}
    {format %d ""} {format %f ""} {format "%d %d" 1} {lrepeat -1 a} {string repeat a x} {split}
    {foreach {} {1 2} {}} {proc} {error} {open nosuch.txt} {source nosuch.tcl}
    {unknown_command_xyz} {after x} {scan abc %d} {scan 12 %d%d} {switch -foo a {a b}} {switch a {a}}
    {return -level -1} {info body nosuch} {info args nosuch} {info level 5} {uplevel 5 {set x}} {upvar 5 a b}
    {string index abc end+1} {lreplace {a b c} 5 6 x} {lset nosuch 0 x} {set l {a b}; lset l 5 x}
} {
    set r [catch $cmd m]
    puts "$cmd => $r $m"
}
