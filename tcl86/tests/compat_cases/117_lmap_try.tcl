# lmap, update, try
puts [lmap x {1 2 3} {expr {$x * 2}}]
puts [lmap {a b} {1 2 3 4} {list $b $a}]
update
try { error bad } on error {m o} { puts "caught $m" } finally { puts fin }
try { set x 1 } on ok {r} { puts "ok $r" }
puts [try { expr 2 } finally { puts f2 }]
try { error x y {MY ERR} } trap {MY} {m} { puts "trapped $m" }
