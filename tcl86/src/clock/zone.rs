//! Time zones for `clock`: fixed offsets (`±HHMM`), TZif files read from the system,
//! the POSIX TZ rules of their footers, and the local zone.

use super::calendar::{civil_from_days, days_from_civil, is_leap, month_days};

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
pub(super) fn fixed_offset(s: &str) -> Option<i64> {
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
