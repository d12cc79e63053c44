# helper procs for 116_source_scan
set common_loaded 1
set frame_prefix "img_"
proc frame_name {i {ext tiff}} {
    global frame_prefix
    return [format "%s%04d.%s" $frame_prefix $i $ext]
}
proc deg2rad {d} {
    return [expr {$d * 3.14159265358979 / 180.0}]
}
