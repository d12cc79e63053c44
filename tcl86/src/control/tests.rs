//! Unit tests of the control commands, checked against tclsh 8.6.13.

fn run(script: &str) -> String {
    crate::run_for_test(script)
}

#[test]
fn procs_and_scopes_match_tclsh() {
    // Verified with tclsh 8.6.13.
    assert_eq!(
        run("proc f {a {b 2} args} {}; f"),
        "ERR wrong # args: should be \"f a ?b? ?arg ...?\""
    );
    assert_eq!(
        run("proc inner {} {return -code return x}; proc outer {} {inner; return y}; outer"),
        "x"
    );
    assert_eq!(run("proc f {} {uplevel 1 {set v 42}}; f; set v"), "42");
    assert_eq!(run("proc f {n} {upvar $n x; set x 7}; f q; set q"), "7");
    assert_eq!(
        run("set x 0; proc q {} {global x; return $x}; proc p {} {upvar x y; set y 5; q}; p"),
        "5"
    );
    assert_eq!(run("proc n2 {a b} {}; catch {n2 1}; info level"), "0");
    assert_eq!(run("catch {error boom} m o; dict get $o -code"), "1");
    assert_eq!(
        run("switch -glob -- a.tif {*.tiff - *.tif {set r tiff} default {set r x}}"),
        "tiff"
    );
    assert_eq!(
        run("set s {}; foreach {a b} {1 2 3} {append s <$a$b>}; set s"),
        "<12><3>"
    );
}

/// `time` reports microseconds as tclsh 8.6 does: a whole number for one iteration
/// (`10133 microseconds per iteration` for `time {after 10}`), 0 for none, a real
/// mean for more; errors and usage as Tcl's.
#[test]
fn time_reports_microseconds_per_iteration() {
    let one = run("time {after 10}");
    let words: Vec<&str> = one.split(' ').collect();
    assert_eq!(words[1..], ["microseconds", "per", "iteration"], "{one}");
    let us: u64 = words[0].parse().expect(&one);
    assert!((10_000..5_000_000).contains(&us), "{one}");
    assert_eq!(run("time {set a 1} 0"), "0 microseconds per iteration");
    assert_eq!(run("time {set a 1} -5"), "0 microseconds per iteration");
    let many = run("set n 0; time {incr n} 100");
    let mean: f64 = many.split(' ').next().unwrap().parse().expect(&many);
    assert!(mean > 0.0 && mean < 1e6, "{many}");
    assert!(many.ends_with(" microseconds per iteration"), "{many}");
    assert_eq!(run("set n 0; time {incr n} 7; set n"), "7");
    assert_eq!(run("time {set a 1} 100; llength [time {set a 1} 3]"), "4");
    assert_eq!(run("time {error boom} 3"), "ERR boom");
    assert_eq!(
        run("time"),
        "ERR wrong # args: should be \"time command ?count?\""
    );
    assert_eq!(run("time {} x"), "ERR expected integer but got \"x\"");
}

/// The `dict` subcommands beyond molt's, as tclsh 8.6.13 answers them (the
/// differential cases in `tests/differential/` compare many more with a real tclsh).
#[test]
fn dict_scripted_subcommands_match_tclsh() {
    assert_eq!(
        run("dict keys {apple 1 banana 2 avocado 3} a*"),
        "apple avocado"
    );
    assert_eq!(run("dict values {a 1 b 22 c 3} ?"), "1 3");
    assert_eq!(run("dict merge {a 1 a 2}"), "a 1 a 2");
    assert_eq!(run("dict merge {a 1 b 2} {b 3 c 4}"), "a 1 b 3 c 4");
    assert_eq!(run("dict filter {ab 1 b 2 ac 3} key a*"), "ab 1 ac 3");
    assert_eq!(
        run("dict filter {a 1 b 22} script {k v} {expr {$v > 5}}"),
        "b 22"
    );
    assert_eq!(
        run("dict filter {a 1} bogus"),
        "ERR bad filterType \"bogus\": must be key, script, or value"
    );
    assert_eq!(run("dict map {k v} {a 1 b 2} {incr v}"), "a 2 b 3");
    assert_eq!(run("dict map {k v} {a 1 b 2} {break}"), "");
    assert_eq!(
        run("set d {a 1 b 2}; dict update d a x b y {incr x; unset y}; set d"),
        "a 2"
    );
    assert_eq!(
        run("set d {p {q 1}}; dict with d p {incr q}; set d"),
        "p {q 2}"
    );
    assert_eq!(
        run("dict with"),
        "ERR wrong # args: should be \"dict with dictVarName ?key ...? script\""
    );
}

/// `parray` and `subst` with `break`/`continue`, and `return -level` keeping the error
/// code, as tclsh 8.6.13 answers them.
#[test]
fn parray_subst_and_return_levels_match_tclsh() {
    assert_eq!(run("parray nosuch"), "ERR \"nosuch\" isn't an array");
    assert_eq!(
        run("parray"),
        "ERR wrong # args: should be \"parray a ?pattern?\""
    );
    assert_eq!(run("subst {a[break]b}"), "a");
    assert_eq!(run("subst {a[continue]b}"), "ab");
    assert_eq!(run("subst {p[return r]q}"), "prq");
    assert_eq!(
        run(
            "proc e2 {} {return -level 2 -code error -errorcode {MY X} m}; \
             proc mid {} {e2; return no}; catch mid m o; dict get $o -errorcode"
        ),
        "MY X"
    );
}
