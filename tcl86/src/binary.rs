//! `binary format`, `binary scan`, `binary encode|decode hex|base64`.
//!
//! A Tcl byte array is a string whose characters are all below U+0100, one character a
//! byte; `binary scan` reads the low eight bits of each character, as Tcl does.

use crate::num::{parse_double, parse_int};
use crate::{err, wrong_args};
use molt::{ContextID, Exception, Interp, MoltResult, Value};

fn bytes_of(s: &str) -> Vec<u8> {
    s.chars().map(|c| c as u32 as u8).collect()
}

fn string_of(b: &[u8]) -> String {
    b.iter().map(|&c| c as char).collect()
}

/// A count after a field letter.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Count {
    None,
    Star,
    N(usize),
}

/// Splits a format string into (type, unsigned flag, count) fields.
fn fields(fmt: &str) -> Result<Vec<(char, bool, Count)>, Exception> {
    let c: Vec<char> = fmt.chars().collect();
    let mut i = 0;
    let mut out = Vec::new();
    while i < c.len() {
        let t = c[i];
        i += 1;
        if t.is_whitespace() {
            continue;
        }
        if !"aAbBhHcsStiInwWmfrRdqQxX@".contains(t) {
            return err(&format!("bad field specifier \"{}\"", t));
        }
        let mut unsigned = false;
        if i < c.len() && c[i] == 'u' {
            unsigned = true;
            i += 1;
        }
        let count = if i < c.len() && c[i] == '*' {
            i += 1;
            Count::Star
        } else if i < c.len() && c[i].is_ascii_digit() {
            let s = i;
            while i < c.len() && c[i].is_ascii_digit() {
                i += 1;
            }
            Count::N(
                c[s..i]
                    .iter()
                    .collect::<String>()
                    .parse()
                    .unwrap_or(usize::MAX),
            )
        } else {
            Count::None
        };
        out.push((t, unsigned, count));
    }
    Ok(out)
}

/// Width in bytes and byte order (true: big-endian) of a numeric field type.
fn num_type(t: char) -> Option<(usize, bool, bool)> {
    // (width, big endian, float)
    Some(match t {
        'c' => (1, false, false),
        's' | 't' => (2, false, false),
        'S' => (2, true, false),
        'i' | 'n' => (4, false, false),
        'I' => (4, true, false),
        'w' | 'm' => (8, false, false),
        'W' => (8, true, false),
        'f' | 'r' => (4, false, true),
        'R' => (4, true, true),
        'd' | 'q' => (8, false, true),
        'Q' => (8, true, true),
        _ => return None,
    })
}

fn int_arg(s: &str) -> Result<i128, Exception> {
    match parse_int(s) {
        Some(n) => Ok(n),
        None => err(&format!("expected integer but got \"{}\"", s)),
    }
}

fn put_num(out: &mut Vec<u8>, pos: &mut usize, t: char, v: &str) -> Result<(), Exception> {
    let (w, be, float) = num_type(t).expect("numeric type");
    let mut b: Vec<u8> = if float {
        let d = match parse_double(v) {
            Some(d) => d,
            None => return err(&format!("expected floating-point number but got \"{}\"", v)),
        };
        if w == 4 {
            (d as f32).to_le_bytes().to_vec()
        } else {
            d.to_le_bytes().to_vec()
        }
    } else {
        let n = int_arg(v)?;
        (n as u128).to_le_bytes()[..w].to_vec()
    };
    if be {
        b.reverse();
    }
    write_at(out, pos, &b);
    Ok(())
}

fn write_at(out: &mut Vec<u8>, pos: &mut usize, b: &[u8]) {
    if out.len() < *pos + b.len() {
        out.resize(*pos + b.len(), 0);
    }
    out[*pos..*pos + b.len()].copy_from_slice(b);
    *pos += b.len();
}

/// `binary format formatString ?arg ...?`.
fn format(argv: &[Value]) -> MoltResult {
    if argv.len() < 3 {
        return wrong_args("binary format formatString ?arg ...?");
    }
    let mut args = argv[3..].iter();
    let mut out: Vec<u8> = Vec::new();
    let mut pos = 0usize;
    let not_enough = || err("not enough arguments for all format specifiers");
    for (t, _, count) in fields(argv[2].as_str())? {
        match t {
            'a' | 'A' | 'b' | 'B' | 'h' | 'H' => {
                let Some(arg) = args.next() else {
                    return not_enough();
                };
                let s = arg.as_str();
                let bytes: Vec<u8> = match t {
                    'a' | 'A' => {
                        let src = bytes_of(s);
                        let n = match count {
                            Count::None => 1,
                            Count::Star => src.len(),
                            Count::N(n) => n,
                        };
                        let pad = if t == 'a' { 0 } else { b' ' };
                        (0..n).map(|i| src.get(i).copied().unwrap_or(pad)).collect()
                    }
                    _ => {
                        let digits: Vec<char> = s.chars().collect();
                        let n = match count {
                            Count::None => 1,
                            Count::Star => digits.len(),
                            Count::N(n) => n,
                        };
                        let bits_per = if t == 'b' || t == 'B' { 1 } else { 4 };
                        let per_byte = 8 / bits_per;
                        let mut v = vec![0u8; n.div_ceil(per_byte)];
                        for (i, &ch) in digits.iter().take(n).enumerate() {
                            let val = match (bits_per, ch.to_digit(16)) {
                                (1, Some(d)) if d < 2 => d as u8,
                                (4, Some(d)) => d as u8,
                                (1, _) => {
                                    return err(&format!(
                                        "expected binary string but got \"{}\" instead",
                                        s
                                    ))
                                }
                                _ => {
                                    return err(&format!(
                                        "expected hexadecimal string but got \"{}\" instead",
                                        s
                                    ))
                                }
                            };
                            let byte = i / per_byte;
                            let slot = i % per_byte;
                            let shift = match t {
                                'b' => slot,
                                'B' => 7 - slot,
                                'h' => 4 * slot,
                                _ => 4 * (1 - slot),
                            };
                            v[byte] |= val << shift;
                        }
                        v
                    }
                };
                write_at(&mut out, &mut pos, &bytes);
            }
            'x' => {
                let n = match count {
                    Count::None => 1,
                    Count::Star => return err("cannot use \"*\" in format string with \"x\""),
                    Count::N(n) => n,
                };
                write_at(&mut out, &mut pos, &vec![0u8; n]);
            }
            'X' => {
                let n = match count {
                    Count::None => 1,
                    Count::Star => pos,
                    Count::N(n) => n,
                };
                pos = pos.saturating_sub(n);
            }
            '@' => match count {
                Count::None => return err("missing count for \"@\" field specifier"),
                Count::Star => pos = out.len(),
                Count::N(n) => {
                    if out.len() < n {
                        out.resize(n, 0);
                    }
                    pos = n;
                }
            },
            _ => {
                let Some(arg) = args.next() else {
                    return not_enough();
                };
                match count {
                    Count::None => put_num(&mut out, &mut pos, t, arg.as_str())?,
                    _ => {
                        let items = crate::lists::as_list(arg)?;
                        let n = match count {
                            Count::N(n) => n,
                            _ => items.len(),
                        };
                        if n > items.len() {
                            return err("number of elements in list does not match count");
                        }
                        for it in items.iter().take(n) {
                            put_num(&mut out, &mut pos, t, it.as_str())?;
                        }
                    }
                }
            }
        }
    }
    Ok(Value::from(string_of(&out)))
}

fn get_num(b: &[u8], t: char, unsigned: bool) -> Value {
    let (w, be, float) = num_type(t).expect("numeric type");
    let mut v = b[..w].to_vec();
    if be {
        v.reverse();
    }
    if float {
        let d = if w == 4 {
            f32::from_le_bytes(v[..4].try_into().unwrap()) as f64
        } else {
            f64::from_le_bytes(v[..8].try_into().unwrap())
        };
        return Value::from(crate::format::tcl_double(d));
    }
    let mut raw = [0u8; 16];
    raw[..w].copy_from_slice(&v);
    let u = u128::from_le_bytes(raw);
    if unsigned {
        return Value::from(u.to_string());
    }
    let shift = 128 - 8 * w as u32;
    let s = ((u << shift) as i128) >> shift;
    Value::from(s.to_string())
}

/// `binary scan string formatString ?varName ...?`.
fn scan(interp: &mut Interp, argv: &[Value]) -> MoltResult {
    if argv.len() < 4 {
        return wrong_args("binary scan value formatString ?varName ...?");
    }
    let data = bytes_of(argv[2].as_str());
    let mut vars = argv[4..].iter();
    let mut pos = 0usize;
    let mut set = 0i64;
    let not_enough = || err("not enough arguments for all format specifiers");
    for (t, unsigned, count) in fields(argv[3].as_str())? {
        let avail = data.len().saturating_sub(pos);
        match t {
            'x' => {
                match count {
                    Count::Star => pos = data.len(),
                    Count::None => pos += 1,
                    Count::N(n) => pos += n,
                }
                if pos > data.len() {
                    pos = data.len();
                }
                continue;
            }
            'X' => {
                let n = match count {
                    Count::None => 1,
                    Count::Star => pos,
                    Count::N(n) => n,
                };
                pos = pos.saturating_sub(n);
                continue;
            }
            '@' => {
                match count {
                    Count::None => return err("missing count for \"@\" field specifier"),
                    Count::Star => pos = data.len(),
                    Count::N(n) => pos = n.min(data.len()),
                }
                continue;
            }
            _ => {}
        }
        let Some(var) = vars.next() else {
            return not_enough();
        };
        let value = match t {
            'a' | 'A' => {
                let n = match count {
                    Count::None => 1,
                    Count::Star => avail,
                    Count::N(n) => n,
                };
                if n > avail {
                    break;
                }
                let mut s = &data[pos..pos + n];
                pos += n;
                if t == 'A' {
                    while let Some((&last, rest)) = s.split_last() {
                        if last == b' ' || last == 0 {
                            s = rest;
                        } else {
                            break;
                        }
                    }
                }
                Value::from(string_of(s))
            }
            'b' | 'B' | 'h' | 'H' => {
                let per_byte = if t == 'b' || t == 'B' { 8 } else { 2 };
                let n = match count {
                    Count::None => 1,
                    Count::Star => avail * per_byte,
                    Count::N(n) => n,
                };
                if n.div_ceil(per_byte) > avail {
                    break;
                }
                let mut s = String::with_capacity(n);
                for i in 0..n {
                    let byte = data[pos + i / per_byte];
                    let slot = i % per_byte;
                    let d = match t {
                        'b' => (byte >> slot) & 1,
                        'B' => (byte >> (7 - slot)) & 1,
                        'h' => (byte >> (4 * slot)) & 0xf,
                        _ => (byte >> (4 * (1 - slot))) & 0xf,
                    };
                    s.push(std::char::from_digit(d as u32, 16).unwrap_or('0'));
                }
                pos += n.div_ceil(per_byte);
                Value::from(s)
            }
            _ => {
                let (w, _, _) = num_type(t).expect("numeric type");
                match count {
                    Count::None => {
                        if w > avail {
                            break;
                        }
                        let v = get_num(&data[pos..], t, unsigned);
                        pos += w;
                        v
                    }
                    _ => {
                        let n = match count {
                            Count::N(n) => n,
                            _ => avail / w,
                        };
                        if n * w > avail {
                            break;
                        }
                        let items: Vec<Value> = (0..n)
                            .map(|i| get_num(&data[pos + i * w..], t, unsigned))
                            .collect();
                        pos += n * w;
                        crate::tcl_list(items)
                    }
                }
            }
        };
        interp.set_var(var, value)?;
        set += 1;
    }
    Ok(Value::from(set))
}

const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

fn encode(argv: &[Value]) -> MoltResult {
    if argv.len() < 4 {
        return wrong_args(&format!(
            "binary encode {} ?-option value ...? data",
            argv.get(2).map(|v| v.as_str()).unwrap_or("format")
        ));
    }
    let data = bytes_of(argv[argv.len() - 1].as_str());
    match argv[2].as_str() {
        "hex" => Ok(Value::from(
            data.iter()
                .map(|b| format!("{:02x}", b))
                .collect::<String>(),
        )),
        "base64" => {
            let mut s = String::new();
            for chunk in data.chunks(3) {
                let b = [
                    chunk[0],
                    *chunk.get(1).unwrap_or(&0),
                    *chunk.get(2).unwrap_or(&0),
                ];
                let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
                for k in 0..4 {
                    if k <= chunk.len() {
                        s.push(B64[(n >> (18 - 6 * k) & 63) as usize] as char);
                    } else {
                        s.push('=');
                    }
                }
            }
            Ok(Value::from(s))
        }
        o => err(&format!(
            "bad format \"{}\": must be base64, hex, or uuencode",
            o
        )),
    }
}

fn decode(argv: &[Value]) -> MoltResult {
    if argv.len() < 4 {
        return wrong_args(&format!(
            "binary decode {} ?-option value ...? data",
            argv.get(2).map(|v| v.as_str()).unwrap_or("format")
        ));
    }
    let text = argv[argv.len() - 1].as_str();
    match argv[2].as_str() {
        "hex" => {
            let mut digits = Vec::new();
            for (i, c) in text.chars().enumerate() {
                if c.is_whitespace() {
                    continue;
                }
                match c.to_digit(16) {
                    Some(d) => digits.push(d),
                    None => {
                        return err(&format!(
                            "invalid hexadecimal digit \"{}\" at position {}",
                            c, i
                        ))
                    }
                }
            }
            let bytes: Vec<u8> = digits
                .chunks(2)
                .filter(|c| c.len() == 2)
                .map(|c| (c[0] * 16 + c[1]) as u8)
                .collect();
            Ok(Value::from(string_of(&bytes)))
        }
        "base64" => {
            let mut bits = 0u32;
            let mut nbits = 0;
            let mut out = Vec::new();
            for c in text.chars() {
                if c == '=' {
                    break;
                }
                if c.is_whitespace() {
                    continue;
                }
                // Without -strict, characters outside the alphabet are skipped.
                let Some(v) = B64.iter().position(|&b| b as char == c) else {
                    continue;
                };
                bits = bits << 6 | v as u32;
                nbits += 6;
                if nbits >= 8 {
                    nbits -= 8;
                    out.push((bits >> nbits) as u8);
                    bits &= (1 << nbits) - 1;
                }
            }
            Ok(Value::from(string_of(&out)))
        }
        o => err(&format!(
            "bad format \"{}\": must be base64, hex, or uuencode",
            o
        )),
    }
}

/// Implements Tcl's `binary format|scan|encode|decode`.
pub fn cmd_binary(interp: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("binary subcommand ?arg ...?");
    }
    match argv[1].as_str() {
        "format" => format(argv),
        "scan" => scan(interp, argv),
        "encode" => encode(argv),
        "decode" => decode(argv),
        o => err(&format!(
            "unknown or ambiguous subcommand \"{}\": must be decode, encode, format, or scan",
            o
        )),
    }
}
