# file pathtype
foreach p {/ /usr/bin a/b . .. ~ ~/x ~user/x {} //server/x ./a C:/x c: \\x a\\b} {
    puts "[list $p] [file pathtype $p]"
}
puts [catch {file pathtype} m]; puts $m
puts [catch {file pathtype a b} m]; puts $m
