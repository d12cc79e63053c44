//! Unit tests of `clock`'s calendar, formatting and scanning.

use super::calendar::add_months;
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
