//! Sample volumes of the shared `vortices.hdf` (48³) with the shipped transfer functions:
//! leaf colours worked by hand from the tables (semantics §1.6, §2.4–§2.8 and the data bytes
//! of Appendix A), the pyramid above them, and thread independence. Skipped with a note
//! when the shared files are missing.

use vfleet::color::Rgba8;
use vfleet::sample::{Cell, SampleVolume};
use vfleet::tfun::{read_tfn, EvalRegion, Mask, TransferFunction, Weighted};
use vfleet::volume::DataVolume;

fn vortices() -> Option<DataVolume> {
    let p = vfleet::shared::shared_file("legacy/vortices.hdf")?;
    Some(vfleet::volume::load(&p).expect("vortices.hdf loads").0)
}

fn tfn(name: &str) -> Option<TransferFunction> {
    let p = vfleet::shared::shared_file(&format!("legacy/{name}"))?;
    Some(read_tfn(&p).expect("shipped .tfn parses"))
}

fn build(tf: &TransferFunction, v: &DataVolume) -> SampleVolume {
    let vols = vec![v; tf.ndata().max(1)];
    SampleVolume::build(tf, &vols, &EvalRegion::whole(v.dims())).unwrap()
}

fn rgba(sv: &SampleVolume, i: usize, j: usize, k: usize) -> Rgba8 {
    sv.leaves().get(i, j, k).unwrap().rgba
}

/// The table child of a shipped Sum(Table, …).
fn first_table(tf: &TransferFunction) -> TransferFunction {
    match tf {
        TransferFunction::Sum(c) => c[0].tfun.clone(),
        _ => panic!("expected a Sum"),
    }
}

#[test]
fn data_bytes_are_the_documented_ones() {
    let Some(v) = vortices() else { return };
    assert_eq!(v.dims(), [48, 48, 48]);
    assert_eq!(v.get(0, 0, 0), 4);
    assert_eq!(v.get(24, 24, 24), 9);
    assert_eq!(v.get(30, 29, 22), 255);
    assert_eq!(v.get(0, 24, 24), 18);
}

#[test]
fn sample_tfn_leaves() {
    let (Some(v), Some(tf)) = (vortices(), tfn("sample.tfn")) else {
        return;
    };
    let sv = build(&tf, &v);
    // (0,0,0): byte 4 → slot 4 = (0,0,253,0), plus BoundBox red on the x-axis edge.
    assert_eq!(rgba(&sv, 0, 0, 0), Rgba8::new(255, 0, 253, 255));
    // The whole 2×2 x-axis edge holds bytes 3..=12 (slots (0,0,253,0)): magenta.
    for i in 0..48 {
        for (j, k) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            assert!((3..=12).contains(&v.get(i, j, k)));
            assert_eq!(
                rgba(&sv, i, j, k),
                Rgba8::new(255, 0, 253, 255),
                "({i},{j},{k})"
            );
        }
    }
    // The y-axis edge (k, i ∈ {0,1}) is cyan, the z-axis edge (i, j ∈ {0,1}) stays blue
    // wherever the byte's slot is (0,0,253,0) (bytes 2..=73).
    let (y, z) = ((0, 30, 1), (1, 0, 30));
    assert!((2..=73).contains(&v.get(y.0, y.1, y.2)) && (2..=73).contains(&v.get(z.0, z.1, z.2)));
    assert_eq!(rgba(&sv, y.0, y.1, y.2), Rgba8::new(0, 255, 253, 255));
    assert_eq!(rgba(&sv, z.0, z.1, z.2), Rgba8::new(0, 0, 255, 255));
    // (24,24,24): byte 9, away from the box: (0,0,253,0).
    assert_eq!(rgba(&sv, 24, 24, 24), Rgba8::new(0, 0, 253, 0));
    // The data maximum (30,29,22): slot 255 = (255,0,0,255).
    assert_eq!(rgba(&sv, 30, 29, 22), Rgba8::new(255, 0, 0, 255));
    // A white one-voxel edge (i = 47, j = 47): byte b adds slot b to white → white.
    assert_eq!(rgba(&sv, 47, 47, 20), Rgba8::new(255, 255, 255, 255));
}

#[test]
fn test_tfn_leaves_with_block() {
    let (Some(v), Some(tf)) = (vortices(), tfn("test.tfn")) else {
        return;
    };
    let sv = build(&tf, &v);
    // Block 0 … 0.510638 on 48 voxels covers 0..=trunc(24.51 + 0.5) = 25 per axis.
    // (0,0,0): slot 4 = (0,0,225,0) + red + block (234,25,37,50), saturating.
    assert_eq!(rgba(&sv, 0, 0, 0), Rgba8::new(255, 25, 255, 255));
    // (24,24,24): slot 9 = (0,0,225,0) + block: (234, 25, min(262,255), 50).
    assert_eq!(rgba(&sv, 24, 24, 24), Rgba8::new(234, 25, 255, 50));
    // (30,29,22): outside the block, slot 255 = (235,0,0,255).
    assert_eq!(rgba(&sv, 30, 29, 22), Rgba8::new(235, 0, 0, 255));
}

#[test]
fn ssum_and_mask_leaves() {
    let (Some(v), Some(sample)) = (vortices(), tfn("sample.tfn")) else {
        return;
    };
    let table = first_table(&sample);
    // SSum(Table, BoundBox): at (0,0,0) the table is transparent and red is opaque:
    // P_a = 1·0 = 0 → A = 1; P_r = 0 → r = 255; P_g = P_b = 1 → 0. Red, not magenta.
    let ssum = TransferFunction::SSum(vec![
        Weighted {
            weight: 1.0,
            tfun: table.clone(),
        },
        Weighted {
            weight: 1.0,
            tfun: TransferFunction::BoundBox,
        },
    ]);
    let sv = build(&ssum, &v);
    assert_eq!(rgba(&sv, 0, 0, 0), Rgba8::new(255, 0, 0, 255));
    // (24,24,24): no contributing child → (0,0,0,0).
    assert_eq!(rgba(&sv, 24, 24, 24), Rgba8::CLEAR);
    // (30,29,22): only the opaque red table slot.
    assert_eq!(rgba(&sv, 30, 29, 22), Rgba8::new(255, 0, 0, 255));

    // Mask(mask = BoundBox, input = Table): factor = box alpha / 255.
    let mask = TransferFunction::Mask(Mask {
        mask_weight: 1.0,
        input_weight: 1.0,
        mask: Some(Box::new(TransferFunction::BoundBox)),
        input: Some(Box::new(table)),
    });
    let sv = build(&mask, &v);
    // On the edge: factor 1, the table colour unchanged.
    assert_eq!(rgba(&sv, 0, 0, 0), Rgba8::new(0, 0, 253, 0));
    // Row (24,24) touches no edge: all (0,0,0,0).
    assert_eq!(rgba(&sv, 24, 24, 24), Rgba8::CLEAR);
    // Row (0,24) is masked at k = 0, 1 (green edge) and 47 (white edge): between them the
    // table colour is kept with alpha 0 (per-row rule, §2.6): byte 18 → (0,0,253,0).
    assert_eq!(rgba(&sv, 0, 24, 24), Rgba8::new(0, 0, 253, 0));
}

#[test]
fn grad_table_leaves() {
    let (Some(v), Some(tf)) = (vortices(), tfn("default_grad_tfun.tfn")) else {
        return;
    };
    let sv = build(&tf, &v);
    // Slots below 20 are (0,0,0,0); slot b ≥ 20 is (255,255,255,b) with alpha scaled by
    // |g|/G_max, rounded.
    let mut best = (0.0f32, [0usize; 3]);
    for i in 0..48 {
        for j in 0..48 {
            for k in 0..48 {
                let b = v.get(i, j, k);
                let c = rgba(&sv, i, j, k);
                if b < 20 {
                    assert_eq!(c, Rgba8::CLEAR);
                } else {
                    assert_eq!([c.r(), c.g(), c.b()], [255, 255, 255]);
                    assert!(c.a() <= b);
                    let g = v.gradient(i, j, k).length();
                    if g > best.0 {
                        best = (g, [i, j, k]);
                    }
                }
            }
        }
    }
    // Where |g| = G_max, alpha is the slot's own alpha: the byte.
    if best.0 == v.max_gradient {
        let [i, j, k] = best.1;
        assert_eq!(rgba(&sv, i, j, k).a(), v.get(i, j, k));
    }
    // The voxel (24,24,24) has byte 9 < 20.
    assert_eq!(rgba(&sv, 24, 24, 24), Rgba8::CLEAR);
}

/// Semantics §4.4 for one parent, written out.
fn parent(kids: &[Cell]) -> Cell {
    let mut rgba = [0u8; 4];
    for (ch, o) in rgba.iter_mut().enumerate() {
        *o = (kids.iter().map(|c| c.rgba.0[ch] as u32).sum::<u32>() / 8) as u8;
    }
    let mut grad = [0i8; 3];
    for (a, o) in grad.iter_mut().enumerate() {
        *o = kids
            .iter()
            .map(|c| c.grad[a] as i32)
            .sum::<i32>()
            .div_euclid(8) as i8;
    }
    let err = kids
        .iter()
        .map(|c| {
            (0..4)
                .map(|ch| c.rgba.0[ch].abs_diff(rgba[ch]) as u32)
                .max()
                .unwrap()
                + c.err as u32
        })
        .max()
        .unwrap()
        .min(255) as u8;
    Cell {
        rgba: Rgba8(rgba),
        grad,
        err,
    }
}

#[test]
fn pyramid_and_threads() {
    let (Some(v), Some(tf)) = (vortices(), tfn("sample.tfn")) else {
        return;
    };
    let region = EvalRegion::whole(v.dims());
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let four = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap();
    let a = one.install(|| SampleVolume::build(&tf, &[&v], &region).unwrap());
    let b = four.install(|| SampleVolume::build(&tf, &[&v], &region).unwrap());
    assert_eq!(a, b);
    // 48³ → L = 6, levels 1, 2, 3, 6, 12, 24, 48 per axis (no padding cells lost).
    assert_eq!(a.depth, 6);
    assert_eq!(
        a.levels.iter().map(|l| l.dims()[0]).collect::<Vec<_>>(),
        [1, 2, 3, 6, 12, 24, 48]
    );
    // Every coarse cell is the parent of its existing children.
    for l in 0..a.depth {
        let (p, c) = (&a.levels[l], &a.levels[l + 1]);
        for i in 0..p.dims()[0] {
            for j in 0..p.dims()[1] {
                for k in 0..p.dims()[2] {
                    let kids: Vec<Cell> = (0..8)
                        .filter_map(|n| {
                            c.get(2 * i + (n >> 2), 2 * j + ((n >> 1) & 1), 2 * k + (n & 1))
                                .copied()
                        })
                        .collect();
                    assert_eq!(
                        *p.get(i, j, k).unwrap(),
                        parent(&kids),
                        "level {l} ({i},{j},{k})"
                    );
                }
            }
        }
    }
    // The leaf (0,0,0) error is the largest channel step to its 7 neighbours (the corner
    // of the volume clips the other 19).
    let l2 = &a.levels[2];
    assert_eq!(l2.dims(), [3, 3, 3]);
    let corner = a.leaves().get(0, 0, 0).unwrap();
    let mut want = 0u8;
    for n in 1..8 {
        let o = rgba(&a, n >> 2, (n >> 1) & 1, n & 1);
        for ch in 0..4 {
            want = want.max(o.0[ch].abs_diff(corner.rgba.0[ch]));
        }
    }
    assert_eq!(corner.err, want);
    // 8 bytes per stored cell, 4 per brick-table entry, plus one max-alpha byte per stored
    // cell of the levels above the leaves' parents.
    let summaries: usize = a.levels[..a.depth - 1]
        .iter()
        .map(|l| l.cells().len())
        .sum();
    assert_eq!(
        a.cell_bytes(),
        a.levels
            .iter()
            .map(|l| 8 * l.cells().len() + 4 * l.table().len())
            .sum::<usize>()
            + summaries
    );
    // Every stored brick but the shared zero brick holds a cell that is not zero.
    for l in &a.levels {
        let stored: std::collections::BTreeSet<u32> = l.table().iter().copied().collect();
        assert_eq!(
            stored.len() + usize::from(!stored.contains(&0)),
            l.stored_bricks()
        );
    }
    // Dense, this pyramid would cost 8 bytes per cell plus the summaries: under the
    // original's 9.2 bytes per voxel. The bricks add a fixed cost (the padding of the small
    // coarse levels' partial bricks, the tables), under 64 KiB however large the volume.
    let cells = |l: &vfleet::sample::Level| l.dims().iter().product::<usize>();
    let dense = 8 * a.levels.iter().map(cells).sum::<usize>()
        + a.levels[..a.depth - 1].iter().map(cells).sum::<usize>();
    assert!(dense as f64 / (48.0 * 48.0 * 48.0) <= 9.2);
    assert!(
        a.cell_bytes() <= dense + 64 * 1024,
        "{} {dense}",
        a.cell_bytes()
    );
    // sample.tfn leaves no 8³ brick of vortices empty: every leaf brick is stored once.
    assert_eq!(a.leaves().stored_bricks(), 6 * 6 * 6);
}
