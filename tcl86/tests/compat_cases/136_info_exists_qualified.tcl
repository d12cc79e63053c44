puts [info exists ::env(HOME)]
set ::gx 1
proc p {} { puts [info exists ::gx][info exists ::nope][info exists gx] }
p
puts [info exists ::gx]
