//! Free-form `clock scan`: tokenising a date-time string and reading it with Tcl's
//! grammar (dates, times, zones, weekdays, relative items).

use super::calendar::{add_days, add_months, days_from_civil, fields};
use super::scan::{month_of, weekday_of};
use super::zone::Zone;

/// Offsets of the zone abbreviations free-form scanning knows (lower case).
pub(super) fn zone_abbrev(w: &str) -> Option<i64> {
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
pub(super) fn free_scan(text: &str, base: i64, zone: &Zone) -> Result<i64, String> {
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
