//! The expression parser and evaluator: a recursive-descent parser over Tcl's operator
//! precedence levels that evaluates as it parses (the untaken branch of `&&`, `||`
//! and `?:` is parsed but not evaluated), and [`eval_expr`], its entry point.

use super::*;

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
                let (name, end) = crate::scan_var_ref(&self.s, self.pos)
                    .ok_or_else(|| self.full("invalid character \"$\""))?;
                self.pos = end;
                if !live {
                    return Ok(V::Int(0));
                }
                let v = crate::read_var_ref(self.interp, &name)?;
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
                let hint = if crate::num::looks_like_bad_octal(&word) {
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
