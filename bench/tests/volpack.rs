//! Our shear-warp picture and VolPack's picture of the same classified volume, each
//! against our trilinear ray-cast picture of the same state, in parallel projection
//! (VolPack's only one): ours must be at least as close (mean and 99th percentile of the
//! per-pixel largest channel difference). Needs Debian's `libvolpack1-dev`
//! (`cargo test -p vfleet-bench --features volpack --test volpack`).

use std::sync::atomic::AtomicBool;
use vfleet::camera::Camera;
use vfleet::grid::BBox;
use vfleet::render::{render, RenderOptions, RenderSettings, ShearWarp, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{EvalRegion, TransferFunction};
use vfleet_bench::volpack::Volpack;

fn compare(label: &str, sv: &SampleVolume, size: usize) {
    let settings = RenderSettings::default();
    let tri = RenderSettings {
        options: RenderOptions {
            trilinear: true,
            ..RenderOptions::default()
        },
        ..settings
    };
    let abort = AtomicBool::new(false);
    for (name, model) in [
        ("front", glam::Mat3::IDENTITY),
        (
            "turned",
            glam::Mat3::from_rotation_y(0.5) * glam::Mat3::from_rotation_x(0.35),
        ),
    ] {
        let mut cam = Camera::for_bbox(&BBox::UNIT);
        cam.parallel = true;
        let mut view = View::new(cam, size, size);
        view.model = model;
        let reference = render(sv, &view, &tri, &abort).unwrap().image;
        let ours = ShearWarp::new()
            .render(sv, &view, &settings, &abort)
            .unwrap()
            .image;
        let mut vp = Volpack::new(sv, &view, &settings).unwrap();
        vp.render().unwrap();
        let theirs = vp.image(true);
        let (om, op) = reference.difference_mean_p99(&ours);
        let (vm, vq) = reference.difference_mean_p99(&theirs);
        println!("{label} {name}: ours mean {om:.3} p99 {op}; VolPack mean {vm:.3} p99 {vq}");
        assert!(
            om <= vm && op <= vq,
            "{label} {name}: ours is farther than VolPack's"
        );
    }
}

#[test]
fn ours_is_at_least_as_close_as_volpack_on_the_demo_volume() {
    use vfleet::demo::{DemoSpec, Kind};
    let vol = vfleet::demo::volume(&DemoSpec::cube(96, Kind::Mixed), BBox::UNIT).unwrap();
    let tf = TransferFunction::Table(vfleet::demo::ramp_table(40, 160, 4));
    let sv = SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims())).unwrap();
    compare("demo 96³", &sv, 256);
}

#[test]
fn ours_is_at_least_as_close_as_volpack_on_vortices() {
    let (Some(hdf), Some(tfn)) = (
        vfleet::shared::shared_file("legacy/vortices.hdf"),
        vfleet::shared::shared_file("legacy/sample.tfn"),
    ) else {
        return;
    };
    let (vol, _) = vfleet::volume::load(&hdf).unwrap();
    let tf = vfleet::tfun::read_tfn(&tfn).unwrap();
    let sv = SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims())).unwrap();
    compare("vortices", &sv, 300);
}
