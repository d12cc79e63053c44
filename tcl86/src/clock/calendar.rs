//! Calendar arithmetic for `clock`: proleptic Gregorian day numbers, month lengths,
//! broken-down local time, ISO weeks, and the units `clock add` steps by.

use super::zone::Zone;

pub(super) const WDAYS: [&str; 7] = [
    "Sunday",
    "Monday",
    "Tuesday",
    "Wednesday",
    "Thursday",
    "Friday",
    "Saturday",
];
pub(super) const MONTHS: [&str; 12] = [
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

pub(super) fn is_leap(y: i64) -> bool {
    (y % 4 == 0 && y % 100 != 0) || y % 400 == 0
}

pub(super) fn month_days(y: i64, m: i64) -> i64 {
    match m {
        2 if is_leap(y) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Broken-down local time.
#[derive(Clone, Copy, Debug)]
pub(super) struct Fields {
    pub(super) y: i64,
    pub(super) m: i64,
    pub(super) d: i64,
    pub(super) hh: i64,
    pub(super) mm: i64,
    pub(super) ss: i64,
    /// Day of the year, 1-based.
    pub(super) doy: i64,
    /// Day of the week, 0 = Sunday.
    pub(super) wday: i64,
    /// Days since 1970-01-01 (local).
    pub(super) days: i64,
}

pub(super) fn fields(local: i64) -> Fields {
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
pub(super) fn iso_week(f: &Fields) -> (i64, i64) {
    let u = if f.wday == 0 { 7 } else { f.wday };
    let thursday = f.days - (u - 1) + 3;
    let (ty, _, _) = civil_from_days(thursday);
    let tdoy = thursday - days_from_civil(ty, 1, 1);
    (ty, tdoy / 7 + 1)
}

/// Adds `n` of `unit` to `t` (calendar units in `zone`'s wall-clock time).
pub(super) fn add_unit(t: i64, n: i64, unit: &str, zone: &Zone) -> Option<i64> {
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

pub(super) fn add_months(t: i64, n: i64, zone: &Zone) -> i64 {
    let local = t + zone.offset_at(t).0;
    let f = fields(local);
    let total = f.y * 12 + (f.m - 1) + n;
    let (y, m) = (total.div_euclid(12), total.rem_euclid(12) + 1);
    let d = f.d.min(month_days(y, m));
    let secs = days_from_civil(y, m, d) * 86400 + local.rem_euclid(86400);
    zone.to_utc(secs)
}

pub(super) fn add_days(t: i64, n: i64, zone: &Zone) -> i64 {
    let local = t + zone.offset_at(t).0;
    zone.to_utc(local + n * 86400)
}
