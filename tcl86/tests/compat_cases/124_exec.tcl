# exec basics
puts [exec echo hello world]
puts [catch {exec false} m]|$m
puts [exec sh -c "echo a; echo b"]
puts [catch {exec sh -c "echo oops >&2"} m]|$m
puts [catch {exec /nonexistent/prog} m]|$m
