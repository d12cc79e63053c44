# errorInfo quotes the source text of the failing command, with its line in the body
proc inner {x} {
    set y [expr {$x * 2}]
    error "bad value $y"
}
proc middle {v} {
    # a comment line
    set r [inner $v]
    return $r
}
proc outer {a} {
    foreach i {1 2} {
        if {$i == 2} {
            middle [expr {$a + $i}]
        }
    }
}
catch {outer 3}
puts $::errorInfo
puts ---
catch {inner 7} msg opts
puts $msg
puts [dict get $opts -errorinfo]
puts ---
set x 5
catch {error "top level $x"}
puts $::errorInfo
puts ---
proc p2 {} { uplevel 1 {error "up $::tcl_version"} }
catch {p2}
puts $::errorInfo
puts ---
catch {eval {error "in eval [string length abc]"}}
puts $::errorInfo
puts ---
namespace eval ns1 {
    proc fail {n} {
        set k $n
        return [lindex {a b} x$k]
    }
}
catch {namespace eval ns1 {
    set z 1
    fail 3
}}
puts $::errorInfo
puts ---
proc nocmd {} {
    set a 1
    no_such_command $a
}
catch nocmd
puts $::errorInfo
puts ---
proc novar {} {
    set a 1
    puts "value: $undefined_var"
}
catch novar
puts $::errorInfo
puts ---
proc multi {} {
    set l [list a \
        b c]
    error "multi\
        line"
}
catch multi
puts $::errorInfo
puts ---
proc longcmd {} {
    error "this is a rather long error message that goes on and on and on, past the limit of one hundred and fifty characters that tclsh keeps in errorInfo"
}
catch longcmd
puts $::errorInfo
puts ---
set f [open errorinfo_sourced.tmp w]
puts $f "set q 1\nproc from_file {} {\n    error \"in file \$::q\"\n}\nfrom_file"
close $f
catch {source errorinfo_sourced.tmp}
puts $::errorInfo
file delete errorinfo_sourced.tmp
puts ---
proc rethrow {} {
    if {[catch {inner 1} m]} {
        error "wrapped: $m" $::errorInfo
    }
}
catch rethrow
puts $::errorInfo
