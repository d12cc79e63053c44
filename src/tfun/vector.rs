//! The vector transfer functions (an extension of the original's seven kinds, after the
//! guide's "transfer functions may be added to calculate vector quantities like vorticity
//! magnitude"): VectorMagnitude `|v|` and CurlMagnitude `|∇×v|` of three component
//! volumes, turned into a byte and coloured by a 256-entry table like a Table's.
//!
//! # Components
//!
//! A node reads three data volumes, the x, y and z components (`vols[0..3]` of the bound
//! list). The bytes stand for signed physical values through each volume's
//! [`DataVolume::range`] (the range its file was converted with, semantics §3.2): byte `b`
//! is taken as the middle of its bin, `min + (b + ½)·(max − min)/255` (capped at `max`),
//! so a component stored with a symmetric range such as `−1 … 1` gives 0 for its middle
//! byte to within half a bin, and the error against the file's value is at most half a bin
//! (`(max − min)/510`). A volume without a range (made from bytes in memory, or a uint8
//! file) gives the byte itself, `0 … 255`. See [`crate::volume::ByteDecode`].
//!
//! # Magnitudes
//!
//! * VectorMagnitude: `|v| = √(vx² + vy² + vz²)` at the voxel.
//! * CurlMagnitude: `|∇×v|` with `∇×v = (∂vz/∂y − ∂vy/∂z, ∂vx/∂z − ∂vz/∂x, ∂vy/∂x − ∂vx/∂y)`,
//!   derivatives per unit world length on the volume's grid: central differences inside,
//!   the second-order one-sided differences GradTable uses on the volume's faces
//!   ([`DataVolume::gradient`]), zero along an axis of fewer than 3 voxels. The stencil
//!   reaches one voxel beyond the voxel coloured, which the tree's ghost layer
//!   ([`crate::partition::GHOST`]) covers.
//!
//! All of it is `f32` arithmetic on the voxel's own neighbourhood, in a fixed order, so a
//! row and a single voxel ([`super::TransferFunction::eval_row`] and `eval_voxel`) agree
//! bit for bit, and a part of a split volume computes exactly the whole volume's values at
//! the voxels it colours.
//!
//! # Bytes
//!
//! The magnitude becomes the table's index by the float rule of semantics §3.2,
//! `trunc(255·(clamp(m, lo, hi) − lo)/(hi − lo))`, over the node's range
//! [`VectorTable::range`] = `[lo, hi]` in physical units (what a `.tfn` file gives as
//! `MIN MAX`). The range is a property of the node, not of the voxels at hand, so every
//! part of a split tree turns the same magnitude into the same byte and the tree stays
//! bit-identical to the unsplit render.
//!
//! A range with `hi ≤ lo` (the editor's default `0 0`) is *automatic*:
//!
//! * [`super::TransferFunction::resolve_ranges`] replaces it by `[0, M]`, `M` the largest
//!   magnitude over the whole volumes ([`max_magnitude`]); the VFleet session does this
//!   (on a copy) whenever it hands the function to the renderers, and the slice views do
//!   it over the whole volumes they read;
//! * evaluated unresolved (a caller of the core that skipped it), the range is `[0, B]`
//!   with `B` a bound that depends only on the component volumes' value ranges, the same
//!   for every part ([`range_bound`]): `√Σ max|v_c|²` for `|v|`, and for `|∇×v|` the
//!   largest a difference of the formulas above can be, `2·span/h` per derivative.

use super::eval::EvalRegion;
use crate::color::Rgba8;
use crate::volume::convert::f32_to_byte;
use crate::volume::{ByteDecode, DataVolume};
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// A VectorMagnitude or CurlMagnitude node: three component volumes, a magnitude range
/// and a colour table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VectorTable {
    /// 0-based positions in the session's data-volume list of the x, y and z components,
    /// as written in the file (out-of-range values mean "the first volume" when bound, as
    /// for a Table's `dvol`).
    pub dvols: [i32; 3],
    /// `[lo, hi]`: the magnitudes (physical units: the components' units for `|v|`, those
    /// per unit world length for `|∇×v|`) that map to bytes 0 and 255. `hi ≤ lo`:
    /// automatic (see the [module documentation](self)).
    pub range: [f32; 2],
    /// Straight (not premultiplied) colours, one per magnitude byte.
    pub entries: Vec<Rgba8>,
}

/// Which magnitude a [`VectorTable`] colours.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// `|v|` (VectorMagnitude).
    Magnitude,
    /// `|∇×v|` (CurlMagnitude).
    Curl,
}

impl VectorTable {
    /// A node on component volumes `dvols` with an automatic range and 256
    /// transparent-black entries.
    pub fn new(dvols: [i32; 3]) -> Self {
        VectorTable {
            dvols,
            range: [0.0, 0.0],
            entries: vec![Rgba8::CLEAR; 256],
        }
    }

    /// Whether the range is automatic (`hi ≤ lo`, or not a number).
    pub fn is_auto(&self) -> bool {
        self.range[1].partial_cmp(&self.range[0]) != Some(std::cmp::Ordering::Greater)
    }

    /// The range the bytes are computed over for component volumes `vols`: the node's
    /// own, or `[0, range_bound]` when it is automatic.
    pub fn effective_range(&self, vols: &[&DataVolume], q: Quantity) -> [f32; 2] {
        if self.is_auto() {
            [0.0, range_bound(vols, q)]
        } else {
            self.range
        }
    }

    /// Makes an automatic range `[0, max_magnitude(vols)]` (`[0, 1]` where every
    /// magnitude is 0); a given range is kept.
    pub(super) fn resolve(&mut self, vols: &[&DataVolume], q: Quantity) {
        if !self.is_auto()
            || vols.len() < 3
            || vols[1..3].iter().any(|v| v.dims() != vols[0].dims())
        {
            return;
        }
        let m = max_magnitude(vols, q);
        self.range = [0.0, if m > 0.0 && m.is_finite() { m } else { 1.0 }];
    }
}

/// The three component volumes and their byte decodings.
struct Components<'a> {
    v: [&'a DataVolume; 3],
    d: [ByteDecode; 3],
}

impl<'a> Components<'a> {
    fn new(vols: &[&'a DataVolume]) -> Self {
        let v = [vols[0], vols[1], vols[2]];
        Components {
            v,
            d: v.map(ByteDecode::of),
        }
    }

    #[inline]
    fn at(&self, c: usize, i: usize, j: usize, k: usize) -> f32 {
        self.d[c].value(self.v[c].get(i, j, k))
    }

    #[inline]
    fn magnitude(&self, i: usize, j: usize, k: usize) -> f32 {
        Vec3::new(
            self.at(0, i, j, k),
            self.at(1, i, j, k),
            self.at(2, i, j, k),
        )
        .length()
    }

    /// `∂v_c/∂x_axis` at `(i, j, k)`, per unit world length.
    #[inline]
    fn partial(&self, c: usize, axis: usize, p: [usize; 3], h: Vec3) -> f32 {
        let n = self.v[c].dims()[axis];
        let at = |q: usize| {
            let mut r = p;
            r[axis] = q;
            self.at(c, r[0], r[1], r[2])
        };
        difference(n, p[axis], h[axis], at)
    }

    #[inline]
    fn curl(&self, i: usize, j: usize, k: usize) -> Vec3 {
        let h = self.v[0].grid.spacing();
        let p = [i, j, k];
        let d = |c, a| self.partial(c, a, p, h);
        Vec3::new(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1))
    }
}

/// The derivative along one axis of `n` voxels of spacing `h` at index `p`, reading the
/// values with `at`: central differences inside, the second-order one-sided ones on the
/// faces (written as differences, as [`DataVolume::gradient`] does, so constant data gives
/// exactly 0), 0 when `n < 3`.
#[inline]
fn difference(n: usize, p: usize, h: f32, at: impl Fn(usize) -> f32) -> f32 {
    if n < 3 {
        0.0
    } else if p == 0 {
        (2.0 * (at(1) - at(0)) - 0.5 * (at(2) - at(0))) / h
    } else if p == n - 1 {
        (2.0 * (at(n - 2) - at(n - 1)) - 0.5 * (at(n - 3) - at(n - 1))) / -h
    } else {
        (at(p + 1) - at(p - 1)) / (2.0 * h)
    }
}

/// `|v|` at voxel `(i, j, k)` of the component volumes `vols[0..3]`, in the components'
/// units (see the [module documentation](self)). Panics when fewer than three volumes are
/// given or the voxel is outside them.
pub fn magnitude_at(vols: &[&DataVolume], i: usize, j: usize, k: usize) -> f32 {
    Components::new(vols).magnitude(i, j, k)
}

/// `∇×v` at voxel `(i, j, k)` of the component volumes `vols[0..3]` (x, y, z), in the
/// components' units per unit world length of the volumes' grid (world axes x, y, z).
/// Panics when fewer than three volumes are given or the voxel is outside them.
pub fn curl_at(vols: &[&DataVolume], i: usize, j: usize, k: usize) -> Vec3 {
    Components::new(vols).curl(i, j, k)
}

/// The largest `|v|` or `|∇×v|` over every voxel of `vols[0..3]` (which must share their
/// dimensions), computed in parallel over x-planes (a maximum, so the same whatever the
/// order).
pub fn max_magnitude(vols: &[&DataVolume], q: Quantity) -> f32 {
    use rayon::prelude::*;
    let c = Components::new(vols);
    let [nx, ny, nz] = vols[0].dims();
    (0..nx)
        .into_par_iter()
        .map(|i| {
            let mut m = 0.0f32;
            for j in 0..ny {
                for k in 0..nz {
                    let v = match q {
                        Quantity::Magnitude => c.magnitude(i, j, k),
                        Quantity::Curl => c.curl(i, j, k).length(),
                    };
                    m = m.max(v);
                }
            }
            m
        })
        .reduce(|| 0.0, f32::max)
}

/// A bound on `|v|` or `|∇×v|` that depends only on the component volumes' value ranges
/// and grid spacing (so every part of a split volume finds the same one): `√Σ max|v_c|²`
/// for `|v|`; for `|∇×v|` each derivative `∂v_c/∂x_a` is at most `2·span_c/h_a` (the
/// one-sided face formula's largest value), summed per curl component. Never 0 (1 then).
pub fn range_bound(vols: &[&DataVolume], q: Quantity) -> f32 {
    let d = [vols[0], vols[1], vols[2]].map(ByteDecode::of);
    let b = match q {
        Quantity::Magnitude => Vec3::new(d[0].max_abs(), d[1].max_abs(), d[2].max_abs()).length(),
        Quantity::Curl => {
            let h = vols[0].grid.spacing();
            let s = |c: usize, a: usize| 2.0 * d[c].span() / h[a];
            Vec3::new(s(2, 1) + s(1, 2), s(0, 2) + s(2, 0), s(1, 0) + s(0, 1)).length()
        }
    };
    if b > 0.0 && b.is_finite() {
        b
    } else {
        1.0
    }
}

/// The table index of magnitude `m` over `range` (the float rule of semantics §3.2).
#[inline]
fn byte_of(m: f32, range: [f32; 2]) -> u8 {
    f32_to_byte(m, range[0], range[1])
}

/// The colour of local voxel `(i, j, k)`.
pub(super) fn eval_voxel(
    t: &VectorTable,
    q: Quantity,
    vols: &[&DataVolume],
    i: usize,
    j: usize,
    k: usize,
) -> Rgba8 {
    let c = Components::new(vols);
    let range = t.effective_range(vols, q);
    let m = match q {
        Quantity::Magnitude => c.magnitude(i, j, k),
        Quantity::Curl => c.curl(i, j, k).length(),
    };
    t.entries[byte_of(m, range) as usize]
}

/// The colours of the local z-row `(i, j, 0..out.len())`.
pub(super) fn eval_row(
    t: &VectorTable,
    q: Quantity,
    _region: &EvalRegion,
    vols: &[&DataVolume],
    i: usize,
    j: usize,
    out: &mut [Rgba8],
) {
    let c = Components::new(vols);
    let range = t.effective_range(vols, q);
    match q {
        Quantity::Magnitude => {
            let rows = [vols[0].row(i, j), vols[1].row(i, j), vols[2].row(i, j)];
            for (k, o) in out.iter_mut().enumerate() {
                let v = Vec3::new(
                    c.d[0].value(rows[0][k]),
                    c.d[1].value(rows[1][k]),
                    c.d[2].value(rows[2][k]),
                );
                *o = t.entries[byte_of(v.length(), range) as usize];
            }
        }
        Quantity::Curl => {
            for (k, o) in out.iter_mut().enumerate() {
                *o = t.entries[byte_of(c.curl(i, j, k).length(), range) as usize];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::BBox;
    use crate::volume::ValueRange;

    /// Component volumes of the linear field `v = (−y, x, 0)·s` on `[−1, 1]`-ranged bytes
    /// (a solid rotation: `∇×v = (0, 0, 2s)` everywhere, `|v| = s·r`).
    fn rotation(n: usize, s: f32) -> Vec<DataVolume> {
        let bbox = BBox::UNIT;
        let range = ValueRange::new(-1.0, 1.0);
        let mk = |f: &dyn Fn(f32, f32) -> f32| {
            let mut data = Vec::new();
            let h = 1.0 / n as f32;
            for i in 0..n {
                for j in 0..n {
                    for _k in 0..n {
                        let (x, y) = (-0.5 + (i as f32 + 0.5) * h, -0.5 + (j as f32 + 0.5) * h);
                        data.push(f32_to_byte(f(x, y), -1.0, 1.0));
                    }
                }
            }
            DataVolume::from_bytes("c", [n; 3], bbox, data)
                .unwrap()
                .with_range(Some(range))
        };
        vec![mk(&|_, y| -y * s), mk(&|x, _| x * s), mk(&|_, _| 0.0)]
    }

    #[test]
    fn solid_rotation_curl_and_magnitude() {
        let v = rotation(16, 1.5);
        let vols: Vec<&DataVolume> = v.iter().collect();
        // Bytes quantise the components to 2/255; a derivative over two voxels of 1/16 is
        // then off by at most 2/255·8 ≈ 0.063 (faces: 2.5× that).
        for (i, j, k) in [(8, 8, 8), (3, 12, 5), (0, 7, 15), (15, 15, 0)] {
            let c = curl_at(&vols, i, j, k);
            assert!((c.z - 3.0).abs() < 0.2, "{c} at {i} {j} {k}");
            assert!(c.x.abs() < 1e-6 && c.y.abs() < 1e-6, "{c}");
        }
        let m = magnitude_at(&vols, 15, 8, 3);
        let r = Vec3::new(-0.5 + 15.5 / 16.0, -0.5 + 8.5 / 16.0, 0.0).length();
        assert!((m - 1.5 * r).abs() < 0.01, "{m} vs {}", 1.5 * r);
    }

    #[test]
    fn constant_components_have_no_curl() {
        let d = DataVolume::from_bytes("c", [4, 5, 6], BBox::UNIT, vec![77; 120]).unwrap();
        let vols = [&d, &d, &d];
        for i in 0..4 {
            assert_eq!(curl_at(&vols, i, 2, 5), Vec3::ZERO);
        }
        assert_eq!(max_magnitude(&vols, Quantity::Curl), 0.0);
        let mut t = VectorTable::new([0, 0, 0]);
        t.resolve(&vols, Quantity::Curl);
        assert_eq!(t.range, [0.0, 1.0]);
    }

    #[test]
    fn rows_and_voxels_agree_and_auto_uses_the_bound() {
        let v = rotation(8, 0.9);
        let vols: Vec<&DataVolume> = v.iter().collect();
        let mut t = VectorTable::new([0, 1, 2]);
        for (b, e) in t.entries.iter_mut().enumerate() {
            *e = Rgba8::new(b as u8, 0, 0, 255);
        }
        let region = EvalRegion::whole([8; 3]);
        for q in [Quantity::Magnitude, Quantity::Curl] {
            assert!(t.is_auto());
            let bound = range_bound(&vols, q);
            assert!(bound >= max_magnitude(&vols, q), "{q:?}");
            let mut row = vec![Rgba8::CLEAR; 8];
            for (i, j) in [(0, 0), (3, 4), (7, 2)] {
                eval_row(&t, q, &region, &vols, i, j, &mut row);
                for (k, &c) in row.iter().enumerate() {
                    assert_eq!(c, eval_voxel(&t, q, &vols, i, j, k));
                }
            }
        }
        let mut r = t.clone();
        r.resolve(&vols, Quantity::Magnitude);
        assert_eq!(r.range, [0.0, max_magnitude(&vols, Quantity::Magnitude)]);
        // The largest magnitude gets byte 255.
        let top = (0..8)
            .flat_map(|i| (0..8).map(move |j| (i, j)))
            .map(|(i, j)| eval_voxel(&r, Quantity::Magnitude, &vols, i, j, 0).r())
            .max();
        assert_eq!(top, Some(255));
    }
}
