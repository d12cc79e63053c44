# a syntax error late in the file: earlier commands still run; regex compile messages
puts [catch {regexp {(a} x} m]$m
puts [catch {regexp {a)} x} m]$m
puts [catch {regexp {[a} x} m]$m
puts [catch {regexp {a{2} x} m]$m
puts [catch {regexp {a\} x} m]$m
