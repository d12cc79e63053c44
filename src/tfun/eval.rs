//! Evaluation of transfer functions over voxels (semantics §2).
//!
//! The sample volume is filled one z-row at a time with [`TransferFunction::eval_row`];
//! slice views use [`TransferFunction::eval_voxel`]. The two agree everywhere except inside
//! a Mask, where the row form leaves voxels outside the masked span of the row fully clear
//! (semantics §2.6; only the RGB of zero-alpha voxels differs).
//!
//! `vols` is the bound data-volume list of the node ([`TransferFunction::bind`] gives the
//! session positions): a node reads `vols[..self.ndata()]`, and children take consecutive
//! slices of it in order.

use super::vector::{self, Quantity};
use super::{Block, Mask, Table, TransferFunction, Weighted};
use crate::color::{ascale, b2f, badd, bmul, rnd8, Rgba8};
use crate::volume::DataVolume;

/// Where the voxels being evaluated sit inside the full data volume. Block and BoundBox are
/// defined on the full volume's index grid; a renderer that owns a sub-box of the volume
/// evaluates its local voxel `(i, j, k)` as full voxel `origin + (i, j, k)`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct EvalRegion {
    /// Voxel counts of the full volume.
    pub full_dims: [usize; 3],
    /// Full-volume index of local voxel `(0, 0, 0)`.
    pub origin: [usize; 3],
}

impl EvalRegion {
    /// The region covering a whole volume of `dims` voxels.
    pub fn whole(dims: [usize; 3]) -> Self {
        EvalRegion {
            full_dims: dims,
            origin: [0, 0, 0],
        }
    }
}

impl Block {
    /// Inclusive full-volume voxel bounds `(lo, hi)` along `axis` for a volume of `n`
    /// voxels: `floor(f·n + 0.5)` (the original truncated toward zero, quirk C-9 fixed).
    pub fn bounds(&self, axis: usize, n: usize) -> (i64, i64) {
        let b = |f: f32| (f * n as f32 + 0.5).floor() as i64;
        (b(self.min[axis]), b(self.max[axis]))
    }

    fn covers(&self, full: [i64; 3], dims: [usize; 3]) -> bool {
        (0..3).all(|a| {
            let (lo, hi) = self.bounds(a, dims[a]);
            lo <= full[a] && full[a] <= hi
        })
    }

    fn color_at(&self, full: [i64; 3], dims: [usize; 3]) -> Rgba8 {
        if self.covers(full, dims) == self.inside {
            self.color
        } else {
            Rgba8::CLEAR
        }
    }
}

/// The BoundBox colour of full-volume voxel `p` in a volume of `dims` voxels
/// (semantics §2.8): 2-voxel-thick red/green/blue axis edges at the minimum corner, the
/// other nine edges one voxel thick and white.
// The white-edge condition is written as the spec's table of nine edge cases.
#[allow(clippy::nonminimal_bool)]
pub fn bound_box_color(p: [i64; 3], dims: [usize; 3]) -> Rgba8 {
    let [i, j, k] = p;
    let (xm, ym, zm) = (dims[0] as i64 - 1, dims[1] as i64 - 1, dims[2] as i64 - 1);
    let lo = |v: i64| v == 0 || v == 1;
    if lo(j) && lo(k) {
        Rgba8::new(255, 0, 0, 255)
    } else if lo(k) && lo(i) {
        Rgba8::new(0, 255, 0, 255)
    } else if lo(i) && lo(j) {
        Rgba8::new(0, 0, 255, 255)
    } else if (j == ym && k == zm)
        || (k == zm && i == xm)
        || (i == xm && j == ym)
        || (i == 0 && j == ym)
        || (j == 0 && i == xm)
        || (j == 0 && k == zm)
        || (k == 0 && j == ym)
        || (i == 0 && k == zm)
        || (k == 0 && i == xm)
    {
        Rgba8::new(255, 255, 255, 255)
    } else {
        Rgba8::CLEAR
    }
}

/// Whether every voxel of row `(i, j)` (local indices in `region`) is clear under
/// [`bound_box_color`]: every coloured voxel has two of its three full-volume indices at
/// the box's faces (0 or 1 below, the last index above), so a row with neither `i` nor
/// `j` there has none.
#[inline]
pub fn bound_box_row_is_clear(region: &EvalRegion, i: usize, j: usize) -> bool {
    let (fi, fj) = (region.origin[0] + i, region.origin[1] + j);
    let face = |v: usize, n: usize| v <= 1 || v + 1 == n;
    !face(fi, region.full_dims[0]) && !face(fj, region.full_dims[1])
}

fn grad_alpha(t: &Table, vol: &DataVolume, i: usize, j: usize, k: usize, v: u8) -> Rgba8 {
    let c = t.entries[v as usize];
    let a = if vol.max_gradient > 0.0 {
        rnd8(vol.gradient(i, j, k).length() / vol.max_gradient * b2f(c.a()))
    } else {
        0 // quirk C-32 fixed: a constant volume has no gradient, so no opacity.
    };
    Rgba8::new(c.r(), c.g(), c.b(), a)
}

/// The SSum combination of children colours (semantics §2.5).
fn ssum_combine(children: &[Weighted], colors: impl Iterator<Item = Rgba8>) -> Rgba8 {
    let (mut pa, mut pr, mut pg, mut pb) = (1.0f32, 1.0f32, 1.0f32, 1.0f32);
    for (w, c) in children.iter().zip(colors) {
        let [r, g, b, a] = c.to_f32();
        let wa = w.weight * a;
        pa *= 1.0 - wa;
        pr *= 1.0 - wa * r;
        pg *= 1.0 - wa * g;
        pb *= 1.0 - wa * b;
    }
    let a = 1.0 - pa;
    let s = if a > 0.0 { 1.0 / a } else { 1.0 };
    Rgba8::new(
        rnd8(s * (1.0 - pr)),
        rnd8(s * (1.0 - pg)),
        rnd8(s * (1.0 - pb)),
        rnd8(a),
    )
}

thread_local! {
    /// Row buffers reused across calls (nested Sums take one each), so filling a sample
    /// volume allocates nothing per row.
    static SCRATCH: std::cell::RefCell<Vec<Vec<Rgba8>>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Runs `f` with a cleared scratch row of `n` colours.
fn with_scratch<R>(n: usize, f: impl FnOnce(&mut [Rgba8]) -> R) -> R {
    let mut buf = SCRATCH.with(|s| s.borrow_mut().pop()).unwrap_or_default();
    buf.clear();
    buf.resize(n, Rgba8::CLEAR);
    let r = f(&mut buf);
    SCRATCH.with(|s| s.borrow_mut().push(buf));
    r
}

fn mask_factor(m: &Mask, mask_color: Rgba8) -> f32 {
    (m.mask_weight * b2f(mask_color.a()) * m.input_weight).clamp(0.0, 1.0)
}

impl TransferFunction {
    /// The colour of local voxel `(i, j, k)` (straight, not premultiplied).
    pub fn eval_voxel(
        &self,
        region: &EvalRegion,
        vols: &[&DataVolume],
        i: usize,
        j: usize,
        k: usize,
    ) -> Rgba8 {
        let full = [
            (region.origin[0] + i) as i64,
            (region.origin[1] + j) as i64,
            (region.origin[2] + k) as i64,
        ];
        match self {
            TransferFunction::Table(t) => t.entries[vols[0].get(i, j, k) as usize],
            TransferFunction::GradTable(t) => grad_alpha(t, vols[0], i, j, k, vols[0].get(i, j, k)),
            TransferFunction::BoundBox => bound_box_color(full, region.full_dims),
            TransferFunction::Block(b) => b.color_at(full, region.full_dims),
            TransferFunction::VectorMagnitude(t) => {
                vector::eval_voxel(t, Quantity::Magnitude, vols, i, j, k)
            }
            TransferFunction::CurlMagnitude(t) => {
                vector::eval_voxel(t, Quantity::Curl, vols, i, j, k)
            }
            TransferFunction::RgbDirect(r) => {
                let a = if r.alpha_dvol.is_some() {
                    vols[3].get(i, j, k)
                } else {
                    0
                };
                r.color(
                    vols[0].get(i, j, k),
                    vols[1].get(i, j, k),
                    vols[2].get(i, j, k),
                    a,
                )
            }
            TransferFunction::Sum(children) => {
                let mut acc = Rgba8::CLEAR;
                let mut off = 0;
                for w in children {
                    let n = w.tfun.ndata();
                    let c = w.tfun.eval_voxel(region, &vols[off..off + n], i, j, k);
                    acc = badd(acc, bmul(c, w.weight));
                    off += n;
                }
                acc
            }
            TransferFunction::SSum(children) => {
                let mut off = 0;
                let colors: Vec<Rgba8> = children
                    .iter()
                    .map(|w| {
                        let n = w.tfun.ndata();
                        let c = w.tfun.eval_voxel(region, &vols[off..off + n], i, j, k);
                        off += n;
                        c
                    })
                    .collect();
                ssum_combine(children, colors.into_iter())
            }
            TransferFunction::Mask(m) => match (&m.mask, &m.input) {
                (Some(mask), Some(input)) => {
                    let nm = mask.ndata();
                    let mc = mask.eval_voxel(region, &vols[..nm], i, j, k);
                    let x = input.eval_voxel(region, &vols[nm..nm + input.ndata()], i, j, k);
                    ascale(x, mask_factor(m, mc))
                }
                _ => Rgba8::CLEAR,
            },
        }
    }

    /// Fills `out[k]` with the colour of local voxel `(i, j, k)` for `k = 0..out.len()`
    /// (a whole z-row; `out.len()` is the local `nz`).
    pub fn eval_row(
        &self,
        region: &EvalRegion,
        vols: &[&DataVolume],
        i: usize,
        j: usize,
        out: &mut [Rgba8],
    ) {
        let nz = out.len();
        match self {
            TransferFunction::Table(t) => {
                for (o, &v) in out.iter_mut().zip(vols[0].row(i, j)) {
                    *o = t.entries[v as usize];
                }
            }
            TransferFunction::GradTable(t) => {
                let row = vols[0].row(i, j);
                for (k, o) in out.iter_mut().enumerate() {
                    *o = grad_alpha(t, vols[0], i, j, k, row[k]);
                }
            }
            TransferFunction::VectorMagnitude(t) => {
                vector::eval_row(t, Quantity::Magnitude, region, vols, i, j, out)
            }
            TransferFunction::CurlMagnitude(t) => {
                vector::eval_row(t, Quantity::Curl, region, vols, i, j, out)
            }
            TransferFunction::RgbDirect(r) => {
                let (rr, gg, bb) = (vols[0].row(i, j), vols[1].row(i, j), vols[2].row(i, j));
                match r.alpha_dvol {
                    Some(_) => {
                        let aa = vols[3].row(i, j);
                        for (k, o) in out.iter_mut().enumerate() {
                            *o = r.color(rr[k], gg[k], bb[k], aa[k]);
                        }
                    }
                    None => {
                        for (k, o) in out.iter_mut().enumerate() {
                            *o = r.color(rr[k], gg[k], bb[k], 0);
                        }
                    }
                }
            }
            TransferFunction::BoundBox => {
                if bound_box_row_is_clear(region, i, j) {
                    out.fill(Rgba8::CLEAR);
                    return;
                }
                let (fi, fj) = ((region.origin[0] + i) as i64, (region.origin[1] + j) as i64);
                let k0 = region.origin[2] as i64;
                for (k, o) in out.iter_mut().enumerate() {
                    *o = bound_box_color([fi, fj, k0 + k as i64], region.full_dims);
                }
            }
            TransferFunction::Block(b) => {
                let (fi, fj) = ((region.origin[0] + i) as i64, (region.origin[1] + j) as i64);
                let (xlo, xhi) = b.bounds(0, region.full_dims[0]);
                let (ylo, yhi) = b.bounds(1, region.full_dims[1]);
                let (zlo, zhi) = b.bounds(2, region.full_dims[2]);
                let row_in = xlo <= fi && fi <= xhi && ylo <= fj && fj <= yhi;
                let k0 = region.origin[2] as i64;
                for (k, o) in out.iter_mut().enumerate() {
                    let fk = k0 + k as i64;
                    let covered = row_in && zlo <= fk && fk <= zhi;
                    *o = if covered == b.inside {
                        b.color
                    } else {
                        Rgba8::CLEAR
                    };
                }
            }
            TransferFunction::Sum(children) => {
                out.fill(Rgba8::CLEAR);
                with_scratch(nz, |scratch| {
                    let mut off = 0;
                    for (n_child, w) in children.iter().enumerate() {
                        let n = w.tfun.ndata();
                        // Adding a clear row changes nothing: skip a BoundBox away from
                        // the box's edges (most rows).
                        if matches!(w.tfun, TransferFunction::BoundBox)
                            && bound_box_row_is_clear(region, i, j)
                        {
                            off += n;
                            continue;
                        }
                        // The first child lands on a clear row: `badd(CLEAR, c) = c`.
                        if n_child == 0 {
                            w.tfun.eval_row(region, &vols[off..off + n], i, j, out);
                            if w.weight != 1.0 {
                                for o in out.iter_mut() {
                                    *o = bmul(*o, w.weight);
                                }
                            }
                            off += n;
                            continue;
                        }
                        w.tfun.eval_row(region, &vols[off..off + n], i, j, scratch);
                        if w.weight == 1.0 {
                            for (o, &c) in out.iter_mut().zip(scratch.iter()) {
                                *o = badd(*o, c);
                            }
                        } else {
                            for (o, &c) in out.iter_mut().zip(scratch.iter()) {
                                *o = badd(*o, bmul(c, w.weight));
                            }
                        }
                        off += n;
                    }
                });
            }
            TransferFunction::SSum(children) => {
                let mut rows = vec![vec![Rgba8::CLEAR; nz]; children.len()];
                let mut off = 0;
                for (w, row) in children.iter().zip(rows.iter_mut()) {
                    let n = w.tfun.ndata();
                    w.tfun.eval_row(region, &vols[off..off + n], i, j, row);
                    off += n;
                }
                for (k, o) in out.iter_mut().enumerate() {
                    *o = ssum_combine(children, rows.iter().map(|r| r[k]));
                }
            }
            TransferFunction::Mask(m) => {
                out.fill(Rgba8::CLEAR);
                let (Some(mask), Some(input)) = (&m.mask, &m.input) else {
                    return; // quirk C-15 fixed: an incomplete Mask is transparent.
                };
                let nm = mask.ndata();
                let mut mrow = vec![Rgba8::CLEAR; nz];
                mask.eval_row(region, &vols[..nm], i, j, &mut mrow);
                let Some(lo) = mrow.iter().position(|c| c.a() != 0) else {
                    return;
                };
                let hi = mrow.iter().rposition(|c| c.a() != 0).unwrap_or(lo);
                let mut xrow = vec![Rgba8::CLEAR; nz];
                input.eval_row(region, &vols[nm..nm + input.ndata()], i, j, &mut xrow);
                for k in lo..=hi {
                    out[k] = ascale(xrow[k], mask_factor(m, mrow[k]));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::BBox;

    #[test]
    fn bound_box_rows_said_clear_are_clear() {
        for full in [[3, 3, 3], [4, 7, 5], [9, 2, 6], [6, 6, 2]] {
            for origin in [[0, 0, 0], [1, 2, 0], [2, 0, 1]] {
                let region = EvalRegion {
                    full_dims: full,
                    origin,
                };
                let mut said_clear = 0;
                for i in 0..full[0].saturating_sub(origin[0]) {
                    for j in 0..full[1].saturating_sub(origin[1]) {
                        let clear = (origin[2]..full[2]).all(|k| {
                            bound_box_color(
                                [(origin[0] + i) as i64, (origin[1] + j) as i64, k as i64],
                                full,
                            ) == Rgba8::CLEAR
                        });
                        if bound_box_row_is_clear(&region, i, j) {
                            said_clear += 1;
                            assert!(clear, "{full:?} {origin:?} row ({i}, {j})");
                        }
                    }
                }
                assert!(said_clear > 0 || full[0].min(full[1]) <= 4, "{full:?}");
            }
        }
    }

    fn ramp(dims: [usize; 3]) -> DataVolume {
        let n = dims[0] * dims[1] * dims[2];
        let data = (0..n).map(|x| (x % 256) as u8).collect();
        DataVolume::from_bytes("ramp", dims, BBox::UNIT, data).unwrap()
    }

    fn identity_table() -> Table {
        let mut t = Table::new(0);
        for (v, e) in t.entries.iter_mut().enumerate() {
            *e = Rgba8::new(v as u8, 255 - v as u8, 7, v as u8);
        }
        t
    }

    #[test]
    fn row_and_voxel_agree_outside_masks() {
        let vol = ramp([5, 6, 7]);
        let tf = TransferFunction::Sum(vec![
            Weighted {
                weight: 0.5,
                tfun: TransferFunction::Table(identity_table()),
            },
            Weighted {
                weight: 1.0,
                tfun: TransferFunction::BoundBox,
            },
            Weighted {
                weight: 1.0,
                tfun: TransferFunction::Block(Block {
                    min: [0.0; 3],
                    max: [0.5; 3],
                    color: Rgba8::new(1, 2, 3, 4),
                    inside: true,
                }),
            },
        ]);
        let region = EvalRegion::whole(vol.dims());
        let mut row = vec![Rgba8::CLEAR; 7];
        for i in 0..5 {
            for j in 0..6 {
                tf.eval_row(&region, &[&vol], i, j, &mut row);
                for (k, &c) in row.iter().enumerate() {
                    assert_eq!(c, tf.eval_voxel(&region, &[&vol], i, j, k));
                }
            }
        }
    }

    #[test]
    fn block_bounds_round_half_up() {
        let b = Block {
            min: [0.0; 3],
            max: [0.5; 3],
            color: Rgba8::CLEAR,
            inside: true,
        };
        assert_eq!(b.bounds(0, 48), (0, 24));
        let b = Block {
            min: [0.0; 3],
            max: [24.0 / 47.0; 3],
            color: Rgba8::CLEAR,
            inside: true,
        };
        assert_eq!(b.bounds(0, 48).1, 25);
    }

    #[test]
    fn bound_box_edges() {
        let d = [48, 48, 48];
        assert_eq!(bound_box_color([10, 1, 0], d), Rgba8::new(255, 0, 0, 255));
        assert_eq!(bound_box_color([0, 10, 1], d), Rgba8::new(0, 255, 0, 255));
        assert_eq!(bound_box_color([1, 1, 10], d), Rgba8::new(0, 0, 255, 255));
        assert_eq!(
            bound_box_color([47, 47, 10], d),
            Rgba8::new(255, 255, 255, 255)
        );
        assert_eq!(bound_box_color([10, 10, 10], d), Rgba8::CLEAR);
        assert_eq!(bound_box_color([2, 47, 2], d), Rgba8::CLEAR);
    }

    #[test]
    fn ssum_of_one_child_is_that_child() {
        let vol = ramp([3, 3, 3]);
        let tf = TransferFunction::SSum(vec![Weighted {
            weight: 1.0,
            tfun: TransferFunction::Table(identity_table()),
        }]);
        let region = EvalRegion::whole(vol.dims());
        let c = tf.eval_voxel(&region, &[&vol], 1, 1, 1);
        let v = vol.get(1, 1, 1);
        assert_eq!(c.a(), v);
        assert!((c.r() as i32 - v as i32).abs() <= 1, "{c:?} vs {v}");
    }

    #[test]
    fn mask_row_clears_outside_the_masked_span() {
        let vol = ramp([3, 3, 8]);
        let mut mt = Table::new(0);
        // Only bytes 2 and 4 are "in the mask".
        mt.entries[2] = Rgba8::new(0, 0, 0, 255);
        mt.entries[4] = Rgba8::new(0, 0, 0, 255);
        let tf = TransferFunction::Mask(Mask {
            mask_weight: 1.0,
            input_weight: 1.0,
            mask: Some(Box::new(TransferFunction::Table(mt))),
            input: Some(Box::new(TransferFunction::Table(identity_table()))),
        });
        let region = EvalRegion::whole(vol.dims());
        let mut row = vec![Rgba8::CLEAR; 8];
        tf.eval_row(&region, &[&vol, &vol], 0, 0, &mut row);
        // Row (0,0) holds bytes 0..8: mask span k = 2..=4.
        assert_eq!(row[0], Rgba8::CLEAR);
        assert_eq!(row[2], Rgba8::new(2, 253, 7, 2));
        assert_eq!(row[3], Rgba8::new(3, 252, 7, 0)); // inside the span: colour kept, alpha 0
        assert_eq!(row[5], Rgba8::CLEAR);
        assert_eq!(
            tf.eval_voxel(&region, &[&vol, &vol], 0, 0, 5),
            Rgba8::new(5, 250, 7, 0)
        );
    }
}
