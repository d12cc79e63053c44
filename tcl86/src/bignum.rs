//! Integers beyond 128 bits (Tcl 8.6 bignums), on `num-bigint`: reading them from strings
//! and the integer arithmetic of `expr` and `incr` on them.

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};

pub use num_bigint::BigInt as Big;

/// Parses a Tcl integer of any size: optional white space and sign, `0x` `0o` `0b`
/// prefixes, a leading `0` meaning octal (Tcl 8.6).
pub fn parse_big(s: &str) -> Option<BigInt> {
    let t = s.trim_matches(|c: char| c.is_ascii_whitespace());
    let (neg, body) = match t.as_bytes().first()? {
        b'-' => (true, &t[1..]),
        b'+' => (false, &t[1..]),
        _ => (false, t),
    };
    let lower = body.to_ascii_lowercase();
    let (radix, digits) = if let Some(d) = lower.strip_prefix("0x") {
        (16, d)
    } else if let Some(d) = lower.strip_prefix("0o") {
        (8, d)
    } else if let Some(d) = lower.strip_prefix("0b") {
        (2, d)
    } else if lower.len() > 1 && lower.starts_with('0') {
        (8, &lower[1..])
    } else {
        (10, lower.as_str())
    };
    if digits.is_empty() || !digits.chars().all(|c| c.is_digit(radix)) {
        return None;
    }
    let v = BigInt::parse_bytes(digits.as_bytes(), radix)?;
    Some(if neg { -v } else { v })
}

/// The value as an `i128` when it fits.
pub fn to_i128(b: &BigInt) -> Option<i128> {
    b.to_i128()
}

/// The nearest double (infinite beyond the double range).
pub fn to_f64(b: &BigInt) -> f64 {
    b.to_f64().unwrap_or(if b.is_negative() {
        f64::NEG_INFINITY
    } else {
        f64::INFINITY
    })
}

/// `x op y` for `+ - * / %` with Tcl's rounding (quotient towards minus infinity, the
/// remainder with the divisor's sign); `None` for a division by zero.
pub fn arith(op: char, x: &BigInt, y: &BigInt) -> Option<BigInt> {
    Some(match op {
        '+' => x + y,
        '-' => x - y,
        '*' => x * y,
        '/' | '%' if y.is_zero() => return None,
        '/' => x.div_floor(y),
        _ => x.mod_floor(y),
    })
}

/// `x ** y` for `y >= 0`; `None` if the result would have more than `max_bits` bits.
pub fn pow(x: &BigInt, y: u64, max_bits: u64) -> Option<BigInt> {
    if x.is_zero() || x.is_one() || y == 0 {
        return Some(if y == 0 { BigInt::one() } else { x.clone() });
    }
    if (-x).is_one() {
        return Some(if y % 2 == 0 { BigInt::one() } else { x.clone() });
    }
    if x.bits().saturating_mul(y) > max_bits {
        return None;
    }
    Some(num_traits::pow::pow(x.clone(), y as usize))
}

/// `x << n` (or `>>` when `right`), with arithmetic (sign-extending) right shifts.
pub fn shift(x: &BigInt, n: u64, right: bool) -> BigInt {
    if right {
        if n > x.bits() + 1 {
            return if x.is_negative() {
                -BigInt::one()
            } else {
                BigInt::zero()
            };
        }
        x >> n
    } else {
        x << n
    }
}

/// `& | ^` in two's complement.
pub fn bitop(op: char, x: &BigInt, y: &BigInt) -> BigInt {
    match op {
        '&' => x & y,
        '|' => x | y,
        _ => x ^ y,
    }
}

/// The absolute value.
pub fn abs(x: &BigInt) -> BigInt {
    x.abs()
}
