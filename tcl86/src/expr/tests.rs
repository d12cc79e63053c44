//! Unit tests of expression evaluation, compared with tclsh.

use super::*;

fn e(s: &str) -> String {
    let mut interp = Interp::new();
    match expr_value(&mut interp, s) {
        Ok(v) => v.as_str().to_string(),
        Err(x) => format!("ERR {}", x.value()),
    }
}

#[test]
fn arithmetic_matches_tclsh() {
    // Verified with tclsh 8.6.13.
    assert_eq!(e("-7/2"), "-4");
    assert_eq!(e("-7%3"), "2");
    assert_eq!(e("7%-3"), "-2");
    assert_eq!(e("010"), "8");
    assert_eq!(e("0x10+0b11+0o17"), "34");
    assert_eq!(e("4/2.0"), "2.0");
    assert_eq!(e("0.1+0.2"), "0.30000000000000004");
    assert_eq!(e("1e20"), "1e+20");
    assert_eq!(e("2**3**2"), "512");
    assert_eq!(e("-2**2"), "4");
    assert_eq!(e("2**-1"), "0");
    assert_eq!(e("9223372036854775807+1"), "9223372036854775808");
    assert_eq!(e("2**64"), "18446744073709551616");
    assert_eq!(e("1.0/0"), "Inf");
    assert_eq!(e("1/0"), "ERR divide by zero");
    assert_eq!(e("round(-2.5)"), "-3");
    assert_eq!(e("int(-2.5)"), "-2");
    assert_eq!(e("min(3,1.5,2)"), "1.5");
    assert_eq!(e("fmod(7,3)"), "1.0");
    assert_eq!(e("isqrt(17)"), "4");
    assert_eq!(e("~5"), "-6");
    assert_eq!(e("-8>>1"), "-4");
    assert_eq!(e("1 in {1 2}"), "1");
    assert_eq!(e("\"a3\" < \"a10\""), "0");
    assert_eq!(
        e("\"abc\" + 1"),
        "ERR can't use non-numeric string as operand of \"+\""
    );
    assert_eq!(
        e("1.5 % 2"),
        "ERR can't use floating-point value as operand of \"%\""
    );
    assert_eq!(
        e("sqrt(-1)"),
        "ERR domain error: argument not in valid range"
    );
    assert_eq!(e("5 > 3 ? \"yes\" : \"no\""), "yes");
    assert_eq!(e("0 ? 2 : 3.0"), "3.0");
    assert_eq!(e("1e3"), "1000.0");
    assert_eq!(e("abs(-2.5)"), "2.5");
    assert_eq!(e("1 || [error x]"), "1");
}
