# A time series read from a frame list: split, lsearch, lsort -dictionary, lreplace,
# linsert, foreach over pairs, scan of frame numbers, string map for output names.
set listing "series_003.hdf,series_001.hdf,series_000.hdf,series_002.hdf"
set files [lsort -dictionary [split $listing ,]]
puts "files: $files"
puts "index of series_002: [lsearch $files series_002.hdf]"
puts "glob match: [lsearch -all -glob $files *_00\[12\]*]"
load_data data/[lindex $files 0]
load_tfun data/vortex.tfn
resize_image 12 12
set angles {0 15 30 45}
foreach file $files angle $angles {
    if {[scan $file "series_%d.hdf" t] != 1} { error "bad name $file" }
    if {$t > 0} { replace_data 1 data/$file }
    orient $angle 0 1 0
    render
    set out [string map {series_ ts_ .hdf .png} $file]
    save_image $out
    puts [format "t=%d angle=%2d -> %s" $t $angle $out]
}
set pairs {}
foreach {a b} [lrange $files 0 end] { lappend pairs "$a+$b" }
puts "pairs: [join $pairs {; }]"
puts "without the first: [lreplace $files 0 0]"
puts "with a marker: [linsert $files 2 MARK]"
puts "reversed: [lreverse $files]"
puts "sorted by number: [lsort -integer -decreasing [lmap f $files {scan $f series_%d.hdf}]]"
puts "concat: [concat {a b} {c {d e}}] llength [llength [concat {a b} {c {d e}}]]"
puts "nested: [lindex {{1 2} {3 {4 5}}} 1 1 0] end-1: [lindex $files end-1]"
