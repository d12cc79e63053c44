//! The vector transfer functions (VectorMagnitude, CurlMagnitude, RgbDirect) against the
//! analytic Burgers vortex of `vfleet::demo::velocity`, inside the other kinds, in the
//! sample volume and in pictures, and their `.tfn` text.

use glam::Vec3;
use std::sync::atomic::AtomicBool;
use vfleet::camera::Camera;
use vfleet::color::Rgba8;
use vfleet::demo::velocity::{
    max_vorticity, velocity, velocity_volumes, vorticity, voxel_centre, VELOCITY_RANGE,
};
use vfleet::partition::{leaf_bricks, Brick, GHOST};
use vfleet::render::{render, RenderSettings, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::vector::{curl_at, magnitude_at, max_magnitude, Quantity};
use vfleet::tfun::{
    parse_tfn, parse_tfn_dialect, parse_tfn_with_warnings, write_tfn, Block, EvalRegion, Mask,
    RgbDirect, Table, TfnDialect, TransferFunction, VectorTable, Weighted,
};
use vfleet::volume::DataVolume;

const N: usize = 64;

fn field() -> [DataVolume; 3] {
    velocity_volumes([N; 3]).unwrap()
}

/// Entry `b` = `(b, b, b, 255)`: a leaf's red is the magnitude byte.
fn byte_table() -> Vec<Rgba8> {
    (0..=255u8).map(|b| Rgba8::new(b, b, b, 255)).collect()
}

/// The computed curl against `Γ/(πa²)·exp(−r²/a²)·e` at every voxel of the 64³ field.
///
/// The error is the bytes': each component carries up to half a bin (1/255 of the range
/// −1 … 1), which a central difference over two voxels of 1/64 turns into up to
/// 2·(1/255)·32 = 0.25 per derivative, so up to 0.5 per curl component and √3·0.5 ≈ 0.87
/// for the vector (twice that where the one-sided face formulas, with weights 1.5, 2, 0.5,
/// are used); the truncation error of the differences (a core radius is 7.7 voxels) is
/// far below it. Measured against the peak Γ/(πa²) = 15.47: max |∇×v − ω| = 0.62 inside
/// (4.0 % of the peak), 1.35 on the faces (8.7 %), rms 0.29 (1.9 %).
#[test]
fn curl_magnitude_matches_the_analytic_vorticity() {
    let f = field();
    let vols: Vec<&DataVolume> = f.iter().collect();
    let (mut worst_inside, mut worst_face, mut worst_mag) = (0.0f32, 0.0f32, 0.0f32);
    let mut sum_sq = 0.0f64;
    for i in 0..N {
        for j in 0..N {
            for k in 0..N {
                let w = vorticity(voxel_centre([N; 3], i, j, k));
                let c = curl_at(&vols, i, j, k);
                let e = (c - w).length();
                let face = [i, j, k].iter().any(|&p| p == 0 || p == N - 1);
                if face {
                    worst_face = worst_face.max(e);
                } else {
                    worst_inside = worst_inside.max(e);
                }
                worst_mag = worst_mag.max((c.length() - w.length()).abs());
                sum_sq += (e as f64).powi(2);
            }
        }
    }
    let rms = (sum_sq / (N * N * N) as f64).sqrt();
    eprintln!(
        "curl error: max inside {worst_inside:.4}, max on faces {worst_face:.4}, \
         max magnitude {worst_mag:.4}, rms {rms:.4} (peak {:.3})",
        max_vorticity()
    );
    assert!(worst_inside < 0.7, "{worst_inside}");
    assert!(worst_face < 1.5, "{worst_face}");
    assert!(worst_mag < 1.5, "{worst_mag}");
    assert!(rms < 0.35, "{rms}");
    // The largest computed curl is the analytic peak to within the inside error.
    let m = max_magnitude(&vols, Quantity::Curl);
    assert!((m - max_vorticity()).abs() < 0.7, "{m}");
}

/// `|v|` from the bytes against the analytic speed: each component is within half a bin
/// (1/255) of its value, so `|v|` is within √3/255 ≈ 0.0068. Measured: 0.0059.
#[test]
fn vector_magnitude_matches_the_analytic_speed() {
    let f = field();
    let vols: Vec<&DataVolume> = f.iter().collect();
    let mut worst = 0.0f32;
    for i in (0..N).step_by(3) {
        for j in 0..N {
            for k in 0..N {
                let v = velocity(voxel_centre([N; 3], i, j, k)).length();
                worst = worst.max((magnitude_at(&vols, i, j, k) - v).abs());
            }
        }
    }
    eprintln!("|v| error: max {worst:.5}");
    assert!(worst < 0.0068, "{worst}");
    assert_eq!(f[0].range, Some(VELOCITY_RANGE));
}

/// The sample volume's leaf colours are the table entries of the magnitude bytes, the
/// bytes being the analytic curl's to within the error above (0.7 of 15.5 inside → 12
/// levels).
#[test]
fn sample_volume_leaves_hold_the_curl_bytes() {
    let f = field();
    let vols: Vec<&DataVolume> = f.iter().collect();
    let peak = max_vorticity();
    let tf = TransferFunction::CurlMagnitude(VectorTable {
        dvols: [0, 1, 2],
        range: [0.0, peak],
        entries: byte_table(),
    });
    let sv = SampleVolume::build(&tf, &vols, &EvalRegion::whole([N; 3])).unwrap();
    let mut worst = 0i32;
    for (i, j, k) in [
        (32, 32, 32),
        (30, 35, 20),
        (36, 31, 40),
        (10, 50, 40),
        (1, 1, 1),
    ] {
        let got = sv.leaves().get(i, j, k).unwrap().rgba;
        let want = (255.0 * vorticity(voxel_centre([N; 3], i, j, k)).length() / peak)
            .clamp(0.0, 255.0) as i32;
        assert_eq!(got.a(), 255);
        worst = worst.max((got.r() as i32 - want).abs());
    }
    assert!(worst <= 12, "{worst}");
}

/// The new kinds inside Sum, SSum and Mask, with weights, beside Block and BoundBox: the
/// row evaluation (the sample volume's) equals the voxel evaluation (the slices') outside
/// Masks, and the bound volumes are consumed in order (vector kinds 3, RgbDirect 4).
#[test]
fn new_kinds_compose_like_tables() {
    let f = field();
    let mut vx = VectorTable::new([0, 1, 2]);
    vx.entries = byte_table();
    let mut rgb = RgbDirect::new([3, 4, 5]);
    rgb.alpha_dvol = Some(0);
    let tf = TransferFunction::SSum(vec![
        Weighted {
            weight: 0.7,
            tfun: TransferFunction::CurlMagnitude(vx.clone()),
        },
        Weighted {
            weight: 0.5,
            tfun: TransferFunction::sum_of([
                TransferFunction::VectorMagnitude(vx.clone()),
                TransferFunction::BoundBox,
                TransferFunction::Block(Block {
                    min: [0.0; 3],
                    max: [0.3; 3],
                    color: Rgba8::new(9, 8, 7, 60),
                    inside: true,
                }),
            ]),
        },
        Weighted {
            weight: 1.0,
            tfun: TransferFunction::RgbDirect(rgb),
        },
    ]);
    assert_eq!(tf.ndata(), 10);
    assert_eq!(tf.bind(6), vec![0, 1, 2, 0, 1, 2, 3, 4, 5, 0]);
    let bound: Vec<&DataVolume> = tf.bind(3).iter().map(|&p| &f[p]).collect();
    let region = EvalRegion::whole([N; 3]);
    let mut row = vec![Rgba8::CLEAR; N];
    for (i, j) in [(0, 0), (31, 33), (63, 10), (5, 60)] {
        tf.eval_row(&region, &bound, i, j, &mut row);
        for (k, &c) in row.iter().enumerate() {
            assert_eq!(c, tf.eval_voxel(&region, &bound, i, j, k), "{i} {j} {k}");
        }
    }
    // A Mask whose mask child is a CurlMagnitude: the input shows only where the curl's
    // table gives opacity (bytes above 100 here).
    let mut m = VectorTable::new([0, 1, 2]);
    m.range = [0.0, max_vorticity()];
    for e in &mut m.entries[101..] {
        *e = Rgba8::new(0, 0, 0, 255);
    }
    let mut input = Table::new(0);
    input.entries = byte_table();
    let masked = TransferFunction::Mask(Mask {
        mask_weight: 1.0,
        input_weight: 1.0,
        mask: Some(Box::new(TransferFunction::CurlMagnitude(m))),
        input: Some(Box::new(TransferFunction::Table(input))),
    });
    let bound: Vec<&DataVolume> = masked.bind(3).iter().map(|&p| &f[p]).collect();
    assert_eq!(bound.len(), 4);
    let (mut shown, mut hidden) = (0, 0);
    for i in 0..N {
        for j in 0..N {
            masked.eval_row(&region, &bound, i, j, &mut row);
            for (k, c) in row.iter().enumerate() {
                let w = vorticity(voxel_centre([N; 3], i, j, k)).length() / max_vorticity();
                if w > 0.5 {
                    shown += (c.a() == 255) as usize;
                } else if w < 0.3 {
                    hidden += (c.a() == 0) as usize;
                    assert_eq!(c.a(), 0, "{i} {j} {k}");
                }
            }
        }
    }
    assert!(shown > 1000 && hidden > 100_000, "{shown} {hidden}");
}

/// Pieces of a split volume (each with its ghost layer) colour their voxels exactly as
/// the whole volume does, for every kind, with automatic ranges resolved on the whole.
#[test]
fn pieces_build_the_whole_volumes_leaves() {
    let f = field();
    let mut curl = TransferFunction::CurlMagnitude(VectorTable {
        dvols: [0, 1, 2],
        range: [0.0, 0.0],
        entries: byte_table(),
    });
    let whole_vols: Vec<&DataVolume> = f.iter().collect();
    curl.resolve_ranges(&whole_vols);
    let mut mag = TransferFunction::VectorMagnitude(VectorTable::new([0, 1, 2]));
    mag.resolve_ranges(&whole_vols);
    let tf = TransferFunction::sum_of([curl, mag, TransferFunction::BoundBox]);
    let bound: Vec<&DataVolume> = tf.bind(3).iter().map(|&p| &f[p]).collect();
    let dims = [N; 3];
    let whole = SampleVolume::build(&tf, &bound, &EvalRegion::whole(dims)).unwrap();
    for procs in [2, 5, 8] {
        for owned in leaf_bricks(Brick::whole(dims), procs).unwrap() {
            let data = owned.grow(GHOST, dims);
            let parts: Vec<DataVolume> = f.iter().map(|v| v.crop(&data).unwrap()).collect();
            let pb: Vec<&DataVolume> = tf.bind(3).iter().map(|&p| &parts[p]).collect();
            let piece = SampleVolume::build_piece(&tf, &pb, data, owned, whole.grid).unwrap();
            for i in 0..owned.dims[0] {
                for j in 0..owned.dims[1] {
                    for k in 0..owned.dims[2] {
                        let g = [
                            owned.origin[0] + i,
                            owned.origin[1] + j,
                            owned.origin[2] + k,
                        ];
                        assert_eq!(
                            piece.leaves().get(i, j, k),
                            whole.leaves().get(g[0], g[1], g[2]),
                            "{procs} parts, voxel {g:?}"
                        );
                    }
                }
            }
            // The trilinear corners beyond the faces (lit with the ghost colours three
            // voxels out, whose curls read the fourth ghost layer) are the whole's too.
            let o = owned.origin.map(|x| x as isize);
            let d = owned.dims.map(|x| x as isize);
            for (i, j, k) in [(-1, 0, 0), (0, -1, 3), (d[0], 2, -1), (3, d[1], d[2])] {
                assert_eq!(
                    piece.interp_leaf(i, j, k),
                    whole.interp_leaf(i + o[0], j + o[1], k + o[2]),
                    "corner ({i},{j},{k}) of {owned:?}"
                );
            }
        }
    }
}

/// An RgbDirect picture equals the picture of a Table built to give the same colours:
/// colour volumes `R = v`, `G = 255 − v`, `B = v/2` of a scalar volume `v`, opacity from
/// `v` through a table; the Table on `v` has entry `v` = `(v, 255 − v, v/2, alpha[v])`.
#[test]
fn rgb_direct_renders_as_the_equivalent_table() {
    let spec = vfleet::demo::DemoSpec::cube(40, vfleet::demo::Kind::Mixed);
    let v = vfleet::demo::volume(&spec, vfleet::grid::BBox::UNIT).unwrap();
    let derived = |f: fn(u8) -> u8| {
        DataVolume::from_bytes(
            "c",
            v.dims(),
            v.grid.bbox,
            v.data.iter().map(|&b| f(b)).collect(),
        )
        .unwrap()
    };
    let (r, g, b) = (derived(|x| x), derived(|x| 255 - x), derived(|x| x / 2));
    let alpha: Vec<u8> = (0..=255u8)
        .map(|x| if x < 60 { 0 } else { x / 3 })
        .collect();
    let mut direct = RgbDirect::new([1, 2, 3]);
    direct.alpha_dvol = Some(0);
    direct.alpha = alpha.clone();
    let rgb_tf = TransferFunction::RgbDirect(direct);
    let mut t = Table::new(0);
    for (x, e) in t.entries.iter_mut().enumerate() {
        let x8 = x as u8;
        *e = Rgba8::new(x8, 255 - x8, x8 / 2, alpha[x]);
    }
    let table_tf = TransferFunction::Table(t);
    let all = [&v, &r, &g, &b];
    let bound_rgb: Vec<&DataVolume> = rgb_tf.bind(4).iter().map(|&p| all[p]).collect();
    assert_eq!(bound_rgb.len(), 4);
    let region = EvalRegion::whole(v.dims());
    let sv_rgb = SampleVolume::build(&rgb_tf, &bound_rgb, &region).unwrap();
    let sv_table = SampleVolume::build(&table_tf, &[&v], &region).unwrap();
    let cam = Camera {
        from: Vec3::new(1.2, 0.9, 2.0),
        at: Vec3::ZERO,
        up: Vec3::Y,
        fovea_deg: 30.0,
        hither: 0.1,
        yon: 10.0,
        parallel: false,
    };
    let view = View::new(cam, 96, 96);
    let settings = RenderSettings::default();
    let a = render(&sv_rgb, &view, &settings, &AtomicBool::new(false)).unwrap();
    let b2 = render(&sv_table, &view, &settings, &AtomicBool::new(false)).unwrap();
    let lit = a.image.pixels.iter().filter(|p| p.a() > 0).count();
    assert!(lit > 1000, "{lit} pixels show something");
    assert_eq!(a.image, b2.image);
    // Without an opacity volume the opacity is indexed by max(r, g, b).
    let mut by_max = RgbDirect::new([0, 1, 2]);
    by_max.alpha = alpha.clone();
    let c = by_max.color(10, 200, 30, 0);
    assert_eq!(c, Rgba8::new(10, 200, 30, alpha[200]));
}

fn vector_text() -> TransferFunction {
    let mut t = VectorTable::new([2, 0, 1]);
    t.range = [0.5, 6.25];
    t.entries[7] = Rgba8::new(1, 2, 3, 4);
    let mut r = RgbDirect::new([0, 1, 2]);
    r.alpha_dvol = Some(3);
    r.alpha[0] = 0;
    TransferFunction::sum_of([
        TransferFunction::CurlMagnitude(t.clone()),
        TransferFunction::VectorMagnitude(VectorTable::new([0, 1, 2])),
        TransferFunction::RgbDirect(r),
        TransferFunction::RgbDirect(RgbDirect::new([-1, 9, 2])),
    ])
}

/// The text of the new kinds, byte for byte, and back.
#[test]
fn tfn_text_of_the_new_kinds_round_trips() {
    let tf = vector_text();
    let text = write_tfn(&tf).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "2 13 SumTransferFunction");
    assert_eq!(lines[3], "12 3 CurlMagnitudeTransferFunction");
    assert_eq!(lines[4], "2 0 1 ");
    assert_eq!(lines[5], "0.500000 6.250000");
    assert_eq!(lines[6], "0: 0 0 0 0 ");
    assert_eq!(lines[13], "7: 1 2 3 4 ");
    assert_eq!(lines[262], "11 3 VectorMagnitudeTransferFunction");
    assert_eq!(lines[264], "0.000000 0.000000");
    let rgb = 265 + 256;
    assert_eq!(lines[rgb], "13 4 RgbDirectTransferFunction");
    assert_eq!(lines[rgb + 1], "0 1 2 1 3 ");
    assert_eq!(lines[rgb + 2], "0: 0 ");
    assert_eq!(lines[rgb + 3], "1: 1 ");
    assert_eq!(lines[rgb + 258], "13 3 RgbDirectTransferFunction");
    assert_eq!(lines[rgb + 259], "-1 9 2 0 ");
    let back = parse_tfn(&text).unwrap();
    assert_eq!(back, tf);
    assert_eq!(write_tfn(&back).unwrap(), text);
    // NDATA is recomputed (a warning for a wrong one), the tokens are free-form.
    let loose = text
        .replacen("13 4 RgbDirect", "13   7\nRgbDirect", 1)
        .replace("0 1 2 1 3 \n", "0 1 2\n1\n3\n");
    let (again, warnings) = parse_tfn_with_warnings(&loose).unwrap();
    assert_eq!(again, tf);
    assert_eq!(warnings.len(), 1, "{warnings:?}"); // the Sum's 13 is right
    assert!(
        warnings[0].message.contains("RgbDirect consumes 4"),
        "{warnings:?}"
    );
}

/// Errors in the new kinds name the field and the place; the original's dialect rejects
/// them naming the kind.
#[test]
fn errors_name_the_kind_and_the_field() {
    let e = parse_tfn("11 3 VectorMagnitudeTransferFunction 0 1\n").unwrap_err();
    assert_eq!(e.location(), Some((2, 1)));
    assert!(
        e.to_string()
            .contains("VectorMagnitude component data-volume index DZ"),
        "{e}"
    );
    let e = parse_tfn("12 3 CurlMagnitudeTransferFunction 0 1 2 0.0 x").unwrap_err();
    assert!(e.to_string().contains("CurlMagnitude range MAX"), "{e}");
    let e = parse_tfn("13 3 RgbDirectTransferFunction 0 1 2 0 0: 1 2").unwrap_err();
    assert!(e.to_string().contains("':' after table index"), "{e}");
    let e = parse_tfn("13 4 RgbDirectTransferFunction 0 1 2 1").unwrap_err();
    assert!(
        e.to_string()
            .contains("RgbDirect opacity data-volume index DA"),
        "{e}"
    );
    let e = parse_tfn("14 3 X").unwrap_err();
    assert!(e.to_string().contains("11, 12 or 13"), "{e}");

    let text = write_tfn(&vector_text()).unwrap();
    let e = parse_tfn_dialect(&text, TfnDialect::Original).unwrap_err();
    assert_eq!(e.location(), Some((4, 1)));
    assert!(
        e.to_string()
            .contains("type code 12 is CurlMagnitude, an extension of this VFleet that the original does not read"),
        "{e}"
    );
    // The original's kinds read the same in both dialects.
    let old = write_tfn(&TransferFunction::sum_of([
        TransferFunction::Table(Table::new(0)),
        TransferFunction::BoundBox,
    ]))
    .unwrap();
    assert_eq!(
        parse_tfn_dialect(&old, TfnDialect::Original).unwrap().tfun,
        parse_tfn(&old).unwrap()
    );
}
