//! `hdftobytes` on the legacy files: the bytes must be what the §3.2 conversion rule gives.
//! Expectations are computed here, independently of the library, from the facts files
//! (dimensions, type, stored attributes, data range, sample values) and Appendix A.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn hdftobytes(path: &Path) -> (i32, Vec<u8>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_hdftobytes"))
        .arg(path)
        .output()
        .expect("run hdftobytes");
    (
        o.status.code().unwrap_or(-1),
        o.stdout,
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn facts(rel: &str) -> Value {
    let p = vfleet::shared::shared_file(rel).expect("facts file");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// Parses "[i,j,k]".
fn idx(key: &str) -> [usize; 3] {
    let v: Vec<usize> = key
        .trim_matches(['[', ']'])
        .split(',')
        .map(|s| s.trim().parse().unwrap())
        .collect();
    [v[0], v[1], v[2]]
}

fn lin(d: [usize; 3], i: [usize; 3]) -> usize {
    (i[0] * d[1] + i[1]) * d[2] + i[2]
}

/// The §3.2 rule, written out again for the test: float32 in f32, float64 in f64, uint8
/// copied, int16 by the documented sane rescale (exact integer arithmetic on the range).
fn expected_byte(dtype: &str, v: f64, min: f64, max: f64) -> u8 {
    match dtype {
        "float32" => {
            let (v, min, max) = (v as f32, min as f32, max as f32);
            if max == min {
                return 0;
            }
            let c = v.max(min).min(max);
            (255.0f32 * (c - min) / (max - min)).trunc() as u8
        }
        "float64" => {
            if max == min {
                return 0;
            }
            let c = v.max(min).min(max);
            (255.0f64 * (c - min) / (max - min)).trunc() as u8
        }
        "uint8" => v as u8,
        "int16" => {
            let (v, min, max) = (v as i64, min as i64, max as i64);
            if max == min {
                return 0;
            }
            (255 * (v.clamp(min, max) - min) / (max - min)) as u8
        }
        other => panic!("no expectation for {other}"),
    }
}

#[test]
fn vortices_matches_appendix_a() {
    let path = vfleet::shared_or_skip!("legacy/vortices.hdf");
    let f = facts("legacy/vortices.facts.json");
    let (rc, bytes, err) = hdftobytes(&path);
    assert_eq!(rc, 0, "{err}");
    let d = [48, 48, 48];
    assert_eq!(bytes.len(), 48 * 48 * 48);
    // Appendix A test vectors.
    assert_eq!(bytes[lin(d, [0, 0, 0])], 4);
    assert_eq!(bytes[lin(d, [24, 24, 24])], 9);
    assert_eq!(bytes[lin(d, [30, 29, 22])], 255);
    assert_eq!(bytes.iter().filter(|&&b| b > 0).count(), 110468);
    assert_eq!(bytes.iter().filter(|&&b| b >= 20).count(), 23523);
    assert_eq!(bytes.iter().filter(|&&b| b >= 74).count(), 5586);
    // Every sample of the facts file, under the stored range (valid_min/valid_max win).
    let min = f["attributes"]["valid_min"].as_f64().unwrap();
    let max = f["attributes"]["valid_max"].as_f64().unwrap();
    for (k, v) in f["samples"].as_object().unwrap() {
        assert_eq!(
            bytes[lin(d, idx(k))],
            expected_byte("float32", v.as_f64().unwrap(), min, max),
            "{k}"
        );
    }
    for s in [
        "label: <vorticity>",
        "format: <e16.7>",
        "coordsys: <cartesian>",
        "dims: 48 48 48",
        "type: float32",
        "valid: 1",
    ] {
        assert!(err.contains(s), "stderr lacks {s:?}:\n{err}");
    }
    assert!(err.contains("max 22.77"), "{err}");
}

#[test]
fn good_fixtures_follow_the_rule() {
    let _ = vfleet::shared_or_skip!("legacy/hdf4-fixtures/facts.json");
    let all = facts("legacy/hdf4-fixtures/facts.json");
    let mut checked = 0;
    for (file, fx) in all.as_object().unwrap() {
        if fx.get("expect").is_some() {
            continue;
        }
        let path = vfleet::shared::shared_file(&format!("legacy/hdf4-fixtures/{file}")).unwrap();
        let (rc, bytes, err) = hdftobytes(&path);
        assert_eq!(rc, 0, "{file}: {err}");
        // The first dataset is the one used.
        let ds = &fx["datasets"][0];
        let dims: Vec<usize> = ds["shape_file_order"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap() as usize)
            .collect();
        let d = [dims[0], dims[1], dims[2]];
        assert_eq!(bytes.len(), d.iter().product::<usize>(), "{file}");
        let dtype = ds["dtype"].as_str().unwrap();
        assert!(
            err.contains(&format!("dims: {} {} {}", d[0], d[1], d[2])),
            "{file}: {err}"
        );
        assert!(err.contains(&format!("type: {dtype}")), "{file}: {err}");
        // Stored valid_range wins over the data's range.
        let (min, max) = match fx["attrs"].get("valid_range") {
            Some(r) => (r[0].as_f64().unwrap(), r[1].as_f64().unwrap()),
            None => (ds["min"].as_f64().unwrap(), ds["max"].as_f64().unwrap()),
        };
        for (k, v) in ds["samples"].as_object().unwrap() {
            let want = expected_byte(dtype, v.as_f64().unwrap(), min, max);
            assert_eq!(bytes[lin(d, idx(k))], want, "{file} {k} = {v}");
        }
        checked += 1;
    }
    assert_eq!(checked, 5);
}

#[test]
fn constant_first_dataset_gives_zeros() {
    let path = vfleet::shared_or_skip!("legacy/hdf4-fixtures/two_volumes_12cubed.hdf");
    let (rc, bytes, err) = hdftobytes(&path);
    assert_eq!(rc, 0, "{err}");
    assert_eq!(bytes.len(), 12 * 12 * 12);
    assert!(bytes.iter().all(|&b| b == 0));
    assert!(err.contains("dataset: <first>"), "{err}");
}

#[test]
fn deflate_valid_range_clamps() {
    let path = vfleet::shared_or_skip!("legacy/hdf4-fixtures/f32_32cubed_deflate.hdf");
    let (rc, bytes, err) = hdftobytes(&path);
    assert_eq!(rc, 0, "{err}");
    // The corners hold 1.732 > 1 → clamp to 255; range reported as stored 0 … 1.
    assert_eq!(bytes[0], 255);
    assert!(bytes.iter().filter(|&&b| b == 255).count() > 1000);
    assert!(err.contains("range: min 0 max 1 (stored)"), "{err}");
}

#[test]
fn int16_sane_rescale_spans_the_bytes() {
    let path = vfleet::shared_or_skip!("legacy/hdf4-fixtures/i16_16cubed.hdf");
    let (rc, bytes, err) = hdftobytes(&path);
    assert_eq!(rc, 0, "{err}");
    // Computed range −8088 … 7077 in the type's own signedness (C-19 fixed): data minimum
    // → 0, maximum → 255.
    assert_eq!(bytes[0], 0);
    assert_eq!(*bytes.iter().max().unwrap(), 255);
    assert!(
        err.contains("range: min -8088 max 7077 (computed from data)"),
        "{err}"
    );
    assert!(err.contains("label: <signed ramp>"), "{err}");
}

#[test]
fn bad_fixtures_fail_naming_the_file() {
    for (file, words) in [
        ("bad_2d_only.hdf", "rank 2"),
        ("not_hdf.hdf", "not an HDF file"),
        ("truncated.hdf", "truncated"),
    ] {
        let path = vfleet::shared_or_skip!(&format!("legacy/hdf4-fixtures/{file}"));
        let (rc, bytes, err) = hdftobytes(&path);
        assert_ne!(rc, 0, "{file}");
        assert!(rc > 0, "{file}: killed by a signal? rc {rc}");
        assert!(bytes.is_empty(), "{file}: wrote {} bytes", bytes.len());
        assert!(err.contains(file), "{file}: {err}");
        assert!(err.contains(words), "{file}: {err}");
    }
}

#[test]
fn missing_file_and_bad_usage() {
    let (rc, _, err) = hdftobytes(Path::new("/definitely/not/here.hdf"));
    assert_eq!(rc, 1);
    assert!(err.contains("/definitely/not/here.hdf"), "{err}");
    let o = Command::new(env!("CARGO_BIN_EXE_hdftobytes"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(255));
    assert!(String::from_utf8_lossy(&o.stderr).contains("usage"));
}
