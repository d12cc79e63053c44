//! Building and regenerating a [`SampleVolume`] (semantics §4.3–§4.6).
//!
//! The build runs in three passes over the pyramid's own cells, with no full-size
//! temporary volume:
//!
//! 1. leaf colours, one transfer-function row `(i, j, 0..nz)` at a time, parallel over
//!    x-planes `i`;
//! 2. leaf opacity gradients (with smoothing) and leaf errors, parallel over chunks of
//!    x-planes (see [`super::leaf`]);
//! 3. coarse levels bottom-up, each parallel over parent x-planes.
//!
//! Every cell is a function of the leaf colours alone, computed with integer arithmetic
//! (and one `f32` multiply per gradient component), so the result is identical whatever
//! the number of threads or the chunking.

use super::{
    brick_local, copy_dense_brick, leaf, zeroed_cells, Cell, Level, LevelBuilder, SampleVolume,
    BRICK, BRICK_CELLS, BRICK_SHIFT,
};
use crate::color::Rgba8;
use crate::grid::Grid;
use crate::tfun::{EvalRegion, TransferFunction};
use crate::volume::DataVolume;
use rayon::prelude::*;

/// Why a sample volume could not be built.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum SampleError {
    /// No data volume was given: the sample volume takes its grid from the first one.
    #[error("no data volume given (the sample volume takes its grid from the first one)")]
    NoVolume,
    /// The transfer function reads more data volumes than were given.
    #[error("the transfer function reads {need} data volumes but only {got} were given")]
    TooFewVolumes {
        /// `tf.ndata()`.
        need: usize,
        /// `vols.len()`.
        got: usize,
    },
    /// Two data volumes have different voxel counts.
    #[error("data volume {index} has dimensions {dims:?} but the first has {first:?}")]
    DimsDiffer {
        /// Position in `vols` of the first volume that differs.
        index: usize,
        /// Dimensions of `vols[0]`.
        first: [usize; 3],
        /// Dimensions of `vols[index]`.
        dims: [usize; 3],
    },
    /// A dimension is below 3 (the gradient formulas need three voxels per axis).
    #[error("dimensions {0:?}: every dimension must be at least 3 voxels")]
    TooSmall([usize; 3]),
    /// A piece's owned brick is not inside its data brick, the data brick not inside the
    /// full volume, or the data volumes do not have the data brick's dimensions.
    #[error(
        "brick {owned_dims:?} at {owned:?} is not inside its data {data_dims:?} at {data:?} (or the data does not match)"
    )]
    PieceOutside {
        /// Owned brick's first voxel (full-volume index).
        owned: [usize; 3],
        /// Owned brick's dimensions.
        owned_dims: [usize; 3],
        /// Data brick's first voxel.
        data: [usize; 3],
        /// Data brick's dimensions.
        data_dims: [usize; 3],
    },
    /// The local voxels do not fit inside the evaluation region's full volume.
    #[error("voxels {dims:?} at origin {origin:?} do not fit in the full volume {full_dims:?}")]
    RegionOutside {
        /// Local dimensions (of `vols[0]`).
        dims: [usize; 3],
        /// `region.origin`.
        origin: [usize; 3],
        /// `region.full_dims`.
        full_dims: [usize; 3],
    },
}

/// Checks the inputs of a build and returns the leaf grid (that of `vols[0]`).
pub(super) fn validate(
    tf: &TransferFunction,
    vols: &[&DataVolume],
    region: &EvalRegion,
) -> Result<Grid, SampleError> {
    let first = vols.first().ok_or(SampleError::NoVolume)?;
    let need = tf.ndata();
    if vols.len() < need {
        return Err(SampleError::TooFewVolumes {
            need,
            got: vols.len(),
        });
    }
    let dims = first.dims();
    if let Some((index, v)) = vols.iter().enumerate().find(|(_, v)| v.dims() != dims) {
        return Err(SampleError::DimsDiffer {
            index,
            first: dims,
            dims: v.dims(),
        });
    }
    if dims.iter().any(|&n| n < 3) {
        return Err(SampleError::TooSmall(dims));
    }
    if (0..3).any(|a| region.origin[a] + dims[a] > region.full_dims[a]) {
        return Err(SampleError::RegionOutside {
            dims,
            origin: region.origin,
            full_dims: region.full_dims,
        });
    }
    Ok(first.grid)
}

/// `ρ`: the inverse voxel aspect ratio `(1/dx, 1/dy, 1/dz) / max(1/dx, 1/dy, 1/dz)`, so
/// that the finest axis has weight 1 (semantics §4.3), in `f32`.
pub fn gradient_scale(grid: &Grid) -> [f32; 3] {
    let s = grid.spacing();
    let inv = [1.0 / s.x, 1.0 / s.y, 1.0 / s.z];
    let m = inv[0].max(inv[1]).max(inv[2]);
    inv.map(|v| v / m)
}

impl SampleVolume {
    /// Builds the sample volume of transfer function `tf` over the data volumes `vols`.
    ///
    /// `vols` is the bound data-volume list ([`TransferFunction::bind`]): the transfer
    /// function reads `vols[..tf.ndata()]`; extra entries are allowed. The leaf grid (dims
    /// and world box) is that of `vols[0]`, so at least one volume is needed even for a
    /// function that reads none (pass the session's first volume). `region` places these
    /// voxels in the full volume (for BoundBox and Block; [`EvalRegion::whole`] for a
    /// whole volume).
    ///
    /// Errors: no volume, fewer volumes than `tf.ndata()`, volumes of different
    /// dimensions, a dimension below 3, or voxels that do not fit in `region`.
    pub fn build(
        tf: &TransferFunction,
        vols: &[&DataVolume],
        region: &EvalRegion,
    ) -> Result<Self, SampleError> {
        let grid = validate(tf, vols, region)?;
        let leaves = build_leaves(tf, vols, region, grid.dims, gradient_scale(&grid));
        Ok(Self::from_leaves(
            grid,
            leaves,
            super::Placement::whole(grid),
        ))
    }

    /// Recomputes every cell after a change of transfer function or data (semantics §4.6),
    /// adopting the new volumes' grid. On error `self` is left unchanged.
    ///
    /// Unlike the original, which refilled its dense pyramid in place, the old pyramid is
    /// freed first and a new one built: which bricks are stored depends on the transfer
    /// function (empty space is not stored), so the old allocation does not fit the new
    /// cells in general. Freeing first keeps the two from ever coexisting. Arguments as
    /// for [`SampleVolume::build`].
    pub fn regenerate(
        &mut self,
        tf: &TransferFunction,
        vols: &[&DataVolume],
        region: &EvalRegion,
    ) -> Result<(), SampleError> {
        let grid = validate(tf, vols, region)?;
        self.levels = Vec::new();
        self.halo = None;
        let leaves = build_leaves(tf, vols, region, grid.dims, gradient_scale(&grid));
        *self = Self::from_leaves(grid, leaves, super::Placement::whole(grid));
        Ok(())
    }

    /// The sample volume over `leaves` (of `grid`'s dims): every coarse level built from
    /// the one below it, then the max-alpha summaries.
    pub(super) fn from_leaves(grid: Grid, leaves: Level, placement: super::Placement) -> Self {
        let (depth, dims) = Self::level_dims(grid.dims);
        let mut levels = Vec::with_capacity(depth + 1);
        levels.push(leaves);
        for l in (0..depth).rev() {
            let parent = coarsen(levels.last().expect("the leaves"), dims[l]);
            levels.push(parent);
        }
        levels.reverse();
        let mut sv = SampleVolume {
            grid,
            depth,
            levels,
            placement,
            halo: None,
            straddling_known: true,
            coarse: None,
        };
        sv.update_max_alpha();
        sv
    }
}

/// x-planes of leaves computed at a time by [`build_leaves`] (a multiple of the brick edge).
const LEAF_SLAB: usize = 4 * BRICK;

/// Passes 1 and 2 for the leaf level of `dims` voxels, stored in bricks as they are made:
/// [`LEAF_SLAB`] x-planes at a time are coloured, given their gradients and errors (which
/// read colours up to two planes on either side) and packed, so the only full-size array
/// is the level itself. The two planes on either side of a slab are kept from the slab
/// before, not coloured again. The cells equal those of [`dense_leaves`].
pub(super) fn build_leaves(
    tf: &TransferFunction,
    vols: &[&DataVolume],
    region: &EvalRegion,
    dims: [usize; 3],
    rho: [f32; 3],
) -> Level {
    let [nx, ny, nz] = dims;
    let p = ny * nz;
    // Empty-space flags per row segment, kept beside the window's planes.
    let fp = ny * leaf::segments(nz);
    let mut builder = LevelBuilder::new(dims);
    let mut window = zeroed_cells((LEAF_SLAB + 4).min(nx) * p);
    let mut flags = vec![false; (LEAF_SLAB + 4).min(nx) * fp];
    // The planes the window holds: `[w0, w1)`.
    let (mut w0, mut w1) = (0usize, 0usize);
    let mut a = 0;
    while a < nx {
        let b = (a + LEAF_SLAB).min(nx);
        let (n0, n1) = (a.saturating_sub(2), (b + 2).min(nx));
        let keep = w1.saturating_sub(n0);
        if keep > 0 {
            window.copy_within((n0 - w0) * p..(w1 - w0) * p, 0);
            flags.copy_within((n0 - w0) * fp..(w1 - w0) * fp, 0);
        }
        fill_leaf_colours(
            &mut window[keep * p..(n1 - n0) * p],
            &mut flags[keep * fp..(n1 - n0) * fp],
            n0 + keep,
            dims,
            tf,
            vols,
            region,
        );
        let empty = leaf::EmptySegments {
            first: n0,
            ny,
            nseg: leaf::segments(nz),
            flags: &flags[..(n1 - n0) * fp],
        };
        let (before, rest) = window[..(n1 - n0) * p].split_at_mut((a - n0) * p);
        let (own, after) = rest.split_at_mut((b - a) * p);
        leaf::gradients_and_errors_planes(own, a, before, after, dims, rho, &empty);
        let own: &[Cell] = own;
        // A brick is all zero where everything within two planes, two rows and one
        // segment of it is empty (its gradients and errors were not even computed).
        let known_empty = |first: [usize; 3]| {
            let (i0, i1) = (first[0].saturating_sub(2), (first[0] + BRICK + 2).min(nx));
            let (j0, j1) = (first[1].saturating_sub(2), (first[1] + BRICK + 2).min(ny));
            let s = first[2] / leaf::SEG;
            let (s0, s1) = (s.saturating_sub(1), (s + 2).min(empty.nseg));
            (i0..i1).all(|i| (j0..j1).all(|j| empty.row(i, j)[s0..s1].iter().all(|&e| e)))
        };
        while builder.next_plane() < b {
            builder.push_slab(
                |first, out| copy_dense_brick(own, a, dims, first, out),
                known_empty,
            );
        }
        (w0, w1) = (n0, n1);
        a = b;
    }
    builder.finish()
}

/// Passes 1 and 2 over a dense grid of leaves (x slowest, z fastest): colours, then
/// gradients (with the inverse aspect `rho`) and errors.
pub(super) fn dense_leaves(
    tf: &TransferFunction,
    vols: &[&DataVolume],
    region: &EvalRegion,
    dims: [usize; 3],
    rho: [f32; 3],
) -> Vec<Cell> {
    let mut cells = zeroed_cells(dims.iter().product());
    let nseg = leaf::segments(dims[2]);
    let mut flags = vec![false; dims[0] * dims[1] * nseg];
    fill_leaf_colours(&mut cells, &mut flags, 0, dims, tf, vols, region);
    let empty = leaf::EmptySegments {
        first: 0,
        ny: dims[1],
        nseg,
        flags: &flags,
    };
    leaf::gradients_and_errors_planes(&mut cells, 0, &[], &[], dims, rho, &empty);
    cells
}

/// Offsets within a brick of the eight children of a parent cell from the first one.
const CHILDREN: [usize; 8] = [
    0,
    1,
    BRICK,
    BRICK + 1,
    BRICK * BRICK,
    BRICK * BRICK + 1,
    BRICK * BRICK + BRICK,
    BRICK * BRICK + BRICK + 1,
];

/// Splits brick number `b` of a level with `bricks` bricks per axis into brick indices.
#[inline]
fn brick_indices(b: usize, bricks: [usize; 3]) -> [usize; 3] {
    [
        b / (bricks[1] * bricks[2]),
        b / bricks[2] % bricks[1],
        b % bricks[2],
    ]
}

/// Calls `f(p, g, n)` for every existing cell of the parent brick whose first cell is
/// `first` (parent level of `pdims` cells over `child`): `p` its position within the
/// brick, `g` its level indices and `n` the index in `child.cells()` of its first child;
/// the others follow at `n + ` [`CHILDREN`] offsets, in the same child brick. A parent brick's children fill the 2×2×2 child
/// bricks below it, one octant of the parent brick each.
#[inline]
fn for_each_parent<F>(child: &Level, pdims: [usize; 3], first: [usize; 3], mut f: F)
where
    F: FnMut([usize; 3], [usize; 3], usize),
{
    let cb = child.bricks();
    let half = BRICK / 2;
    for o in 0..8 {
        let oct = [o >> 2, (o >> 1) & 1, o & 1];
        let b = [0, 1, 2].map(|a| 2 * (first[a] >> BRICK_SHIFT) + oct[a]);
        if (0..3).any(|a| b[a] >= cb[a]) {
            continue; // no children there: parent padding
        }
        let kids = child.table()[(b[0] * cb[1] + b[1]) * cb[2] + b[2]] as usize * BRICK_CELLS;
        for pi in 0..half {
            for pj in 0..half {
                for pk in 0..half {
                    let p = [oct[0] * half + pi, oct[1] * half + pj, oct[2] * half + pk];
                    let g = [0, 1, 2].map(|a| first[a] + p[a]);
                    if (0..3).any(|a| g[a] >= pdims[a]) {
                        continue;
                    }
                    f(p, g, kids + brick_local(2 * pi, 2 * pj, 2 * pk));
                }
            }
        }
    }
}

/// The max-alpha summary of `parent` from the level below it: per parent cell, the largest
/// of its existing children's alpha bytes (when `child_is_leaf`) or max-alpha bytes.
/// A brick sharing the zero brick whose summary is not all zero (a level edited by hand)
/// is given a slot of its own.
pub(super) fn coarsen_max_alpha(child: &Level, child_is_leaf: bool, parent: &mut Level) {
    let pdims = parent.dims();
    let pb = parent.bricks();
    let nb = pb.iter().product::<usize>();
    let child_max: &[u8] = if child_is_leaf { &[] } else { &child.max_alpha };
    let cells = child.cells();
    let maxes: Vec<[u8; BRICK_CELLS]> = (0..nb)
        .into_par_iter()
        .map(|b| {
            let first = brick_indices(b, pb).map(|x| x * BRICK);
            let mut out = [0u8; BRICK_CELLS];
            for_each_parent(child, pdims, first, |p, _, n| {
                // Padding children have zero alpha and summary, so all eight may count.
                let m = CHILDREN
                    .iter()
                    .map(|&o| {
                        if child_is_leaf {
                            cells[n + o].rgba.a()
                        } else {
                            child_max[n + o]
                        }
                    })
                    .max()
                    .unwrap_or(0);
                out[brick_local(p[0], p[1], p[2])] = m;
            });
            out
        })
        .collect();
    parent.max_alpha = Vec::new();
    for (b, m) in maxes.iter().enumerate() {
        if m.iter().any(|&x| x > 0) {
            parent.unshare(b);
        }
    }
    let mut out = vec![0u8; parent.cells().len()];
    for (b, m) in maxes.iter().enumerate() {
        let slot = parent.table()[b] as usize;
        if parent.zero_slot != Some(slot as u32) {
            out[slot * BRICK_CELLS..][..BRICK_CELLS].copy_from_slice(m);
        }
    }
    parent.max_alpha = out;
}

/// Pass 1: the colours of x-planes `first..` of `dims` leaves into the dense `cells`
/// (whole planes) from the transfer function's row evaluation, parallel over planes, and
/// their empty-space flags into `flags` ([`leaf::EmptySegments`]). Gradient and error
/// fields are zeroed, for pass 2.
fn fill_leaf_colours(
    cells: &mut [Cell],
    flags: &mut [bool],
    first: usize,
    dims: [usize; 3],
    tf: &TransferFunction,
    vols: &[&DataVolume],
    region: &EvalRegion,
) {
    let [_, ny, nz] = dims;
    let fp = ny * leaf::segments(nz);
    cells
        .par_chunks_mut(ny * nz)
        .zip(flags.par_chunks_mut(fp))
        .enumerate()
        .for_each_init(
            || vec![Rgba8::CLEAR; nz],
            |row, (n, (plane, flags))| {
                for (j, cells) in plane.chunks_exact_mut(nz).enumerate() {
                    row.fill(Rgba8::CLEAR);
                    tf.eval_row(region, vols, first + n, j, row);
                    for (c, &colour) in cells.iter_mut().zip(row.iter()) {
                        *c = Cell {
                            rgba: colour,
                            ..Cell::default()
                        };
                    }
                }
                leaf::empty_segment_flags(plane, nz, flags);
            },
        );
}

/// One coarse level of `pdims` cells from the level below it (semantics §4.4): colour
/// channels and gradient components are the sums over the existing children shifted right
/// by 3 (always divided by 8, quirks C-3/C-4 kept), the error is
/// `min(255, max over children (max_channel |c_child − c_parent| + err_child))`.
fn coarsen(child: &Level, pdims: [usize; 3]) -> Level {
    let cdims = child.dims();
    let cb = child.bricks();
    // A parent brick whose child bricks all share the zero brick is all zero.
    let known_empty = |first: [usize; 3]| {
        let Some(zero) = child.zero_slot else {
            return false;
        };
        (0..8).all(|o| {
            let oct = [o >> 2, (o >> 1) & 1, o & 1];
            let b: [usize; 3] = std::array::from_fn(|a| 2 * (first[a] >> BRICK_SHIFT) + oct[a]);
            (0..3).any(|a| b[a] >= cb[a])
                || child.table()[(b[0] * cb[1] + b[1]) * cb[2] + b[2]] == zero
        })
    };
    Level::from_bricks_skipping(
        pdims,
        |first, out| {
            let cells = child.cells();
            for_each_parent(child, pdims, first, |p, g, n| {
                let upper = [0, 1, 2].map(|a| 2 * g[a] + 1 < cdims[a]);
                out[brick_local(p[0], p[1], p[2])] = combine(cells, n, upper);
            });
        },
        known_empty,
    )
}

/// The parent of the eight children `cells[n + o]`, `o = (a·64 + b·8 + d)` for `a, b, d`
/// in `0..2`, of which the upper one along axis `x` exists where `upper[x]`. Children
/// beyond the level are padding, zero, so the sums can include them; the error counts the
/// existing ones only.
#[inline]
fn combine(cells: &[Cell], n: usize, upper: [bool; 3]) -> Cell {
    let kids = &cells[n..n + CHILDREN[7] + 1];
    let at =
        |a: usize, b: usize, d: usize| &kids[(a << (2 * BRICK_SHIFT)) + (b << BRICK_SHIFT) + d];
    combine_with(at, upper)
}

/// The parent of eight children given as `kids[a·4 + b·2 + d]` (`a`, `b`, `d` the child's
/// offset along x, y, z), of which the upper one along axis `x` exists where `upper[x]`;
/// children that do not exist must be zero cells. The same cell as the level build makes.
#[inline]
pub(super) fn combine8(kids: &[Cell; 8], upper: [bool; 3]) -> Cell {
    combine_with(|a, b, d| &kids[a * 4 + b * 2 + d], upper)
}

/// [`combine`] over children read by `at(a, b, d)`.
#[inline(always)]
fn combine_with<'c>(at: impl Fn(usize, usize, usize) -> &'c Cell, upper: [bool; 3]) -> Cell {
    let mut sum = [0u32; 4];
    let mut gsum = [0i32; 3];
    for a in 0..2 {
        for b in 0..2 {
            for d in 0..2 {
                let k = at(a, b, d);
                for (s, &v) in sum.iter_mut().zip(&k.rgba.0) {
                    *s += v as u32;
                }
                for (s, &v) in gsum.iter_mut().zip(&k.grad) {
                    *s += v as i32;
                }
            }
        }
    }
    let rgba = Rgba8(sum.map(|s| (s >> 3) as u8));
    let grad = gsum.map(|s| (s >> 3) as i8);
    let mut err = 0u32;
    for a in 0..=upper[0] as usize {
        for b in 0..=upper[1] as usize {
            for d in 0..=upper[2] as usize {
                let k = at(a, b, d);
                let diff = (0..4)
                    .map(|ch| k.rgba.0[ch].abs_diff(rgba.0[ch]))
                    .max()
                    .unwrap_or(0);
                err = err.max(diff as u32 + k.err as u32);
            }
        }
    }
    Cell {
        rgba,
        grad,
        err: err.min(255) as u8,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demo::{DemoSpec, Kind};
    use crate::grid::BBox;
    use crate::sample::tests::sparse_demo;

    #[test]
    fn slab_by_slab_leaves_equal_the_dense_computation() {
        // More planes than one slab, and a last slab that is not whole.
        for dims in [[75, 9, 13], [LEAF_SLAB + 1, 5, 4], [LEAF_SLAB, 3, 3]] {
            let mut spec = DemoSpec::cube(dims[0], Kind::Mixed);
            spec.dims = dims;
            let vol = crate::demo::volume(&spec, BBox::UNIT).unwrap();
            let tf = crate::tfun::TransferFunction::sum_of([
                crate::tfun::TransferFunction::Table(crate::tfun::Table::new(0)),
                crate::tfun::TransferFunction::BoundBox,
            ]);
            let region = EvalRegion::whole(dims);
            let rho = [1.0, 0.5, 0.75];
            let dense = dense_leaves(&tf, &[&vol], &region, dims, rho);
            let want = Level::from_bricks(dims, |first, out| {
                copy_dense_brick(&dense, 0, dims, first, out)
            });
            let got = build_leaves(&tf, &[&vol], &region, dims, rho);
            assert_eq!(got, want, "{dims:?}");
            assert!(dense.iter().any(|c| c.grad != [0; 3] && c.err > 0));
        }
    }

    #[test]
    fn empty_bricks_are_shared_and_read_as_zero() {
        let sv = sparse_demo([40, 12, 23]);
        for lv in &sv.levels {
            let zero = lv.zero_slot;
            let shared = lv.table().iter().filter(|&&s| Some(s) == zero).count();
            let own = lv.table().len() - shared;
            assert_eq!(
                lv.stored_bricks(),
                own + zero.is_some() as usize,
                "{:?}",
                lv.dims()
            );
            assert_eq!(zero.is_some(), shared > 0);
            // The shared brick is all zero, and every other stored brick is not.
            for s in 0..lv.stored_bricks() {
                let cells = &lv.cells()[s * BRICK_CELLS..][..BRICK_CELLS];
                let all_zero = cells.iter().all(|c| *c == Cell::default());
                assert_eq!(Some(s as u32) == zero, all_zero);
            }
        }
        // The leaves have some empty bricks here, so the test means something.
        let zero = sv.leaves().zero_slot.unwrap();
        assert!(sv.leaves().stored_bricks() < sv.leaves().table().len());
        // Writing into a shared brick gives it a slot of its own.
        let mut lv = sv.leaves().clone();
        let b = lv.table().iter().position(|&s| s == zero).unwrap();
        let bi = brick_indices(b, lv.bricks()).map(|x| x * BRICK);
        let before = lv.stored_bricks();
        lv.get_mut(bi[0], bi[1], bi[2]).unwrap().err = 7;
        assert_eq!(lv.stored_bricks(), before + 1);
        assert_eq!(lv.get(bi[0], bi[1], bi[2]).unwrap().err, 7);
        assert_eq!(
            lv.get(bi[0], bi[1], bi[2] + 1),
            sv.leaves().get(bi[0], bi[1], bi[2] + 1)
        );
        let z = zero as usize * BRICK_CELLS;
        assert!(lv.cells()[z..z + BRICK_CELLS]
            .iter()
            .all(|c| *c == Cell::default()));
        assert_ne!(lv, *sv.leaves());
    }
}
