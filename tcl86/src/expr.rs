//! A Tcl 8.6 expression evaluator, and the commands that evaluate expressions: `expr`,
//! `if`, `while`, `for`, and `incr` (which shares the integer rules).

use super::bignum::{self, Big};
use super::format::tcl_double_interp;
use super::num::{parse_bool, parse_int, parse_num, Num};
use super::{err, find_close_brace, find_close_bracket, subst_str, wrong_args};
use molt::{ContextID, Exception, Interp, MoltResult, ResultCode, Value};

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

/// `l op r` for `& | ^`.
fn bit_op(op: char, l: &V, r: &V) -> R {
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

struct Parser<'a> {
    s: Vec<char>,
    pos: usize,
    interp: &'a mut Interp,
    text: String,
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.pos < self.s.len() && self.s[self.pos].is_whitespace() {
            self.pos += 1;
        }
    }
    fn peek(&mut self) -> Option<char> {
        self.ws();
        self.s.get(self.pos).copied()
    }
    fn starts(&mut self, op: &str) -> bool {
        self.ws();
        let n = op.chars().count();
        if self.pos + n > self.s.len() {
            return false;
        }
        let ok = self.s[self.pos..self.pos + n]
            .iter()
            .copied()
            .eq(op.chars());
        if !ok {
            return false;
        }
        // Word operators must not run into a following identifier character.
        if op.chars().all(|c| c.is_ascii_alphabetic()) {
            if let Some(c) = self.s.get(self.pos + n) {
                if c.is_ascii_alphanumeric() || *c == '_' {
                    return false;
                }
            }
        }
        true
    }
    fn eat(&mut self, op: &str) -> bool {
        if self.starts(op) {
            self.pos += op.chars().count();
            true
        } else {
            false
        }
    }
    fn full(&self, msg: &str) -> Exception {
        Exception::molt_err(Value::from(format!(
            "{}\nin expression \"{}\"",
            msg, self.text
        )))
    }
    fn syntax(&self, msg: &str) -> Exception {
        let before: String = self.s[..self.pos.min(self.s.len())].iter().collect();
        let after: String = self.s[self.pos.min(self.s.len())..].iter().collect();
        Exception::molt_err(Value::from(format!(
            "{} _@_\nin expression \"{}_@_{}\"",
            msg, before, after
        )))
    }

    fn ternary(&mut self, live: bool) -> R {
        let c = self.or(live)?;
        if self.eat("?") {
            let b = if live { bool_of(&c)? } else { false };
            let t = self.ternary(live && b)?;
            if !self.eat(":") {
                return Err(self.syntax("missing operator \":\" at"));
            }
            let f = self.ternary(live && !b)?;
            return Ok(if b { t } else { f });
        }
        Ok(c)
    }
    fn or(&mut self, live: bool) -> R {
        let mut l = self.and(live)?;
        while self.eat("||") {
            let lb = if live { bool_of(&l)? } else { false };
            let r = self.and(live && !lb)?;
            l = if !live {
                V::Int(0)
            } else if lb {
                V::Int(1)
            } else {
                V::Int(bool_of(&r)? as i128)
            };
        }
        Ok(l)
    }
    fn and(&mut self, live: bool) -> R {
        let mut l = self.bitor(live)?;
        while self.eat("&&") {
            let lb = if live { bool_of(&l)? } else { false };
            let r = self.bitor(live && lb)?;
            l = if !live || !lb {
                V::Int(0)
            } else {
                V::Int(bool_of(&r)? as i128)
            };
        }
        Ok(l)
    }
    fn bitor(&mut self, live: bool) -> R {
        let mut l = self.bitxor(live)?;
        loop {
            if self.starts("||") || !self.eat("|") {
                return Ok(l);
            }
            let r = self.bitxor(live)?;
            l = if live {
                bit_op('|', &l, &r)?
            } else {
                V::Int(0)
            };
        }
    }
    fn bitxor(&mut self, live: bool) -> R {
        let mut l = self.bitand(live)?;
        while self.eat("^") {
            let r = self.bitand(live)?;
            l = if live {
                bit_op('^', &l, &r)?
            } else {
                V::Int(0)
            };
        }
        Ok(l)
    }
    fn bitand(&mut self, live: bool) -> R {
        let mut l = self.inni(live)?;
        loop {
            if self.starts("&&") || !self.eat("&") {
                return Ok(l);
            }
            let r = self.inni(live)?;
            l = if live {
                bit_op('&', &l, &r)?
            } else {
                V::Int(0)
            };
        }
    }
    fn inni(&mut self, live: bool) -> R {
        let mut l = self.eqne(live)?;
        loop {
            let neg = if self.eat("in") {
                false
            } else if self.eat("ni") {
                true
            } else {
                return Ok(l);
            };
            let r = self.eqne(live)?;
            if live {
                let needle = l.plain_string();
                let list = Value::from(r.plain_string()).to_list()?;
                let found = list.iter().any(|x| x.as_str() == needle);
                l = V::Int((found != neg) as i128);
            }
        }
    }
    fn eqne(&mut self, live: bool) -> R {
        let mut l = self.equality(live)?;
        loop {
            let ne = if self.eat("eq") {
                false
            } else if self.eat("ne") {
                true
            } else {
                return Ok(l);
            };
            let r = self.equality(live)?;
            if live {
                let eq = l.plain_string() == r.plain_string();
                l = V::Int((eq != ne) as i128);
            }
        }
    }
    fn equality(&mut self, live: bool) -> R {
        let mut l = self.relational(live)?;
        loop {
            let op = if self.eat("==") {
                "=="
            } else if self.eat("!=") {
                "!="
            } else {
                return Ok(l);
            };
            let r = self.relational(live)?;
            if live {
                let o = compare(&l, &r);
                let eq = o == Some(std::cmp::Ordering::Equal);
                l = V::Int(((op == "==") == eq) as i128);
            }
        }
    }
    fn relational(&mut self, live: bool) -> R {
        let mut l = self.shift(live)?;
        loop {
            let op = if self.eat("<=") {
                "<="
            } else if self.eat(">=") {
                ">="
            } else if !self.starts("<<") && self.eat("<") {
                "<"
            } else if !self.starts(">>") && self.eat(">") {
                ">"
            } else {
                return Ok(l);
            };
            let r = self.shift(live)?;
            if live {
                use std::cmp::Ordering::*;
                let o = compare(&l, &r);
                let b = match (op, o) {
                    (_, None) => false,
                    ("<", Some(o)) => o == Less,
                    (">", Some(o)) => o == Greater,
                    ("<=", Some(o)) => o != Greater,
                    (_, Some(o)) => o != Less,
                };
                l = V::Int(b as i128);
            }
        }
    }
    fn shift(&mut self, live: bool) -> R {
        let mut l = self.additive(live)?;
        loop {
            let op = if self.eat("<<") {
                "<<"
            } else if self.eat(">>") {
                ">>"
            } else {
                return Ok(l);
            };
            let r = self.additive(live)?;
            if live && (is_big(&l) || matches!(int_or_err(&l, op), Ok(a) if op == "<<" && a != 0)) {
                if let (Some(a), Ok(b)) = (big_of(&l), int_or_err(&r, op)) {
                    if b < 0 {
                        return err("negative shift argument");
                    }
                    if op == "<<" && (a.bits() as i128 + b) > 1 << 24 {
                        return err("integer value too large to represent");
                    }
                    l = from_big(bignum::shift(
                        &a,
                        b.min(u64::MAX as i128) as u64,
                        op == ">>",
                    ));
                    continue;
                }
            }
            if live {
                let a = int_or_err(&l, op)?;
                let b = int_or_err(&r, op)?;
                if b < 0 {
                    return err("negative shift argument");
                }
                l = if op == "<<" {
                    if b >= 127 {
                        if a == 0 {
                            V::Int(0)
                        } else {
                            V::Dbl(a as f64 * 2f64.powi(b.min(2000) as i32))
                        }
                    } else {
                        match a.checked_mul(1i128 << b) {
                            Some(v) => V::Int(v),
                            None => V::Dbl(a as f64 * 2f64.powi(b as i32)),
                        }
                    }
                } else {
                    V::Int(a >> b.min(127))
                };
            }
        }
    }
    fn additive(&mut self, live: bool) -> R {
        let mut l = self.mult(live)?;
        loop {
            let op = if self.eat("+") {
                '+'
            } else if self.eat("-") {
                '-'
            } else {
                return Ok(l);
            };
            let r = self.mult(live)?;
            if live {
                l = arith(op, &l, &r)?;
            }
        }
    }
    fn mult(&mut self, live: bool) -> R {
        let mut l = self.power(live)?;
        loop {
            let op = if self.starts("**") {
                return Ok(l);
            } else if self.eat("*") {
                '*'
            } else if self.eat("/") {
                '/'
            } else if self.eat("%") {
                '%'
            } else {
                return Ok(l);
            };
            let r = self.power(live)?;
            if live {
                l = arith(op, &l, &r)?;
            }
        }
    }
    fn power(&mut self, live: bool) -> R {
        let base = self.unary(live)?;
        if self.eat("**") {
            let e = self.power(live)?;
            if live {
                return pow(&base, &e);
            }
            return Ok(V::Int(0));
        }
        Ok(base)
    }
    fn unary(&mut self, live: bool) -> R {
        match self.peek() {
            Some('-') => {
                self.pos += 1;
                let v = self.unary(live)?;
                if !live {
                    return Ok(v);
                }
                if is_big(&v) || matches!(v.num(), Some(Num::Int(i128::MIN))) {
                    if let Some(b) = big_of(&v) {
                        return Ok(from_big(-b));
                    }
                }
                match num_or_err(&v, "-")? {
                    Num::Int(i) => Ok(V::Int(-i)),
                    Num::Dbl(d) => Ok(V::Dbl(-d)),
                }
            }
            Some('+') => {
                self.pos += 1;
                let v = self.unary(live)?;
                if !live {
                    return Ok(v);
                }
                Ok(from_num(num_or_err(&v, "+")?))
            }
            Some('~') => {
                self.pos += 1;
                let v = self.unary(live)?;
                if !live {
                    return Ok(v);
                }
                Ok(V::Int(!int_or_err(&v, "~")?))
            }
            Some('!') if !self.starts("!=") => {
                self.pos += 1;
                let v = self.unary(live)?;
                if !live {
                    return Ok(v);
                }
                match v.num() {
                    Some(n) => Ok(V::Int((dbl(n) == 0.0) as i128)),
                    None => match &v {
                        V::Str(s) => match parse_bool(s) {
                            Some(b) => Ok(V::Int((!b) as i128)),
                            None => Err(operand_err(&v, "!")),
                        },
                        _ => unreachable!(),
                    },
                }
            }
            _ => self.primary(live),
        }
    }

    fn primary(&mut self, live: bool) -> R {
        let c = match self.peek() {
            Some(c) => c,
            None => {
                if self.s.iter().all(|c| c.is_whitespace()) {
                    return Err(Exception::molt_err(Value::from(format!(
                        "empty expression\nin expression \"{}\"",
                        self.text
                    ))));
                }
                return Err(self.syntax("missing operand at"));
            }
        };
        match c {
            '(' => {
                self.pos += 1;
                let v = self.ternary(live)?;
                if !self.eat(")") {
                    return Err(Exception::molt_err(Value::from(format!(
                        "unbalanced open paren\nin expression \"{}\"",
                        self.text
                    ))));
                }
                Ok(v)
            }
            '$' => {
                let (name, end) = super::scan_var_ref(&self.s, self.pos)
                    .ok_or_else(|| self.full("invalid character \"$\""))?;
                self.pos = end;
                if !live {
                    return Ok(V::Int(0));
                }
                let v = super::read_var_ref(self.interp, &name)?;
                Ok(V::Str(v))
            }
            '[' => {
                let end = find_close_bracket(&self.s, self.pos)
                    .ok_or_else(|| self.full("missing close-bracket"))?;
                let script: String = self.s[self.pos + 1..end].iter().collect();
                self.pos = end + 1;
                if !live {
                    return Ok(V::Int(0));
                }
                let v = self.interp.eval(&script)?;
                Ok(V::Str(v.as_str().to_string()))
            }
            '"' => {
                let start = self.pos + 1;
                let mut i = start;
                while i < self.s.len() && self.s[i] != '"' {
                    if self.s[i] == '\\' {
                        i += 1;
                    } else if self.s[i] == '[' {
                        i = find_close_bracket(&self.s, i).unwrap_or(self.s.len());
                    }
                    i += 1;
                }
                if i >= self.s.len() {
                    return Err(self.full("missing \""));
                }
                let raw: String = self.s[start..i].iter().collect();
                self.pos = i + 1;
                if !live {
                    return Ok(V::Int(0));
                }
                Ok(V::Str(subst_str(self.interp, &raw)?))
            }
            '{' => {
                let end = find_close_brace(&self.s, self.pos)
                    .ok_or_else(|| self.full("missing close-brace"))?;
                let raw: String = self.s[self.pos + 1..end].iter().collect();
                self.pos = end + 1;
                Ok(V::Str(raw))
            }
            c if c.is_ascii_digit() || c == '.' => self.number(),
            c if c.is_alphabetic() || c == '_' => {
                let start = self.pos;
                while self.pos < self.s.len()
                    && (self.s[self.pos].is_alphanumeric()
                        || self.s[self.pos] == '_'
                        || self.s[self.pos] == ':')
                {
                    self.pos += 1;
                }
                let word: String = self.s[start..self.pos].iter().collect();
                if self.peek() == Some('(') {
                    self.pos += 1;
                    let mut args = Vec::new();
                    if self.peek() == Some(')') {
                        self.pos += 1;
                    } else {
                        loop {
                            args.push(self.ternary(live)?);
                            if self.eat(",") {
                                continue;
                            }
                            if self.eat(")") {
                                break;
                            }
                            return Err(self.full("unbalanced open paren"));
                        }
                    }
                    if !live {
                        return Ok(V::Int(0));
                    }
                    return call_func(self.interp, &word, &args);
                }
                let lw = word.to_ascii_lowercase();
                if lw == "inf" || lw == "infinity" {
                    return Ok(V::Dbl(f64::INFINITY));
                }
                if lw == "nan" {
                    return Ok(V::Dbl(f64::NAN));
                }
                if parse_bool(&word).is_some() && !word.is_empty() {
                    return Ok(V::Str(word));
                }
                Err(Exception::molt_err(Value::from(format!(
                    "invalid bareword \"{}\"\nin expression \"{}\";\nshould be \"${}\" or \"{{{}}}\" or \"{}(...)\" or ...",
                    word, self.text, word, word, word
                ))))
            }
            '*' | '/' | '%' | '<' | '>' | '=' | '&' | '|' | '^' | ')' | '?' | ':' | ',' => {
                Err(self.syntax("missing operand at"))
            }
            _ => Err(self.full(&format!("invalid character \"{}\"", c))),
        }
    }

    fn number(&mut self) -> R {
        let start = self.pos;
        let s = &self.s;
        let mut i = self.pos;
        if s[i] == '0' && i + 1 < s.len() && matches!(s[i + 1], 'x' | 'X' | 'o' | 'O' | 'b' | 'B') {
            i += 2;
            while i < s.len() && s[i].is_ascii_alphanumeric() {
                i += 1;
            }
        } else {
            while i < s.len() && s[i].is_ascii_digit() {
                i += 1;
            }
            if i < s.len() && s[i] == '.' {
                i += 1;
                while i < s.len() && s[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i < s.len() && (s[i] == 'e' || s[i] == 'E') {
                let mut j = i + 1;
                if j < s.len() && (s[j] == '+' || s[j] == '-') {
                    j += 1;
                }
                if j < s.len() && s[j].is_ascii_digit() {
                    while j < s.len() && s[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
        }
        // Letters or `_` straight after the digits make the whole run one bad word (`1abc`,
        // `1_000`: Tcl 8.6 has no digit separators).
        let mut end = i;
        while end < s.len() && (s[end].is_ascii_alphanumeric() || s[end] == '_') {
            end += 1;
        }
        let lit: String = s[start..i].iter().collect();
        let word: String = s[start..end].iter().collect();
        self.pos = end;
        match parse_num(&lit) {
            // Keep the literal text: Tcl compares literals such as 0x10 by their text in eq/ne.
            Some(_) if end == i => Ok(V::Str(lit)),
            None if end == i && bignum::parse_big(&lit).is_some() => Ok(V::Str(lit)),
            _ => {
                let hint = if super::num::looks_like_bad_octal(&word) {
                    " (invalid octal number?)"
                } else {
                    ""
                };
                Err(Exception::molt_err(Value::from(format!(
                    "invalid bareword \"{w}\"\nin expression \"{}\";\nshould be \"${w}\" or \"{{{w}}}\" or \"{w}(...)\" or ...{hint}",
                    self.text,
                    w = word
                ))))
            }
        }
    }
}

/// Compares two values: numerically when both are numbers, else as strings.
fn compare(a: &V, b: &V) -> Option<std::cmp::Ordering> {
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

fn arith(op: char, l: &V, r: &V) -> R {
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

fn pow(b: &V, e: &V) -> R {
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

fn call_func(interp: &mut Interp, name: &str, args: &[V]) -> R {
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

/// Evaluates a Tcl expression, returning the raw expression value.
pub fn eval_expr(interp: &mut Interp, text: &str) -> R {
    let mut p = Parser {
        s: text.chars().collect(),
        pos: 0,
        interp,
        text: text.to_string(),
    };
    let v = p.ternary(true)?;
    p.ws();
    if p.pos < p.s.len() {
        let c = p.s[p.pos];
        if c == ')' {
            return Err(p.full("unbalanced close paren"));
        }
        return Err(p.syntax("missing operator at"));
    }
    Ok(v)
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

/// Implements Tcl's `expr arg ?arg ...?`.
pub fn cmd_expr(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("expr arg ?arg ...?");
    }
    let text = argv[1..]
        .iter()
        .map(|v| v.as_str())
        .collect::<Vec<_>>()
        .join(" ");
    expr_value(interp, &text)
}

/// Implements Tcl's `if expr1 ?then? body1 elseif expr2 ?then? body2 ... ?else? ?bodyN?`.
pub fn cmd_if(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    let mut i = 1;
    loop {
        if i >= argv.len() {
            return err(&format!(
                "wrong # args: no expression after \"{}\" argument",
                argv[i - 1].as_str()
            ));
        }
        let cond = expr_bool(interp, argv[i].as_str())?;
        i += 1;
        if i < argv.len() && argv[i].as_str() == "then" {
            i += 1;
        }
        if i >= argv.len() {
            return err(&format!(
                "wrong # args: no script following \"{}\" argument",
                argv[i - 1].as_str()
            ));
        }
        if cond {
            return interp.eval_value(&argv[i]);
        }
        i += 1;
        if i >= argv.len() {
            return Ok(Value::empty());
        }
        match argv[i].as_str() {
            "elseif" => {
                i += 1;
                continue;
            }
            "else" => {
                i += 1;
                if i >= argv.len() {
                    return err("wrong # args: no script following \"else\" argument");
                }
                return interp.eval_value(&argv[i]);
            }
            _ => {
                if i + 1 == argv.len() {
                    return interp.eval_value(&argv[i]);
                }
                return err(&format!("invalid command name \"{}\"", argv[i].as_str()));
            }
        }
    }
}

/// Runs a loop body, mapping break/continue; `Ok(true)` means break.
pub fn loop_body(interp: &mut Interp, body: &Value) -> Result<bool, Exception> {
    // Every turn, so that even an empty body (`while 1 {}`) stops on Ctrl-C.
    super::check_interrupt()?;
    match interp.eval_value(body) {
        Ok(_) => Ok(false),
        Err(e) => match e.code() {
            ResultCode::Break => Ok(true),
            ResultCode::Continue => Ok(false),
            _ => Err(e),
        },
    }
}

/// Implements Tcl's `while test command`.
pub fn cmd_while(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 3 {
        return wrong_args("while test command");
    }
    while expr_bool(interp, argv[1].as_str())? {
        if loop_body(interp, &argv[2])? {
            break;
        }
    }
    Ok(Value::empty())
}

/// Implements Tcl's `for start test next command`.
pub fn cmd_for(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() != 5 {
        return wrong_args("for start test next command");
    }
    interp.eval_value(&argv[1])?;
    while expr_bool(interp, argv[2].as_str())? {
        if loop_body(interp, &argv[4])? {
            break;
        }
        interp.eval_value(&argv[3])?;
    }
    Ok(Value::empty())
}

/// Implements Tcl's `incr varName ?increment?`.
pub fn cmd_incr(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 || argv.len() > 3 {
        return wrong_args("incr varName ?increment?");
    }
    super::control::note_var(argv[1].as_str());
    let by = if argv.len() == 3 {
        match parse_int(argv[2].as_str()) {
            Some(i) => i,
            None if bignum::parse_big(argv[2].as_str()).is_some() => {
                let name = argv[1].clone();
                let by = bignum::parse_big(argv[2].as_str()).unwrap_or_default();
                return super::with_qualified(interp, &name, |interp, name| {
                    let cur = match interp.var(name) {
                        Ok(v) => match bignum::parse_big(v.as_str()) {
                            Some(b) => b,
                            None => {
                                return err(&format!("expected integer but got \"{}\"", v.as_str()))
                            }
                        },
                        Err(_) => Big::from(0),
                    };
                    interp.set_var_return(name, Value::from((cur + by).to_string()))
                });
            }
            None => {
                return err(&format!(
                    "expected integer but got \"{}\"",
                    argv[2].as_str()
                ))
            }
        }
    } else {
        1
    };
    let name = argv[1].clone();
    super::with_qualified(interp, &name, |interp, name| incr_var(interp, name, by))
}

fn incr_var(interp: &mut Interp, name: &Value, by: i128) -> MoltResult {
    let cur = match interp.var(name) {
        Ok(v) => match parse_int(v.as_str()) {
            Some(i) => i,
            None => match bignum::parse_big(v.as_str()) {
                Some(b) => return interp.set_var_return(name, Value::from((b + by).to_string())),
                None => return err(&format!("expected integer but got \"{}\"", v.as_str())),
            },
        },
        Err(e) => {
            if interp.var_exists(name) {
                return Err(e);
            }
            0
        }
    };
    let sum = match cur.checked_add(by) {
        Some(v) => v.to_string(),
        None => (Big::from(cur) + by).to_string(),
    };
    interp.set_var_return(name, Value::from(sum))
}

#[cfg(test)]
mod tests {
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
}
