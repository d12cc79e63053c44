//! `clock scan -format`: reading a date against explicit `%` codes, and the month and
//! weekday names both kinds of scanning share.

use super::calendar::{days_from_civil, fields, iso_week, MONTHS, WDAYS};
use super::freeform::zone_abbrev;
use super::zone::fixed_offset;
use super::zone::Zone;

/// The month (1-12) a name or abbreviation stands for.
pub(super) fn month_of(word: &str) -> Option<i64> {
    let w = word.to_ascii_lowercase();
    let w = w.trim_end_matches('.');
    if w.len() < 3 {
        return None;
    }
    MONTHS
        .iter()
        .position(|m| {
            let m = m.to_ascii_lowercase();
            m == w || (w.len() == 3 && m.starts_with(w)) || (w == "sept" && m == "september")
        })
        .map(|i| i as i64 + 1)
}

/// The weekday (0 = Sunday) a name or abbreviation stands for.
pub(super) fn weekday_of(word: &str) -> Option<i64> {
    let w = word.to_ascii_lowercase();
    let w = w.trim_end_matches('.');
    if w.len() < 3 {
        return None;
    }
    WDAYS
        .iter()
        .position(|d| {
            let d = d.to_ascii_lowercase();
            d == w
                || (w.len() == 3 && d.starts_with(w))
                || matches!(w, "tues" | "wednes" | "thur" | "thurs") && d.starts_with(w)
        })
        .map(|i| i as i64)
}

/// Scans `text` with a `clock scan -format` format.
pub(super) fn scan_format(text: &str, fmt: &str, base: i64, zone: &Zone) -> Option<i64> {
    let s: Vec<char> = text.trim().chars().collect();
    let mut p = 0;
    let (mut y, mut m, mut d, mut doy) = (None, None, None, None);
    let (mut hh, mut mi, mut ss) = (None::<i64>, None::<i64>, None::<i64>);
    let mut pm: Option<bool> = None;
    let mut epoch = None;
    let mut julian = None;
    let (mut iso_y, mut iso_w, mut iso_u) = (None, None, None);
    let mut off: Option<i64> = None;
    let mut century: Option<i64> = None;
    let mut yy: Option<i64> = None;
    let skip_ws = |p: &mut usize| {
        while *p < s.len() && s[*p].is_whitespace() {
            *p += 1;
        }
    };
    let num = |p: &mut usize, max: usize, signed: bool| -> Option<i64> {
        let start = *p;
        let mut neg = false;
        if signed && *p < s.len() && (s[*p] == '-' || s[*p] == '+') {
            neg = s[*p] == '-';
            *p += 1;
        }
        let ds = *p;
        while *p < s.len() && *p - ds < max && s[*p].is_ascii_digit() {
            *p += 1;
        }
        if *p == ds {
            *p = start;
            return None;
        }
        let v: i64 = s[ds..*p].iter().collect::<String>().parse().ok()?;
        Some(if neg { -v } else { v })
    };
    let word = |p: &mut usize| -> String {
        let start = *p;
        while *p < s.len() && (s[*p].is_alphabetic() || s[*p] == '.') {
            *p += 1;
        }
        s[start..*p].iter().collect()
    };
    let expanded = fmt
        .replace("%D", "%m/%d/%Y")
        .replace("%T", "%H:%M:%S")
        .replace("%R", "%H:%M")
        .replace("%x", "%m/%d/%Y")
        .replace("%X", "%H:%M:%S")
        .replace("%r", "%I:%M:%S %p")
        .replace("%c", "%a %b %e %H:%M:%S %Y");
    let f: Vec<char> = expanded.chars().collect();
    let mut i = 0;
    while i < f.len() {
        let c = f[i];
        if c.is_whitespace() {
            skip_ws(&mut p);
            i += 1;
            continue;
        }
        if c != '%' || i + 1 >= f.len() {
            if p < s.len() && s[p] == c {
                p += 1;
                i += 1;
                continue;
            }
            return None;
        }
        let mut code = f[i + 1];
        i += 2;
        if (code == 'E' || code == 'O') && i < f.len() {
            code = f[i];
            i += 1;
        }
        match code {
            'Y' => y = Some(num(&mut p, 4, false)?),
            'y' => yy = Some(num(&mut p, 2, false)?),
            'C' => century = Some(num(&mut p, 2, false)?),
            'm' => m = Some(num(&mut p, 2, false)?),
            'd' | 'e' => {
                skip_ws(&mut p);
                d = Some(num(&mut p, 2, false)?)
            }
            'j' => doy = Some(num(&mut p, 3, false)?),
            'H' | 'k' | 'I' | 'l' => {
                skip_ws(&mut p);
                hh = Some(num(&mut p, 2, false)?)
            }
            'M' => mi = Some(num(&mut p, 2, false)?),
            'S' => ss = Some(num(&mut p, 2, false)?),
            's' => epoch = Some(num(&mut p, 19, true)?),
            'J' => julian = Some(num(&mut p, 19, false)?),
            'G' => iso_y = Some(num(&mut p, 4, false)?),
            'V' => iso_w = Some(num(&mut p, 2, false)?),
            'u' | 'w' => {
                let v = num(&mut p, 1, false)?;
                iso_u = Some(if code == 'w' && v == 0 { 7 } else { v });
            }
            'b' | 'B' | 'h' => m = Some(month_of(&word(&mut p))?),
            'a' | 'A' => {
                let wd = weekday_of(&word(&mut p))?;
                iso_u = Some(if wd == 0 { 7 } else { wd });
            }
            'p' | 'P' => {
                let w = word(&mut p).to_ascii_lowercase().replace('.', "");
                pm = Some(match w.as_str() {
                    "am" => false,
                    "pm" => true,
                    _ => return None,
                });
            }
            'z' => {
                let start = p;
                while p < s.len()
                    && (s[p] == '+' || s[p] == '-' || s[p] == ':' || s[p].is_ascii_digit())
                {
                    p += 1;
                }
                let z: String = s[start..p].iter().collect();
                off = Some(fixed_offset(&z)?);
            }
            'Z' => {
                let start = p;
                while p < s.len() && !s[p].is_whitespace() {
                    p += 1;
                }
                let z: String = s[start..p].iter().collect();
                off = Some(match fixed_offset(&z) {
                    Some(o) => o,
                    None => zone_abbrev(&z.to_ascii_lowercase())?,
                });
            }
            'n' | 't' => skip_ws(&mut p),
            '%' if p < s.len() && s[p] == '%' => p += 1,
            _ => return None,
        }
    }
    if p != s.len() {
        return None;
    }
    if let Some(e) = epoch {
        return Some(e);
    }
    if let Some(v) = yy {
        y = Some(match century {
            Some(c) => c * 100 + v,
            None if v < 38 => 2000 + v,
            None => 1900 + v,
        });
    }
    let mut secs_of_day = 0;
    if hh.is_some() || mi.is_some() || ss.is_some() {
        let mut h = hh.unwrap_or(0);
        if let Some(pm) = pm {
            h %= 12;
            if pm {
                h += 12;
            }
        }
        secs_of_day = h * 3600 + mi.unwrap_or(0) * 60 + ss.unwrap_or(0);
    }
    let base_local = base + zone.offset_at(base).0;
    let bf = fields(base_local);
    // Monday of ISO week 1 of year `gy` is the Monday on or before January 4th.
    let iso_day = |gy: i64, w: i64, u: i64| {
        let jan4 = days_from_civil(gy, 1, 4);
        jan4 - (jan4 + 3).rem_euclid(7) + (w - 1) * 7 + u - 1
    };
    // The first complete set of fields, in Tcl's order, makes the date; fields outside
    // it are ignored, and missing ones come from the base time.
    let days = match (julian, y, m, d, doy, iso_y, iso_w, iso_u) {
        (Some(j), ..) => j - 2440588,
        (_, Some(y), Some(m), Some(d), ..) => days_from_civil(y, m, d),
        (_, Some(y), _, _, Some(doy), ..) => days_from_civil(y, 1, 1) + doy - 1,
        (_, _, _, _, _, Some(gy), Some(w), Some(u)) => iso_day(gy, w, u),
        (_, _, Some(m), Some(d), ..) => days_from_civil(bf.y, m, d),
        (_, _, _, _, Some(doy), ..) => days_from_civil(bf.y, 1, 1) + doy - 1,
        (_, _, _, _, _, _, Some(w), Some(u)) => iso_day(iso_week(&bf).0, w, u),
        (_, _, _, Some(d), ..) => days_from_civil(bf.y, bf.m, d),
        (_, _, _, _, _, _, _, Some(u)) => {
            let bu = if bf.wday == 0 { 7 } else { bf.wday };
            bf.days - bu + u
        }
        _ => bf.days,
    };
    let local = days * 86400 + secs_of_day;
    Some(match off {
        Some(o) => local - o,
        None => zone.to_utc(local),
    })
}
