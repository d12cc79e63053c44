# wrong # args and other error messages
foreach cmd {
    {set} {set a b c} {puts} {puts a b c d} {format} {expr} {if} {if 1} {while 1} {for 1 2 3} {foreach x} {incr}
    {llength} {lindex} {lrange a} {lappend} {linsert a} {lreplace a 1} {lsort} {lsearch a} {join} {split}
    {string} {string length} {string index a} {string range a 1} {string foo} {concat} {list}
    {append} {array} {array set a} {unset nosuch} {proc a} {return -code bad} {error} {catch} {eval}
    {upvar} {uplevel} {info} {info foo} {switch} {switch a} {file} {file foo a} {open} {close} {gets} {read}
    {regexp} {regsub a} {scan} {clock} {source} {exit a b} {lassign} {lrepeat} {lreverse} {string repeat a}
    {string is} {string is foo a} {file tail} {glob} {incr a b c} {expr 1 +} {lindex {a b} x} {string index abc x}
    {set x(1) 1; set x} {array get} {dict} {subst} {rename} {rename nosuch x} {lsort -foo {a}} {after}
} {
    catch $cmd m
    puts "$cmd => $m"
}
