//! Sample volumes of one brick of a split volume (semantics §7.3–§7.4).
//!
//! A leaf renderer of a split tree holds the data of its own [`Brick`] plus a ghost layer
//! around it ([`crate::partition::GHOST`] voxels, clipped to the full volume). Its sample
//! volume is built so that rendering the bricks and compositing them gives the whole
//! volume's picture:
//!
//! * the leaves are computed over the ghosted data and then cut to the brick, so colours,
//!   opacity gradients (with smoothing) and leaf errors at the split faces are exactly the
//!   whole volume's;
//! * the coarse levels are the full volume's levels cut to the cells that meet the brick
//!   (see [`super::lattice`]): the cells inside the brick are computed from its leaves and
//!   equal the whole volume's; the cells that straddle a split face are exchanged between
//!   the pieces ([`SampleVolume::border`], [`super::Straddling`]) and, once installed,
//!   equal the whole volume's too. So a walk through the pieces, handed from one to the
//!   next where the ray leaves each, is the whole volume's walk, bit for bit;
//! * the ghost leaves next to the brick are kept as a [`Halo`], the trilinear corners
//!   beyond the brick's faces.

use super::build::{build_leaves, dense_leaves, validate};
use super::{brick_local, Cell, Level, SampleError, SampleVolume, BRICK};
use crate::grid::Grid;
use crate::partition::Brick;
use crate::tfun::{EvalRegion, TransferFunction};
use crate::volume::DataVolume;

/// Where a sample volume's leaves sit in the full volume.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Placement {
    /// The full volume's grid (dims and world box): its voxel spacing, its pyramid depth
    /// and its fixed-point lattice are what a piece renders with.
    pub full: Grid,
    /// Full-volume index of leaf `(0, 0, 0)`.
    pub origin: [usize; 3],
}

impl Placement {
    /// A sample volume of the whole of `grid`.
    pub fn whole(grid: Grid) -> Self {
        Placement {
            full: grid,
            origin: [0; 3],
        }
    }

    /// Whether the leaves are the whole full volume.
    pub fn is_whole(&self, dims: [usize; 3]) -> bool {
        self.origin == [0; 3] && self.full.dims == dims
    }
}

/// The ghost leaves one voxel around a piece, where the full volume has them.
///
/// Stored as six slabs: the x faces over the grown y and z extents, the y faces over the
/// piece's x and the grown z extent, the z faces over the piece's x and y extents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Halo {
    /// Per axis, whether a ghost layer exists below (`lo`) and above (`hi`) the piece.
    lo: [bool; 3],
    hi: [bool; 3],
    /// The piece's leaf dims.
    dims: [usize; 3],
    /// Slabs `[x−, x+, y−, y+, z−, z+]` (empty where there is no ghost layer).
    slabs: [Vec<Cell>; 6],
}

impl Halo {
    /// Grown extent along `a`: `(first index, count)` in piece-local coordinates.
    fn span(&self, a: usize) -> (isize, usize) {
        let lo = self.lo[a] as usize;
        (-(lo as isize), self.dims[a] + lo + self.hi[a] as usize)
    }

    /// The ghost leaf at piece-local `(i, j, k)`, already clamped to the grown box and
    /// lying outside the piece.
    fn get(&self, p: [isize; 3]) -> &Cell {
        let [nx, ny, _] = self.dims.map(|d| d as isize);
        let (y0, gy) = self.span(1);
        let (z0, gz) = self.span(2);
        let gz_i = gz as isize;
        if p[0] < 0 || p[0] >= nx {
            let s = if p[0] < 0 { 0 } else { 1 };
            return &self.slabs[s][((p[1] - y0) * gz_i + (p[2] - z0)) as usize];
        }
        if p[1] < 0 || p[1] >= ny {
            let s = if p[1] < 0 { 2 } else { 3 };
            return &self.slabs[s][(p[0] * gz_i + (p[2] - z0)) as usize];
        }
        let s = if p[2] < 0 { 4 } else { 5 };
        let _ = gy;
        &self.slabs[s][(p[0] * ny + p[1]) as usize]
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.slabs.iter().map(|s| s.len()).sum::<usize>() * std::mem::size_of::<Cell>()
    }
}

impl SampleVolume {
    /// The leaf cell used as the trilinear corner `(i, j, k)` (leaf indices, which may lie
    /// one step outside the leaf grid): a ghost leaf of a piece's [`Halo`] where the full
    /// volume has one there, otherwise the nearest leaf (constant extrapolation at the
    /// volume's faces, semantics §5.9).
    #[inline]
    pub fn interp_leaf(&self, i: isize, j: isize, k: isize) -> &Cell {
        let leaves = &self.levels[self.depth];
        let d = leaves.dims().map(|n| n as isize);
        let cell = |p: [isize; 3]| {
            &leaves.cells()[leaves.index(p[0] as usize, p[1] as usize, p[2] as usize)]
        };
        let inside = |p: isize, n: isize| p >= 0 && p < n;
        if inside(i, d[0]) && inside(j, d[1]) && inside(k, d[2]) {
            return cell([i, j, k]);
        }
        let clamp_to = |p: isize, a: usize, lo: bool, hi: bool| -> isize {
            let min = if lo { -1 } else { 0 };
            let max = if hi { d[a] } else { d[a] - 1 };
            p.clamp(min, max)
        };
        match &self.halo {
            Some(h) => {
                let p = [
                    clamp_to(i, 0, h.lo[0], h.hi[0]),
                    clamp_to(j, 1, h.lo[1], h.hi[1]),
                    clamp_to(k, 2, h.lo[2], h.hi[2]),
                ];
                if (0..3).all(|a| inside(p[a], d[a])) {
                    cell(p)
                } else {
                    h.get(p)
                }
            }
            None => {
                let p = [
                    i.clamp(0, d[0] - 1),
                    j.clamp(0, d[1] - 1),
                    k.clamp(0, d[2] - 1),
                ];
                cell(p)
            }
        }
    }

    /// Builds the sample volume of one brick `owned` of a full volume on grid `full`, from
    /// data volumes `vols` that hold the voxels of the brick `data` (the owned brick grown
    /// by a ghost layer and clipped to the full volume). Both bricks are in full-volume
    /// voxel indices. See the module docs for what the piece shares with the whole volume's
    /// sample volume.
    ///
    /// When `owned` is the whole volume this is [`SampleVolume::build`].
    ///
    /// Errors as [`SampleVolume::build`], and [`SampleError::PieceOutside`] when `owned`
    /// is not inside `data`, `data` is not inside `full`, or `vols` do not have `data`'s
    /// dimensions.
    pub fn build_piece(
        tf: &TransferFunction,
        vols: &[&DataVolume],
        data: Brick,
        owned: Brick,
        full: Grid,
    ) -> Result<Self, SampleError> {
        let bad = || SampleError::PieceOutside {
            owned: owned.origin,
            owned_dims: owned.dims,
            data: data.origin,
            data_dims: data.dims,
        };
        if !data.contains(&owned)
            || !Brick::whole(full.dims).contains(&data)
            || owned.is_empty()
            || vols.first().is_some_and(|v| v.dims() != data.dims)
        {
            return Err(bad());
        }
        let region = EvalRegion {
            full_dims: full.dims,
            origin: data.origin,
        };
        let data_grid = validate(tf, vols, &region)?;
        let rho = super::gradient_scale(&full);
        let whole = super::Placement::whole(full);
        if owned == Brick::whole(full.dims) {
            let leaves = build_leaves(tf, vols, &region, full.dims, rho);
            return Ok(Self::from_leaves(full, leaves, whole));
        }
        // Leaves over the ghosted data in one dense array (x slowest; the piece's size, not
        // the whole volume's), then cut to the brick and stored in bricks.
        let gd = data_grid.dims;
        let ghosted = dense_leaves(tf, vols, &region, gd, rho);
        let off = [0, 1, 2].map(|a| owned.origin[a] - data.origin[a]);
        let at = |q: [usize; 3]| (q[0] * gd[1] + q[1]) * gd[2] + q[2];
        let pd = owned.dims;
        let leaves = Level::from_bricks(pd, |first, out| {
            for i in first[0]..(first[0] + BRICK).min(pd[0]) {
                for j in first[1]..(first[1] + BRICK).min(pd[1]) {
                    let k1 = (first[2] + BRICK).min(pd[2]);
                    let src = at([i + off[0], j + off[1], first[2] + off[2]]);
                    let dst = brick_local(i, j, first[2]);
                    out[dst..dst + k1 - first[2]]
                        .copy_from_slice(&ghosted[src..src + k1 - first[2]]);
                }
            }
        });
        let halo = cut_halo(|q| ghosted[at(q)], gd, off, owned.dims);
        drop(ghosted);
        let placement = Placement {
            full,
            origin: owned.origin,
        };
        let mut sv = Self::from_piece_leaves(owned.grid(&full), leaves, placement);
        sv.halo = Some(halo);
        Ok(sv)
    }
}

/// The ghost leaves one voxel around the piece at offset `off` (dims `dims`) inside the
/// ghosted leaves of `gd` cells, whose cell `q` is `g(q)`.
fn cut_halo(
    g: impl Fn([usize; 3]) -> Cell,
    gd: [usize; 3],
    off: [usize; 3],
    dims: [usize; 3],
) -> Halo {
    let lo = [0, 1, 2].map(|a| off[a] > 0);
    let hi = [0, 1, 2].map(|a| off[a] + dims[a] < gd[a]);
    let mut halo = Halo {
        lo,
        hi,
        dims,
        slabs: Default::default(),
    };
    let (y0, gy) = halo.span(1);
    let (z0, gz) = halo.span(2);
    let at = |p: [isize; 3]| -> Cell { g([0, 1, 2].map(|a| (p[a] + off[a] as isize) as usize)) };
    let [nx, ny, nz] = dims.map(|d| d as isize);
    for (s, (exists, x)) in [(lo[0], -1), (hi[0], nx)].into_iter().enumerate() {
        if exists {
            for y in y0..y0 + gy as isize {
                for z in z0..z0 + gz as isize {
                    halo.slabs[s].push(at([x, y, z]));
                }
            }
        }
    }
    for (s, (exists, y)) in [(lo[1], -1), (hi[1], ny)].into_iter().enumerate() {
        if exists {
            for x in 0..nx {
                for z in z0..z0 + gz as isize {
                    halo.slabs[2 + s].push(at([x, y, z]));
                }
            }
        }
    }
    for (s, (exists, z)) in [(lo[2], -1), (hi[2], nz)].into_iter().enumerate() {
        if exists {
            for x in 0..nx {
                for y in 0..ny {
                    halo.slabs[4 + s].push(at([x, y, z]));
                }
            }
        }
    }
    halo
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demo::{DemoSpec, Kind};
    use crate::grid::BBox;
    use crate::partition::{leaf_bricks, GHOST};
    use crate::sample::tests::sparse_demo;

    fn table_tf() -> TransferFunction {
        TransferFunction::Table(crate::demo::ramp_table(90, 90, 5))
    }

    #[test]
    fn pieces_share_leaves_and_aligned_cells_with_the_whole() {
        let dims = [19, 12, 23];
        let whole = sparse_demo(dims);
        let mut spec = DemoSpec::cube(dims[0], Kind::Mixed);
        spec.dims = dims;
        let vol = crate::demo::volume(&spec, BBox::UNIT).unwrap();
        let tf = table_tf();
        for procs in [2, 3, 5, 8] {
            let mut pieces = Vec::new();
            for owned in leaf_bricks(Brick::whole(dims), procs).unwrap() {
                let data = owned.grow(GHOST, dims);
                let part = vol.crop(&data).unwrap();
                let sv = SampleVolume::build_piece(&tf, &[&part], data, owned, vol.grid).unwrap();
                assert_eq!(sv.grid.dims, owned.dims);
                // Every leaf equals the whole volume's.
                let wl = whole.leaves();
                for i in 0..owned.dims[0] {
                    for j in 0..owned.dims[1] {
                        for k in 0..owned.dims[2] {
                            let o = owned.origin;
                            assert_eq!(
                                sv.leaves().get(i, j, k),
                                wl.get(i + o[0], j + o[1], k + o[2]),
                                "procs {procs} brick {owned:?} leaf ({i},{j},{k})"
                            );
                        }
                    }
                }
                // Trilinear corners one step outside read the whole volume's leaves.
                for (i, j, k) in [(-1, 0, 0), (0, -1, 3), (owned.dims[0] as isize, 2, -1)] {
                    let o = owned.origin.map(|x| x as isize);
                    assert_eq!(
                        sv.interp_leaf(i, j, k),
                        whole.interp_leaf(i + o[0], j + o[1], k + o[2]),
                        "corner ({i},{j},{k}) of {owned:?}"
                    );
                }
                // Coarse cells: the piece's own are the whole volume's, the others unknown.
                assert_eq!(sv.depth, whole.depth);
                let compare = |sv: &SampleVolume, all: bool| {
                    for l in 1..sv.depth {
                        let lo = sv.level_origin(l);
                        let lev = &sv.levels[l];
                        for (c, cell) in lev.iter() {
                            if !all && cell.err == 255 {
                                continue;
                            }
                            let p = [0, 1, 2].map(|a| lo[a] + c[a]);
                            let w = whole.levels[l].get(p[0], p[1], p[2]).unwrap();
                            assert_eq!(cell, w, "level {l} cell {p:?} of {owned:?}");
                        }
                    }
                };
                compare(&sv, false);
                pieces.push(sv);
            }
            // With the straddling cells exchanged, every cell is the whole volume's.
            assert!(pieces.iter().all(|p| p.straddling_pending()));
            SampleVolume::share_straddling(&mut pieces).unwrap();
            for sv in &pieces {
                assert!(!sv.straddling_pending());
                for l in 1..sv.depth {
                    let lo = sv.level_origin(l);
                    for (c, cell) in sv.levels[l].iter() {
                        let p = [0, 1, 2].map(|a| lo[a] + c[a]);
                        assert_eq!(
                            Some(cell),
                            whole.levels[l].get(p[0], p[1], p[2]),
                            "{l} {p:?}"
                        );
                    }
                    if let (Some(m), Some(wm)) =
                        (sv.levels[l].max_alpha(), whole.levels[l].max_alpha())
                    {
                        for (c, _) in sv.levels[l].iter() {
                            let p = [0, 1, 2].map(|a| lo[a] + c[a]);
                            let wl = &whole.levels[l];
                            assert_eq!(
                                m[sv.levels[l].index(c[0], c[1], c[2])],
                                wm[wl.index(p[0], p[1], p[2])],
                                "max alpha {l} {p:?}"
                            );
                        }
                    }
                }
                // And every piece holds the whole volume's coarse cells as the walk's
                // empty-space test reads them, every piece's included.
                let summary = sv.coarse.as_ref().expect("the coarse cells");
                assert_eq!(summary.levels.len(), crate::sample::coarse_levels(sv.depth));
                assert!(!summary.levels.is_empty());
                for (n, (d, cells)) in summary.levels.iter().enumerate() {
                    let l = n + 1;
                    let wl = &whole.levels[l];
                    assert_eq!(*d, wl.dims());
                    let wm = wl.max_alpha().expect("coarse levels keep a summary");
                    for i in 0..d[0] {
                        for j in 0..d[1] {
                            for k in 0..d[2] {
                                let w = wl.get(i, j, k).unwrap();
                                assert_eq!(
                                    cells[(i * d[1] + j) * d[2] + k],
                                    [w.rgba.a(), w.err, wm[wl.index(i, j, k)]],
                                    "procs {procs} level {l} cell {:?}",
                                    [i, j, k]
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_piece_outside_its_data_is_an_error() {
        let dims = [8, 8, 8];
        let spec = DemoSpec::cube(8, Kind::Mixed);
        let vol = crate::demo::volume(&spec, BBox::UNIT).unwrap();
        let owned = Brick {
            origin: [0, 4, 0],
            dims: [8, 4, 8],
        };
        let data = Brick::whole(dims);
        let wrong = Brick {
            origin: [0, 0, 0],
            dims: [8, 4, 8],
        };
        let tf = table_tf();
        assert!(SampleVolume::build_piece(&tf, &[&vol], wrong, owned, vol.grid).is_err());
        assert!(SampleVolume::build_piece(&tf, &[&vol], data, owned, vol.grid).is_ok());
    }
}
