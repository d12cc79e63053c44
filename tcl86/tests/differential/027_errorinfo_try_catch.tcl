# errorInfo and -errorline in catch and try options
proc f {x} { error "bad $x" }
try { f 1 } on error {m o} {
    puts [dict get $o -errorinfo]
    puts "[dict get $o -errorcode] [dict get $o -errorline] [dict get $o -level]"
}
puts $::errorInfo
try {
    set q 1
    set q [f 2]
} trap NONE {m o} { puts [dict get $o -errorinfo]; puts [dict get $o -errorline] }
catch {error a b c} m o
puts "[dict get $o -errorinfo] [dict get $o -errorcode] [dict get $o -errorline]"
catch {

  error x} m o
puts [dict get $o -errorinfo]
puts [dict get $o -errorline]
puts [catch {try { error inner } finally { set done 1 }} m]
puts $::errorInfo
try { expr {1 + 1} } on ok {r o} { puts "$r [dict get $o -code] [dict get $o -level]" }
catch {try { error inner } on break {} {}}; puts $::errorInfo
catch {try { error inner2 } trap {FOO} {} {} finally {}}; puts $::errorInfo
# catch into qualified variables
namespace eval r {}
catch {error boom} ::r::msg ::r::opts
puts "$::r::msg [dict get $r::opts -code]"
proc p {} { catch {expr {1/0}} ::r::m2; return $::r::m2 }
puts [p]
