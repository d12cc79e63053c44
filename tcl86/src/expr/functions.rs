//! The math functions (`sin`, `abs`, `int`, `rand`, ...) that expressions call.

use super::*;

thread_local! {
    static RAND_STATE: std::cell::Cell<u64> = const { std::cell::Cell::new(0x2545_F491_4F6C_DD1D) };
}

fn next_rand() -> f64 {
    RAND_STATE.with(|s| {
        let mut x = s.get();
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        s.set(x);
        (x >> 11) as f64 / (1u64 << 53) as f64
    })
}

fn float_arg(v: &V) -> Result<Num, Exception> {
    v.num().ok_or_else(|| {
        Exception::molt_err(Value::from(format!(
            "expected floating-point number but got \"{}\"",
            v.plain_string()
        )))
    })
}

fn number_arg(v: &V) -> Result<Num, Exception> {
    v.num().ok_or_else(|| {
        Exception::molt_err(Value::from(format!(
            "expected number but got \"{}\"",
            v.plain_string()
        )))
    })
}

pub(super) fn call_func(interp: &mut Interp, name: &str, args: &[V]) -> R {
    let _ = interp;
    let arity = |n: usize| -> Result<(), Exception> {
        if args.len() < n {
            err(&format!("too few arguments for math function \"{}\"", name))
        } else if args.len() > n {
            err(&format!(
                "too many arguments for math function \"{}\"",
                name
            ))
        } else {
            Ok(())
        }
    };
    let f1 = |f: fn(f64) -> f64| -> R {
        arity(1)?;
        let x = dbl(float_arg(&args[0])?);
        check_dbl(f(x))
    };
    match name {
        "sin" => f1(f64::sin),
        "cos" => f1(f64::cos),
        "tan" => f1(f64::tan),
        "asin" => f1(f64::asin),
        "acos" => f1(f64::acos),
        "atan" => f1(f64::atan),
        "sinh" => f1(f64::sinh),
        "cosh" => f1(f64::cosh),
        "tanh" => f1(f64::tanh),
        // Tcl's sqrt() lets NaN through (an error only when it is used).
        "sqrt" => {
            arity(1)?;
            Ok(V::Dbl(dbl(float_arg(&args[0])?).sqrt()))
        }
        "exp" => f1(f64::exp),
        "log" => f1(f64::ln),
        "log10" => f1(f64::log10),
        "floor" => f1(f64::floor),
        "ceil" => f1(f64::ceil),
        "double" => f1(|x| x),
        "atan2" | "pow" | "fmod" | "hypot" => {
            arity(2)?;
            let x = dbl(float_arg(&args[0])?);
            let y = dbl(float_arg(&args[1])?);
            if name == "fmod" && y == 0.0 {
                return err("domain error: argument not in valid range");
            }
            check_dbl(match name {
                "atan2" => x.atan2(y),
                "pow" => x.powf(y),
                "fmod" => x % y,
                _ => x.hypot(y),
            })
        }
        "abs" => {
            arity(1)?;
            if is_big(&args[0]) {
                if let Some(b) = big_of(&args[0]) {
                    return Ok(from_big(bignum::abs(&b)));
                }
            }
            match number_arg(&args[0])? {
                Num::Int(i) => Ok(V::Int(i.abs())),
                Num::Dbl(d) => Ok(V::Dbl(d.abs())),
            }
        }
        "int" | "entier" | "wide" | "round" => {
            arity(1)?;
            if is_big(&args[0]) {
                let b = big_of(&args[0]).unwrap_or_default();
                return Ok(match name {
                    "entier" | "round" => from_big(b),
                    // The low 64 bits, as Tcl 8.6 does.
                    _ => {
                        let low: Big = b & Big::from(u64::MAX);
                        V::Int(num_traits::ToPrimitive::to_u64(&low).unwrap_or(0) as i64 as i128)
                    }
                });
            }
            let n = number_arg(&args[0])?;
            if let Num::Dbl(d) = n {
                // Doubles beyond 128 bits keep their exact value in entier() and round().
                if d.is_finite() && d.abs() >= 1.7e38 && (name == "entier" || name == "round") {
                    if let Some(b) = num_traits::FromPrimitive::from_f64(d.trunc()) {
                        return Ok(from_big(b));
                    }
                }
            }
            let i = match n {
                Num::Int(i) => i,
                Num::Dbl(d) => {
                    if d.is_nan() {
                        return err("floating point value is Not a Number");
                    }
                    if !d.is_finite() {
                        return err("integer value too large to represent");
                    }
                    if name == "round" {
                        d.round() as i128
                    } else if name == "entier" {
                        d.trunc() as i128
                    } else {
                        // int() and wide() keep the low 64 bits, as Tcl 8.6 does. Beyond
                        // 2^63 a double is a multiple of 2^11, so its remainder by 2^64 is
                        // exact.
                        let t = d.trunc();
                        if t.abs() < 9_223_372_036_854_775_808.0 {
                            t as i128
                        } else {
                            t.rem_euclid(18_446_744_073_709_551_616.0) as u64 as i64 as i128
                        }
                    }
                }
            };
            Ok(V::Int(if name == "wide" || name == "int" {
                i as i64 as i128
            } else {
                i
            }))
        }
        "isqrt" => {
            arity(1)?;
            let x = match number_arg(&args[0])? {
                Num::Int(i) => i as f64,
                Num::Dbl(d) => d.floor(),
            };
            if x < 0.0 {
                return err("square root of negative argument");
            }
            let mut r = x.sqrt() as i128;
            let xi = x as i128;
            while r * r > xi {
                r -= 1;
            }
            while (r + 1) * (r + 1) <= xi {
                r += 1;
            }
            Ok(V::Int(r))
        }
        "bool" => {
            arity(1)?;
            Ok(V::Int(bool_of(&args[0])? as i128))
        }
        "min" | "max" => {
            if args.is_empty() {
                return err(&format!(
                    "not enough arguments to math function \"{}\"",
                    name
                ));
            }
            let mut best = args[0].clone();
            float_arg(&best)?;
            for a in &args[1..] {
                float_arg(a)?;
                let o = compare(a, &best);
                let better = if name == "min" {
                    o == Some(std::cmp::Ordering::Less)
                } else {
                    o == Some(std::cmp::Ordering::Greater)
                };
                if better {
                    best = a.clone();
                }
            }
            Ok(from_num(best.num().unwrap()))
        }
        "rand" => {
            arity(0)?;
            Ok(V::Dbl(next_rand()))
        }
        "srand" => {
            arity(1)?;
            let seed = int_or_err(&args[0], name)?;
            RAND_STATE.with(|s| s.set((seed as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1));
            Ok(V::Dbl(next_rand()))
        }
        _ => err(&format!("invalid command name \"tcl::mathfunc::{}\"", name)),
    }
}
