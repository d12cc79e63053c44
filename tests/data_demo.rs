//! The demo generator: deterministic, and identical through HDF4 and HDF5 files.

use std::process::Command;
use vfleet::demo::{self, DemoSpec, Kind};
use vfleet::grid::BBox;
use vfleet::volume::{self, ValueRange};

#[test]
fn deterministic_and_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    for kind in [Kind::Tubes, Kind::Rings, Kind::Mixed] {
        let spec = DemoSpec {
            dims: [20, 18, 16],
            kind,
            frame: 3,
        };
        let a = demo::volume(&spec, BBox::UNIT).unwrap();
        let b = demo::volume(&spec, BBox::UNIT).unwrap();
        assert_eq!(a.data, b.data);
        assert!(
            a.data.iter().any(|&x| x > 100),
            "{kind:?} has no strong cores"
        );
        for ext in ["hdf", "h5"] {
            let p = dir.path().join(format!("d.{ext}"));
            demo::write(&spec, &p).unwrap();
            let (v, info) = volume::load(&p).unwrap();
            assert_eq!(info.stored_range, Some(ValueRange::new(0.0, 1.0)));
            assert_eq!(info.dims, [20, 18, 16]);
            assert_eq!(v.data, a.data, "{kind:?} {ext}");
            let first = std::fs::read(&p).unwrap();
            demo::write(&spec, &p).unwrap();
            if ext == "hdf" {
                assert_eq!(
                    std::fs::read(&p).unwrap(),
                    first,
                    "HDF4 file bytes differ between runs"
                );
            }
        }
    }
}

#[test]
fn cli_writes_a_series() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_vfleet-demo-data"))
        .args(["--size", "12", "--frames", "3", "--kind", "rings"])
        .arg(dir.path().join("s.hdf"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut frames = Vec::new();
    for t in 0..3 {
        let (v, _) = volume::load(&dir.path().join(format!("s_{t:03}.hdf"))).unwrap();
        let want = demo::volume(
            &DemoSpec {
                dims: [12; 3],
                kind: Kind::Rings,
                frame: t,
            },
            BBox::UNIT,
        )
        .unwrap();
        assert_eq!(v.data, want.data);
        frames.push(v.data);
    }
    assert_ne!(frames[0], frames[1]);
    let bad = Command::new(env!("CARGO_BIN_EXE_vfleet-demo-data"))
        .args(["--size", "2000", "x.hdf"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(!bad.status.success());
}

/// Volumes larger than one 64 MiB slab are written and read in several slabs; the bytes
/// must not change (HDF4 DFSD slices, HDF5 hyperslabs, SDreaddata by x-plane ranges).
#[test]
fn multi_slab_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let spec = DemoSpec {
        dims: [1024, 160, 128],
        kind: Kind::Tubes,
        frame: 1,
    };
    let want = demo::volume(&spec, BBox::UNIT).unwrap();
    for ext in ["hdf", "h5"] {
        let p = dir.path().join(format!("big.{ext}"));
        demo::write(&spec, &p).unwrap();
        let (bytes, info) = volume::read_bytes(&p).unwrap();
        assert_eq!(info.dims, spec.dims);
        assert!(bytes == want.data, "{ext}: bytes differ");
        std::fs::remove_file(&p).unwrap();
    }
}

/// `vfleet-demo-data --velocity` writes the three components of the analytic vortex:
/// loaded, each is the library's volume with its range (`−1 … 1`), in HDF4 and HDF5.
#[test]
fn velocity_components_through_the_binary() {
    let dir = tempfile::tempdir().unwrap();
    let want = demo::velocity::velocity_volumes([12, 10, 8]).unwrap();
    for name in ["vel.hdf", "vel.h5"] {
        let out = Command::new(env!("CARGO_BIN_EXE_vfleet-demo-data"))
            .args(["--velocity", "--dims", "12,10,8", name])
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let paths = demo::velocity::component_paths(&dir.path().join(name));
        for (p, w) in paths.iter().zip(&want) {
            let (v, info) = volume::load(p).unwrap();
            assert_eq!(info.stored_range, Some(demo::velocity::VELOCITY_RANGE));
            assert_eq!(v.range, Some(demo::velocity::VELOCITY_RANGE));
            assert_eq!(v.data, w.data, "{}", p.display());
        }
    }
    let bad = Command::new(env!("CARGO_BIN_EXE_vfleet-demo-data"))
        .args(["--velocity", "--frames", "3", "x.h5"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(!bad.status.success());
}
