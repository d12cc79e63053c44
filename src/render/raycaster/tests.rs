//! Unit tests of the ray caster.

use super::entry::floor;
use super::*;
use crate::camera::{Camera, Orientation};
use crate::grid::BBox;

#[test]
fn inline_floor_matches_the_library() {
    for x in [
        0.0f32, -0.0, 0.5, -0.5, 1.0, -1.0, 1e-30, -1e-30, 32767.9, -3.2, 7e9, -7e9,
    ] {
        assert_eq!(floor(x).to_bits(), x.floor().to_bits(), "{x}");
        // The entry's floor in either instruction set (the x86-64-v3 copy uses the
        // library's).
        assert_eq!(
            floor_in::<true>(x).to_bits(),
            floor_in::<false>(x).to_bits(),
            "{x}"
        );
    }
    assert!(floor(f32::NAN).is_nan());
    assert!(floor_in::<true>(f32::NAN).is_nan());
}

/// The x86-64-v3 loop and the baseline loop give the same pictures, bit for bit, in
/// the basic walk and in the modes' walk (where the processor has the wider set; on
/// others both renders take the baseline loop).
#[test]
fn wide_and_baseline_loops_agree() {
    let sv = crate::sample::tests::sparse_demo([29, 24, 31]);
    let mut view = View::new(Camera::for_bbox(&BBox::UNIT), 61, 53);
    view.model = Orientation::rotation(35.0, Vec3::new(0.3, 1.0, 0.2)).0;
    let abort = AtomicBool::new(false);
    let mut modes = RenderSettings::default();
    modes.options.trilinear = true;
    for settings in [RenderSettings::default(), modes] {
        use_wide_instructions(true);
        let wide = render(&sv, &view, &settings, &abort).unwrap();
        use_wide_instructions(false);
        assert_eq!(tracing_instruction_set(), "baseline");
        let base = render(&sv, &view, &settings, &abort).unwrap();
        use_wide_instructions(true);
        assert_eq!(wide, base);
        assert!(wide.stats.cells_integrated > 0);
    }
}

/// The max-alpha skip is exact: stripping the summary (the walker then bounds leaf
/// alpha by `alpha + err` only, the skip it had before) gives the same pixels.
#[test]
fn max_alpha_skip_keeps_the_image() {
    let sv = crate::sample::tests::sparse_demo([29, 24, 31]);
    let mut plain = sv.clone();
    for l in &mut plain.levels {
        l.clear_max_alpha();
    }
    assert!(plain.levels[1].max_alpha().is_none());
    let mut view = View::new(Camera::for_bbox(&BBox::UNIT), 97, 83);
    view.model = Orientation::rotation(25.0, Vec3::new(1.0, 0.5, 0.2)).0;
    let abort = AtomicBool::new(false);
    for settings in [
        RenderSettings::default(),
        RenderSettings {
            options: super::super::RenderOptions::NONE,
            ..Default::default()
        },
    ] {
        let a = render(&sv, &view, &settings, &abort).unwrap();
        let b = render(&plain, &view, &settings, &abort).unwrap();
        assert_eq!(a.image, b.image);
        assert_eq!(a.stats.cells_integrated, b.stats.cells_integrated);
        assert!(a.stats.cells_visited < b.stats.cells_visited);
        assert!(a.stats.cells_integrated > 0);
    }
}

/// The first-come bins filled by bands in parallel give the picture of one serial
/// render in the original's order, whatever the number of threads (more threads than
/// cores make more bands race for the same bins), in every mode without specular.
#[test]
fn first_come_bands_equal_the_serial_render() {
    let sv = crate::sample::tests::sparse_demo([29, 24, 31]);
    for (n, opts) in [
        super::super::RenderOptions::default(),
        super::super::RenderOptions {
            trilinear: true,
            ..Default::default()
        },
        super::super::RenderOptions {
            mipmap: true,
            ..Default::default()
        },
    ]
    .into_iter()
    .enumerate()
    {
        let settings = RenderSettings {
            options: opts,
            fast_light_cache: FastLightCache::FirstCome,
            ..Default::default()
        };
        let mut view = View::new(Camera::for_bbox(&BBox::UNIT), 71, 58);
        view.model = Orientation::rotation(20.0 + 35.0 * n as f32, Vec3::new(1.0, 0.4, 0.2)).0;
        let abort = AtomicBool::new(false);
        let serial = {
            let mut rc = RayCaster::new();
            let tracer = rc.tracer(&sv, &view, &settings).unwrap();
            let mut img = Image::new(view.width, view.height);
            let (_, _, aborted) = tracer.render_in_original_order(&mut img.pixels, &abort);
            assert!(!aborted);
            img
        };
        let per_gradient = render(
            &sv,
            &view,
            &RenderSettings {
                options: opts,
                ..Default::default()
            },
            &abort,
        )
        .unwrap()
        .image;
        assert_ne!(
            serial, per_gradient,
            "the bins make no difference here: a weak test"
        );
        for threads in [1, 2, 5] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for _ in 0..3 {
                let out = pool
                    .install(|| render(&sv, &view, &settings, &abort))
                    .unwrap();
                assert_eq!(out.image, serial, "{threads} threads, options {opts:?}");
            }
        }
    }
}

/// A view that is not finite is refused before any ray is cast (a NaN rotation once
/// made every walk spin for ever), and a render always ends: run on a thread with a
/// deadline, so that a walk that does not end fails the test instead of hanging it.
#[test]
fn non_finite_views_are_refused_and_renders_end() {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let sv = crate::sample::tests::sparse_demo([13, 11, 9]);
        let abort = AtomicBool::new(false);
        let settings = RenderSettings::default();
        let cam = Camera::for_bbox(&BBox::UNIT);
        let mut results = Vec::new();
        for bad in [f32::NAN, f32::INFINITY] {
            let mut view = View::new(cam, 17, 13);
            view.model = Orientation::rotation(bad, Vec3::Y).0;
            results.push(render(&sv, &view, &settings, &abort).map(|_| ()));
        }
        let mut far = cam;
        far.from = Vec3::new(3e38, -3e38, 3e38);
        results.push(render(&sv, &View::new(far, 17, 13), &settings, &abort).map(|_| ()));
        tx.send(results).unwrap();
    });
    let results = rx
        .recv_timeout(std::time::Duration::from_secs(60))
        .expect("a render of a non-finite view did not end");
    assert_eq!(results[0], Err(RenderError::NotFiniteModel));
    assert_eq!(results[1], Err(RenderError::NotFiniteModel));
    assert!(
        matches!(
            results[2],
            Err(RenderError::Camera(CameraError::ViewOverflow(_)))
        ),
        "{:?}",
        results[2]
    );
}
