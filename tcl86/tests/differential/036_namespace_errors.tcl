# namespace-related error messages, and rename into a new namespace
namespace eval ns { proc p {} {} ; variable v 1 }
foreach c {
    {variable}
    {proc q {} { variable a(1) }; q}
    {namespace children ::ns a b}
    {namespace parent ::ns x}
    {namespace exists}
    {namespace tail}
    {namespace current x}
    {namespace code}
    {namespace upvar}
    {namespace upvar nosuch a b}
    {namespace origin nosuch}
    {namespace origin}
    {namespace inscope nosuch {set x}}
    {namespace path nosuch}
    {namespace import ::nosuch::*}
    {namespace ensemble create -bogus 1}
    {namespace ensemble create -map}
    {namespace ensemble exists}
    {namespace export ::ns::p}
    {rename ::ns::p ::nons::p}
    {rename ::ns::nosuch x}
    {set ::nons::x 1}
    {namespace eval ::ns::a::b {proc ::zz::y {} {}}}
    {namespace delete ::ns::nope}
    {info body ::ns::nosuch}
    {ns::p extra}
} {
    puts "[catch $c m]: $m"
}
namespace eval ns2 {proc p {} {}}
puts [catch {rename ::ns2::p ::nons9::p} m]:$m
puts [namespace exists nons9]
puts [catch {set ::nons9::x 1} m]:$m
