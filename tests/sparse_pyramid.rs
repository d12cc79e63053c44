//! The bricked pyramid stores no empty space, and that costs nothing: a sample volume whose
//! transfer function leaves most of the volume transparent keeps far fewer bytes than a
//! dense pyramid, yet every cell reads the same and every picture is bit-identical to the
//! one rendered from the same cells with every brick stored.

use glam::Vec3;
use std::sync::atomic::AtomicBool;
use vfleet::camera::{Camera, Orientation};
use vfleet::demo::{DemoSpec, Kind};
use vfleet::grid::{BBox, Grid};
use vfleet::render::{render, RenderOptions, RenderSettings, View};
use vfleet::sample::{Level, SampleVolume};
use vfleet::tfun::{EvalRegion, TransferFunction};

/// The demo volume's vortex tubes and rings, bytes below 40 transparent.
fn sparse(n: usize) -> SampleVolume {
    let vol = vfleet::demo::volume(&DemoSpec::cube(n, Kind::Mixed), BBox::UNIT).unwrap();
    let tf = TransferFunction::Table(vfleet::demo::ramp_table(40, 160, 4));
    SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims())).unwrap()
}

/// The same cells with every brick stored.
fn densified(sv: &SampleVolume) -> SampleVolume {
    let levels = sv
        .levels
        .iter()
        .map(|l| {
            let mut d = Level::new(l.dims());
            for (p, c) in l.iter() {
                *d.get_mut(p[0], p[1], p[2]).unwrap() = *c;
            }
            d
        })
        .collect();
    let mut out = SampleVolume::from_levels(Grid::new(sv.grid.dims, sv.grid.bbox), levels);
    out.update_max_alpha();
    out
}

#[test]
fn empty_space_is_not_stored_and_changes_no_pixel() {
    let n = 96;
    let sv = sparse(n);
    let dense = densified(&sv);
    assert_eq!(sv, dense);
    let voxels = (n * n * n) as f64;
    let (sparse_bytes, dense_bytes) = (sv.cell_bytes() as f64, dense.cell_bytes() as f64);
    // Dense: 8 bytes per leaf and 8/7 more for the coarse levels (and their summaries).
    assert!(dense_bytes / voxels > 9.0, "{}", dense_bytes / voxels);
    assert!(sparse_bytes / voxels < 6.0, "{}", sparse_bytes / voxels);
    assert!(sv.leaves().stored_bricks() < sv.leaves().table().len() / 2);

    let abort = AtomicBool::new(false);
    let trilinear = RenderSettings {
        options: RenderOptions {
            trilinear: true,
            ..Default::default()
        },
        ..Default::default()
    };
    for (axis, angle) in [
        (Vec3::Y, 0.0),
        (Vec3::new(1.0, 2.0, 0.5), 40.0),
        (Vec3::Z, 75.0),
    ] {
        let mut view = View::new(Camera::for_bbox(&BBox::UNIT), 120, 100);
        view.model = Orientation::rotation(angle, axis).0;
        for settings in [RenderSettings::default(), trilinear] {
            let a = render(&sv, &view, &settings, &abort).unwrap();
            let b = render(&dense, &view, &settings, &abort).unwrap();
            assert_eq!(a.image.pixels, b.image.pixels, "rotate {axis:?} {angle}");
            assert!(a.image.pixels.iter().filter(|p| p.a() > 0).count() > 1000);
        }
    }
}
