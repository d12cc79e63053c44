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

/// Bricks to read of a volume of `dims`: the whole, the eight corners, middles, single
/// voxels (first, last, centre) and thin slabs along each axis.
fn bricks_for(dims: [usize; 3]) -> Vec<vfleet::partition::Brick> {
    use vfleet::partition::Brick;
    let half = dims.map(|d| d.div_ceil(2));
    let mut out = vec![Brick::whole(dims)];
    for corner in 0..8 {
        let origin = [0, 1, 2].map(|a| {
            if (corner >> a) & 1 == 1 {
                dims[a] - half[a]
            } else {
                0
            }
        });
        out.push(Brick { origin, dims: half });
    }
    let mid = dims.map(|d| d / 4);
    out.push(Brick {
        origin: mid,
        dims: [0, 1, 2].map(|a| (dims[a] / 2).max(1)),
    });
    for at in [[0; 3], dims.map(|d| d - 1), dims.map(|d| d / 2)] {
        out.push(Brick {
            origin: at,
            dims: [1, 1, 1],
        });
    }
    for a in 0..3 {
        let mut d = dims;
        d[a] = 1;
        let mut o = [0; 3];
        o[a] = dims[a] / 2;
        out.push(Brick { origin: o, dims: d });
    }
    out
}

/// Every brick of `spec` read alone equals the whole read cropped, with the range from the
/// header read and without it; bricks outside the volume are errors naming the file.
fn check_bricks(spec: &Path) {
    use vfleet::partition::Brick;
    let (whole, info) = volume::load(spec).unwrap();
    let header = volume::read_info(spec).unwrap();
    assert_eq!(header, info, "{}", spec.display());
    for b in bricks_for(info.dims) {
        let want = whole.crop(&b).unwrap().data;
        let (got, binfo) = volume::read_brick(spec, &b, Some(header.range)).unwrap();
        assert!(got == want, "{}: brick {b:?} differs", spec.display());
        assert_eq!(binfo.dims, info.dims);
        let (alone, _) = volume::read_brick(spec, &b, None).unwrap();
        assert!(
            alone == want,
            "{}: brick {b:?} (own range) differs",
            spec.display()
        );
    }
    let file = volume::split_dataset(spec).0;
    let name = file.file_name().unwrap().to_string_lossy().into_owned();
    let d = info.dims;
    for bad in [
        Brick {
            origin: [d[0] - 1, 0, 0],
            dims: [2, 1, 1],
        },
        Brick {
            origin: [0, 0, d[2]],
            dims: [1, 1, 1],
        },
        Brick {
            origin: [0, 0, 0],
            dims: [1, 0, 1],
        },
        Brick {
            origin: [usize::MAX, 0, 0],
            dims: [2, 1, 1],
        },
    ] {
        let e = volume::read_brick(spec, &bad, None).unwrap_err();
        assert!(matches!(e, LoadError::BrickOutside { .. }), "{e:?}");
        assert!(e.to_string().contains(&name), "{e}");
    }
}

#[test]
fn bricks_of_the_legacy_files_equal_the_cropped_whole() {
    let mut any = false;
    for rel in [
        "legacy/vortices.hdf",
        "legacy/hdf4-fixtures/f32_32cubed_deflate.hdf",
        "legacy/hdf4-fixtures/f64_8cubed.hdf",
        "legacy/hdf4-fixtures/i16_16cubed.hdf",
        "legacy/hdf4-fixtures/u8_20x30x40.hdf",
        "legacy/hdf4-fixtures/two_volumes_12cubed.hdf",
    ] {
        let p = vfleet::shared_or_skip!(rel);
        check_bricks(&p);
        any = true;
    }
    assert!(any);
}

#[test]
fn bricks_of_generated_files_equal_the_cropped_whole() {
    let dir = tempfile::tempdir().unwrap();
    // Demo data (float32 with a stored range) in both HDF formats, odd dimensions.
    let spec = vfleet::demo::DemoSpec {
        dims: [13, 10, 7],
        kind: vfleet::demo::Kind::Mixed,
        frame: 0,
    };
    for ext in ["hdf", "h5"] {
        let p = dir.path().join(format!("demo.{ext}"));
        vfleet::demo::write(&spec, &p).unwrap();
        check_bricks(&p);
    }
    // No stored range: the range is the whole data's, found by a scan.
    let dims = [6, 5, 9];
    let n = 6 * 5 * 9;
    let f: Vec<f32> = (0..n)
        .map(|v| ((v * 29) % 97) as f32 * 0.25 - 3.0)
        .collect();
    let i: Vec<i16> = (0..n).map(|v| ((v * 31) % 211) as i16 - 90).collect();
    let u: Vec<u16> = (0..n).map(|v| ((v * 977) % 65_521) as u16).collect();
    for ext in ["hdf", "h5"] {
        let at = |k: &str| dir.path().join(format!("{k}.{ext}"));
        let none = DataStrings::default();
        write_array(&at("f32"), dims, &none, None, &f).unwrap();
        write_array(&at("i16"), dims, &none, None, &i).unwrap();
        write_array(&at("u16"), dims, &none, None, &u).unwrap();
        for k in ["f32", "i16", "u16"] {
            check_bricks(&at(k));
        }
    }
    // A named HDF5 dataset.
    let p = dir.path().join("demo.h5");
    check_bricks(&p.with_file_name("demo.h5:/data"));
}

#[test]
fn bricks_of_raw_files_equal_the_cropped_whole() {
    use vfleet::partition::Brick;
    let dir = tempfile::tempdir().unwrap();
    let dims = [5, 4, 6];
    let n = 5 * 4 * 6;
    let p = dir.path().join("v.raw");
    let cases: Vec<(RawType, ByteOrder, Vec<u8>)> = vec![
        (
            RawType::U8,
            ByteOrder::Native,
            (0..n).map(|v| (v * 13 % 256) as u8).collect(),
        ),
        (
            RawType::U16,
            ByteOrder::Little,
            (0..n)
                .flat_map(|v| ((v * 2011 % 65_536) as u16).to_le_bytes())
                .collect(),
        ),
        (
            RawType::F32,
            ByteOrder::Big,
            (0..n)
                .flat_map(|v| (((v * 7) % 23) as f32 - 4.5).to_be_bytes())
                .collect(),
        ),
    ];
    for (ty, order, body) in cases {
        for range in [None, Some(ValueRange::new(-2.0, 9.0))] {
            let mut bytes = vec![1u8, 2, 3];
            bytes.extend_from_slice(&body);
            std::fs::write(&p, &bytes).unwrap();
            let spec = RawSpec {
                dims,
                ty,
                order,
                header: 3,
                range,
            };
            let (whole, info) = volume::load_raw(&p, &spec, BBox::UNIT).unwrap();
            for b in bricks_for(dims) {
                let want = whole.crop(&b).unwrap().data;
                let (got, _) = volume::raw::read_brick(&p, &spec, &b, Some(info.range)).unwrap();
                assert_eq!(got, want, "{ty:?} {range:?} {b:?}");
                let (alone, _) = volume::raw::read_brick(&p, &spec, &b, None).unwrap();
                assert_eq!(alone, want, "{ty:?} {range:?} {b:?} (own range)");
            }
            let e = volume::raw::read_brick(
                &p,
                &spec,
                &Brick {
                    origin: [4, 0, 0],
                    dims: [2, 1, 1],
                },
                None,
            )
            .unwrap_err();
            assert!(matches!(e, LoadError::BrickOutside { .. }), "{e}");
            assert!(e.to_string().contains("v.raw"), "{e}");
            // Cut short: an error naming the file.
            std::fs::write(&p, &bytes[..bytes.len() - 1]).unwrap();
            let e = volume::raw::read_brick(&p, &spec, &Brick::whole([1, 1, 1]), None).unwrap_err();
            assert!(matches!(e, LoadError::Short { .. }), "{e}");
            assert!(e.to_string().contains("v.raw"), "{e}");
        }
    }
}

/// Bricks of cut files give an error naming the file (or, where the cut spares what the
/// brick needs, the right bytes), never a crash.
#[test]
fn bricks_of_cut_files_never_crash() {
    use vfleet::partition::Brick;
    let dir = tempfile::tempdir().unwrap();
    let spec = vfleet::demo::DemoSpec::cube(16, vfleet::demo::Kind::Rings);
    let whole = vfleet::demo::volume(&spec, BBox::UNIT).unwrap();
    let last = Brick {
        origin: [12, 12, 12],
        dims: [4, 4, 4],
    };
    let want = whole.crop(&last).unwrap().data;
    for ext in ["hdf", "h5"] {
        let full = dir.path().join(format!("whole.{ext}"));
        vfleet::demo::write(&spec, &full).unwrap();
        let bytes = std::fs::read(&full).unwrap();
        let cut = dir.path().join(format!("cut.{ext}"));
        let mut errors = 0;
        for k in 1..32 {
            std::fs::write(&cut, &bytes[..bytes.len() * k / 32]).unwrap();
            let info = volume::read_info(&cut).map(|_| want.clone());
            let brick = volume::read_brick(&cut, &last, None).map(|(b, _)| b);
            for r in [info, brick] {
                match r {
                    Ok(b) => assert_eq!(b, want, "{ext} cut {k}/32"),
                    Err(e) => {
                        assert!(e.to_string().contains("cut."), "{e}");
                        errors += 1;
                    }
                }
            }
        }
        assert!(errors > 0, "{ext}: no cut was detected");
    }
    // The fixture cut in half: its header, or else its last voxel, is missing.
    let p = vfleet::shared_or_skip!("legacy/hdf4-fixtures/truncated.hdf");
    let e = match volume::read_info(&p) {
        Err(e) => e,
        Ok(info) => {
            let last = Brick {
                origin: info.dims.map(|d| d - 1),
                dims: [1, 1, 1],
            };
            volume::read_brick(&p, &last, Some(info.range)).unwrap_err()
        }
    };
    assert!(e.to_string().contains("truncated.hdf"), "{e}");
}
