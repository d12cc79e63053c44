# errorInfo: continuation lines, -errorinfo, uplevel bodies, {*}, expr errors (logged as Tcl's bytecode logs them)
catch {set x "a[error inner]b"}; puts $::errorInfo; puts ---
proc p1 {} {
    set a [list 1 \
       2 3]
    set b [llength $a]
    error "after continuation $b"
}
catch p1; puts $::errorInfo; puts ---
proc p2 {} { error "custom" "my info here" }
catch p2; puts $::errorInfo; puts ---
proc p3 {} { return -code error -errorinfo "ret info" "msg3" }
proc p3b {} { p3 }
catch p3b; puts $::errorInfo; puts ---
proc p5 {} {
    uplevel 1 {
        set q 1
        error "uplevel line $q"
    }
}
catch p5; puts $::errorInfo; puts ---
proc p6 {} { expr {1 + "abc"} }
catch p6; puts $::errorInfo; puts ---
proc p7 {} { set l {a b}; lindex $l 5 6 }
catch p7; puts $::errorInfo; puts ---
proc p8 {args} { p8b {*}$args }
proc p8b {a} { error "p8b $a" }
catch {p8 1}; puts $::errorInfo; puts ---
catch {p8 1 2}; puts $::errorInfo; puts ---
foreach e {{1/0} {1 + "abc"} {1 +} {nosuch(1)} {$nov + 1} {sqrt(-1)} {"a" < } {int("x")}} {
  proc pe {} "expr {$e}"
  catch pe; puts [lrange [split $::errorInfo \n] 0 2]
}
proc pi {} { if {1/0} { return } }
catch pi; puts [lrange [split $::errorInfo \n] 0 2]
proc pw {} { while {"x" > 1 + "y"} { return } }
catch pw; puts [lrange [split $::errorInfo \n] 0 2]
catch {expr {1/0}}; puts [lrange [split $::errorInfo \n] 0 2]
set zz abc
catch {incr zz}; puts [lrange [split $::errorInfo \n] 0 2]
catch {dict get {a 1} b}; puts $::errorInfo
proc pd {} {
  set d {a 1}
  dict get $d zz
}
catch pd; puts $::errorInfo
namespace eval ic {}
catch {namespace inscope ::ic {error boom}}; puts $::errorInfo
catch {namespace inscope ::ic {error} boom2}; puts $::errorInfo
array set arr {a 1}
proc p {} {
  global arr
  puts "x $arr(zz)"
}
catch p; puts $::errorInfo
proc q {} {
  global arr
  set y $arr
}
catch q; puts $::errorInfo
catch {puts [format %s $undefined_top]}; puts $::errorInfo
namespace eval ns {}
proc p {} {
  set a 1
  puts "value $ns::nosuch"
}
catch p; puts $::errorInfo
catch {puts $::nosuch_global}; puts $::errorInfo
proc r {} {
  return [expr {$::ns::nope + 1}]
}
catch r; puts $::errorInfo
