# global after a renamed alias; continuation inside an eval string
set x 0
proc p {} { upvar x y; set y 5; global x; return $x }
puts [p]
eval "puts \[list a \\\n b\]"
