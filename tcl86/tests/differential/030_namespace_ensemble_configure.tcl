# namespace ensemble configure
namespace eval en {
    namespace export one two
    proc one {} { return 1 }
    proc two {} { return 2 }
    proc three {} { return 3 }
    namespace ensemble create
}
puts [namespace ensemble configure en]
puts [namespace ensemble configure en -namespace]
puts [en o]
namespace ensemble configure en -prefixes 0
puts [catch {en o} m]; puts $m
namespace ensemble configure en -subcommands {one three}
puts [en three]
puts [catch {en two} m]; puts $m
namespace ensemble configure en -map {uno ::en::one tres en::three} -subcommands {}
puts [en uno][en tres]
puts [namespace ensemble configure en -map]
puts [catch {namespace ensemble configure nosuch} m]; puts $m
puts [catch {namespace ensemble configure en -bogus} m]; puts $m
puts [catch {namespace ensemble configure en -namespace ::x} m]; puts $m
namespace eval en { namespace ensemble configure ::en -map {eins one} }
puts [en eins]
puts [namespace ensemble configure en -map]
namespace eval e { namespace export a; proc a {x} { return [info level 0] }; namespace ensemble create }
puts [e a 1]
puts [catch {e a} m]; puts $m
namespace eval e { proc b {} { return [info level 0] }; namespace export b }
puts [e b]
namespace eval e { puts [b] }
puts [e::b]
catch {e a}; puts $::errorInfo
# nested ensembles
namespace eval na {
  namespace eval b { namespace export x; proc x {} {return x}; namespace ensemble create }
  namespace export b y
  proc y {args} { return "y $args" }
  namespace ensemble create
}
puts [na b x]
puts [na y 1 2]
puts [catch {na b z} m]; puts $m
puts [namespace ensemble exists na::b]
namespace eval c { namespace import ::na::y }
puts [c::y 3]
puts [info commands ::na::*]
