//! A Tcl 8.6 expression evaluator, and the commands that evaluate expressions: `expr`,
//! `if`, `while`, `for`, and `incr` (which shares the integer rules).
//!
//! This file holds the expression value ([`V`]), its conversions and checks, and the
//! evaluation of an expression to a Tcl value or a condition; `parser` parses and
//! evaluates, `operators` computes the binary operators, `functions` the math
//! functions and `commands` implements the commands.

use super::bignum::{self, Big};
use super::format::tcl_double_interp;
use super::num::{parse_bool, parse_int, parse_num, Num};
use super::{err, find_close_brace, find_close_bracket, subst_str, wrong_args};
use molt::{ContextID, Exception, Interp, MoltResult, ResultCode, Value};

mod commands;
mod functions;
mod operators;
mod parser;
#[cfg(test)]
mod tests;

pub use commands::*;
use functions::*;
use operators::*;
pub use parser::eval_expr;

/// An expression value: a number, or a string that is read as a number on demand.
#[derive(Debug, Clone)]
pub enum V {
    /// An integer.
    Int(i128),
    /// A double.
    Dbl(f64),
    /// A string (from a variable, command, or quoted word).
    Str(String),
    /// An integer beyond 128 bits.
    Big(Big),
}

type R = Result<V, Exception>;

impl V {
    fn num(&self) -> Option<Num> {
        match self {
            V::Int(i) => Some(Num::Int(*i)),
            V::Dbl(d) => Some(Num::Dbl(*d)),
            V::Str(s) => parse_num(s),
            V::Big(b) => Some(Num::Dbl(bignum::to_f64(b))),
        }
    }
    fn string(&self, interp: &mut Interp) -> String {
        match self {
            V::Int(i) => i.to_string(),
            V::Dbl(d) => tcl_double_interp(interp, *d),
            V::Str(s) => s.clone(),
            V::Big(b) => b.to_string(),
        }
    }
    fn plain_string(&self) -> String {
        match self {
            V::Int(i) => i.to_string(),
            V::Dbl(d) => super::format::tcl_double(*d),
            V::Str(s) => s.clone(),
            V::Big(b) => b.to_string(),
        }
    }
}

fn from_num(n: Num) -> V {
    match n {
        Num::Int(i) => V::Int(i),
        Num::Dbl(d) => V::Dbl(d),
    }
}

/// The value as an integer of any size, if it is an integer.
fn big_of(v: &V) -> Option<Big> {
    match v {
        V::Int(i) => Some(Big::from(*i)),
        V::Big(b) => Some(b.clone()),
        V::Str(s) => bignum::parse_big(s),
        V::Dbl(_) => None,
    }
}

/// Whether the value is an integer beyond 128 bits.
fn is_big(v: &V) -> bool {
    match v {
        V::Big(_) => true,
        // Fewer than 33 characters always fit in 128 bits (32 decimal or 30 hex digits).
        V::Str(s) if s.len() < 33 => false,
        V::Str(s) => parse_int(s).is_none() && bignum::parse_big(s).is_some(),
        _ => false,
    }
}

/// An integer result: an `Int` when it fits.
fn from_big(b: Big) -> V {
    match bignum::to_i128(&b) {
        Some(i) => V::Int(i),
        None => V::Big(b),
    }
}

/// Both operands as big integers when either is beyond 128 bits and both are integers.
fn big_pair(l: &V, r: &V) -> Option<(Big, Big)> {
    if is_big(l) || is_big(r) {
        Some((big_of(l)?, big_of(r)?))
    } else {
        None
    }
}

fn operand_err(v: &V, op: &str) -> Exception {
    let what = match v {
        V::Str(s) if s.is_empty() => "empty string",
        V::Dbl(_) => "floating-point value",
        V::Str(s) if matches!(parse_num(s), Some(Num::Dbl(_))) => "floating-point value",
        _ => "non-numeric string",
    };
    Exception::molt_err(Value::from(format!(
        "can't use {} as operand of \"{}\"",
        what, op
    )))
}

fn num_or_err(v: &V, op: &str) -> Result<Num, Exception> {
    match v.num() {
        Some(Num::Dbl(d)) if d.is_nan() => Err(Exception::molt_err(Value::from(format!(
            "can't use non-numeric floating-point value as operand of \"{}\"",
            op
        )))),
        Some(n) => Ok(n),
        None => {
            let what = match v {
                V::Str(s) if s.is_empty() => "empty string",
                V::Str(s) if super::num::looks_like_bad_octal(s) => "invalid octal number",
                _ => "non-numeric string",
            };
            Err(Exception::molt_err(Value::from(format!(
                "can't use {} as operand of \"{}\"",
                what, op
            ))))
        }
    }
}

fn int_or_err(v: &V, op: &str) -> Result<i128, Exception> {
    match v.num() {
        Some(Num::Int(i)) => Ok(i),
        _ => Err(operand_err(v, op)),
    }
}

fn bool_of(v: &V) -> Result<bool, Exception> {
    match v {
        V::Int(i) => Ok(*i != 0),
        V::Dbl(d) => Ok(*d != 0.0),
        V::Big(_) => Ok(true),
        V::Str(s) => match parse_bool(s) {
            Some(b) => Ok(b),
            None => err(&format!("expected boolean value but got \"{}\"", s)),
        },
    }
}

fn dbl(n: Num) -> f64 {
    match n {
        Num::Int(i) => i as f64,
        Num::Dbl(d) => d,
    }
}

fn check_dbl(d: f64) -> R {
    if d.is_nan() {
        err("domain error: argument not in valid range")
    } else {
        Ok(V::Dbl(d))
    }
}

/// Evaluates an expression to its Tcl string value.
pub fn expr_value(interp: &mut Interp, text: &str) -> MoltResult {
    let v = eval_expr(interp, text)?;
    if let V::Dbl(d) = v {
        if d.is_nan() {
            return err("domain error: argument not in valid range");
        }
    }
    let v = match v {
        V::Str(s) if is_big(&V::Str(s.clone())) => {
            from_big(bignum::parse_big(&s).unwrap_or_default())
        }
        V::Str(s) => match parse_num(&s) {
            Some(n) => from_num(n),
            None => V::Str(s),
        },
        v => v,
    };
    Ok(Value::from(v.string(interp)))
}

/// Evaluates an expression as a condition.
pub fn expr_bool(interp: &mut Interp, text: &str) -> Result<bool, Exception> {
    let v = eval_expr(interp, text)?;
    bool_of(&v)
}
