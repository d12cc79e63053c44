//! Sample-volume build (semantics §4.3–§4.6): hand-worked leaf gradients, smoothing, leaf
//! errors and coarse cells on small synthetic volumes; a naive per-voxel reference; thread
//! independence; errors; regeneration.

use vfleet::color::Rgba8;
use vfleet::grid::BBox;
use vfleet::sample::{Cell, SampleError, SampleVolume};
use vfleet::tfun::{Block, EvalRegion, Mask, Table, TransferFunction, Weighted};
use vfleet::volume::DataVolume;

/// Table with entry `v = (v, 255 − v, 7, v)`: alpha equals the data byte.
fn ident() -> Table {
    let mut t = Table::new(0);
    for (v, e) in t.entries.iter_mut().enumerate() {
        *e = Rgba8::new(v as u8, 255 - v as u8, 7, v as u8);
    }
    t
}

fn ident_table() -> TransferFunction {
    TransferFunction::Table(ident())
}

fn volume(dims: [usize; 3], f: impl Fn(usize, usize, usize) -> u8) -> DataVolume {
    let mut data = Vec::with_capacity(dims[0] * dims[1] * dims[2]);
    for i in 0..dims[0] {
        for j in 0..dims[1] {
            for k in 0..dims[2] {
                data.push(f(i, j, k));
            }
        }
    }
    DataVolume::from_bytes("synthetic", dims, BBox::UNIT, data).unwrap()
}

fn build(tf: &TransferFunction, v: &DataVolume) -> SampleVolume {
    SampleVolume::build(tf, &[v], &EvalRegion::whole(v.dims())).unwrap()
}

fn leaf(sv: &SampleVolume, i: usize, j: usize, k: usize) -> Cell {
    *sv.leaves().get(i, j, k).unwrap()
}

/// 5×4×6 on the unit box, alpha = 8i² + 5j² + 3k². Spacing (1/5, 1/4, 1/6), so
/// ρ = (5/6, 4/6, 1).
fn quadratic() -> DataVolume {
    volume([5, 4, 6], |i, j, k| {
        (8 * i * i + 5 * j * j + 3 * k * k) as u8
    })
}

#[test]
fn interior_gradient_with_smoothing() {
    let sv = build(&ident_table(), &quadratic());
    // x at i = 1, 2, 3: d = (32−0)/2 = 16, (72−8)/2 = 32, (128−32)/2 = 48
    //   → trunc(5/6·d + 0.5) = 13, 27, 40; smoothed: (1 + 27 + 6 + 20) >> 1 = 27.
    // y at j = 0, 1, 2: d = (−0 + 20 − 20)/2 = 0, (20−0)/2 = 10, (45−5)/2 = 20
    //   → trunc(4/6·d + 0.5) = 0, 7, 13; smoothed: (1 + 7 + 0 + 6) >> 1 = 7.
    // z at k = 2, 3, 4: d = (27−3)/2 = 12, (48−12)/2 = 18, (75−27)/2 = 24
    //   → 12, 18, 24; smoothed: (1 + 18 + 6 + 12) >> 1 = 18.
    assert_eq!(leaf(&sv, 2, 1, 3).grad, [27, 7, 18]);
}

#[test]
fn face_and_edge_gradients() {
    let sv = build(&ident_table(), &quadratic());
    // (0,0,5): x face i=0 on 75, 83, 107: (−225 + 332 − 107)/2 = 0 → 0;
    // y face j=0 on 75, 80, 95: 0; z face k=5 on 27, 48, 75: (225 − 192 + 27)/2 = 30 → 30.
    // Face values are never smoothed.
    assert_eq!(leaf(&sv, 0, 0, 5).grad, [0, 0, 30]);
    // Edge (4,3,0): x face on 173, 117, 77: (519 − 468 + 77)/2 = 64 → trunc(53.3+.5) = 53;
    // y face on 173, 148, 133: (519 − 592 + 133)/2 = 30 → trunc(20 + .5) = 20;
    // z face k=0 on 173, 176, 185: 0.
    assert_eq!(leaf(&sv, 4, 3, 0).grad, [53, 20, 0]);
}

#[test]
fn decreasing_alpha_rounds_toward_zero() {
    let mut t = Table::new(0);
    for (v, e) in t.entries.iter_mut().enumerate() {
        *e = Rgba8::new(0, 0, 0, 255 - v as u8);
    }
    let sv = build(&TransferFunction::Table(t), &quadratic());
    // x at i = 1, 2, 3: d = −16, −32, −48 → trunc(5/6·d + 0.5) = −12, −26, −39;
    // smoothed: (1 − 26 + (−12 >> 1) + (−39 >> 1)) >> 1 = (1 − 26 − 6 − 20) >> 1 = −26.
    assert_eq!(leaf(&sv, 2, 1, 3).grad[0], -26);
}

/// 3×3×6, every z-row alpha = 10, 3, 1, 7, 100, 20 (ρ = (1/2, 1/2, 1)).
fn zline() -> DataVolume {
    const A: [u8; 6] = [10, 3, 1, 7, 100, 20];
    volume([3, 3, 6], |_, _, k| A[k])
}

#[test]
fn z_line_truncation_clamp_and_smoothing() {
    let sv = build(&ident_table(), &zline());
    // Unsmoothed: k=0 (−30 + 12 − 1)/2 = −9 (C division) → trunc(−8.5) = −8;
    // k=1 (1 − 10)/2 = −4 → −3; k=2 (7 − 3)/2 = 2 → 2; k=3 (100 − 1)/2 = 49;
    // k=4 (20 − 7)/2 = 6; k=5 (60 − 400 + 7)/2 = −166 → −165 → clamped to −128 (C-7 fixed;
    // the original wrapped to 91).
    // Smoothed: k=1 (1 − 3 − 4 + 1) >> 1 = −3; k=2 (1 + 2 − 2 + 24) >> 1 = 12;
    // k=3 (1 + 49 + 1 + 3) >> 1 = 27; k=4 (1 + 6 + 24 − 64) >> 1 = −17.
    let want = [-8, -3, 12, 27, -17, -128];
    for i in 0..3 {
        for j in 0..3 {
            for (k, &w) in want.iter().enumerate() {
                // x and y are constant: d = 0 → trunc(0.5) = 0; no smoothing on 3-wide axes.
                assert_eq!(leaf(&sv, i, j, k).grad, [0, 0, w], "({i},{j},{k})");
            }
        }
    }
}

#[test]
fn leaf_errors() {
    let sv = build(&ident_table(), &zline());
    // Colour (v, 255 − v, 7, v): the largest channel difference is |Δv|.
    // k=0: |3−10| = 7; k=1: max(7, 2) = 7; k=2: max(2, 6) = 6; k=3: max(6, 93) = 93;
    // k=4: max(93, 80) = 93; k=5: 80.
    let want = [7, 7, 6, 93, 93, 80];
    for (k, &w) in want.iter().enumerate() {
        assert_eq!(leaf(&sv, 1, 0, k).err, w);
    }
    let sv = build(&ident_table(), &quadratic());
    // (2,1,3) has v = 64; the extremes of its box are (3,2,4) with 72 + 20 + 48 = 140 (Δ 76)
    // and (1,0,2) with 8 + 0 + 12 = 20 (Δ 44).
    assert_eq!(leaf(&sv, 2, 1, 3).err, 76);
    // Corner (0,0,0), v = 0: neighbours up to (1,1,1) = 16.
    assert_eq!(leaf(&sv, 0, 0, 0).err, 16);
}

#[test]
fn coarse_cells() {
    let sv = build(&ident_table(), &zline());
    assert_eq!(sv.depth, 3);
    let l2 = &sv.levels[2];
    assert_eq!(l2.dims(), [2, 2, 3]);
    // (0,0,0): 8 children, four of v = 10 (err 7) and four of v = 3 (err 7).
    // r = 52 >> 3 = 6, g = (4·245 + 4·252) >> 3 = 248, b = 56 >> 3 = 7, a = 6;
    // z-grad (4·(−8) + 4·(−3)) >> 3 = −44 >> 3 = −6;
    // error: max(max(4, 3, 0, 4) + 7, max(3, 4, 0, 3) + 7) = 11.
    let c = *l2.get(0, 0, 0).unwrap();
    assert_eq!(
        c,
        Cell {
            rgba: Rgba8::new(6, 248, 7, 6),
            grad: [0, 0, -6],
            err: 11
        }
    );
    // (1,0,0) on the +x face: only x = 2 exists, 4 children, still divided by 8 (C-3):
    // r = 26 >> 3 = 3, g = (2·245 + 2·252) >> 3 = 124, b = 28 >> 3 = 3, a = 3;
    // z-grad (2·(−8) + 2·(−3)) >> 3 = −22 >> 3 = −3;
    // error: max(|245 − 124| + 7, |252 − 124| + 7) = 135.
    let c = *l2.get(1, 0, 0).unwrap();
    assert_eq!(
        c,
        Cell {
            rgba: Rgba8::new(3, 124, 3, 3),
            grad: [0, 0, -3],
            err: 135
        }
    );
    // (1,1,2): 2 children (2,2,4) v=100 err 93 and (2,2,5) v=20 err 80:
    // r = 120 >> 3 = 15, g = (155 + 235) >> 3 = 48, b = 14 >> 3 = 1, a = 15;
    // z-grad (−17 − 128) >> 3 = −145 >> 3 = −19 (floor);
    // error: max(107 + 93, 187 + 80) = 267 → 255.
    let c = *l2.get(1, 1, 2).unwrap();
    assert_eq!(
        c,
        Cell {
            rgba: Rgba8::new(15, 48, 1, 15),
            grad: [0, 0, -19],
            err: 255
        }
    );
    // Level 1 (1,1,2) cells; (0,0,0) has level-2 children (0..2, 0..2, 0..2).
    let l1 = &sv.levels[1];
    assert_eq!(l1.dims(), [1, 1, 2]);
    let kids: Vec<Cell> = (0..2)
        .flat_map(|a| (0..2).flat_map(move |b| (0..2).map(move |c| (a, b, c))))
        .map(|(a, b, c)| *l2.get(a, b, c).unwrap())
        .collect();
    let want = reference_parent(&kids);
    assert_eq!(*l1.get(0, 0, 0).unwrap(), want);
    assert_eq!(sv.levels[0].dims(), [1, 1, 1]);
}

/// The parent rule of semantics §4.4, written out per child.
fn reference_parent(kids: &[Cell]) -> Cell {
    let mut rgba = [0u8; 4];
    for (ch, out) in rgba.iter_mut().enumerate() {
        *out = (kids.iter().map(|c| c.rgba.0[ch] as u32).sum::<u32>() / 8) as u8;
    }
    let mut grad = [0i8; 3];
    for (a, out) in grad.iter_mut().enumerate() {
        *out = kids
            .iter()
            .map(|c| c.grad[a] as i32)
            .sum::<i32>()
            .div_euclid(8) as i8;
    }
    let err = kids
        .iter()
        .map(|c| {
            (0..4)
                .map(|ch| (c.rgba.0[ch] as i32 - rgba[ch] as i32).abs())
                .max()
                .unwrap()
                + c.err as i32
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

/// A naive, per-voxel implementation of semantics §4.3–§4.4 (with C-7 and C-8 fixed).
fn reference(tf: &TransferFunction, vols: &[&DataVolume]) -> SampleVolume {
    let grid = vols[0].grid;
    let dims = grid.dims;
    let [nx, ny, nz] = dims;
    let region = EvalRegion::whole(dims);
    let idx = |i: usize, j: usize, k: usize| (i * ny + j) * nz + k;
    let col: Vec<Rgba8> = (0..nx * ny * nz)
        .map(|x| {
            let (i, j, k) = (x / (ny * nz), (x / nz) % ny, x % nz);
            tf.eval_voxel(&region, vols, i, j, k)
        })
        .collect();
    let s = grid.spacing();
    let inv = [1.0 / s.x, 1.0 / s.y, 1.0 / s.z];
    let m = inv[0].max(inv[1]).max(inv[2]);
    let rho = inv.map(|v| v / m);
    let alpha = |p: [usize; 3]| col[idx(p[0], p[1], p[2])].a() as i32;
    let raw = |p: [usize; 3], ax: usize| -> i32 {
        let n = dims[ax];
        let at = |q: usize| {
            let mut r = p;
            r[ax] = q;
            alpha(r)
        };
        let q = p[ax];
        let d = if q == 0 {
            (-3 * at(0) + 4 * at(1) - at(2)) / 2
        } else if q == n - 1 {
            (3 * at(n - 1) - 4 * at(n - 2) + at(n - 3)) / 2
        } else {
            (at(q + 1) - at(q - 1)) / 2
        };
        ((rho[ax] * d as f32 + 0.5).trunc() as i32).clamp(-128, 127)
    };
    let (depth, ldims) = SampleVolume::level_dims(dims);
    let mut levels: Vec<vfleet::sample::Level> = ldims
        .iter()
        .map(|&d| vfleet::sample::Level::new(d))
        .collect();
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                let p = [i, j, k];
                let mut grad = [0i8; 3];
                for ax in 0..3 {
                    let q = p[ax];
                    let v = raw(p, ax);
                    grad[ax] = if dims[ax] > 3 && q >= 1 && q + 1 < dims[ax] {
                        let mut a = p;
                        a[ax] = q - 1;
                        let mut b = p;
                        b[ax] = q + 1;
                        ((1 + v + (raw(a, ax) >> 1) + (raw(b, ax) >> 1)) >> 1) as i8
                    } else {
                        v as i8
                    };
                }
                let c = col[idx(i, j, k)];
                let mut err = 0;
                for a in i.saturating_sub(1)..=(i + 1).min(nx - 1) {
                    for b in j.saturating_sub(1)..=(j + 1).min(ny - 1) {
                        for cc in k.saturating_sub(1)..=(k + 1).min(nz - 1) {
                            let o = col[idx(a, b, cc)];
                            for ch in 0..4 {
                                err = err.max(o.0[ch].abs_diff(c.0[ch]));
                            }
                        }
                    }
                }
                *levels[depth].get_mut(i, j, k).unwrap() = Cell { rgba: c, grad, err };
            }
        }
    }
    for l in (0..depth).rev() {
        let d = levels[l].dims();
        for i in 0..d[0] {
            for j in 0..d[1] {
                for k in 0..d[2] {
                    let mut kids = Vec::new();
                    for a in 0..2 {
                        for b in 0..2 {
                            for c in 0..2 {
                                if let Some(x) = levels[l + 1].get(2 * i + a, 2 * j + b, 2 * k + c)
                                {
                                    kids.push(*x);
                                }
                            }
                        }
                    }
                    *levels[l].get_mut(i, j, k).unwrap() = reference_parent(&kids);
                }
            }
        }
    }
    let _ = depth;
    SampleVolume::from_levels(grid, levels)
}

/// A deterministic pseudo-random byte field.
fn hashed(dims: [usize; 3], seed: u32) -> DataVolume {
    volume(dims, |i, j, k| {
        let mut h = (i as u32).wrapping_mul(73856093)
            ^ (j as u32).wrapping_mul(19349663)
            ^ (k as u32).wrapping_mul(83492791)
            ^ seed;
        h ^= h >> 13;
        h = h.wrapping_mul(0x5bd1e995);
        h ^= h >> 15;
        // Mix smooth structure with noise so gradients span the whole range.
        let smooth = ((i * 37 + j * 11 + k * 23) % 256) as u32;
        ((smooth + (h & 63)) % 256) as u8
    })
}

fn rich_tf() -> TransferFunction {
    TransferFunction::Sum(vec![
        Weighted {
            weight: 1.0,
            tfun: ident_table(),
        },
        Weighted {
            weight: 1.0,
            tfun: TransferFunction::BoundBox,
        },
        Weighted {
            weight: 0.5,
            tfun: TransferFunction::Block(Block {
                min: [0.2, 0.1, 0.0],
                max: [0.6, 0.5, 0.7],
                color: Rgba8::new(30, 40, 50, 60),
                inside: true,
            }),
        },
    ])
}

#[test]
fn matches_naive_reference() {
    for dims in [[5, 4, 6], [3, 3, 3], [7, 5, 9], [17, 6, 11], [4, 9, 3]] {
        let v = hashed(dims, 7);
        let tf = rich_tf();
        let got = build(&tf, &v);
        let want = reference(&tf, &[&v]);
        assert_same_cells(&got, &want, dims);
    }
}

/// Every cell of every level of `got` equals `want`'s (the first difference named), and
/// so do the levels' storage.
fn assert_same_cells(got: &SampleVolume, want: &SampleVolume, dims: [usize; 3]) {
    assert_eq!(got.depth, want.depth);
    for (l, (g, w)) in got.levels.iter().zip(&want.levels).enumerate() {
        assert_eq!(g.dims(), w.dims());
        let d = g.dims();
        for i in 0..d[0] {
            for j in 0..d[1] {
                for k in 0..d[2] {
                    assert_eq!(
                        g.get(i, j, k),
                        w.get(i, j, k),
                        "dims {dims:?} level {l} cell ({i},{j},{k})"
                    );
                }
            }
        }
        assert_eq!(g, w);
    }
}

/// Mostly empty volumes (isolated voxels and small blobs in zero space, reaching the
/// edges) against the naive reference: the empty-space skipping of the leaf pass must
/// give every cell the full computation gives, next to empty segments, rows and planes.
#[test]
fn sparse_volumes_match_naive_reference() {
    for (n, dims) in [
        [9, 7, 30],
        [20, 11, 17],
        [4, 5, 3],
        [33, 3, 41],
        [12, 19, 8],
    ]
    .into_iter()
    .enumerate()
    {
        let v = volume(dims, |i, j, k| {
            let h = (i as u32).wrapping_mul(2654435761)
                ^ (j as u32).wrapping_mul(40503)
                ^ (k as u32).wrapping_mul(97)
                ^ n as u32;
            let blob = (i + 2 * j + k) % 29 < 2 && (i * 7 + k * 3) % 13 == 0;
            let corner = i == dims[0] - 1 && k == 0;
            if h % 61 == 0 || blob || corner {
                (h % 250 + 5) as u8
            } else {
                0
            }
        });
        // As `ident`, but value 0 is transparent black: empty space.
        let mut table = ident();
        table.entries[0] = Rgba8::new(0, 0, 0, 0);
        let tf = TransferFunction::Table(table);
        let got = build(&tf, &v);
        let want = reference(&tf, &[&v]);
        assert!(
            got.leaves()
                .cells()
                .iter()
                .any(|c| c.err > 0 && c.rgba.0 == [0; 4]),
            "no gradient spreads into empty space in {dims:?}"
        );
        assert_same_cells(&got, &want, dims);
        assert_eq!(got, want, "{dims:?}");
    }
}

#[test]
fn anisotropic_box_scales_gradients() {
    // dx = 2/8, dy = 1/8, dz = 0.5/8 → ρ = (1/4, 1/2, 1).
    let dims = [8, 8, 8];
    let data = (0..512)
        .map(|x| ((x / 64) * 20 + ((x / 8) % 8) * 10 + (x % 8) * 5) as u8)
        .collect();
    let bbox = BBox::new(
        glam::Vec3::new(-1.0, -0.5, -0.25),
        glam::Vec3::new(1.0, 0.5, 0.25),
    );
    let v = DataVolume::from_bytes("aniso", dims, bbox, data).unwrap();
    let tf = ident_table();
    let sv = build(&tf, &v);
    // Interior: d = (20, 10, 5) per voxel → (trunc(5 + .5), trunc(5 + .5), trunc(5 + .5)).
    assert_eq!(leaf(&sv, 3, 3, 3).grad, [5, 5, 5]);
    assert_eq!(sv, reference(&tf, &[&v]));
    assert_eq!(vfleet::sample::gradient_scale(&v.grid), [0.25, 0.5, 1.0]);
}

#[test]
fn identical_whatever_the_thread_count() {
    let v = hashed([37, 20, 23], 3);
    let w = hashed([37, 20, 23], 11);
    let tf = TransferFunction::SSum(vec![
        Weighted {
            weight: 0.7,
            tfun: ident_table(),
        },
        Weighted {
            weight: 1.0,
            tfun: rich_tf(),
        },
    ]);
    let vols = [&v, &w];
    let region = EvalRegion::whole(v.dims());
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let four = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap();
    let a = one.install(|| SampleVolume::build(&tf, &vols, &region).unwrap());
    let b = four.install(|| SampleVolume::build(&tf, &vols, &region).unwrap());
    assert_eq!(a, b);
    let c = four
        .install(|| SampleVolume::build(&tf, &vols, &region))
        .unwrap();
    assert_eq!(a, c);
    assert_eq!(a, reference(&tf, &vols));
}

#[test]
fn input_errors() {
    let a = hashed([5, 4, 6], 1);
    let b = hashed([5, 4, 7], 1);
    let r = EvalRegion::whole([5, 4, 6]);
    let two = TransferFunction::Sum(vec![
        Weighted {
            weight: 1.0,
            tfun: ident_table(),
        },
        Weighted {
            weight: 1.0,
            tfun: ident_table(),
        },
    ]);
    assert_eq!(
        SampleVolume::build(&two, &[&a, &b], &r).unwrap_err(),
        SampleError::DimsDiffer {
            index: 1,
            first: [5, 4, 6],
            dims: [5, 4, 7]
        }
    );
    assert_eq!(
        SampleVolume::build(&two, &[&a], &r).unwrap_err(),
        SampleError::TooFewVolumes { need: 2, got: 1 }
    );
    assert_eq!(
        SampleVolume::build(&TransferFunction::BoundBox, &[], &r).unwrap_err(),
        SampleError::NoVolume
    );
    let thin = hashed([5, 2, 6], 1);
    assert_eq!(
        SampleVolume::build(&ident_table(), &[&thin], &EvalRegion::whole([5, 2, 6])).unwrap_err(),
        SampleError::TooSmall([5, 2, 6])
    );
    assert!(matches!(
        SampleVolume::build(&ident_table(), &[&a], &EvalRegion::whole([4, 4, 6])),
        Err(SampleError::RegionOutside { .. })
    ));
    // A function that reads no data still takes its grid from the first volume.
    let sv = SampleVolume::build(&TransferFunction::BoundBox, &[&a], &r).unwrap();
    assert_eq!(leaf(&sv, 3, 0, 1).rgba, Rgba8::new(255, 0, 0, 255));
}

#[test]
fn regenerate_rebuilds_for_the_new_function() {
    let v = hashed([9, 7, 5], 2);
    let w = hashed([9, 7, 5], 5);
    let r = EvalRegion::whole(v.dims());
    let mut sv = build(&ident_table(), &v);
    sv.regenerate(&rich_tf(), &[&w], &r).unwrap();
    assert_eq!(sv, build(&rich_tf(), &w));
    // An error leaves the volume as it was.
    let before = sv.clone();
    assert!(sv.regenerate(&rich_tf(), &[], &r).is_err());
    assert_eq!(sv, before);
    // New dimensions rebuild.
    let big = hashed([10, 7, 5], 2);
    sv.regenerate(&rich_tf(), &[&big], &EvalRegion::whole(big.dims()))
        .unwrap();
    assert_eq!(sv, build(&rich_tf(), &big));
}

#[test]
fn grad_table_ssum_and_mask_leaves_follow_row_evaluation() {
    let v = hashed([6, 5, 7], 9);
    let region = EvalRegion::whole(v.dims());
    let t = ident();
    let mut mt = Table::new(0);
    for (x, e) in mt.entries.iter_mut().enumerate() {
        *e = Rgba8::new(0, 0, 0, if x % 3 == 0 { 200 } else { 0 });
    }
    let cases = [
        TransferFunction::GradTable(t.clone()),
        TransferFunction::SSum(vec![
            Weighted {
                weight: 1.0,
                tfun: TransferFunction::Table(t.clone()),
            },
            Weighted {
                weight: 0.5,
                tfun: TransferFunction::BoundBox,
            },
        ]),
        TransferFunction::Mask(Mask {
            mask_weight: 1.0,
            input_weight: 1.0,
            mask: Some(Box::new(TransferFunction::Table(mt))),
            input: Some(Box::new(TransferFunction::Table(t.clone()))),
        }),
    ];
    for tf in &cases {
        let vols = vec![&v; tf.ndata()];
        let sv = SampleVolume::build(tf, &vols, &region).unwrap();
        let mut row = vec![Rgba8::CLEAR; 7];
        for i in 0..6 {
            for j in 0..5 {
                tf.eval_row(&region, &vols, i, j, &mut row);
                for (k, &c) in row.iter().enumerate() {
                    assert_eq!(leaf(&sv, i, j, k).rgba, c);
                }
            }
        }
        // Mask rows differ from per-voxel evaluation, so compare the pyramid above the
        // leaves with the reference only where they agree.
        if !matches!(tf, TransferFunction::Mask(_)) {
            assert_eq!(sv, reference(tf, &vols));
        }
    }
}
