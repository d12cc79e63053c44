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

mod calendar;
mod format;
mod freeform;
mod scan;
#[cfg(test)]
mod tests;
mod zone;

pub use calendar::{civil_from_days, days_from_civil};
pub use format::format_time;
pub use zone::{local_zone, Tzif, Zone};

use crate::num::{parse_bool, parse_int};
use crate::{err, wrong_args};
use calendar::add_unit;
use freeform::free_scan;
use molt::{ContextID, Interp, MoltResult, Value};
use scan::scan_format;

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
