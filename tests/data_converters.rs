//! The converters, run as real binaries on real input, read back by the loaders.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};
use vfleet::volume::{self, FileFormat, SourceType, ValueRange};

fn run(bin: &str, dir: &Path, args: &[&str], input: &[u8]) -> (i32, String) {
    let mut c = Command::new(bin)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // A failing tool may exit before reading everything.
    let _ = c.stdin.take().unwrap().write_all(input);
    let o = c.wait_with_output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

const BYTES: &str = env!("CARGO_BIN_EXE_bytestohdf");
const SHORTS: &str = env!("CARGO_BIN_EXE_shortstohdf");
const FLOATS: &str = env!("CARGO_BIN_EXE_floatstohdf");

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn bytestohdf_round_trip_with_skip_and_strings() {
    let dir = tempfile::tempdir().unwrap();
    let mut input = vec![0xaa; 5];
    let data: Vec<u8> = (0..60).map(|v| (v * 4 + 10) as u8).collect();
    input.extend_from_slice(&data);
    let (rc, err) = run(
        BYTES,
        dir.path(),
        &[
            "-lMy label",
            "-u",
            "kg",
            "-fi3",
            "-c",
            "cartesian",
            "-s5",
            "3",
            "4",
            "5",
        ],
        &input,
    );
    assert_eq!(rc, 0, "{err}");
    let (v, info) = volume::load(&dir.path().join("bytes.hdf")).unwrap();
    assert_eq!(info.format, FileFormat::Hdf4);
    assert_eq!(info.source_type, SourceType::U8);
    assert_eq!(info.dims, [3, 4, 5]);
    assert_eq!(v.data, data);
    assert_eq!(info.stored_range, Some(ValueRange::new(10.0, 246.0)));
    assert_eq!(info.label.as_deref(), Some("My label"));
    assert_eq!(info.units.as_deref(), Some("kg"));
    assert_eq!(info.format_string.as_deref(), Some("i3"));
    assert_eq!(info.coordsys.as_deref(), Some("cartesian"));
}

#[test]
fn short_input_fails_and_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let (rc, err) = run(
        BYTES,
        dir.path(),
        &["-o", "b.hdf", "4", "4", "4"],
        &[1u8; 63],
    );
    assert_eq!(rc, 1);
    assert!(err.contains("expected 64 bytes, got 63"), "{err}");
    let (rc, err) = run(
        SHORTS,
        dir.path(),
        &["-o", "s.h5", "2", "2", "2"],
        &[1u8; 15],
    );
    assert_eq!(rc, 1);
    assert!(err.contains("expected 16 bytes, got 15"), "{err}");
    let (rc, err) = run(FLOATS, dir.path(), &["2", "2", "2"], b"1 2 3 4 5 6 7");
    assert_eq!(rc, 1);
    assert!(err.contains("expected 8 values, got 7"), "{err}");
    let (rc, err) = run(FLOATS, dir.path(), &["-b", "2", "2", "2"], &[0u8; 31]);
    assert_eq!(rc, 1);
    assert!(err.contains("expected 32 bytes, got 31"), "{err}");
    assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));
}

/// Input after the data is ignored, as the original ignored it (the file is the same),
/// and each converter says so on stderr; exactly the data, or trailing blanks after text
/// values, gives no note.
#[test]
fn input_after_the_data_is_ignored_with_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let data: Vec<u8> = (0..64u8).collect();
    let (rc, err) = run(BYTES, d, &["-o", "exact.hdf", "4", "4", "4"], &data);
    assert_eq!((rc, err.as_str()), (0, ""));
    let mut more = data.clone();
    more.extend_from_slice(&[9u8; 10]);
    let (rc, err) = run(BYTES, d, &["-o", "more.hdf", "4", "4", "4"], &more);
    assert_eq!(rc, 0, "{err}");
    assert_eq!(
        err.trim_end(),
        "bytestohdf: note: the input goes on after the 64 data bytes: 10 more bytes ignored, as the original did (are nx ny nz right?)"
    );
    let (a, _) = volume::load(&d.join("exact.hdf")).unwrap();
    let (b, _) = volume::load(&d.join("more.hdf")).unwrap();
    assert_eq!(a.data, b.data);

    let (rc, err) = run(SHORTS, d, &["-o", "s.hdf", "2", "2", "2"], &[1u8; 17]);
    assert_eq!(rc, 0, "{err}");
    assert!(
        err.contains("after the 8 uint16 values: 1 more byte ignored"),
        "{err}"
    );
    let (rc, err) = run(
        FLOATS,
        d,
        &["-o", "f.hdf", "2", "2", "2"],
        b"1 2 3 4 5 6 7 8 \n\t\n",
    );
    assert_eq!((rc, err.as_str()), (0, ""));
    let (rc, err) = run(
        FLOATS,
        d,
        &["-o", "g.hdf", "2", "2", "2"],
        b"1 2 3 4 5 6 7 8\n9 10e3 x\n",
    );
    assert_eq!(rc, 0, "{err}");
    assert!(
        err.contains("after the 8 values: 3 more values ignored"),
        "{err}"
    );
    let (rc, err) = run(FLOATS, d, &["-b", "-o", "h.hdf", "2", "2", "2"], &[0u8; 36]);
    assert_eq!(rc, 0, "{err}");
    assert!(
        err.contains("after the 8 float32 values: 4 more bytes ignored"),
        "{err}"
    );
}

#[test]
fn usage_errors_exit_255() {
    let dir = tempfile::tempdir().unwrap();
    for (bin, args) in [
        (BYTES, &["1", "2"][..]),
        (SHORTS, &["-s3", "1", "1", "1"]),
        (FLOATS, &["-z", "1", "1", "1"]),
        (FLOATS, &["a", "b", "c"]),
    ] {
        let (rc, err) = run(bin, dir.path(), args, b"");
        assert_eq!(rc, 255, "{bin} {args:?}");
        assert!(err.contains("usage:"), "{err}");
    }
}

#[test]
fn floatstohdf_ascii_binary_fortran_and_hdf5() {
    let dir = tempfile::tempdir().unwrap();
    // ASCII, range from the data.
    let (rc, err) = run(
        FLOATS,
        dir.path(),
        &["1", "2", "2"],
        b"0.0 1.0\n2.0\t\t4.0\n",
    );
    assert_eq!(rc, 0, "{err}");
    let (v, info) = volume::load(&dir.path().join("floats.hdf")).unwrap();
    assert_eq!(info.source_type, SourceType::F32);
    assert_eq!(info.stored_range, Some(ValueRange::new(0.0, 4.0)));
    assert_eq!(v.data, vec![0, 63, 127, 255]);
    // -M alone works (C-22 fixed): min from the data.
    let (rc, err) = run(
        FLOATS,
        dir.path(),
        &["-M2", "-o", "m.hdf", "1", "2", "2"],
        b"1 1.5 2 4",
    );
    assert_eq!(rc, 0, "{err}");
    let (v, info) = volume::load(&dir.path().join("m.hdf")).unwrap();
    assert_eq!(info.stored_range, Some(ValueRange::new(1.0, 2.0)));
    assert_eq!(v.data, vec![0, 127, 255, 255]);
    // Binary C with a header skip, written as HDF5.
    let vals = [0.5f32, 0.25, 0.0, 1.0, 0.75, 0.125];
    let mut input = vec![7u8; 3];
    for f in vals {
        input.extend_from_slice(&f.to_ne_bytes());
    }
    let (rc, err) = run(
        FLOATS,
        dir.path(),
        &["-b", "-s", "3", "-m0", "-M1", "-o", "bin.h5", "1", "2", "3"],
        &input,
    );
    assert_eq!(rc, 0, "{err}");
    let (v, info) = volume::load(&dir.path().join("bin.h5")).unwrap();
    assert_eq!(info.format, FileFormat::Hdf5);
    assert_eq!(info.dims, [1, 2, 3]);
    assert_eq!(info.stored_range, Some(ValueRange::new(0.0, 1.0)));
    assert_eq!(v.data, vec![127, 63, 0, 255, 191, 31]);
    // Fortran: one record marker, dimensions stored reversed.
    let mut input = 24u32.to_ne_bytes().to_vec();
    for f in vals {
        input.extend_from_slice(&f.to_ne_bytes());
    }
    let (rc, err) = run(
        FLOATS,
        dir.path(),
        &["-bF", "-o", "f.hdf", "3", "2", "1"],
        &input,
    );
    assert_eq!(rc, 0, "{err}");
    let (v, info) = volume::load(&dir.path().join("f.hdf")).unwrap();
    assert_eq!(info.dims, [1, 2, 3]);
    assert_eq!(v.data, vec![127, 63, 0, 255, 191, 31]);
}

#[test]
fn shortstohdf_rescales_in_64_bits() {
    let dir = tempfile::tempdir().unwrap();
    let vals: [u16; 4] = [1000, 41000, 61000, 21000];
    let input: Vec<u8> = vals.iter().flat_map(|v| v.to_ne_bytes()).collect();
    let (rc, err) = run(SHORTS, dir.path(), &["2", "1", "2"], &input);
    assert_eq!(rc, 0, "{err}");
    // The default name is shorts.hdf (C-24 fixed); range stored = original (min, max).
    let p = dir.path().join("shorts.hdf");
    let (v, info) = volume::load(&p).unwrap();
    assert_eq!(info.source_type, SourceType::U16);
    assert_eq!(info.stored_range, Some(ValueRange::new(1000.0, 61000.0)));
    // 65535·(v − 1000)/60000: 0, 43690, 65535, 21845 → high bytes 0, 170, 255, 85.
    assert_eq!(v.data, vec![0, 170, 255, 85]);
    // Constant data → zeros, also through HDF5.
    let input: Vec<u8> = [5u16; 8].iter().flat_map(|v| v.to_ne_bytes()).collect();
    let (rc, err) = run(SHORTS, dir.path(), &["-o", "c.h5", "2", "2", "2"], &input);
    assert_eq!(rc, 0, "{err}");
    let (v, info) = volume::load(&dir.path().join("c.h5")).unwrap();
    assert_eq!(info.stored_range, Some(ValueRange::new(5.0, 5.0)));
    assert_eq!(v.data, vec![0; 8]);
}

#[test]
fn unwritable_output_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    for out in ["no/such/dir/x.hdf", "no/such/dir/x.h5"] {
        let (rc, err) = run(BYTES, dir.path(), &["-o", out, "1", "1", "2"], &[1, 2]);
        assert_eq!(rc, 1, "{err}");
        assert!(err.contains(out), "{err}");
        assert!(err.contains("cannot write"), "{err}");
    }
    assert!(entries(dir.path()).is_empty());
}
