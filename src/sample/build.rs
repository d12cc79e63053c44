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

use super::{leaf, Cell, Level, SampleVolume};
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
        let mut sv = Self::allocate(grid);
        sv.fill(tf, vols, region);
        Ok(sv)
    }

    /// Recomputes every cell after a change of transfer function or data, keeping the
    /// pyramid's allocation (semantics §4.6). If the dimensions changed, the pyramid is
    /// freed and rebuilt for the new ones; a changed world box with the same dimensions
    /// is adopted in place (it only changes the gradient scale `ρ`). On error `self` is
    /// left unchanged. Arguments as for [`SampleVolume::build`].
    pub fn regenerate(
        &mut self,
        tf: &TransferFunction,
        vols: &[&DataVolume],
        region: &EvalRegion,
    ) -> Result<(), SampleError> {
        let grid = validate(tf, vols, region)?;
        if grid.dims != self.grid.dims {
            // Free the old pyramid first so that the two never coexist.
            self.levels = Vec::new();
            *self = Self::allocate(grid);
        }
        self.grid = grid;
        self.placement = super::Placement::whole(grid);
        self.halo = None;
        self.fill(tf, vols, region);
        Ok(())
    }

    /// A pyramid of default cells for `grid`.
    pub(super) fn allocate(grid: Grid) -> Self {
        let (depth, dims) = Self::level_dims(grid.dims);
        let levels = dims.into_iter().map(Level::new).collect();
        SampleVolume {
            grid,
            depth,
            levels,
            placement: super::Placement::whole(grid),
            halo: None,
        }
    }

    /// Fills every level from the transfer function (inputs already validated).
    fn fill(&mut self, tf: &TransferFunction, vols: &[&DataVolume], region: &EvalRegion) {
        self.fill_leaves(tf, vols, region, gradient_scale(&self.grid));
        self.coarsen_all();
    }

    /// Passes 1 and 2: leaf colours, gradients (with the inverse aspect `rho`) and errors.
    pub(super) fn fill_leaves(
        &mut self,
        tf: &TransferFunction,
        vols: &[&DataVolume],
        region: &EvalRegion,
        rho: [f32; 3],
    ) {
        let leaves = &mut self.levels[self.depth];
        fill_leaf_colours(leaves, tf, vols, region);
        leaf::gradients_and_errors(&mut leaves.cells, leaves.dims, rho);
    }

    /// Pass 3: every coarse level from the leaves, then the max-alpha summaries.
    pub(super) fn coarsen_all(&mut self) {
        for l in (0..self.depth).rev() {
            let (coarse, fine) = self.levels.split_at_mut(l + 1);
            coarsen(&fine[0], &mut coarse[l]);
        }
        self.update_max_alpha();
    }
}

/// The max-alpha summary of `parent` from the level below it: per parent cell, the largest
/// of its existing children's alpha bytes (when `child_is_leaf`) or max-alpha bytes.
/// Reuses `parent`'s allocation when it has the right size.
pub(super) fn coarsen_max_alpha(child: &Level, child_is_leaf: bool, parent: &mut Level) {
    let [cx, cy, cz] = child.dims;
    let [_, py, pz] = parent.dims;
    let n = parent.cells.len();
    let mut out = std::mem::take(&mut parent.max_alpha);
    out.resize(n, 0);
    let child_max: &[u8] = if child_is_leaf { &[] } else { &child.max_alpha };
    let value = |idx: usize| -> u8 {
        if child_is_leaf {
            child.cells[idx].rgba.a()
        } else {
            child_max[idx]
        }
    };
    out.par_chunks_mut(py * pz)
        .enumerate()
        .for_each(|(i, plane)| {
            for (j, row) in plane.chunks_exact_mut(pz).enumerate() {
                row.fill(0);
                for a in 2 * i..(2 * i + 2).min(cx) {
                    for b in 2 * j..(2 * j + 2).min(cy) {
                        let base = (a * cy + b) * cz;
                        for (k, o) in row.iter_mut().enumerate() {
                            for c in 2 * k..(2 * k + 2).min(cz) {
                                *o = (*o).max(value(base + c));
                            }
                        }
                    }
                }
            }
        });
    parent.max_alpha = out;
}

/// Pass 1: every leaf's colour from the transfer function's row evaluation, parallel over
/// x-planes. Gradient and error fields are left for pass 2.
fn fill_leaf_colours(
    leaves: &mut Level,
    tf: &TransferFunction,
    vols: &[&DataVolume],
    region: &EvalRegion,
) {
    let [_, ny, nz] = leaves.dims;
    leaves
        .cells
        .par_chunks_mut(ny * nz)
        .enumerate()
        .for_each_init(
            || vec![Rgba8::CLEAR; nz],
            |row, (i, plane)| {
                for (j, cells) in plane.chunks_exact_mut(nz).enumerate() {
                    row.fill(Rgba8::CLEAR);
                    tf.eval_row(region, vols, i, j, row);
                    for (c, &colour) in cells.iter_mut().zip(row.iter()) {
                        c.rgba = colour;
                    }
                }
            },
        );
}

/// One coarse level from the level below it (semantics §4.4): colour channels and
/// gradient components are the sums over the existing children shifted right by 3
/// (always divided by 8, quirks C-3/C-4 kept), the error is
/// `min(255, max over children (max_channel |c_child − c_parent| + err_child))`.
fn coarsen(child: &Level, parent: &mut Level) {
    let [cx, cy, cz] = child.dims;
    let [_, py, pz] = parent.dims;
    parent
        .cells
        .par_chunks_mut(py * pz)
        .enumerate()
        .for_each(|(i, plane)| {
            for (j, out) in plane.chunks_exact_mut(pz).enumerate() {
                // The up-to-four child rows (2i + a, 2j + b).
                let mut rows: [&[Cell]; 4] = [&[]; 4];
                let mut nr = 0;
                for a in 2 * i..(2 * i + 2).min(cx) {
                    for b in 2 * j..(2 * j + 2).min(cy) {
                        rows[nr] = &child.cells[(a * cy + b) * cz..][..cz];
                        nr += 1;
                    }
                }
                let rows = &rows[..nr];
                for (k, o) in out.iter_mut().enumerate() {
                    let z0 = 2 * k;
                    *o = combine(rows, z0, if z0 + 1 < cz { 2 } else { 1 });
                }
            }
        });
}

/// The parent of the children `rows[r][z0..z0 + nz]` (1 to 4 rows of 1 or 2 cells).
#[inline]
fn combine(rows: &[&[Cell]], z0: usize, nz: usize) -> Cell {
    let mut sum = [0u32; 4];
    let mut gsum = [0i32; 3];
    for r in rows {
        for c in &r[z0..z0 + nz] {
            for (s, &v) in sum.iter_mut().zip(&c.rgba.0) {
                *s += v as u32;
            }
            for (s, &v) in gsum.iter_mut().zip(&c.grad) {
                *s += v as i32;
            }
        }
    }
    let rgba = Rgba8(sum.map(|s| (s >> 3) as u8));
    let grad = gsum.map(|s| (s >> 3) as i8);
    let mut err = 0u32;
    for r in rows {
        for c in &r[z0..z0 + nz] {
            let d = (0..4)
                .map(|ch| c.rgba.0[ch].abs_diff(rgba.0[ch]))
                .max()
                .unwrap_or(0);
            err = err.max(d as u32 + c.err as u32);
        }
    }
    Cell {
        rgba,
        grad,
        err: err.min(255) as u8,
    }
}
