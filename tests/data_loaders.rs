//! The library loaders on real files: typed errors for the bad fixtures, the HDF5 reader
//! (dataset search, `file.h5:/path`, range attributes) and the raw reader.

use std::path::Path;
use vfleet::grid::BBox;
use vfleet::volume::raw::{ByteOrder, RawSpec, RawType};
use vfleet::volume::write::{write_array, DataStrings};
use vfleet::volume::{self, FileFormat, LoadError, SourceType, ValueRange};

#[test]
fn vortices_through_the_api() {
    let path = vfleet::shared_or_skip!("legacy/vortices.hdf");
    let (v, info) = volume::load(&path).unwrap();
    assert_eq!(v.name, "vortices.hdf");
    assert_eq!(v.dims(), [48, 48, 48]);
    assert_eq!(v.grid.bbox, BBox::UNIT);
    assert_eq!(v.get(30, 29, 22), 255);
    assert_eq!(v.get(0, 0, 0), 4);
    assert!(v.max_gradient > 0.0);
    assert_eq!(info.format, FileFormat::Hdf4);
    assert_eq!(info.source_type, SourceType::F32);
    assert_eq!(info.dataset, "Data-Set-2");
    assert_eq!(info.stored_range.unwrap().min, 0.0);
    assert!((info.range.max - 22.7731).abs() < 1e-4);
    assert_eq!(info.label.as_deref(), Some("vorticity"));
    assert_eq!(info.coordsys.as_deref(), Some("cartesian"));
    assert_eq!(info.format_string.as_deref(), Some("e16.7"));
    let b = BBox::new(glam::Vec3::splat(-1.0), glam::Vec3::splat(1.0));
    let (v2, _) = volume::load_with_bbox(&path, b).unwrap();
    assert_eq!(v2.grid.bbox, b);
    assert_eq!(v2.data, v.data);
}

#[test]
fn bad_fixtures_give_typed_errors() {
    let p = vfleet::shared_or_skip!("legacy/hdf4-fixtures/bad_2d_only.hdf");
    let e = volume::load(&p).unwrap_err();
    assert!(matches!(e, LoadError::NoVolume { .. }), "{e:?}");
    assert!(e.to_string().contains("bad_2d_only.hdf"));
    assert_eq!(e.path(), p);

    let p = vfleet::shared_or_skip!("legacy/hdf4-fixtures/not_hdf.hdf");
    let e = volume::load(&p).unwrap_err();
    assert!(matches!(e, LoadError::NotHdf { .. }), "{e:?}");
    // The HDF4 reader itself checks too.
    assert!(matches!(
        volume::hdf4::read(&p, None),
        Err(LoadError::NotHdf { .. })
    ));

    let p = vfleet::shared_or_skip!("legacy/hdf4-fixtures/truncated.hdf");
    let e = volume::load(&p).unwrap_err();
    assert!(matches!(e, LoadError::Truncated { .. }), "{e:?}");
    assert!(e.to_string().contains("truncated.hdf"));

    assert!(matches!(
        volume::load(Path::new("/no/such/file.hdf")),
        Err(LoadError::Missing { .. })
    ));
    let e = volume::load(Path::new("some/dir/")).unwrap_err();
    assert_eq!(e.to_string(), "some/dir/ not a valid datafile!");
    let dir = tempfile::tempdir().unwrap();
    assert!(matches!(
        volume::load(dir.path()),
        Err(LoadError::NotADataFile { .. })
    ));
}

#[test]
fn loads_are_thread_safe() {
    let path = vfleet::shared_or_skip!("legacy/vortices.hdf");
    let want = volume::read_bytes(&path).unwrap().0;
    std::thread::scope(|s| {
        let hs: Vec<_> = (0..4)
            .map(|_| s.spawn(|| volume::read_bytes(&path).unwrap().0))
            .collect();
        for h in hs {
            assert_eq!(h.join().unwrap(), want);
        }
    });
}

#[test]
fn hdf5_search_order_named_dataset_and_range() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("multi.h5");
    {
        let f = hdf5::File::create(&p).unwrap();
        // A 2-D dataset is skipped; groups are searched depth-first in name order.
        f.new_dataset::<f32>()
            .shape([4, 4])
            .create("a_plane")
            .unwrap();
        let g = f.create_group("b").unwrap();
        let inner = g
            .new_dataset::<i16>()
            .shape([2, 3, 4])
            .create("vol")
            .unwrap();
        let vals: Vec<i16> = (0..24).map(|v| v * 100 - 1000).collect();
        inner.write_raw(&vals).unwrap();
        let later = f
            .new_dataset::<f64>()
            .shape([2, 2, 2])
            .create("c_vol")
            .unwrap();
        later
            .write_raw(&[0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0])
            .unwrap();
        later
            .new_attr::<f64>()
            .shape([2])
            .create("valid_range")
            .unwrap()
            .write_raw(&[0.0, 2.0])
            .unwrap();
    }
    let (v, info) = volume::load(&p).unwrap();
    assert_eq!(info.format, FileFormat::Hdf5);
    assert_eq!(info.dataset, "/b/vol");
    // The other volume (`/c_vol`) is counted, for the log; the plane is no volume.
    assert_eq!(info.other_datasets, 1);
    assert_eq!(info.source_type, SourceType::I16);
    assert_eq!(v.dims(), [2, 3, 4]);
    assert_eq!(info.range, ValueRange::new(-1000.0, 1300.0));
    assert_eq!(v.data[0], 0);
    assert_eq!(v.data[23], 255);
    // 255·(100·10 − 1000 + 1000)/2300 = 110.8 → 110
    assert_eq!(v.data[10], 110);

    let spec = format!("{}:/c_vol", p.display());
    let (v, info) = volume::load(Path::new(&spec)).unwrap();
    assert_eq!(info.dataset, "/c_vol");
    assert_eq!(info.other_datasets, 0);
    assert_eq!(v.name, "multi.h5");
    assert_eq!(info.stored_range, Some(ValueRange::new(0.0, 2.0)));
    assert_eq!(v.data, vec![0, 63, 127, 191, 255, 255, 255, 255]);

    let e = volume::load(Path::new(&format!("{}:/a_plane", p.display()))).unwrap_err();
    assert!(matches!(e, LoadError::NoVolume { .. }), "{e}");
    let e = volume::load(Path::new(&format!("{}:/nope", p.display()))).unwrap_err();
    assert!(matches!(e, LoadError::NoVolume { .. }), "{e}");

    let only2d = dir.path().join("flat.h5");
    hdf5::File::create(&only2d)
        .unwrap()
        .new_dataset::<u8>()
        .shape([3, 3])
        .create("x")
        .unwrap();
    assert!(matches!(
        volume::load(&only2d),
        Err(LoadError::NoVolume { .. })
    ));
}

#[test]
fn hdf5_valid_min_max_and_strings_from_the_writer() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("w.hdf5");
    let s = DataStrings {
        label: "lab".into(),
        units: "m".into(),
        format: "f8.2".into(),
        coordsys: "cartesian".into(),
    };
    let vals: Vec<f32> = (0..27).map(|v| v as f32 / 10.0).collect();
    write_array(&p, [3, 3, 3], &s, Some(ValueRange::new(0.5, 2.0)), &vals).unwrap();
    let (v, info) = volume::load(&p).unwrap();
    assert_eq!(info.stored_range, Some(ValueRange::new(0.5, 2.0)));
    assert_eq!(info.label.as_deref(), Some("lab"));
    assert_eq!(info.units.as_deref(), Some("m"));
    assert_eq!(info.format_string.as_deref(), Some("f8.2"));
    assert_eq!(info.coordsys.as_deref(), Some("cartesian"));
    assert_eq!(v.data[0], 0);
    assert_eq!(v.data[10], 85); // 255·(1.0 − 0.5)/1.5 = 85.0 in f32
    assert_eq!(v.data[26], 255);
}

#[test]
fn raw_reader() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("v.raw");
    let vals: Vec<f32> = (0..8).map(|v| v as f32).collect();
    let mut bytes = vec![9u8, 9]; // a 2-byte header
    for v in &vals {
        bytes.extend_from_slice(&v.to_be_bytes());
    }
    std::fs::write(&p, &bytes).unwrap();
    let spec = RawSpec {
        dims: [2, 2, 2],
        ty: RawType::F32,
        order: ByteOrder::Big,
        header: 2,
        range: None,
    };
    let (v, info) = volume::load_raw(&p, &spec, BBox::UNIT).unwrap();
    assert_eq!(info.range, ValueRange::new(0.0, 7.0));
    assert_eq!(v.data, vec![0, 36, 72, 109, 145, 182, 218, 255]);
    let big = RawSpec {
        dims: [3, 2, 2],
        ..spec
    };
    let e = volume::load_raw(&p, &big, BBox::UNIT).unwrap_err();
    assert!(
        matches!(
            e,
            LoadError::Short {
                want: 50,
                got: 34,
                ..
            }
        ),
        "{e}"
    );
    let u16s = RawSpec {
        dims: [1, 1, 2],
        ty: RawType::U16,
        order: ByteOrder::Little,
        header: 0,
        range: None,
    };
    std::fs::write(&p, [0x34, 0x12, 0xff, 0xab]).unwrap();
    let (v, _) = volume::load_raw(&p, &u16s, BBox::UNIT).unwrap();
    assert_eq!(v.data, vec![0x12, 0xab]);
}

#[test]
fn hdf4_named_dataset_and_size_limit() {
    let p = vfleet::shared_or_skip!("legacy/hdf4-fixtures/two_volumes_12cubed.hdf");
    let (_, info) = volume::load(&p).unwrap();
    assert_eq!((info.dataset.as_str(), info.other_datasets), ("first", 1));
    let spec = format!("{}:/second", p.display());
    let (v, info) = volume::load(Path::new(&spec)).unwrap();
    assert_eq!(info.dataset, "second");
    assert_eq!(info.other_datasets, 0);
    assert_eq!(info.range, ValueRange::new(0.0, 1727.0));
    // Sample [6,4,3] = 915 → trunc(255·915/1727) = 135.
    assert_eq!(v.get(6, 4, 3), 135);
    assert_eq!(v.get(11, 11, 11), 255);
    let e = volume::load(Path::new(&format!("{}:/third", p.display()))).unwrap_err();
    assert!(matches!(e, LoadError::NoVolume { .. }), "{e}");

    // 1024³ float32 does not fit an HDF4 file: a clear error before any data is generated.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big.hdf");
    let spec = vfleet::demo::DemoSpec::cube(1024, vfleet::demo::Kind::Mixed);
    let e = vfleet::demo::write(&spec, &out).unwrap_err();
    assert!(matches!(e, LoadError::TooLarge { .. }), "{e}");
    assert!(e.to_string().contains("big.hdf"), "{e}");
    assert!(!out.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// Every number type of §3.1 through both writers and readers, with the range computed
/// from the data and with a stored one.
#[test]
fn every_type_round_trips_through_hdf4_and_hdf5() {
    use vfleet::volume::write::WriteSample;
    fn check<T: WriteSample + std::fmt::Debug>(
        vals: &[T],
        want_computed: &[u8],
        stored: ValueRange,
        want_stored: &[u8],
    ) {
        let dir = tempfile::tempdir().unwrap();
        for ext in ["hdf", "h5"] {
            let p = dir.path().join(format!("t.{ext}"));
            write_array(&p, [1, 1, vals.len()], &DataStrings::default(), None, vals).unwrap();
            let (v, info) = volume::load(&p).unwrap();
            assert_eq!(info.source_type, T::TYPE, "{ext}");
            assert_eq!(info.stored_range, None, "{ext} {:?}", T::TYPE);
            assert_eq!(v.data, want_computed, "{ext} {:?} computed", T::TYPE);
            write_array(
                &p,
                [1, 1, vals.len()],
                &DataStrings::default(),
                Some(stored),
                vals,
            )
            .unwrap();
            let (v, info) = volume::load(&p).unwrap();
            assert_eq!(info.stored_range, Some(stored), "{ext} {:?}", T::TYPE);
            assert_eq!(v.data, want_stored, "{ext} {:?} stored", T::TYPE);
        }
    }
    // Stored ranges clamp for every rescaled type; uint8 is copied, uint16 takes the
    // high byte whatever the range.
    check::<i8>(
        &[-128, -1, 0, 127],
        &[0, 127, 128, 255],
        ValueRange::new(-1.0, 0.0),
        &[0, 0, 255, 255],
    );
    check::<u8>(
        &[0, 7, 200, 255],
        &[0, 7, 200, 255],
        ValueRange::new(10.0, 20.0),
        &[0, 7, 200, 255],
    );
    check::<i16>(
        &[-300, 0, 300, 600],
        &[0, 85, 170, 255],
        ValueRange::new(0.0, 300.0),
        &[0, 0, 255, 255],
    );
    check::<u16>(
        &[0, 0x1234, 0x8000, 0xffff],
        &[0, 0x12, 0x80, 0xff],
        ValueRange::new(0.0, 1.0),
        &[0, 0x12, 0x80, 0xff],
    );
    check::<i32>(
        &[-2_000_000_000, 0, 2_000_000_000, 1],
        &[0, 127, 255, 127],
        ValueRange::new(0.0, 2.0),
        &[0, 0, 255, 127],
    );
    check::<u32>(
        &[0, 1 << 31, u32::MAX, 3],
        &[0, 127, 255, 0],
        ValueRange::new(0.0, 6.0),
        &[0, 255, 255, 127],
    );
    check::<f32>(
        &[0.0, 0.5, 1.0, 2.0],
        &[0, 63, 127, 255],
        ValueRange::new(0.0, 1.0),
        &[0, 127, 255, 255],
    );
    check::<f64>(
        &[-1.0, 0.0, 1.0, 3.0],
        &[0, 63, 127, 255],
        ValueRange::new(0.0, 2.0),
        &[0, 0, 127, 255],
    );
}

/// Files cut anywhere give an error (or, where the cut spares everything needed, the
/// right bytes), never a crash — for files of our own writers.
#[test]
fn cut_files_never_crash() {
    let dir = tempfile::tempdir().unwrap();
    let spec = vfleet::demo::DemoSpec::cube(16, vfleet::demo::Kind::Rings);
    let want = vfleet::demo::volume(&spec, BBox::UNIT).unwrap().data;
    for ext in ["hdf", "h5"] {
        let whole = dir.path().join(format!("whole.{ext}"));
        vfleet::demo::write(&spec, &whole).unwrap();
        let bytes = std::fs::read(&whole).unwrap();
        let cut = dir.path().join(format!("cut.{ext}"));
        let mut errors = 0;
        for k in 1..32 {
            let n = bytes.len() * k / 32;
            std::fs::write(&cut, &bytes[..n]).unwrap();
            match volume::load(&cut) {
                Ok((v, _)) => assert_eq!(v.data, want, "{ext} cut at {n}"),
                Err(e) => {
                    assert!(e.to_string().contains("cut."), "{e}");
                    errors += 1;
                }
            }
        }
        assert!(errors > 0, "{ext}: no cut was detected");
    }
}
