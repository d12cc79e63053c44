//! Transfer-function evaluation (semantics §2) on small hand-made volumes, with every
//! expected colour worked out by hand from the tables and the §2 formulas.

use vfleet::color::Rgba8;
use vfleet::grid::BBox;
use vfleet::tfun::{
    parse_tfn, read_tfn, Block, EvalRegion, Mask, Table, TransferFunction, Weighted,
};
use vfleet::volume::DataVolume;

fn volume(dims: [usize; 3], f: impl Fn(usize, usize, usize) -> u8) -> DataVolume {
    let mut data = Vec::with_capacity(dims[0] * dims[1] * dims[2]);
    for i in 0..dims[0] {
        for j in 0..dims[1] {
            for k in 0..dims[2] {
                data.push(f(i, j, k));
            }
        }
    }
    DataVolume::from_bytes("test", dims, BBox::UNIT, data).unwrap()
}

fn row(tf: &TransferFunction, vols: &[&DataVolume], i: usize, j: usize) -> Vec<Rgba8> {
    let dims = vols.first().map_or([48, 48, 48], |v| v.dims());
    let mut out = vec![Rgba8::new(9, 9, 9, 9); dims[2]];
    tf.eval_row(&EvalRegion::whole(dims), vols, i, j, &mut out);
    out
}

fn voxel(tf: &TransferFunction, vols: &[&DataVolume], p: [usize; 3]) -> Rgba8 {
    tf.eval_voxel(&EvalRegion::whole(vols[0].dims()), vols, p[0], p[1], p[2])
}

fn uniform_table(c: Rgba8) -> Table {
    Table {
        dvol: 0,
        entries: vec![c; 256],
    }
}

/// Semantics §2.4's worked example: on edge voxels with data bytes 3–12 (table slots
/// (0,0,253,0) in sample.tfn) the BoundBox's red x edge turns magenta, green y edge cyan,
/// and the blue z edge stays blue; with default_tfun.tfn the edges are pure until the data
/// reaches 20.
#[test]
fn sample_sum_turns_the_axes_magenta_and_cyan() {
    let Some(p) = vfleet::shared::shared_file("legacy/sample.tfn") else {
        return;
    };
    let tf = read_tfn(&p).unwrap();
    let vol = volume([8, 8, 8], |i, j, k| 3 + ((i + j + k) % 10) as u8);
    let vols = [&vol];
    let magenta = Rgba8::new(255, 0, 253, 255);
    let cyan = Rgba8::new(0, 255, 253, 255);
    let blue = Rgba8::new(0, 0, 255, 255);
    for t in 2..6 {
        assert_eq!(voxel(&tf, &vols, [t, 0, 1]), magenta, "x edge");
        assert_eq!(voxel(&tf, &vols, [1, t, 0]), cyan, "y edge");
        assert_eq!(voxel(&tf, &vols, [0, 1, t]), blue, "z edge");
    }
    // One of the white edges: (255,255,255,255) + (0,0,253,0) saturates to white.
    assert_eq!(voxel(&tf, &vols, [7, 7, 3]), Rgba8::new(255, 255, 255, 255));
    // Inside: the table alone, blue with zero alpha.
    assert_eq!(voxel(&tf, &vols, [4, 4, 4]), Rgba8::new(0, 0, 253, 0));
    // Row and voxel forms agree for a Sum.
    for i in 0..8 {
        for j in 0..8 {
            let r = row(&tf, &vols, i, j);
            for (k, c) in r.iter().enumerate() {
                assert_eq!(*c, voxel(&tf, &vols, [i, j, k]));
            }
        }
    }

    let Some(p) = vfleet::shared::shared_file("legacy/default_tfun.tfn") else {
        return;
    };
    let tf = read_tfn(&p).unwrap();
    assert_eq!(
        voxel(&tf, &vols, [4, 0, 0]),
        Rgba8::new(255, 0, 0, 255),
        "pure red below 20"
    );
    assert_eq!(voxel(&tf, &vols, [4, 4, 4]), Rgba8::CLEAR);
    let bright = volume([8, 8, 8], |_, _, _| 30);
    // Slot 30 is white, so every edge turns white (alpha saturates with the box's 255).
    assert_eq!(
        voxel(&tf, &[&bright], [4, 0, 0]),
        Rgba8::new(255, 255, 255, 255)
    );
}

/// GradTable (§2.3): x profile f = 0, 0.2, 0.6, 1.0 on a 4-voxel axis of a unit box
/// (dx = 0.25). One-sided and central differences give |g| = 0.4, 1.2, 1.6, 1.6, so
/// G_max = 1.6 and the relative magnitudes are 0.25, 0.75, 1, 1. With table alpha 201:
/// rnd8(0.25·201/255) = ⌊50.25 + 0.5⌋ = 50, rnd8(0.75·201/255) = ⌊150.75 + 0.5⌋ = 151
/// (rounded, not truncated), and 201 where the gradient is largest.
#[test]
fn grad_table_scales_alpha_by_relative_gradient() {
    let profile = [0u8, 51, 153, 255];
    let vol = volume([4, 3, 3], |i, _, _| profile[i]);
    assert!(
        (vol.max_gradient - 1.6).abs() < 1e-5,
        "{}",
        vol.max_gradient
    );
    let tf = TransferFunction::GradTable(uniform_table(Rgba8::new(10, 20, 30, 201)));
    let want = [50, 151, 201, 201];
    for (i, &a) in want.iter().enumerate() {
        assert_eq!(
            voxel(&tf, &[&vol], [i, 1, 1]),
            Rgba8::new(10, 20, 30, a),
            "i = {i}"
        );
        assert!(row(&tf, &[&vol], i, 2)
            .iter()
            .all(|&c| c == Rgba8::new(10, 20, 30, a)));
    }
    // Constant data: G_max = 0, alpha 0 instead of a division by zero (quirk C-32 fixed).
    let flat = volume([4, 4, 4], |_, _, _| 77);
    assert_eq!(voxel(&tf, &[&flat], [1, 2, 3]), Rgba8::new(10, 20, 30, 0));
}

/// SSum (§2.5) of child 1 = (255,0,0,102) [a = 0.4] with weight 1 and child 2 =
/// (0,0,255,153) [a = 0.6] with weight 0.5, each a Table on its own volume:
/// w·a = 0.4 and 0.3; P_a = 0.6·0.7 = 0.42, A = 0.58 → alpha ⌊147.9 + 0.5⌋ = 148;
/// P_r = 0.6 → 0.4/0.58 = 0.6897 → ⌊175.86 + 0.5⌋ = 176; P_g = 1 → 0;
/// P_b = 0.7 → 0.3/0.58 = 0.5172 → ⌊131.9 + 0.5⌋ = 132. The plain Sum would give
/// (255, 0, 127, 178).
#[test]
fn ssum_is_an_opacity_weighted_average() {
    let a = volume([3, 3, 3], |_, _, _| 7);
    let b = volume([3, 3, 3], |_, _, _| 9);
    let mut ta = Table::new(0);
    ta.entries[7] = Rgba8::new(255, 0, 0, 102);
    let mut tb = Table::new(1);
    tb.entries[9] = Rgba8::new(0, 0, 255, 153);
    let kids = vec![
        Weighted {
            weight: 1.0,
            tfun: TransferFunction::Table(ta),
        },
        Weighted {
            weight: 0.5,
            tfun: TransferFunction::Table(tb),
        },
    ];
    let ssum = TransferFunction::SSum(kids.clone());
    assert_eq!(ssum.bind(2), vec![0, 1]);
    let vols = [&a, &b];
    assert_eq!(voxel(&ssum, &vols, [1, 1, 1]), Rgba8::new(176, 0, 132, 148));
    assert!(row(&ssum, &vols, 0, 2)
        .iter()
        .all(|&c| c == Rgba8::new(176, 0, 132, 148)));
    let sum = TransferFunction::Sum(kids);
    assert_eq!(voxel(&sum, &vols, [1, 1, 1]), Rgba8::new(255, 0, 127, 178));
    // No contributing child: (0,0,0,0).
    let none = TransferFunction::SSum(vec![Weighted {
        weight: 0.0,
        tfun: TransferFunction::BoundBox,
    }]);
    assert_eq!(voxel(&none, &vols, [0, 0, 0]), Rgba8::CLEAR);
}

/// Mask (§2.6): the mask is a Table on a volume whose byte is the z index, opaque (255) at
/// k = 2 and half (128) at k = 4; the input is a Block covering everything with colour
/// (10,20,30,200); mask weight 1, input weight 0.5.
/// k = 2: f = 1·1·0.5 → alpha ⌊200·0.5⌋ = 100. k = 3: f = 0 → alpha 0, colour kept
/// (inside the masked span). k = 4: f = 128/255·0.5 = 0.25098 → ⌊50.2⌋ = 50.
/// Outside k = 2..=4 the row form gives (0,0,0,0), the voxel form (10,20,30,0).
#[test]
fn mask_row_and_voxel_differ_only_outside_the_span() {
    let m = volume([3, 3, 8], |_, _, k| k as u8);
    let mut mt = Table::new(0);
    mt.entries[2] = Rgba8::new(1, 1, 1, 255);
    mt.entries[4] = Rgba8::new(1, 1, 1, 128);
    let input = Block {
        min: [0.0; 3],
        max: [1.0; 3],
        color: Rgba8::new(10, 20, 30, 200),
        inside: true,
    };
    let tf = TransferFunction::Mask(Mask {
        mask_weight: 1.0,
        input_weight: 0.5,
        mask: Some(Box::new(TransferFunction::Table(mt.clone()))),
        input: Some(Box::new(TransferFunction::Block(input.clone()))),
    });
    assert_eq!(tf.ndata(), 1);
    let c = |a| Rgba8::new(10, 20, 30, a);
    let r = row(&tf, &[&m], 1, 1);
    assert_eq!(
        r,
        vec![
            Rgba8::CLEAR,
            Rgba8::CLEAR,
            c(100),
            c(0),
            c(50),
            Rgba8::CLEAR,
            Rgba8::CLEAR,
            Rgba8::CLEAR
        ]
    );
    let v: Vec<_> = (0..8).map(|k| voxel(&tf, &[&m], [1, 1, k])).collect();
    assert_eq!(v, vec![c(0), c(0), c(100), c(0), c(50), c(0), c(0), c(0)]);
    // The input weight only scales the mask factor, which is clamped to 1:
    // k = 4 with input weight 2: 128/255·2 = 1.004 → 1 → alpha 200.
    let strong = TransferFunction::Mask(Mask {
        mask_weight: 1.0,
        input_weight: 2.0,
        mask: Some(Box::new(TransferFunction::Table(mt))),
        input: Some(Box::new(TransferFunction::Block(input))),
    });
    assert_eq!(voxel(&strong, &[&m], [0, 0, 4]), c(200));
    // A Mask lacking a child is transparent in both forms (quirk C-15 fixed), never the
    // caller's previous buffer contents.
    let lacking =
        parse_tfn("9 0 MaskTransferFunction 0 1.0 1 1.0 1 0 BoundBoxTransferFunction").unwrap();
    assert!(row(&lacking, &[&m], 0, 0)
        .iter()
        .all(|&x| x == Rgba8::CLEAR));
    assert_eq!(voxel(&lacking, &[&m], [0, 0, 0]), Rgba8::CLEAR);
}

/// Block (§2.7): `fmax = 0.5` on 48 voxels covers 0..=24 (25 voxels); the GUI's index-mode
/// fraction 24/47 = 0.510638 reaches voxel 25 (quirk C-29 kept); `inside = 0` reverses.
#[test]
fn block_bounds() {
    let region = EvalRegion::whole([48, 48, 48]);
    let half = Block {
        min: [0.0; 3],
        max: [0.5; 3],
        color: Rgba8::new(1, 2, 3, 4),
        inside: true,
    };
    assert_eq!(half.bounds(0, 48), (0, 24));
    let tf = TransferFunction::Block(half.clone());
    assert_eq!(
        tf.eval_voxel(&region, &[], 24, 24, 24),
        Rgba8::new(1, 2, 3, 4)
    );
    assert_eq!(tf.eval_voxel(&region, &[], 25, 0, 0), Rgba8::CLEAR);
    assert_eq!(tf.eval_voxel(&region, &[], 0, 0, 25), Rgba8::CLEAR);
    let mut out = vec![Rgba8::CLEAR; 48];
    tf.eval_row(&region, &[], 3, 3, &mut out);
    assert_eq!(out.iter().filter(|c| c.a() == 4).count(), 25);

    let Some(p) = vfleet::shared::shared_file("legacy/test.tfn") else {
        return;
    };
    let TransferFunction::Sum(kids) = read_tfn(&p).unwrap() else {
        panic!()
    };
    let block = kids[2].tfun.clone();
    let TransferFunction::Block(b) = &block else {
        panic!()
    };
    assert_eq!(b.bounds(0, 48), (0, 25), "24/47 maps back to 25, not 24");
    assert_eq!(
        block.eval_voxel(&region, &[], 25, 25, 25),
        Rgba8::new(234, 25, 37, 50)
    );
    assert_eq!(block.eval_voxel(&region, &[], 26, 25, 25), Rgba8::CLEAR);
    let outside = TransferFunction::Block(Block {
        inside: false,
        ..b.clone()
    });
    assert_eq!(
        outside.eval_voxel(&region, &[], 26, 25, 25),
        Rgba8::new(234, 25, 37, 50)
    );
    assert_eq!(outside.eval_voxel(&region, &[], 0, 0, 0), Rgba8::CLEAR);

    // A sub-volume starting at full x = 24 sees the same full-volume bounds (no
    // truncation-toward-zero leak into the next sub-volume, quirk C-9 fixed).
    let sub = EvalRegion {
        full_dims: [48, 48, 48],
        origin: [25, 0, 0],
    };
    let tfh = TransferFunction::Block(half);
    assert_eq!(tfh.eval_voxel(&sub, &[], 0, 0, 0), Rgba8::CLEAR);
    let sub = EvalRegion {
        full_dims: [48, 48, 48],
        origin: [24, 0, 0],
    };
    assert_eq!(tfh.eval_voxel(&sub, &[], 0, 0, 0), Rgba8::new(1, 2, 3, 4));
}

/// Sum weights (§2.4): a negative weight contributes nothing (quirk C-5 fixed: the
/// original wrapped, e.g. −1·253 → 3); weights above 1 saturate; 0.5 truncates.
#[test]
fn sum_weights() {
    let vol = volume([5, 5, 5], |_, _, _| 0);
    let t = || TransferFunction::Table(uniform_table(Rgba8::new(253, 200, 3, 101)));
    let sum = |w: f32| {
        TransferFunction::Sum(vec![Weighted {
            weight: w,
            tfun: t(),
        }])
    };
    let centre = [2, 2, 2];
    assert_eq!(voxel(&sum(-1.0), &[&vol], centre), Rgba8::CLEAR);
    assert_eq!(voxel(&sum(-0.5), &[&vol], centre), Rgba8::CLEAR);
    assert_eq!(
        voxel(&sum(2.0), &[&vol], centre),
        Rgba8::new(255, 255, 6, 202)
    );
    assert_eq!(
        voxel(&sum(0.5), &[&vol], centre),
        Rgba8::new(126, 100, 1, 50)
    );
    assert_eq!(
        voxel(&sum(1.0), &[&vol], centre),
        Rgba8::new(253, 200, 3, 101)
    );
    // With a negative-weighted child beside a positive one only the positive one counts.
    let mixed = TransferFunction::Sum(vec![
        Weighted {
            weight: -1.0,
            tfun: t(),
        },
        Weighted {
            weight: 1.0,
            tfun: TransferFunction::BoundBox,
        },
    ]);
    assert_eq!(
        voxel(&mixed, &[&vol], [3, 0, 0]),
        Rgba8::new(255, 0, 0, 255)
    );
    assert_eq!(voxel(&mixed, &[&vol], centre), Rgba8::CLEAR);
    assert!(row(&mixed, &[&vol], 2, 2)
        .iter()
        .all(|&c| c == Rgba8::CLEAR));
}
