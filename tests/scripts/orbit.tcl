# An orbit around the volume: trigonometry in braced expr, format for names and for a
# report table, the frames collected in a list.
load_data data/vortex.hdf
load_tfun data/vortex.tfn
resize_image 24 20
set nframes 6
set radius 4.0
set pi [expr {atan(1.0) * 4.0}]
set frames {}
for {set i 0} {$i < $nframes} {incr i} {
    set theta [expr {2.0 * $pi * $i / $nframes}]
    set x [expr {$radius * sin($theta)}]
    set z [expr {$radius * cos($theta)}]
    camera set_from $x 0.0 $z
    render
    set name [format "orbit_%03d.png" $i]
    save_image $name
    lappend frames $name
    puts [format "%-14s theta %6.2f deg  from %7.3f %4.1f %7.3f" \
        $name [expr {$theta * 180 / $pi}] $x 0.0 $z]
}
puts "[llength $frames] frames: first [lindex $frames 0], last [lindex $frames end]"
puts "middle: [lrange $frames [expr {$nframes / 2 - 1}] [expr {$nframes / 2}]]"
puts [join [lsort -decreasing $frames] ,]
puts "step [expr 360 / $nframes] degrees, [expr 360.0 / $nframes] exactly"
