//! `format` with Tcl 8.6 semantics, C-printf number conversions, and the Tcl 8.6 rules for
//! turning numbers into strings.

use super::num::{parse_int, parse_num, Num};
use super::{err, wrong_args};
use molt::{ContextID, Interp, MoltResult, Value};

/// Formats a double the way Tcl 8.6 prints it with `tcl_precision` 0: the shortest string
/// that reads back as the same double, always with a `.` or an exponent.
pub fn tcl_double(x: f64) -> String {
    tcl_double_prec(x, 0)
}

/// Formats a double as Tcl 8.6 does for `tcl_precision` `prec` (0 = shortest round-trip):
/// fixed notation for decimal exponents -4..=16 (with `.0` added to integral values),
/// exponential otherwise.
pub fn tcl_double_prec(x: f64, prec: usize) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "Inf".into() } else { "-Inf".into() };
    }
    let s = if prec == 0 {
        format!("{:e}", x)
    } else {
        format!("{:.*e}", prec.min(17) - 1, x)
    };
    let (mant, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let (neg, mant) = match mant.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mant),
    };
    let mut digits: String = mant.chars().filter(|c| *c != '.').collect();
    while digits.len() > 1 && digits.ends_with('0') {
        digits.pop();
    }
    let mut out = String::new();
    if neg {
        out.push('-');
    }
    if !(-4..=16).contains(&exp) {
        out.push_str(&digits[..1]);
        if digits.len() > 1 {
            out.push('.');
            out.push_str(&digits[1..]);
        }
        if exp < 0 {
            if prec == 0 {
                out.push_str(&format!("e-{}", -exp));
            } else {
                out.push_str(&format!("e-{:02}", -exp));
            }
        } else {
            out.push_str(&format!("e+{:02}", exp));
        }
    } else if exp >= 0 {
        let e = exp as usize;
        if digits.len() > e + 1 {
            out.push_str(&digits[..e + 1]);
            out.push('.');
            out.push_str(&digits[e + 1..]);
        } else {
            out.push_str(&digits);
            for _ in digits.len()..e + 1 {
                out.push('0');
            }
            out.push_str(".0");
        }
    } else {
        out.push_str("0.");
        for _ in 0..(-exp - 1) {
            out.push('0');
        }
        out.push_str(&digits);
    }
    out
}

/// Formats a double as Tcl does, honouring the global `tcl_precision` variable.
pub fn tcl_double_interp(interp: &mut Interp, x: f64) -> String {
    let prec = super::get_global(interp, "tcl_precision")
        .and_then(|v| v.as_str().trim().parse::<usize>().ok())
        .unwrap_or(0);
    tcl_double_prec(x, prec)
}

/// C `printf` of one double for conversion `conv` (one of `f e E g G`), with an optional
/// precision and the `#` flag; no width or sign handling.
pub fn c_float(x: f64, conv: char, prec: Option<usize>, alt: bool) -> String {
    if x.is_nan() {
        let s = if x.is_sign_negative() { "-nan" } else { "nan" };
        return if conv.is_ascii_uppercase() {
            s.to_uppercase()
        } else {
            s.into()
        };
    }
    if x.is_infinite() {
        let s = if x < 0.0 { "-inf" } else { "inf" };
        return if conv.is_ascii_uppercase() {
            s.to_uppercase()
        } else {
            s.into()
        };
    }
    let p = prec.unwrap_or(6);
    match conv {
        'f' | 'F' => {
            let mut s = format!("{:.*}", p, x);
            if alt && p == 0 {
                s.push('.');
            }
            s
        }
        'e' | 'E' => {
            let mut s = c_exp(x, p);
            if alt && p == 0 {
                let i = s.find('e').unwrap();
                s.insert(i, '.');
            }
            if conv == 'E' {
                s = s.to_uppercase();
            }
            s
        }
        _ => {
            let p = if p == 0 { 1 } else { p };
            let probe = format!("{:.*e}", p - 1, x);
            let xexp: i32 = probe.split_once('e').unwrap().1.parse().unwrap();
            let mut s = if xexp < -4 || xexp >= p as i32 {
                c_exp(x, p - 1)
            } else {
                format!("{:.*}", (p as i32 - 1 - xexp) as usize, x)
            };
            if alt {
                if !s.contains('.') {
                    match s.find('e') {
                        Some(i) => s.insert(i, '.'),
                        None => s.push('.'),
                    }
                }
            } else if s.contains('.') {
                let (m, e) = match s.find('e') {
                    Some(i) => (s[..i].to_string(), s[i..].to_string()),
                    None => (s.clone(), String::new()),
                };
                let m = m.trim_end_matches('0').trim_end_matches('.');
                s = format!("{}{}", m, e);
            }
            if conv == 'G' {
                s = s.to_uppercase();
            }
            s
        }
    }
}

/// `%.{p}e` as C prints it: at least two exponent digits with a sign.
fn c_exp(x: f64, p: usize) -> String {
    let s = format!("{:.*e}", p, x);
    let (m, e) = s.split_once('e').unwrap();
    let e: i32 = e.parse().unwrap();
    format!("{}e{}{:02}", m, if e < 0 { '-' } else { '+' }, e.abs())
}

/// Parses an argument for a floating-point conversion.
fn float_arg(s: &str) -> Result<f64, molt::Exception> {
    match parse_num(s) {
        Some(Num::Int(i)) => Ok(i as f64),
        Some(Num::Dbl(d)) => Ok(d),
        None if super::num::looks_like_bad_octal(s) => err(&format!(
            "expected floating-point number but got \"{}\" (looks like invalid octal number)",
            s
        )),
        None => err(&format!("expected floating-point number but got \"{}\"", s)),
    }
}

/// Parses an argument for an integer conversion.
fn int_arg(s: &str) -> Result<i128, molt::Exception> {
    match parse_int(s) {
        Some(i) => Ok(i),
        // A bignum: its low 128 bits (conversions keep at most 64 of them).
        None if crate::bignum::parse_big(s).is_some() => {
            let b = crate::bignum::parse_big(s).unwrap_or_default();
            let low = b & crate::bignum::Big::from(u128::MAX);
            Ok(num_traits::ToPrimitive::to_u128(&low).unwrap_or(0) as i128)
        }
        None => err(&format!("expected integer but got \"{}\"", s)),
    }
}

/// Implements Tcl's `format formatString ?arg ...?`.
pub fn cmd_format(_interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("format formatString ?arg ...?");
    }
    let out = tcl_format(argv[1].as_str(), &argv[2..])?;
    Ok(Value::from(out))
}

/// The `format` engine: formats `args` according to `fmt`.
pub fn tcl_format(fmt: &str, args: &[Value]) -> Result<String, molt::Exception> {
    let chars: Vec<char> = fmt.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    let mut next_arg = 0usize;
    let mut used_pos = false;
    let mut used_seq = false;
    let mid = "format string ended in middle of field specifier";
    while i < chars.len() {
        let c = chars[i];
        i += 1;
        if c != '%' {
            out.push(c);
            continue;
        }
        if i >= chars.len() {
            return err(mid);
        }
        if chars[i] == '%' {
            out.push('%');
            i += 1;
            continue;
        }
        // Positional specifier?
        let mut j = i;
        while j < chars.len() && chars[j].is_ascii_digit() {
            j += 1;
        }
        if j > i && j < chars.len() && chars[j] == '$' {
            let n: usize = chars[i..j].iter().collect::<String>().parse().unwrap_or(0);
            if used_seq {
                return err("cannot mix \"%\" and \"%n$\" conversion specifiers");
            }
            used_pos = true;
            if n == 0 || n > args.len() {
                return err("\"%n$\" argument index out of range");
            }
            next_arg = n - 1;
            i = j + 1;
        } else {
            if used_pos {
                return err("cannot mix \"%\" and \"%n$\" conversion specifiers");
            }
            used_seq = true;
        }
        let take = |next_arg: &mut usize| -> Result<String, molt::Exception> {
            if *next_arg >= args.len() {
                if used_pos {
                    return err("\"%n$\" argument index out of range");
                }
                return err("not enough arguments for all format specifiers");
            }
            let v = args[*next_arg].as_str().to_string();
            *next_arg += 1;
            Ok(v)
        };
        let (mut left, mut plus, mut space, mut zero, mut alt) =
            (false, false, false, false, false);
        while i < chars.len() {
            match chars[i] {
                '-' => left = true,
                '+' => plus = true,
                ' ' => space = true,
                '0' => zero = true,
                '#' => alt = true,
                _ => break,
            }
            i += 1;
        }
        let mut width = 0usize;
        if i < chars.len() && chars[i] == '*' {
            let w = int_arg(&take(&mut next_arg)?)?;
            if w < 0 {
                left = true;
            }
            width = w.unsigned_abs() as usize;
            i += 1;
        } else {
            while i < chars.len() && chars[i].is_ascii_digit() {
                width = (width * 10 + chars[i].to_digit(10).unwrap() as usize).min(1 << 20);
                i += 1;
            }
        }
        let mut prec: Option<usize> = None;
        if i < chars.len() && chars[i] == '.' {
            i += 1;
            if i < chars.len() && chars[i] == '*' {
                let p = int_arg(&take(&mut next_arg)?)?;
                prec = Some(p.max(0) as usize);
                i += 1;
            } else {
                let mut p = 0usize;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    p = (p * 10 + chars[i].to_digit(10).unwrap() as usize).min(1 << 20);
                    i += 1;
                }
                prec = Some(p);
            }
        }
        // Size modifiers.
        let mut size = 0; // 0 = long (64), 1 = short, 2 = ll (big)
        if i < chars.len() && chars[i] == 'h' {
            size = 1;
            i += 1;
        } else if i < chars.len() && (chars[i] == 'l' || chars[i] == 'L' || chars[i] == 'j') {
            i += 1;
            if i < chars.len() && chars[i] == 'l' {
                size = 2;
                i += 1;
            }
        } else if i < chars.len() && (chars[i] == 'z' || chars[i] == 't') {
            i += 1;
        }
        if i >= chars.len() {
            return err(mid);
        }
        let conv = chars[i];
        i += 1;
        let mut sign = String::new();
        let mut prefix = String::new();
        let body: String;
        let mut numeric = true;
        match conv {
            's' => {
                let s = take(&mut next_arg)?;
                body = match prec {
                    Some(p) => s.chars().take(p).collect(),
                    None => s,
                };
                numeric = false;
            }
            'c' => {
                let v = int_arg(&take(&mut next_arg)?)?;
                // Tcl 8.6 characters are 16-bit: anything else becomes U+FFFD.
                let c = if (0..=0xFFFF).contains(&v) {
                    char::from_u32(v as u32).unwrap_or('\u{FFFD}')
                } else {
                    '\u{FFFD}'
                };
                body = c.to_string();
                numeric = false;
            }
            'd' | 'i' | 'u' | 'x' | 'X' | 'o' | 'b' => {
                let raw = int_arg(&take(&mut next_arg)?)?;
                let v: i128 = match size {
                    1 => raw as i16 as i128,
                    2 => raw,
                    _ => raw as i64 as i128,
                };
                let unsigned = |v: i128| -> u128 {
                    if v >= 0 {
                        v as u128
                    } else {
                        match size {
                            1 => v as u16 as u128,
                            2 => v as u128,
                            _ => v as u64 as u128,
                        }
                    }
                };
                let mut digits = match conv {
                    'd' | 'i' => {
                        if v < 0 {
                            sign.push('-');
                        } else if plus {
                            sign.push('+');
                        } else if space {
                            sign.push(' ');
                        }
                        v.unsigned_abs().to_string()
                    }
                    'u' => unsigned(v).to_string(),
                    'x' => format!("{:x}", unsigned(v)),
                    'X' => format!("{:X}", unsigned(v)),
                    'b' => format!("{:b}", unsigned(v)),
                    _ => format!("{:o}", unsigned(v)),
                };
                if alt {
                    match conv {
                        'x' => prefix.push_str("0x"),
                        'X' => prefix.push_str("0X"),
                        'b' => prefix.push_str("0b"),
                        'o' if prec.is_none_or(|p| p <= digits.len())
                            && !digits.starts_with('0') =>
                        {
                            prefix.push('0')
                        }
                        _ => {}
                    }
                }
                if let Some(p) = prec {
                    while digits.len() < p {
                        digits.insert(0, '0');
                    }
                    zero = false;
                } else if zero {
                    // Tcl zero-fills integers to the width even with `-`.
                    left = false;
                }
                body = digits;
            }
            'f' | 'F' | 'e' | 'E' | 'g' | 'G' | 'a' | 'A' => {
                let x = float_arg(&take(&mut next_arg)?)?;
                let conv = if conv == 'a' || conv == 'A' {
                    'e'
                } else {
                    conv
                };
                let s = c_float(x, conv, prec, alt);
                let s = match s.strip_prefix('-') {
                    Some(r) => {
                        sign.push('-');
                        r.to_string()
                    }
                    None => {
                        if plus {
                            sign.push('+');
                        } else if space {
                            sign.push(' ');
                        }
                        s
                    }
                };
                if !x.is_finite() {
                    zero = false;
                }
                body = s;
            }
            other => {
                return err(&format!("bad field specifier \"{}\"", other));
            }
        }
        let len = sign.chars().count() + prefix.chars().count() + body.chars().count();
        let pad = width.saturating_sub(len);
        if !numeric {
            // %s and %c: Tcl pads with zeros too when asked, on either side.
            let fill = if zero { '0' } else { ' ' };
            if left {
                out.push_str(&body);
                out.extend(std::iter::repeat_n(fill, pad));
            } else {
                out.extend(std::iter::repeat_n(fill, pad));
                out.push_str(&body);
            }
        } else if left {
            out.push_str(&sign);
            out.push_str(&prefix);
            out.push_str(&body);
            out.extend(std::iter::repeat_n(' ', pad));
        } else if zero && numeric {
            out.push_str(&sign);
            out.push_str(&prefix);
            out.extend(std::iter::repeat_n('0', pad));
            out.push_str(&body);
        } else {
            out.extend(std::iter::repeat_n(' ', pad));
            out.push_str(&sign);
            out.push_str(&prefix);
            out.push_str(&body);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(fmt: &str, args: &[&str]) -> String {
        let a: Vec<Value> = args.iter().map(|s| Value::from(*s)).collect();
        match tcl_format(fmt, &a) {
            Ok(s) => s,
            Err(e) => format!("ERR {}", e.value()),
        }
    }

    #[test]
    fn doubles_print_like_tcl() {
        // Verified with tclsh 8.6.13.
        assert_eq!(tcl_double(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(tcl_double(2.0), "2.0");
        assert_eq!(tcl_double(1e20), "1e+20");
        assert_eq!(tcl_double(1e16), "10000000000000000.0");
        assert_eq!(tcl_double(1e17), "1e+17");
        assert_eq!(tcl_double(1e-4), "0.0001");
        assert_eq!(tcl_double(1e-5), "1e-5");
        assert_eq!(tcl_double(1.0 / 3e10), "3.3333333333333335e-11");
        assert_eq!(tcl_double(-0.0), "-0.0");
        assert_eq!(tcl_double(1.2345e16), "12345000000000000.0");
        assert_eq!(tcl_double(f64::INFINITY), "Inf");
        assert_eq!(tcl_double(f64::NEG_INFINITY), "-Inf");
    }

    #[test]
    fn format_matches_tclsh() {
        // Verified with tclsh 8.6.13.
        assert_eq!(f("%04d", &["7"]), "0007");
        assert_eq!(f("%.3f", &["2"]), "2.000");
        assert_eq!(f("%g", &["0.0001"]), "0.0001");
        assert_eq!(f("%g", &["1000000"]), "1e+06");
        assert_eq!(f("%g", &["1e-5"]), "1e-05");
        assert_eq!(f("%g", &["123456789"]), "1.23457e+08");
        assert_eq!(f("%#g", &["1"]), "1.00000");
        assert_eq!(f("%e", &["12345.678"]), "1.234568e+04");
        assert_eq!(f("%#x", &["255"]), "0xff");
        assert_eq!(f("%#o", &["8"]), "010");
        assert_eq!(f("%+d", &["5"]), "+5");
        assert_eq!(f("% d", &["5"]), " 5");
        assert_eq!(f("%c", &["65"]), "A");
        assert_eq!(f("%5.2s", &["abcdef"]), "   ab");
        assert_eq!(f("%*d", &["5", "3"]), "    3");
        assert_eq!(f("%2$s %1$s", &["a", "b"]), "b a");
        assert_eq!(f("%.0f", &["2.5"]), "2");
        assert_eq!(f("%.0f", &["3.5"]), "4");
        assert_eq!(f("%x", &["-1"]), "ffffffffffffffff");
        assert_eq!(f("%u", &["-1"]), "18446744073709551615");
        assert_eq!(f("%hd", &["70000"]), "4464");
        assert_eq!(f("%o", &["-1"]), "1777777777777777777777");
        assert_eq!(f("%.3e", &["0"]), "0.000e+00");
        assert_eq!(f("%G", &["1e-10"]), "1E-10");
        assert_eq!(f("%i", &["0x1f"]), "31");
        assert_eq!(f("%d", &["99999999999999999999"]), "7766279631452241919");
        assert_eq!(f("%d", &["x"]), "ERR expected integer but got \"x\"");
        assert_eq!(f("%d", &["3.0"]), "ERR expected integer but got \"3.0\"");
        assert_eq!(
            f("%d", &[]),
            "ERR not enough arguments for all format specifiers"
        );
        assert_eq!(f("%q", &["1"]), "ERR bad field specifier \"q\"");
        assert_eq!(f("%5.2f%%", &["12.345"]), "12.35%");
    }
}
