//! Tcl's rules for reading numbers and booleans out of strings.

/// A Tcl number: an integer (wider than 64 bits so that most bignum results survive) or a
/// double.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Num {
    /// An integer value.
    Int(i128),
    /// A floating-point value.
    Dbl(f64),
}

fn is_space(c: char) -> bool {
    c.is_ascii_whitespace()
}

/// Parses a Tcl integer: optional surrounding white space, sign, `0x` `0o` `0b` prefixes,
/// and a leading `0` meaning octal (Tcl 8.6).
pub fn parse_int(s: &str) -> Option<i128> {
    let t = s.trim_matches(is_space);
    let (neg, t) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    if t.is_empty() {
        return None;
    }
    let lower = t.to_ascii_lowercase();
    let (radix, digits) = if let Some(r) = lower.strip_prefix("0x") {
        (16, r.to_string())
    } else if let Some(r) = lower.strip_prefix("0o") {
        (8, r.to_string())
    } else if let Some(r) = lower.strip_prefix("0b") {
        (2, r.to_string())
    } else if lower.len() > 1 && lower.starts_with('0') {
        (8, lower[1..].to_string())
    } else {
        (10, lower)
    };
    if digits.is_empty() || !digits.chars().all(|c| c.is_digit(radix)) {
        return None;
    }
    let v = i128::from_str_radix(&digits, radix).ok()?;
    Some(if neg { -v } else { v })
}

/// Parses a Tcl double (decimal, exponent, `Inf`, `NaN`), with optional white space.
pub fn parse_double(s: &str) -> Option<f64> {
    let t = s.trim_matches(is_space);
    if t.is_empty() {
        return None;
    }
    let body = t.trim_start_matches(['+', '-']);
    let lb = body.to_ascii_lowercase();
    if lb == "inf" || lb == "infinity" || lb == "nan" {
        return t.parse::<f64>().ok();
    }
    if !body
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-'))
    {
        return None;
    }
    if !body
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit() || c == '.')
    {
        return None;
    }
    if looks_like_bad_octal(t) {
        return None;
    }
    t.parse::<f64>().ok()
}

/// Whether `s` is digits only with a leading `0` and an `8` or `9` among them (`08`,
/// `-019`): Tcl 8.6 reads a leading zero as octal, so such a word is no number at all.
pub fn looks_like_bad_octal(s: &str) -> bool {
    let body = s.trim_matches(is_space).trim_start_matches(['+', '-']);
    body.len() > 1
        && body.starts_with('0')
        && body.bytes().all(|c| c.is_ascii_digit())
        && body.bytes().any(|c| c == b'8' || c == b'9')
}

/// Parses any Tcl number, preferring an integer reading.
pub fn parse_num(s: &str) -> Option<Num> {
    if let Some(i) = parse_int(s) {
        return Some(Num::Int(i));
    }
    parse_double(s).map(Num::Dbl)
}

/// Parses a Tcl boolean: a number (non-zero is true) or one of `true false yes no on off`
/// (case-insensitive, unique abbreviations allowed).
pub fn parse_bool(s: &str) -> Option<bool> {
    match parse_num(s) {
        Some(Num::Int(i)) => return Some(i != 0),
        Some(Num::Dbl(d)) => return Some(d != 0.0),
        None => {}
    }
    let l = s.trim_matches(is_space).to_ascii_lowercase();
    if l.is_empty() {
        return None;
    }
    for (word, val) in [
        ("true", true),
        ("false", false),
        ("yes", true),
        ("no", false),
    ] {
        if word.starts_with(&l) {
            return Some(val);
        }
    }
    match l.as_str() {
        "on" => Some(true),
        "off" | "of" => Some(false),
        _ => None,
    }
}

/// Parses a list index: an integer, `end`, `end-N`, `end+N`, `M+N` or `M-N`, against a
/// list of length `len`.  Returns `None` for a malformed index.
pub fn parse_index(s: &str, len: usize) -> Option<i64> {
    let t = s.trim();
    let len = len as i64;
    if let Some(rest) = t.strip_prefix("end") {
        if rest.is_empty() {
            return Some(len - 1);
        }
        let off = parse_int(rest)? as i64;
        if !rest.starts_with(['-', '+']) {
            return None;
        }
        return Some(len - 1 + off);
    }
    if let Some(i) = parse_int(t) {
        return Some(i as i64);
    }
    // M+N or M-N
    let bytes = t.as_bytes();
    for k in 1..bytes.len() {
        if bytes[k] == b'+' || bytes[k] == b'-' {
            let a = parse_int(&t[..k])? as i64;
            let b = parse_int(&t[k + 1..])? as i64;
            return Some(if bytes[k] == b'+' { a + b } else { a - b });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ints() {
        assert_eq!(parse_int("010"), Some(8));
        assert_eq!(parse_int(" 0x10 "), Some(16));
        assert_eq!(parse_int("-0b11"), Some(-3));
        assert_eq!(parse_int("08"), None);
        assert_eq!(parse_int("1.0"), None);
        assert_eq!(parse_int(""), None);
        assert_eq!(parse_double("1e1"), Some(10.0));
        assert_eq!(parse_double("abc"), None);
        assert_eq!(parse_bool("yes"), Some(true));
        assert_eq!(parse_index("end-1", 3), Some(1));
    }
}
