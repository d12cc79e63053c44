//! `clock format`: the `%` codes, rendered in the C locale.

use super::calendar::{fields, is_leap, iso_week, Fields, MONTHS, WDAYS};
use super::zone::Zone;

/// Formats UTC instant `t` in `zone` with Tcl's `clock format` codes.
pub fn format_time(t: i64, fmt: &str, zone: &Zone) -> String {
    let (off, abbrev) = zone.offset_at(t);
    let local = t + off;
    let f = fields(local);
    let mut out = String::new();
    let mut it = fmt.chars().peekable();
    while let Some(c) = it.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        let mut code = match it.next() {
            Some(c) => c,
            None => {
                out.push('%');
                break;
            }
        };
        if code == 'E' || code == 'O' {
            match it.peek().copied() {
                Some(n) if code == 'E' && n == 'E' => {
                    it.next();
                    out.push_str(if f.y > 0 { "C.E." } else { "B.C.E." });
                    continue;
                }
                Some(n) if code == 'O' && (n == 'u' || n == 'w') => {
                    it.next();
                    let w = if n == 'u' && f.wday == 0 { 7 } else { f.wday };
                    out.push_str(&format!("{:02}", w));
                    continue;
                }
                Some(n) if "CyYxXcdeHIkmMSuwly".contains(n) => {
                    it.next();
                    code = n;
                }
                _ => {
                    out.push('%');
                    out.push(code);
                    continue;
                }
            }
        }
        format_code(&mut out, code, t, &f, off, &abbrev);
    }
    out
}

fn format_code(out: &mut String, code: char, t: i64, f: &Fields, off: i64, abbrev: &str) {
    let h12 = if f.hh % 12 == 0 { 12 } else { f.hh % 12 };
    let sub = |out: &mut String, s: &str| {
        for (i, part) in s.split('%').enumerate() {
            if i == 0 {
                out.push_str(part);
                continue;
            }
            let mut cs = part.chars();
            if let Some(c) = cs.next() {
                format_code(out, c, t, f, off, abbrev);
                out.push_str(cs.as_str());
            }
        }
    };
    match code {
        'a' => out.push_str(&WDAYS[f.wday as usize][..3]),
        'A' => out.push_str(WDAYS[f.wday as usize]),
        'b' | 'h' => out.push_str(&MONTHS[f.m as usize - 1][..3]),
        'B' => out.push_str(MONTHS[f.m as usize - 1]),
        'c' => sub(out, "%a %b %e %H:%M:%S %Y"),
        'C' => out.push_str(&format!("{:02}", f.y.div_euclid(100))),
        'd' => out.push_str(&format!("{:02}", f.d)),
        'D' => sub(out, "%m/%d/%Y"),
        'e' => out.push_str(&format!("{:2}", f.d)),
        'g' => out.push_str(&format!("{:02}", iso_week(f).0.rem_euclid(100))),
        'G' => out.push_str(&format!("{:04}", iso_week(f).0)),
        'H' => out.push_str(&format!("{:02}", f.hh)),
        'I' => out.push_str(&format!("{:02}", h12)),
        'j' => out.push_str(&format!("{:03}", f.doy)),
        'J' => out.push_str(&(f.days + 2440588).to_string()),
        'k' => out.push_str(&format!("{:2}", f.hh)),
        'l' => out.push_str(&format!("{:2}", h12)),
        'm' => out.push_str(&format!("{:02}", f.m)),
        'M' => out.push_str(&format!("{:02}", f.mm)),
        'n' => out.push('\n'),
        'N' => out.push_str(&format!("{:2}", f.m)),
        'p' => out.push_str(if f.hh < 12 { "AM" } else { "PM" }),
        'P' => out.push_str(if f.hh < 12 { "am" } else { "pm" }),
        'Q' => {
            let len = if is_leap(f.y) { 366 } else { 365 };
            let frac = 1000 * (f.doy - 1) / len;
            let tenth = (f.days * 86400 + f.hh * 3600 + f.mm * 60 + f.ss).rem_euclid(86400) / 8640;
            out.push_str(&format!("Stardate {:02}{:03}.{}", f.y - 1946, frac, tenth));
        }
        'r' => sub(out, "%I:%M:%S %P"),
        'R' => sub(out, "%H:%M"),
        's' => out.push_str(&t.to_string()),
        'S' => out.push_str(&format!("{:02}", f.ss)),
        't' => out.push('\t'),
        'T' => sub(out, "%H:%M:%S"),
        'u' => out.push_str(&(if f.wday == 0 { 7 } else { f.wday }).to_string()),
        'U' => out.push_str(&format!("{:02}", (f.doy - 1 + 7 - f.wday) / 7)),
        'V' => out.push_str(&format!("{:02}", iso_week(f).1)),
        'w' => out.push_str(&f.wday.to_string()),
        'W' => out.push_str(&format!("{:02}", (f.doy - 1 + 7 - (f.wday + 6) % 7) / 7)),
        'x' => sub(out, "%m/%d/%Y"),
        'X' => sub(out, "%H:%M:%S"),
        'y' => out.push_str(&format!("{:02}", f.y.rem_euclid(100))),
        'Y' => out.push_str(&format!("{:04}", f.y)),
        'z' => {
            let a = off.abs();
            let sign = if off < 0 { '-' } else { '+' };
            if a % 60 != 0 {
                out.push_str(&format!(
                    "{}{:02}{:02}{:02}",
                    sign,
                    a / 3600,
                    a % 3600 / 60,
                    a % 60
                ));
            } else {
                out.push_str(&format!("{}{:02}{:02}", sign, a / 3600, a % 3600 / 60));
            }
        }
        'Z' => out.push_str(abbrev),
        '+' => sub(out, "%a %b %e %H:%M:%S %Z %Y"),
        '%' => out.push('%'),
        o => {
            out.push('%');
            out.push(o);
        }
    }
}
