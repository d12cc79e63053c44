//! The binary operators' arithmetic: comparison, `+ - * / %`, the bitwise operators
//! and `**`, on integers, doubles and bignums.

use super::*;

/// `l op r` for `& | ^`.
pub(super) fn bit_op(op: char, l: &V, r: &V) -> R {
    if let Some((x, y)) = big_pair(l, r) {
        return Ok(from_big(bignum::bitop(op, &x, &y)));
    }
    let ops = op.to_string();
    let (a, b) = (int_or_err(l, &ops)?, int_or_err(r, &ops)?);
    Ok(V::Int(match op {
        '&' => a & b,
        '|' => a | b,
        _ => a ^ b,
    }))
}

/// Compares two values: numerically when both are numbers, else as strings.
pub(super) fn compare(a: &V, b: &V) -> Option<std::cmp::Ordering> {
    if let Some((x, y)) = big_pair(a, b) {
        return Some(x.cmp(&y));
    }
    // A big integer against a double: an infinity is beyond every integer.
    let big_vs_dbl = |big: &V, d: &V| -> Option<Option<std::cmp::Ordering>> {
        if !is_big(big) {
            return None;
        }
        let x = big_of(big)?;
        let Some(Num::Dbl(d)) = d.num() else {
            return None;
        };
        let xf = bignum::to_f64(&x);
        use std::cmp::Ordering::{Greater, Less};
        Some(if d.is_nan() {
            None
        } else if d.is_infinite() {
            Some(if d > 0.0 { Less } else { Greater })
        } else if xf.is_infinite() {
            Some(if xf > 0.0 { Greater } else { Less })
        } else {
            xf.partial_cmp(&d)
        })
    };
    if let Some(o) = big_vs_dbl(a, b) {
        return o;
    }
    if let Some(o) = big_vs_dbl(b, a) {
        return o.map(|o| o.reverse());
    }
    match (a.num(), b.num()) {
        (Some(Num::Int(x)), Some(Num::Int(y))) => Some(x.cmp(&y)),
        (Some(x), Some(y)) => dbl(x).partial_cmp(&dbl(y)),
        _ => Some(a.plain_string().cmp(&b.plain_string())),
    }
}

pub(super) fn arith(op: char, l: &V, r: &V) -> R {
    if let Some((x, y)) = big_pair(l, r) {
        return big_arith(op, &x, &y);
    }
    let ops = op.to_string();
    if op == '%' {
        int_or_err(l, "%")?;
        int_or_err(r, "%")?;
    }
    let a = num_or_err(l, &ops)?;
    let b = num_or_err(r, &ops)?;
    match (a, b) {
        (Num::Int(x), Num::Int(y)) => {
            let res = match op {
                '+' => x.checked_add(y),
                '-' => x.checked_sub(y),
                '*' => x.checked_mul(y),
                '/' => {
                    if y == 0 {
                        return err("divide by zero");
                    }
                    let q = x / y;
                    Some(if x % y != 0 && ((x < 0) != (y < 0)) {
                        q - 1
                    } else {
                        q
                    })
                }
                _ => {
                    if y == 0 {
                        return err("divide by zero");
                    }
                    let m = x % y;
                    Some(if m != 0 && ((m < 0) != (y < 0)) {
                        m + y
                    } else {
                        m
                    })
                }
            };
            match res {
                Some(v) => Ok(V::Int(v)),
                None => big_arith(op, &Big::from(x), &Big::from(y)),
            }
        }
        _ => {
            if op == '%' {
                let bad = if matches!(a, Num::Dbl(_)) { l } else { r };
                return Err(operand_err(
                    &match bad {
                        V::Str(_) => V::Dbl(0.0),
                        v => v.clone(),
                    },
                    "%",
                ));
            }
            check_dbl(float_op(op, dbl(a), dbl(b)))
        }
    }
}

fn big_arith(op: char, x: &Big, y: &Big) -> R {
    match bignum::arith(op, x, y) {
        Some(v) => Ok(from_big(v)),
        None => err("divide by zero"),
    }
}

/// The most bits a `**` result may have (Tcl's limit is memory; this keeps it quick).
const MAX_POW_BITS: u64 = 1 << 24;

fn float_op(op: char, x: f64, y: f64) -> f64 {
    match op {
        '+' => x + y,
        '-' => x - y,
        '*' => x * y,
        _ => x / y,
    }
}

pub(super) fn pow(b: &V, e: &V) -> R {
    if let Some((x, y)) = big_pair(b, e) {
        if y.sign() == num_bigint::Sign::Minus {
            return Ok(V::Int(if x == Big::from(1) {
                1
            } else if x == Big::from(-1) {
                if (&y % 2u32) == Big::from(0) {
                    1
                } else {
                    -1
                }
            } else {
                0
            }));
        }
        return big_pow(&x, &y);
    }
    let x = num_or_err(b, "**")?;
    let y = num_or_err(e, "**")?;
    match (x, y) {
        (Num::Int(x), Num::Int(y)) => {
            if y < 0 {
                return match x {
                    0 => err("exponentiation of zero by negative power"),
                    1 => Ok(V::Int(1)),
                    -1 => Ok(V::Int(if y % 2 == 0 { 1 } else { -1 })),
                    _ => Ok(V::Int(0)),
                };
            }
            let mut acc: i128 = 1;
            for _ in 0..y.min(100_000) {
                match acc.checked_mul(x) {
                    Some(v) => acc = v,
                    None => return big_pow(&Big::from(x), &Big::from(y)),
                }
                if acc == 0 || acc == 1 {
                    break;
                }
            }
            if acc == 1 && x == -1 && y % 2 == 1 {
                acc = -1;
            }
            Ok(V::Int(acc))
        }
        (x, y) => check_dbl(dbl(x).powf(dbl(y))),
    }
}

fn big_pow(x: &Big, y: &Big) -> R {
    let y = num_traits::ToPrimitive::to_u64(y).unwrap_or(u64::MAX);
    match bignum::pow(x, y, MAX_POW_BITS) {
        Some(v) => Ok(from_big(v)),
        None => err("exponent too large"),
    }
}
