//! `clock`: `seconds milliseconds microseconds clicks format scan add`, as Tcl 8.6 does
//! them in the C locale.
//!
//! Time zones: `-gmt 1`, `:UTC`/`UTC`/`GMT`, fixed offsets (`+HHMM`, `-HH:MM`, `+HH`), a
//! few common abbreviations, and `:Area/City` names read from the system's TZif files
//! (`/usr/share/zoneinfo`); the local zone is `$TZ` or `/etc/localtime` (UTC if neither is
//! readable). Dates are proleptic Gregorian (Tcl switches to the Julian calendar before
//! 1582). Free-form `clock scan` follows Tcl's grammar for the common forms: ISO 8601
//! dates and times, `yyyymmdd`, `mm/dd/yyyy`, `15 Mar 2024`, `Mar 15, 2024`, times with
//! `am`/`pm` and zones, weekdays (`monday`, `next friday`), and relative items (`+2
//! weeks`, `3 days ago`, `tomorrow`, `next month`).

use crate::num::{parse_bool, parse_int};
use crate::{err, wrong_args};
use molt::{ContextID, Interp, MoltResult, Value};

const WDAYS: [&str; 7] = [
    "Sunday",
    "Monday",
    "Tuesday",
    "Wednesday",
    "Thursday",
    "Friday",
    "Saturday",
];
const MONTHS: [&str; 12] = [
    "January",
    "February",
    "March",
    "April",
    "May",
    "June",
    "July",
    "August",
    "September",
    "October",
    "November",
    "December",
];

/// Days since 1970-01-01 of a (proleptic Gregorian) date; `m` and `d` may overflow.
pub fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = y + (m - 1).div_euclid(12);
    let m = (m - 1).rem_euclid(12) + 1;
    let yy = if m <= 2 { y - 1 } else { y };
    let era = yy.div_euclid(400);
    let yoe = yy - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146097 + doe - 719468 + d - 1
}

/// The (year, month, day) of a day number since 1970-01-01.
pub fn civil_from_days(days: i64) -> (i64, i64, i64) {
    let z = days + 719468;
    let era = z.div_euclid(146097);
    let doe = z.rem_euclid(146097);
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (if m <= 2 { y + 1 } else { y }, m, d)
}

fn is_leap(y: i64) -> bool {
    (y % 4 == 0 && y % 100 != 0) || y % 400 == 0
}

fn month_days(y: i64, m: i64) -> i64 {
    match m {
        2 if is_leap(y) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// A time zone.
#[derive(Clone, Debug)]
pub enum Zone {
    /// A fixed offset east of UTC in seconds, with the name `%Z` shows.
    Fixed(i64, String),
    /// Transitions read from a TZif file.
    Rules(Box<Tzif>),
}

/// The contents of a TZif file that matter here.
#[derive(Clone, Debug)]
pub struct Tzif {
    /// Transition instants (UTC seconds) and the index of the type in force from each.
    trans: Vec<(i64, usize)>,
    /// Local time types: offset and abbreviation.
    types: Vec<(i64, String)>,
    /// The POSIX TZ rule of the file's footer, for instants after the last transition.
    rule: Option<PosixTz>,
}

/// A POSIX TZ rule such as `EST5EDT,M3.2.0,M11.1.0`.
#[derive(Clone, Debug)]
struct PosixTz {
    std: (String, i64),
    /// The daylight-saving name and offset with its start and end rules.
    dst: Option<(String, i64, DstRule, DstRule)>,
}

/// When a daylight-saving period starts or ends: a day rule and seconds of local time.
#[derive(Clone, Copy, Debug)]
enum DstRule {
    /// `Mm.w.d`: day `d` (0 = Sunday) of week `w` (5 = last) of month `m`.
    Month(i64, i64, i64, i64),
    /// `Jn`: day `n` (1-365) not counting February 29th.
    Julian(i64, i64),
    /// `n`: day `n` (0-365) counting February 29th.
    Day(i64, i64),
}

impl DstRule {
    /// The local seconds (from 1970) at which the rule fires in year `y`.
    fn local_at(self, y: i64) -> i64 {
        let (days, secs) = match self {
            DstRule::Month(m, w, d, secs) => {
                let first = days_from_civil(y, m, 1);
                let wd_first = (first + 4).rem_euclid(7);
                let mut day = first + (d - wd_first).rem_euclid(7) + (w - 1) * 7;
                while w == 5 && day >= first + month_days(y, m) {
                    day -= 7;
                }
                while day >= first + month_days(y, m) {
                    day -= 7;
                }
                (day, secs)
            }
            DstRule::Julian(n, secs) => {
                let jan1 = days_from_civil(y, 1, 1);
                let leap_skip = if is_leap(y) && n >= 60 { 1 } else { 0 };
                (jan1 + n - 1 + leap_skip, secs)
            }
            DstRule::Day(n, secs) => (days_from_civil(y, 1, 1) + n, secs),
        };
        days * 86400 + secs
    }
}

impl PosixTz {
    fn parse(s: &str) -> Option<PosixTz> {
        let b: Vec<char> = s.chars().collect();
        let mut i = 0;
        let name = |i: &mut usize| -> Option<String> {
            let start = *i;
            if b.get(*i) == Some(&'<') {
                while *i < b.len() && b[*i] != '>' {
                    *i += 1;
                }
                *i += 1;
                return Some(b[start + 1..*i - 1].iter().collect());
            }
            while *i < b.len() && b[*i].is_ascii_alphabetic() {
                *i += 1;
            }
            (*i - start >= 3).then(|| b[start..*i].iter().collect())
        };
        // `[+-]hh[:mm[:ss]]` as seconds.
        let time = |i: &mut usize| -> Option<i64> {
            let mut sign = 1;
            if b.get(*i) == Some(&'+') || b.get(*i) == Some(&'-') {
                if b[*i] == '-' {
                    sign = -1;
                }
                *i += 1;
            }
            let mut parts = [0i64; 3];
            for (k, part) in parts.iter_mut().enumerate() {
                if k > 0 {
                    if b.get(*i) != Some(&':') {
                        break;
                    }
                    *i += 1;
                }
                let start = *i;
                while *i < b.len() && b[*i].is_ascii_digit() {
                    *i += 1;
                }
                *part = b[start..*i].iter().collect::<String>().parse().ok()?;
            }
            Some(sign * (parts[0] * 3600 + parts[1] * 60 + parts[2]))
        };
        let std_name = name(&mut i)?;
        let std_off = -time(&mut i)?;
        if i >= b.len() {
            return Some(PosixTz {
                std: (std_name, std_off),
                dst: None,
            });
        }
        let dst_name = name(&mut i)?;
        let dst_off = if i < b.len() && b[i] != ',' {
            -time(&mut i)?
        } else {
            std_off + 3600
        };
        let mut rules = Vec::new();
        while i < b.len() && b[i] == ',' {
            i += 1;
            let num = |i: &mut usize| -> Option<i64> {
                let start = *i;
                while *i < b.len() && b[*i].is_ascii_digit() {
                    *i += 1;
                }
                b[start..*i].iter().collect::<String>().parse().ok()
            };
            let kind = b.get(i).copied();
            let day = match kind {
                Some('M') => {
                    i += 1;
                    let m = num(&mut i)?;
                    i += 1;
                    let w = num(&mut i)?;
                    i += 1;
                    let d = num(&mut i)?;
                    (0, m, w, d)
                }
                Some('J') => {
                    i += 1;
                    (1, num(&mut i)?, 0, 0)
                }
                _ => (2, num(&mut i)?, 0, 0),
            };
            let secs = if b.get(i) == Some(&'/') {
                i += 1;
                time(&mut i)?
            } else {
                7200
            };
            rules.push(match day.0 {
                0 => DstRule::Month(day.1, day.2, day.3, secs),
                1 => DstRule::Julian(day.1, secs),
                _ => DstRule::Day(day.1, secs),
            });
        }
        let (start, end) = match rules.as_slice() {
            [a, b] => (*a, *b),
            _ => (
                DstRule::Month(3, 2, 0, 7200),
                DstRule::Month(11, 1, 0, 7200),
            ),
        };
        Some(PosixTz {
            std: (std_name, std_off),
            dst: Some((dst_name, dst_off, start, end)),
        })
    }

    fn at(&self, t: i64) -> (i64, String) {
        let std = (self.std.1, self.std.0.clone());
        let Some((dname, doff, start, end)) = &self.dst else {
            return std;
        };
        let soff = self.std.1;
        let (y, _, _) = civil_from_days((t + soff).div_euclid(86400));
        // Tcl applies the rule up to the year 2099 and keeps the state it ends in.
        let (y, t) = if y >= 2100 {
            (2099, days_from_civil(2100, 1, 1) * 86400 - soff - 1)
        } else {
            (y, t)
        };
        let s = start.local_at(y) - soff;
        let e = end.local_at(y) - doff;
        let in_dst = if s < e {
            t >= s && t < e
        } else {
            !(t >= e && t < s)
        };
        if in_dst {
            (*doff, dname.clone())
        } else {
            std
        }
    }
}

impl Tzif {
    fn parse(data: &[u8]) -> Option<Tzif> {
        if data.len() < 44 || &data[..4] != b"TZif" {
            return None;
        }
        let header = |d: &[u8]| -> Option<[usize; 6]> {
            let mut v = [0usize; 6];
            for (i, x) in v.iter_mut().enumerate() {
                let o = 20 + 4 * i;
                *x = u32::from_be_bytes(d.get(o..o + 4)?.try_into().ok()?) as usize;
            }
            Some(v)
        };
        let [isutc, isstd, leap, timecnt, typecnt, charcnt] = header(data)?;
        let v1_len = timecnt * 5 + typecnt * 6 + charcnt + leap * 8 + isstd + isutc;
        let (body, tsize) = if data[4] >= b'2' && data.len() > 44 + v1_len + 44 {
            (&data[44 + v1_len..], 8)
        } else {
            (data, 4)
        };
        let [isutc, isstd, leap, timecnt, typecnt, charcnt] = header(body)?;
        let _ = (isutc, isstd, leap);
        let mut p = 44;
        let mut times = Vec::with_capacity(timecnt);
        for _ in 0..timecnt {
            let b = body.get(p..p + tsize)?;
            times.push(if tsize == 8 {
                i64::from_be_bytes(b.try_into().ok()?)
            } else {
                i32::from_be_bytes(b.try_into().ok()?) as i64
            });
            p += tsize;
        }
        let idx: Vec<usize> = body
            .get(p..p + timecnt)?
            .iter()
            .map(|&b| b as usize)
            .collect();
        p += timecnt;
        let mut raw = Vec::with_capacity(typecnt);
        for _ in 0..typecnt {
            let b = body.get(p..p + 6)?;
            raw.push((
                i32::from_be_bytes(b[..4].try_into().ok()?) as i64,
                b[5] as usize,
            ));
            p += 6;
        }
        let chars = body.get(p..p + charcnt)?;
        let types = raw
            .into_iter()
            .map(|(off, ai)| {
                let s = chars.get(ai..).unwrap_or(&[]);
                let end = s.iter().position(|&c| c == 0).unwrap_or(s.len());
                (off, String::from_utf8_lossy(&s[..end]).into_owned())
            })
            .collect::<Vec<_>>();
        if types.is_empty() {
            return None;
        }
        // The footer of a version 2+ file: a POSIX TZ rule between the last two newlines.
        let rule = if data[4] >= b'2' && data.ends_with(b"\n") {
            let body = &data[..data.len() - 1];
            body.iter()
                .rposition(|&c| c == b'\n')
                .and_then(|p| std::str::from_utf8(&body[p + 1..]).ok())
                .and_then(PosixTz::parse)
        } else {
            None
        };
        Some(Tzif {
            trans: times.into_iter().zip(idx).collect(),
            types,
            rule,
        })
    }

    fn at(&self, t: i64) -> (i64, String) {
        if let (Some(rule), Some(&(last, _))) = (&self.rule, self.trans.last()) {
            if t >= last {
                return rule.at(t);
            }
        }
        if self.trans.is_empty() {
            if let Some(rule) = &self.rule {
                return rule.at(t);
            }
        }
        let i = self.trans.partition_point(|&(tt, _)| tt <= t);
        let ty = if i == 0 {
            // Before the first transition: the first standard type (or the first type).
            0
        } else {
            self.trans[i - 1].1
        };
        self.types.get(ty).unwrap_or(&self.types[0]).clone()
    }
}

impl Zone {
    /// UTC as `-gmt 1` gives it.
    pub fn gmt() -> Zone {
        Zone::Fixed(0, "GMT".into())
    }

    /// The offset (seconds east of UTC) and the abbreviation in force at UTC instant `t`.
    pub fn offset_at(&self, t: i64) -> (i64, String) {
        match self {
            Zone::Fixed(o, n) => (*o, n.clone()),
            Zone::Rules(r) => r.at(t),
        }
    }

    /// The UTC instant of local wall-clock seconds `local`.
    pub fn to_utc(&self, local: i64) -> i64 {
        match self {
            Zone::Fixed(o, _) => local - o,
            Zone::Rules(_) => {
                let (o1, _) = self.offset_at(local);
                let t = local - o1;
                let (o2, _) = self.offset_at(t);
                if o2 == o1 {
                    t
                } else {
                    let t2 = local - o2;
                    if self.offset_at(t2).0 == o2 {
                        t2
                    } else {
                        t
                    }
                }
            }
        }
    }

    /// Parses a `-timezone` value.
    pub fn parse(spec: &str) -> Result<Zone, String> {
        let not_found = || {
            if spec.starts_with(':') {
                format!("time zone \"{}\" not found", spec)
            } else {
                format!("time zone {} not found", spec)
            }
        };
        if spec.is_empty() || spec == ":localtime" {
            return Ok(local_zone());
        }
        if let Some(z) = fixed_offset(spec) {
            return Ok(Zone::Fixed(z, spec.to_string()));
        }
        let name = spec.strip_prefix(':').unwrap_or(spec);
        match name {
            "UTC" | "GMT" | "Etc/UTC" | "Etc/GMT" | "UCT" | "Zulu" | "Universal" => {
                return Ok(Zone::Fixed(
                    0,
                    name.strip_prefix("Etc/").unwrap_or(name).into(),
                ))
            }
            _ => {}
        }
        if name.contains("..") || name.is_empty() {
            return Err(not_found());
        }
        let path = format!("/usr/share/zoneinfo/{}", name);
        match std::fs::read(&path).ok().and_then(|d| Tzif::parse(&d)) {
            Some(t) => Ok(Zone::Rules(Box::new(t))),
            None => Err(not_found()),
        }
    }
}

/// `+HHMM`, `-HH:MM`, `+HH`, `+HHMMSS` as seconds east of UTC.
fn fixed_offset(s: &str) -> Option<i64> {
    let sign = match s.as_bytes().first()? {
        b'+' => 1,
        b'-' => -1,
        _ => return None,
    };
    let digits: String = s[1..].chars().filter(|&c| c != ':').collect();
    if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    let n = |a: usize, b: usize| digits.get(a..b).and_then(|x| x.parse::<i64>().ok());
    let (h, m, sec) = match digits.len() {
        1 | 2 => (n(0, digits.len())?, 0, 0),
        4 => (n(0, 2)?, n(2, 4)?, 0),
        6 => (n(0, 2)?, n(2, 4)?, n(4, 6)?),
        _ => return None,
    };
    if m > 59 || sec > 59 {
        return None;
    }
    Some(sign * (h * 3600 + m * 60 + sec))
}

/// The local time zone: `$TZ`, else `/etc/localtime`, else UTC.
pub fn local_zone() -> Zone {
    if let Ok(tz) = std::env::var("TZ") {
        if !tz.is_empty() {
            if let Ok(z) = Zone::parse(&tz) {
                return z;
            }
        }
    }
    match std::fs::read("/etc/localtime")
        .ok()
        .and_then(|d| Tzif::parse(&d))
    {
        Some(t) => Zone::Rules(Box::new(t)),
        None => Zone::Fixed(0, "UTC".into()),
    }
}

/// Broken-down local time.
#[derive(Clone, Copy, Debug)]
struct Fields {
    y: i64,
    m: i64,
    d: i64,
    hh: i64,
    mm: i64,
    ss: i64,
    /// Day of the year, 1-based.
    doy: i64,
    /// Day of the week, 0 = Sunday.
    wday: i64,
    /// Days since 1970-01-01 (local).
    days: i64,
}

fn fields(local: i64) -> Fields {
    let days = local.div_euclid(86400);
    let rem = local.rem_euclid(86400);
    let (y, m, d) = civil_from_days(days);
    Fields {
        y,
        m,
        d,
        hh: rem / 3600,
        mm: rem % 3600 / 60,
        ss: rem % 60,
        doy: days - days_from_civil(y, 1, 1) + 1,
        wday: (days + 4).rem_euclid(7),
        days,
    }
}

/// ISO 8601 week-based year and week number.
fn iso_week(f: &Fields) -> (i64, i64) {
    let u = if f.wday == 0 { 7 } else { f.wday };
    let thursday = f.days - (u - 1) + 3;
    let (ty, _, _) = civil_from_days(thursday);
    let tdoy = thursday - days_from_civil(ty, 1, 1);
    (ty, tdoy / 7 + 1)
}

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

/// Common options of `format`, `scan` and `add`.
struct Opts {
    zone: Zone,
    format: Option<String>,
    base: Option<i64>,
}

fn expect_int(s: &str) -> Result<i64, molt::Exception> {
    match parse_int(s.trim()) {
        Some(n) if n >= i64::MIN as i128 && n <= i64::MAX as i128 => Ok(n as i64),
        _ => err(&format!("expected integer but got \"{}\"", s)),
    }
}

/// Reads `-option value` pairs; `allowed` lists the option names of the subcommand.
fn parse_opts(
    args: &[Value],
    allowed: &[&str],
    bad: &dyn Fn(&str) -> String,
) -> Result<Opts, molt::Exception> {
    let mut gmt = false;
    let mut tz: Option<String> = None;
    let mut format = None;
    let mut base = None;
    let mut i = 0;
    while i + 1 < args.len() {
        let (k, v) = (args[i].as_str(), args[i + 1].as_str());
        if !allowed.contains(&k) {
            return err(&bad(k));
        }
        match k {
            "-gmt" => {
                gmt = match parse_bool(v) {
                    Some(b) => b,
                    None => return err(&format!("expected boolean value but got \"{}\"", v)),
                }
            }
            "-timezone" => tz = Some(v.to_string()),
            "-format" => format = Some(v.to_string()),
            "-base" => base = Some(expect_int(v)?),
            _ => {}
        }
        i += 2;
    }
    if gmt && tz.is_some() {
        return err("cannot use -gmt and -timezone in same call");
    }
    let zone = match (gmt, tz) {
        (true, _) => Zone::gmt(),
        (false, Some(z)) => match Zone::parse(&z) {
            Ok(z) => z,
            Err(e) => return err(&e),
        },
        (false, None) => local_zone(),
    };
    Ok(Opts { zone, format, base })
}

fn now_secs() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0)
}

/// Implements Tcl's `clock` ensemble.
pub fn cmd_clock(_: &mut Interp, _: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return wrong_args("clock subcommand ?arg ...?");
    }
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or_default();
    let sub = argv[1].as_str();
    let no_args = |name: &str| {
        if argv.len() != 2 {
            wrong_args(&format!("clock {}", name))
        } else {
            Ok(())
        }
    };
    match sub {
        "seconds" => {
            no_args(sub)?;
            Ok(Value::from(now.as_secs() as i64))
        }
        "milliseconds" => {
            no_args(sub)?;
            Ok(Value::from(now.as_millis() as i64))
        }
        "microseconds" => {
            no_args(sub)?;
            Ok(Value::from(now.as_micros() as i64))
        }
        "clicks" => {
            let unit = argv.get(2).map(|v| v.as_str()).unwrap_or("-microseconds");
            match unit {
                "-milliseconds" => Ok(Value::from(now.as_millis() as i64)),
                "-microseconds" => Ok(Value::from(now.as_micros() as i64)),
                _ => Ok(Value::from(now.as_nanos() as i64)),
            }
        }
        "format" => clock_format_cmd(argv),
        "scan" => clock_scan_cmd(argv),
        "add" => clock_add_cmd(argv),
        o => err(&format!(
            "unknown or ambiguous subcommand \"{}\": must be add, clicks, format, microseconds, milliseconds, scan, or seconds",
            o
        )),
    }
}

fn clock_format_cmd(argv: &[Value]) -> MoltResult {
    let usage =
        "clock format clockval ?-format string? ?-gmt boolean? ?-locale LOCALE? ?-timezone ZONE?";
    if argv.len() < 3 || argv.len() % 2 == 0 {
        return wrong_args(usage);
    }
    let t = expect_int(argv[2].as_str())?;
    let opts = parse_opts(
        &argv[3..],
        &["-format", "-gmt", "-locale", "-timezone"],
        &|k| {
            format!(
                "bad option \"{}\": must be -format, -gmt, -locale, or -timezone",
                k
            )
        },
    )?;
    let fmt = opts
        .format
        .unwrap_or_else(|| "%a %b %d %H:%M:%S %Z %Y".to_string());
    Ok(Value::from(format_time(t, &fmt, &opts.zone)))
}

fn clock_add_cmd(argv: &[Value]) -> MoltResult {
    if argv.len() < 3 {
        return wrong_args(
            "clock add clockval ?number units?... ?-gmt boolean? ?-locale LOCALE? ?-timezone ZONE?",
        );
    }
    let mut t = match parse_int(argv[2].as_str().trim()) {
        Some(n) if n >= i64::MIN as i128 && n <= i64::MAX as i128 => n as i64,
        _ => return err(&format!("expected number but got \"{}\"", argv[2].as_str())),
    };
    let rest = &argv[3..];
    if rest.len() % 2 != 0 {
        return wrong_args(
            "clock add clockval ?number units?... ?-gmt boolean? ?-locale LOCALE? ?-timezone ZONE?",
        );
    }
    let mut offsets = Vec::new();
    let mut opt_args = Vec::new();
    for pair in rest.chunks(2) {
        match parse_int(pair[0].as_str()) {
            Some(n) if !pair[0].as_str().trim().is_empty() => {
                offsets.push((n as i64, pair[1].as_str().to_string()))
            }
            _ => {
                opt_args.push(pair[0].clone());
                opt_args.push(pair[1].clone());
            }
        }
    }
    let opts = parse_opts(&opt_args, &["-gmt", "-locale", "-timezone"], &|k| {
        format!("bad option \"{}\", must be -gmt, -locale or -timezone", k)
    })?;
    for (n, unit) in offsets {
        t = match add_unit(t, n, &unit, &opts.zone) {
            Some(t) => t,
            None => {
                return err(&format!(
                    "unknown unit \"{}\", must be  years, months, weeks, days, hours, minutes or seconds",
                    unit
                ))
            }
        };
    }
    Ok(Value::from(t))
}

/// Adds `n` of `unit` to `t` (calendar units in `zone`'s wall-clock time).
fn add_unit(t: i64, n: i64, unit: &str, zone: &Zone) -> Option<i64> {
    Some(match unit {
        "years" | "year" => add_months(t, n * 12, zone),
        "months" | "month" => add_months(t, n, zone),
        "weeks" | "week" => add_days(t, n * 7, zone),
        "days" | "day" => add_days(t, n, zone),
        "hours" | "hour" => t + n * 3600,
        "minutes" | "minute" => t + n * 60,
        "seconds" | "second" => t + n,
        _ => return None,
    })
}

fn add_months(t: i64, n: i64, zone: &Zone) -> i64 {
    let local = t + zone.offset_at(t).0;
    let f = fields(local);
    let total = f.y * 12 + (f.m - 1) + n;
    let (y, m) = (total.div_euclid(12), total.rem_euclid(12) + 1);
    let d = f.d.min(month_days(y, m));
    let secs = days_from_civil(y, m, d) * 86400 + local.rem_euclid(86400);
    zone.to_utc(secs)
}

fn add_days(t: i64, n: i64, zone: &Zone) -> i64 {
    let local = t + zone.offset_at(t).0;
    zone.to_utc(local + n * 86400)
}

fn clock_scan_cmd(argv: &[Value]) -> MoltResult {
    let usage = "clock scan string ?-base seconds? ?-format string? ?-gmt boolean? ?-locale LOCALE? ?-timezone ZONE?";
    if argv.len() < 3 || argv.len() % 2 == 0 {
        return wrong_args(usage);
    }
    let text = argv[2].as_str();
    let opts = parse_opts(
        &argv[3..],
        &["-base", "-format", "-gmt", "-locale", "-timezone"],
        &|k| {
            format!(
                "bad option \"{}\", must be -base, -format, -gmt, -locale or -timezone",
                k
            )
        },
    )?;
    let base = opts.base.unwrap_or_else(now_secs);
    match &opts.format {
        Some(fmt) => match scan_format(text, fmt, base, &opts.zone) {
            Some(t) => Ok(Value::from(t)),
            None => err("input string does not match supplied format"),
        },
        None => match free_scan(text, base, &opts.zone) {
            Ok(t) => Ok(Value::from(t)),
            Err(e) => err(&format!(
                "unable to convert date-time string \"{}\": {}",
                text, e
            )),
        },
    }
}

/// The month (1-12) a name or abbreviation stands for.
fn month_of(word: &str) -> Option<i64> {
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
fn weekday_of(word: &str) -> Option<i64> {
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
fn scan_format(text: &str, fmt: &str, base: i64, zone: &Zone) -> Option<i64> {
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

/// Offsets of the zone abbreviations free-form scanning knows (lower case).
fn zone_abbrev(w: &str) -> Option<i64> {
    let h = |x: i64| x * 3600;
    Some(match w {
        "gmt" | "ut" | "utc" | "uct" | "z" | "wet" => 0,
        "bst" | "wat" | "cet" | "met" | "mewt" | "fwt" => h(1),
        "mest" | "mesz" | "cest" | "sst" | "fst" | "eet" => h(2),
        "bt" | "msk" => h(3),
        "ist" => h(5) + 1800,
        "cct" => h(8),
        "jst" => h(9),
        "aest" | "east" => h(10),
        "nzst" | "nzt" => h(12),
        "nzdt" => h(13),
        "ast" => -h(4),
        "adt" => -h(3),
        "est" => -h(5),
        "edt" => -h(4),
        "cst" => -h(6),
        "cdt" => -h(5),
        "mst" => -h(7),
        "mdt" => -h(6),
        "pst" => -h(8),
        "pdt" => -h(7),
        "akst" => -h(9),
        "akdt" => -h(8),
        "hst" => -h(10),
        _ => return None,
    })
}

/// One token of a free-form date: its text, kind and character span.
#[derive(Clone, Debug)]
struct Tok {
    kind: TokKind,
    start: usize,
    end: usize,
}

#[derive(Clone, Debug, PartialEq)]
enum TokKind {
    /// Digits: value and digit count.
    Num(i64, usize),
    Word(String),
    Punct(char),
}

fn tokenize(text: &str) -> Vec<Tok> {
    let s: Vec<char> = text.chars().collect();
    let mut v = Vec::new();
    let mut i = 0;
    while i < s.len() {
        let c = s[i];
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        if c.is_ascii_digit() {
            while i < s.len() && s[i].is_ascii_digit() {
                i += 1;
            }
            let t: String = s[start..i].iter().collect();
            v.push(Tok {
                kind: TokKind::Num(t.parse().unwrap_or(i64::MAX), i - start),
                start,
                end: i - 1,
            });
        } else if c.is_alphabetic() {
            while i < s.len() && (s[i].is_alphabetic() || s[i] == '.') {
                i += 1;
            }
            let t: String = s[start..i].iter().collect();
            v.push(Tok {
                kind: TokKind::Word(t.to_ascii_lowercase()),
                start,
                end: i - 1,
            });
        } else {
            i += 1;
            v.push(Tok {
                kind: TokKind::Punct(c),
                start,
                end: start,
            });
        }
    }
    v
}

/// What a free-form string said.
#[derive(Default)]
struct Parsed {
    date: Option<(Option<i64>, i64, i64)>,
    time: Option<i64>,
    times: usize,
    dates: usize,
    zone: Option<i64>,
    rel_month: i64,
    rel_day: i64,
    rel_sec: i64,
    has_rel: bool,
    weekday: Option<(i64, i64)>,
}

/// Free-form `clock scan`.
fn free_scan(text: &str, base: i64, zone: &Zone) -> Result<i64, String> {
    let toks = tokenize(text);
    let mut p = Parsed::default();
    let mut i = 0;
    let syntax = |t: &Tok| format!("syntax error (characters {}-{})", t.start, t.end);
    let num_at = |i: usize| match toks.get(i).map(|t| &t.kind) {
        Some(TokKind::Num(n, l)) => Some((*n, *l)),
        _ => None,
    };
    let punct_at = |i: usize, c: char| matches!(toks.get(i).map(|t| &t.kind), Some(TokKind::Punct(x)) if *x == c);
    let word_at = |i: usize| match toks.get(i).map(|t| &t.kind) {
        Some(TokKind::Word(w)) => Some(w.clone()),
        _ => None,
    };
    // Reads `:MM[:SS] [am|pm]` after an hour at `i`; returns seconds of day and next index.
    let time_after = |i: usize, h: i64| -> Option<(i64, usize)> {
        let mut j = i;
        let (mut mi, mut ss) = (0, 0);
        if punct_at(j, ':') {
            mi = num_at(j + 1)?.0;
            j += 2;
            if punct_at(j, ':') {
                ss = num_at(j + 1)?.0;
                j += 2;
            }
        }
        let mut h = h;
        if let Some(w) = word_at(j) {
            let w = w.replace('.', "");
            if w == "am" || w == "pm" {
                if !(1..=12).contains(&h) {
                    return None;
                }
                h %= 12;
                if w == "pm" {
                    h += 12;
                }
                j += 1;
            }
        }
        Some((h * 3600 + mi * 60 + ss, j))
    };
    while i < toks.len() {
        let t = &toks[i];
        match &t.kind {
            TokKind::Num(n, len) => {
                let n = *n;
                let len = *len;
                // yyyy-mm-dd[Thh:mm[:ss]]
                if len == 4
                    && punct_at(i + 1, '-')
                    && num_at(i + 2).is_some()
                    && punct_at(i + 3, '-')
                {
                    let (mo, _) = num_at(i + 2).unwrap();
                    let Some((d, _)) = num_at(i + 4) else {
                        return Err(syntax(&toks[i + 3]));
                    };
                    p.date = Some((Some(n), mo, d));
                    p.dates += 1;
                    i += 5;
                    if let Some(w) = word_at(i) {
                        if w == "t" {
                            if let Some((h, hl)) = num_at(i + 1) {
                                if hl == 6 || hl == 4 {
                                    let s = if hl == 6 {
                                        h / 10000 * 3600 + h / 100 % 100 * 60 + h % 100
                                    } else {
                                        h / 100 * 3600 + h % 100 * 60
                                    };
                                    p.time = Some(s);
                                    p.times += 1;
                                    i += 2;
                                } else if let Some((s, j)) = time_after(i + 2, h) {
                                    p.time = Some(s);
                                    p.times += 1;
                                    i = j;
                                }
                            }
                        }
                    }
                    continue;
                }
                // yyyymmdd[Thhmmss]
                if len == 8 {
                    p.date = Some((Some(n / 10000), n / 100 % 100, n % 100));
                    p.dates += 1;
                    i += 1;
                    if word_at(i).as_deref() == Some("t") {
                        match num_at(i + 1) {
                            Some((h, 6)) => {
                                p.time = Some(h / 10000 * 3600 + h / 100 % 100 * 60 + h % 100);
                                p.times += 1;
                                i += 2;
                            }
                            Some((h, 4)) => {
                                p.time = Some(h / 100 * 3600 + h % 100 * 60);
                                p.times += 1;
                                i += 2;
                            }
                            Some((h, _)) => {
                                let Some((s, j)) = time_after(i + 2, h) else {
                                    return Err(syntax(&toks[i]));
                                };
                                p.time = Some(s);
                                p.times += 1;
                                i = j;
                            }
                            None => return Err(syntax(&toks[i])),
                        }
                    }
                    continue;
                }
                // mm/dd[/yyyy]
                if punct_at(i + 1, '/') {
                    let Some((d, _)) = num_at(i + 2) else {
                        return Err(syntax(&toks[i + 1]));
                    };
                    if punct_at(i + 3, '/') {
                        let Some((y, _)) = num_at(i + 4) else {
                            return Err(syntax(&toks[i + 3]));
                        };
                        p.date = Some((Some(y), n, d));
                        i += 5;
                    } else {
                        p.date = Some((None, n, d));
                        i += 3;
                    }
                    p.dates += 1;
                    continue;
                }
                // dd-Mon-yyyy
                if punct_at(i + 1, '-') {
                    if let Some(mo) = word_at(i + 2).and_then(|w| month_of(&w)) {
                        if punct_at(i + 3, '-') {
                            if let Some((y, _)) = num_at(i + 4) {
                                p.date = Some((Some(y), mo, n));
                                p.dates += 1;
                                i += 5;
                                continue;
                            }
                        }
                    }
                }
                // hh:mm[:ss] [am|pm]
                if punct_at(i + 1, ':') {
                    let Some((s, j)) = time_after(i + 1, n) else {
                        return Err(syntax(t));
                    };
                    p.time = Some(s);
                    p.times += 1;
                    i = j;
                    continue;
                }
                // N unit (relative), dd Month [yyyy]
                if let Some(w) = word_at(i + 1) {
                    if let Some((mo_, dd, sec)) = rel_unit(&w) {
                        p.rel_month += n * mo_;
                        p.rel_day += n * dd;
                        p.rel_sec += n * sec;
                        p.has_rel = true;
                        i += 2;
                        continue;
                    }
                    if let Some(mo) = month_of(&w) {
                        if let Some((y, _)) = num_at(i + 2) {
                            p.date = Some((Some(y), mo, n));
                            i += 3;
                        } else {
                            p.date = Some((None, mo, n));
                            i += 2;
                        }
                        p.dates += 1;
                        continue;
                    }
                    let ww = w.replace('.', "");
                    if ww == "am" || ww == "pm" {
                        let Some((s, j)) = time_after(i + 1, n) else {
                            return Err(syntax(t));
                        };
                        p.time = Some(s);
                        p.times += 1;
                        i = j;
                        continue;
                    }
                    if let Some(wd) = weekday_of(&w) {
                        p.weekday = Some((n, wd));
                        i += 2;
                        continue;
                    }
                }
                // A bare number: the year once a date and time are known, else a time.
                if p.times > 0 && p.dates > 0 && !p.has_rel {
                    if let Some((a, mo, d)) = p.date {
                        let _ = a;
                        p.date = Some((Some(n), mo, d));
                    }
                } else {
                    p.times += 1;
                    p.time = Some(if len <= 2 {
                        n * 3600
                    } else {
                        n / 100 * 3600 + n % 100 * 60
                    });
                }
                i += 1;
            }
            TokKind::Punct(c @ ('+' | '-')) => {
                let sign = if *c == '-' { -1 } else { 1 };
                // +hhmm zone after a time, else a signed relative count.
                if let Some((n, len)) = num_at(i + 1) {
                    if let Some(w) = word_at(i + 2) {
                        if let Some((mo_, dd, sec)) = rel_unit(&w) {
                            p.rel_month += sign * n * mo_;
                            p.rel_day += sign * n * dd;
                            p.rel_sec += sign * n * sec;
                            p.has_rel = true;
                            i += 3;
                            continue;
                        }
                        if let Some(wd) = weekday_of(&w) {
                            p.weekday = Some((sign * n, wd));
                            i += 3;
                            continue;
                        }
                    }
                    if len == 4 && p.times > 0 {
                        p.zone = Some(sign * (n / 100 * 3600 + n % 100 * 60));
                        i += 2;
                        continue;
                    }
                    if i + 2 == toks.len() {
                        // A signed number with no unit: the input ended too soon.
                        let n = text.chars().count();
                        return Err(format!("syntax error (characters {n}-{n})"));
                    }
                }
                return Err(syntax(t));
            }
            TokKind::Punct(',') => i += 1,
            TokKind::Punct(_) => return Err(syntax(t)),
            TokKind::Word(w) => {
                let w = w.clone();
                if let Some(mo) = month_of(&w) {
                    // Month dd[, yyyy]
                    if let Some((d, _)) = num_at(i + 1) {
                        if punct_at(i + 2, ',') {
                            if let Some((y, _)) = num_at(i + 3) {
                                p.date = Some((Some(y), mo, d));
                                p.dates += 1;
                                i += 4;
                                continue;
                            }
                        }
                        p.date = Some((None, mo, d));
                        p.dates += 1;
                        i += 2;
                        continue;
                    }
                    return Err(syntax(t));
                }
                if let Some(wd) = weekday_of(&w) {
                    p.weekday = Some((1, wd));
                    i += 1;
                    if punct_at(i, ',') {
                        i += 1;
                    }
                    continue;
                }
                match w.as_str() {
                    "tomorrow" => {
                        p.rel_day += 1;
                        p.has_rel = true;
                    }
                    "yesterday" => {
                        p.rel_day -= 1;
                        p.has_rel = true;
                    }
                    "today" | "now" => p.has_rel = true,
                    "ago" => {
                        p.rel_month = -p.rel_month;
                        p.rel_day = -p.rel_day;
                        p.rel_sec = -p.rel_sec;
                    }
                    "next" | "last" => {
                        let sign = if w == "next" { 1 } else { -1 };
                        let Some(u) = word_at(i + 1) else {
                            return Err(syntax(t));
                        };
                        if let Some((mo_, dd, sec)) = rel_unit(&u) {
                            p.rel_month += sign * mo_;
                            p.rel_day += sign * dd;
                            p.rel_sec += sign * sec;
                            p.has_rel = true;
                        } else if let Some(wd) = weekday_of(&u) {
                            p.weekday = Some((if sign > 0 { 2 } else { -1 }, wd));
                        } else {
                            return Err(syntax(&toks[i + 1]));
                        }
                        i += 1;
                    }
                    _ => {
                        if let Some((mo_, dd, sec)) = rel_unit(&w) {
                            p.rel_month += mo_;
                            p.rel_day += dd;
                            p.rel_sec += sec;
                            p.has_rel = true;
                        } else if let Some(o) = zone_abbrev(&w) {
                            p.zone = Some(o);
                        } else {
                            return Err(syntax(t));
                        }
                    }
                }
                i += 1;
            }
        }
    }
    if p.times > 1 {
        return Err("more than one time of day in string".into());
    }
    if p.dates > 1 {
        return Err("more than one date in string".into());
    }
    // A weekday only counts without a date (`Fri Mar 15 2024` is just the date).
    if p.dates > 0 {
        p.weekday = None;
    }
    let base_local = base + zone.offset_at(base).0;
    let bf = fields(base_local);
    let mut days = bf.days;
    let mut sod = base_local.rem_euclid(86400);
    if let Some((y, m, d)) = p.date {
        // A year below 100 is 1939-2038.
        let y = match y {
            Some(y) if y < 100 => Some(if y <= 38 { 2000 + y } else { 1900 + y }),
            y => y,
        };
        days = days_from_civil(y.unwrap_or(bf.y), m, d);
        if p.time.is_none() {
            sod = 0;
        }
    }
    if let Some(t) = p.time {
        sod = t;
    } else if p.weekday.is_some() || (p.has_rel && (p.rel_month != 0 || p.rel_day != 0)) {
        sod = 0;
    }
    let local = days * 86400 + sod;
    let mut t = match p.zone {
        Some(o) => local - o,
        None => zone.to_utc(local),
    };
    if p.rel_month != 0 {
        t = add_months(t, p.rel_month, zone);
    }
    if p.rel_day != 0 {
        t = add_days(t, p.rel_day, zone);
    }
    t += p.rel_sec;
    if let Some((ord, wd)) = p.weekday {
        let local = t + zone.offset_at(t).0;
        let f = fields(local);
        // The weekday on or before day + 6, moved by whole weeks.
        let target = f.days + 6;
        let back = ((target + 4).rem_euclid(7) - wd).rem_euclid(7);
        let mut jd = target - back + 7 * ord;
        if ord > 0 {
            jd -= 7;
        }
        t = zone.to_utc(jd * 86400 + local.rem_euclid(86400));
    }
    Ok(t)
}

/// (months, days, seconds) of one relative unit word.
fn rel_unit(w: &str) -> Option<(i64, i64, i64)> {
    Some(match w.trim_end_matches('.') {
        "year" | "years" => (12, 0, 0),
        "month" | "months" => (1, 0, 0),
        "fortnight" | "fortnights" => (0, 14, 0),
        "week" | "weeks" => (0, 7, 0),
        "day" | "days" => (0, 1, 0),
        "hour" | "hours" => (0, 0, 3600),
        "minute" | "minutes" | "min" | "mins" => (0, 0, 60),
        "second" | "seconds" | "sec" | "secs" => (0, 0, 1),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calendar_round_trip() {
        for d in [-800_000, -1, 0, 1, 59, 60, 365, 19_000, 2_932_896] {
            let (y, m, dd) = civil_from_days(d);
            assert_eq!(days_from_civil(y, m, dd), d);
        }
        assert_eq!(days_from_civil(2024, 14, 1), days_from_civil(2025, 2, 1));
    }

    #[test]
    fn formats_and_scans() {
        // Verified with tclsh 8.6.13.
        let g = Zone::gmt();
        assert_eq!(
            format_time(1_700_000_000, "%G-W%V-%u %U/%W %J", &g),
            "2023-W46-2 46/46 2460263"
        );
        assert_eq!(scan_format("2024-075", "%Y-%j", 0, &g), Some(1_710_460_800));
        assert_eq!(free_scan("+2 weeks", 1_700_000_000, &g), Ok(1_701_129_600));
        assert_eq!(
            free_scan("next monday", 1_700_000_000, &g),
            Ok(1_701_043_200)
        );
        assert_eq!(add_months(1_706_659_200, 1, &g), 1_709_164_800);
    }
}
