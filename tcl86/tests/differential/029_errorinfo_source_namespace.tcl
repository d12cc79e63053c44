# errorInfo through source, namespace eval and uplevel together
set f [open ei_lib.tmp w]
puts $f {namespace eval ::lib {
    variable limit 3
    proc check {n} {
        variable limit
        if {$n > $limit} {
            error "too big: $n > $limit"
        }
        return ok
    }
}
proc ::lib::run {n} {
    uplevel 1 [list ::lib::check $n]
}
}
close $f
source ei_lib.tmp
puts [lib::run 2]
catch {lib::run 5}
puts $::errorInfo
puts ---
set f [open ei_bad.tmp w]
puts $f "set a 1\nnamespace eval ::bad {\n    set b 2\n    lib::check 10\n}\nset c 3"
close $f
catch {source ei_bad.tmp}
puts $::errorInfo
puts [info exists c]
file delete ei_lib.tmp ei_bad.tmp
puts ---
proc level1 {} { level2 }
proc level2 {} {
    namespace eval ::lib {
        check 99
    }
}
catch level1
puts $::errorInfo
