# glob -tails (fixtures in data/globdir)
puts [lsort [glob -tails -directory data/globdir *.txt]]
puts [lsort [glob -tails -directory data/globdir *]]
puts [lsort [glob -tails -directory data/globdir -types d *]]
puts [lsort [glob -tails -directory data/globdir sub/*]]
puts [lsort [glob -tails -path data/globdir/ *.txt]]
puts [lsort [glob -tails -path data/globdir/a *]]
puts [lsort [glob -nocomplain -tails -directory data/globdir *.none]]
puts [catch {glob -tails *.txt} m]; puts $m
puts [catch {glob -tails -directory data/globdir *.none} m]; puts $m
puts [lsort [glob -directory data/globdir *.txt]]
puts [lsort [glob -path data/globdir/a *]]
puts [lsort [glob -tails -directory data/globdir/ *.dat]]
puts [catch {glob -directory data -path data/x *} m]; puts $m
