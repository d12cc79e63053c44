# tcl_precision formatting
foreach p {17 12 6 3 1} {
    set tcl_precision $p
    set a 0.1; set b 0.2; set c 3.0; set d 123456.789; set e 1e-5; set big 1e20
    puts "$p: [expr {$a+$b}] [expr {1/$c}] [expr {$c-1}] [expr {$big*1}] [expr {$d*1}] [expr {$e*1}] [expr {100.0*$c}] [expr {1e16*$c}]"
}
