//! Argument conversion for VFleet commands, with Tcl 8.6's own error messages.

use molt::types::{Exception, Value};

/// `wrong # args: should be "USAGE"` unless `argv.len()` is `want`.
pub fn expect_args(argv: &[Value], want: usize, usage: &str) -> Result<(), Exception> {
    if argv.len() == want {
        Ok(())
    } else {
        Err(wrong_args(usage))
    }
}

/// The Tcl error `wrong # args: should be "USAGE"`.
pub fn wrong_args(usage: &str) -> Exception {
    Exception::molt_err(Value::from(format!("wrong # args: should be \"{usage}\"")))
}

/// A Tcl error with message `msg`.
pub fn tcl_error(msg: impl Into<String>) -> Exception {
    Exception::molt_err(Value::from(msg.into()))
}

/// A real number, or `expected floating-point number but got "x"`.
pub fn float(v: &Value) -> Result<f32, Exception> {
    let s = v.as_str().trim();
    let parsed = s
        .parse::<f64>()
        .ok()
        .or_else(|| parse_tcl_int(s).map(|i| i as f64));
    match parsed {
        Some(f) if !s.is_empty() => Ok(f as f32),
        _ => Err(tcl_error(format!(
            "expected floating-point number but got \"{}\"",
            v.as_str()
        ))),
    }
}

/// A real number that is finite once stored as `f32`, or `expected finite
/// floating-point number but got "x"` (for `nan`, `inf`, and numbers beyond `f32`'s range
/// such as `1e300`). Every command that puts a number into the camera, the orientation or
/// the opacity scale reads it with this: a non-finite view has no picture.
pub fn finite_float(v: &Value) -> Result<f32, Exception> {
    let f = float(v)?;
    if f.is_finite() {
        Ok(f)
    } else {
        Err(tcl_error(format!(
            "expected finite floating-point number but got \"{}\"",
            v.as_str()
        )))
    }
}

/// An integer (decimal, `0x` hex, `0o`/`0b`), or `expected integer but got "x"`.
pub fn int(v: &Value) -> Result<i64, Exception> {
    parse_tcl_int(v.as_str().trim())
        .ok_or_else(|| tcl_error(format!("expected integer but got \"{}\"", v.as_str())))
}

fn parse_tcl_int(s: &str) -> Option<i64> {
    let (neg, body) = match s.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, s.strip_prefix('+').unwrap_or(s)),
    };
    let lower = body.to_ascii_lowercase();
    let v = if let Some(h) = lower.strip_prefix("0x") {
        i64::from_str_radix(h, 16).ok()?
    } else if let Some(o) = lower.strip_prefix("0o") {
        i64::from_str_radix(o, 8).ok()?
    } else if let Some(b) = lower.strip_prefix("0b") {
        i64::from_str_radix(b, 2).ok()?
    } else if body.is_empty() || !body.bytes().all(|c| c.is_ascii_digit()) {
        return None;
    } else {
        body.parse::<i64>().ok()?
    };
    Some(if neg { -v } else { v })
}

/// A Tcl boolean (`1/0`, any number, and unique prefixes of `true/false/yes/no/on/off`),
/// or `expected boolean value but got "x"`.
pub fn boolean(v: &Value) -> Result<bool, Exception> {
    let s = v.as_str().trim().to_ascii_lowercase();
    if let Ok(f) = s.parse::<f64>() {
        return Ok(f != 0.0);
    }
    if let Some(i) = parse_tcl_int(&s) {
        return Ok(i != 0);
    }
    let words: [(&str, bool, usize); 6] = [
        ("true", true, 1),
        ("false", false, 1),
        ("yes", true, 1),
        ("no", false, 1),
        ("on", true, 2),
        ("off", false, 2),
    ];
    for (word, val, min) in words {
        if s.len() >= min && word.starts_with(s.as_str()) {
            return Ok(val);
        }
    }
    Err(tcl_error(format!(
        "expected boolean value but got \"{}\"",
        v.as_str()
    )))
}

/// A file name argument as Tcl 8.6 reads one: `~` or `~/...` at its start stands for
/// `$HOME` (left as typed when `HOME` is not set). Every VFleet command that takes a file
/// name reads it through this.
pub fn file_name(v: &Value) -> String {
    home_path(v.as_str())
}

/// [`file_name`] for a word already taken as text (Tcl's own rule,
/// [`tcl86::io::home_path`]).
pub fn home_path(word: &str) -> String {
    tcl86::io::home_path(word)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_give_tcl_messages() {
        assert_eq!(float(&Value::from("2.5")).unwrap(), 2.5);
        assert_eq!(float(&Value::from("3")).unwrap(), 3.0);
        let e = float(&Value::from("x")).unwrap_err();
        assert_eq!(
            e.value().as_str(),
            "expected floating-point number but got \"x\""
        );
        assert_eq!(int(&Value::from("0x10")).unwrap(), 16);
        assert_eq!(
            int(&Value::from("1.5")).unwrap_err().value().as_str(),
            "expected integer but got \"1.5\""
        );
        assert!(boolean(&Value::from("yes")).unwrap());
        assert!(!boolean(&Value::from("of")).unwrap());
        assert!(boolean(&Value::from("on")).unwrap());
        assert!(boolean(&Value::from("o")).is_err());
        assert!(!boolean(&Value::from("0")).unwrap());
    }

    #[test]
    fn finite_float_refuses_nan_inf_and_overflow() {
        assert_eq!(finite_float(&Value::from("-2.5")).unwrap(), -2.5);
        for bad in ["nan", "NaN", "inf", "-Inf", "1e300", "-1e39"] {
            assert_eq!(
                finite_float(&Value::from(bad))
                    .unwrap_err()
                    .value()
                    .as_str(),
                format!("expected finite floating-point number but got \"{bad}\"")
            );
        }
        assert_eq!(
            finite_float(&Value::from("x"))
                .unwrap_err()
                .value()
                .as_str(),
            "expected floating-point number but got \"x\""
        );
    }
}
