# More format conversions
puts [format %g 1e-5]|[format %g 123456789]|[format %#g 1]|[format %#x 255]|[format %#o 8]
puts [format %+d 5]|[format "% d" 5]|[format %c 65]|[format %5.2s abcdef]|[format %*d 5 3]
puts [format {%2$s %1$s} a b]|[format %x -1]|[format %u -1]|[format %hd 70000]|[format %o -1]
puts [format %s 1.0]|[format %.3e 0]|[format %G 1e-10]|[format %i 0x1f]|[format %d 99999999999999999999]
puts [format %-8.3f| 3.14159]|[format %08.3f -3.14159]|[format %+.2e 12345]|[format %.10g 0.1]
puts [format %e 0.000123]|[format %g 1e100]|[format %.0e 5]|[format %5s%-5s| ab cd]
foreach bad {{%d x} {%d} {%q 1} {%f abc}} {
    catch {format {*}$bad} m
    puts $m
}
puts [format "%-*s|" 6 ab]|[format %.*f 2 3.14159]|[format %ld 12]|[format %lld 12]
puts [format %3c| 66]|[format %%]
