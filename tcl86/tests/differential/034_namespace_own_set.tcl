# a namespace with its own set command; qualified references do not call it
namespace eval config {
  variable data
  array set data {a 1}
  proc set {k v} { variable data; ::set data($k) $v; return "config set $k" }
  proc get {k} { return $::config::data($k) }
  proc show {} { return "a=$config::data(a) ${::config::data(a)}" }
}
puts [config::set a 5]
puts [config::get a]
puts [config::show]
namespace eval config { puts [set a 7] }
puts [config::get a]
proc e {} {
  return ${::config::nodata}
}
catch e; puts $::errorInfo
