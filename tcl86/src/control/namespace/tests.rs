//! Unit tests of namespace name handling and command resolution.

use super::{normalize, tcl_qualifiers, tcl_tail};

fn run(script: &str) -> String {
    crate::run_for_test(script)
}

#[test]
fn qualifiers_and_tails_match_tclsh() {
    // Verified with tclsh 8.6.13.
    for (name, q, t) in [
        ("::a::b::c", "::a::b", "c"),
        ("a::b", "a", "b"),
        ("::a", "", "a"),
        ("::", "", ""),
        ("a:::b::c", "a:::b", "c"),
        ("::a::b::", "::a::b", ""),
        ("path", "", "path"),
    ] {
        assert_eq!(tcl_qualifiers(name), q, "{name}");
        assert_eq!(tcl_tail(name), t, "{name}");
    }
    assert_eq!(normalize("::a:::b::"), "::a::b");
    assert_eq!(normalize("::"), "::");
}

#[test]
fn commands_resolve_in_the_namespace_then_globally() {
    assert_eq!(
        run("proc h {} {return g}; namespace eval n {proc h {} {return n}; proc r {} {h}}; list [n::r] [h]"),
        "n g"
    );
    assert_eq!(
        run("namespace eval n {variable v 1; proc p {} {variable v; incr v}}; n::p; set n::v"),
        "2"
    );
    assert_eq!(run("namespace eval n {namespace current}"), "::n");
    assert_eq!(
        run("namespace delete nosuch"),
        "ERR unknown namespace \"nosuch\" in namespace delete command"
    );
}
