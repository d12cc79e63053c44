//! Unit tests of the string, pattern and `scan` commands.

use super::*;

fn run(script: &str) -> String {
    crate::run_for_test(script)
}

#[test]
fn globbing() {
    assert!(glob_match("*.tif*", "a.tiff", false));
    assert!(glob_match("[a-c]?", "b1", false));
    assert!(!glob_match("[a-c]*", "dog", false));
    assert!(glob_match("A*", "abc", true));
}

#[test]
fn string_commands_match_tclsh() {
    // Verified with tclsh 8.6.13.
    assert_eq!(run("string map {a 1 b 2} abcab"), "12c12");
    assert_eq!(run("string toupper abc 1 1"), "aBc");
    assert_eq!(run("string is true 12"), "0");
    assert_eq!(run("string first o {Hello, World} 5"), "8");
    assert_eq!(
        run("regsub {(\\w+) (\\w+)} {hello world} {\\2 \\1}"),
        "world hello"
    );
    assert_eq!(run("scan {12 3.5 abc} {%d %f %s}"), "12 3.5 abc");
    assert_eq!(run("expr {\"10\" eq \"10.0\"}"), "0");
}

/// `scan` with `%n` and `regexp -start`, as tclsh 8.6.13 answers them.
#[test]
fn scan_count_and_regexp_start_match_tclsh() {
    assert_eq!(run("list [scan {hello world} %s%n w n] $n"), "2 5");
    assert_eq!(run("scan {3.5 go} {%f %n%s}"), "3.5 4 go");
    assert_eq!(run("list [scan {} %n e] $e"), "1 0");
    assert_eq!(run("regexp -start 3 -inline {a} abcabc"), "a");
    assert_eq!(run("regexp -start 3 -indices {a} abcabc m; set m"), "3 3");
    assert_eq!(run("regexp -start 1 {^b} abc"), "0");
    assert_eq!(run("regexp -start end {c} abc"), "0");
    assert_eq!(run("regexp -start end-1 -inline {.*} abcd"), "d");
    assert_eq!(
        run("regexp -start x a abc"),
        "ERR bad index \"x\": must be integer?[+-]integer? or end?[+-]integer?"
    );
}
