//! A piece's pyramid on the full volume's cell lattice, and the exchange that makes its
//! straddling cells exact (semantics §4.4, §7.3).
//!
//! A piece of a split volume (one leaf renderer's brick) keeps every level of the **full**
//! volume's pyramid, cut to the cells that meet its brick: level ℓ of the piece holds the
//! full level's cells `lo_ℓ ..` per axis, `lo_ℓ = origin >> (L − ℓ)`
//! ([`SampleVolume::level_origin`]), up to the last cell that meets the brick. So a walk in
//! a piece is the full volume's walk, cell for cell and index for index, and a ray can be
//! handed from piece to piece in the middle of its walk (the render module's `WalkPoint`).
//!
//! Most of those cells lie inside the brick (clipped to the full volume): the piece
//! computes them from its own leaves exactly as the whole volume's build does. The others,
//! the **straddling** cells, also cover voxels of other pieces. The piece cannot compute
//! them alone; until it is told them they read as "unknown" (error 255, largest leaf alpha
//! 255), which the walk never accepts or skips, so it descends to cells it knows: the
//! picture is then close to, not equal to, the whole volume's.
//!
//! A straddling cell depends only on its eight children ([`super::build`]'s `combine`),
//! and every child is either a cell inside one piece or straddling itself. So each piece
//! sends the cells inside it whose parent straddles ([`SampleVolume::border`], a few
//! layers of cells at its faces: no data), anyone holding all pieces' borders computes
//! every straddling cell bottom-up ([`Straddling::resolve`]), and each piece takes the
//! ones it needs ([`SampleVolume::install_straddling`]). The result is bit for bit the
//! whole volume's cell.

use super::build::combine8;
use super::{Cell, Level, SampleVolume};
use crate::grid::Grid;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// One cell of a piece's border ([`SampleVolume::border`]) or a straddling cell.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct LatticeCell {
    /// Level (0 = root).
    pub level: u8,
    /// Index at that level in the full volume's lattice.
    pub idx: [u32; 3],
    /// The cell.
    pub cell: Cell,
    /// The largest leaf alpha below the cell (its own alpha for a leaf).
    pub max_alpha: u8,
}

/// The cells one piece contributes to the straddling cells above it.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Border {
    /// The full volume's voxel dims (all borders of one exchange must agree).
    pub full_dims: [usize; 3],
    /// Cells inside the piece whose parent straddles, in no particular order.
    pub cells: Vec<LatticeCell>,
    /// The piece's own cells of the coarse levels a [`CoarseSummary`] holds (levels
    /// `1 ..= `[`coarse_levels`]), in no particular order.
    #[serde(default)]
    pub coarse: Vec<LatticeCell>,
}

/// Every straddling cell of a split, computed from all pieces' borders.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Straddling {
    /// The full volume's voxel dims.
    pub full_dims: [usize; 3],
    /// The straddling cells, coarse levels 1 and below, sorted by level and index.
    pub cells: Vec<LatticeCell>,
    /// The whole volume's coarse cells, from every piece's own and the straddling ones
    /// (`None` when a piece's were missing).
    #[serde(default)]
    pub coarse: Option<std::sync::Arc<CoarseSummary>>,
}

/// The whole volume's cells of levels `1 ..= levels.len()` as the walk's empty-space test
/// reads them: per cell its alpha, its error byte and the largest leaf alpha below it.
///
/// Every piece of a split volume holds it, for the cells of the other pieces too: a walk
/// that leaves its piece's brick (and would pause there, to be taken up by the piece
/// behind) goes on by itself through the cells behind that the unsplit walk would pass
/// as empty, exactly as that walk passes them, and pauses only at the first cell it
/// would not pass (one that is not empty, or below these levels). Most rays of a sparse
/// volume cross the other pieces' parts in empty space: measured at `-n 8` on the 256³
/// demo volume at 512², 82 % of the walks taken up in a piece behind gathered nothing,
/// and three in four of those went no deeper than level 6. Such a walk is then never
/// taken up there (`vfleet::render::WalkPoint`).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CoarseSummary {
    /// Per level `ℓ = 1, 2, …`: the full level's cells per axis and, per cell (x
    /// slowest, z fastest), `[alpha, error, largest leaf alpha below]`.
    pub levels: Vec<([usize; 3], Vec<[u8; 3]>)>,
}

/// How many coarse levels below the root a [`CoarseSummary`] of a pyramid of `depth`
/// levels holds: down to level 6 (64³ cells, 0.8 MB), and never the last two levels
/// above the leaves (which keep no largest-alpha summary).
pub fn coarse_levels(depth: usize) -> usize {
    depth.saturating_sub(2).min(6)
}

impl CoarseSummary {
    /// The summary from `cells` (each cell of the levels once, in any order); `None`
    /// when one is missing.
    fn from_cells<'c>(
        depth: usize,
        full_dims: [usize; 3],
        cells: impl Iterator<Item = &'c LatticeCell>,
    ) -> Option<Self> {
        let n = coarse_levels(depth);
        if n == 0 {
            return None;
        }
        let dims = SampleVolume::level_dims(full_dims).1;
        // Per level: its dims and each cell once found.
        type Filling = ([usize; 3], Vec<Option<[u8; 3]>>);
        let mut levels: Vec<Filling> = (1..=n)
            .map(|l| (dims[l], vec![None; dims[l].iter().product()]))
            .collect();
        for c in cells {
            let l = c.level as usize;
            if l == 0 || l > n {
                continue;
            }
            let (d, v) = &mut levels[l - 1];
            let [i, j, k] = c.idx.map(|x| x as usize);
            if i < d[0] && j < d[1] && k < d[2] {
                v[(i * d[1] + j) * d[2] + k] = Some([c.cell.rgba.a(), c.cell.err, c.max_alpha]);
            }
        }
        let levels = levels
            .into_iter()
            .map(|(d, v)| Some((d, v.into_iter().collect::<Option<Vec<_>>>()?)))
            .collect::<Option<Vec<_>>>()?;
        Some(CoarseSummary { levels })
    }
}

/// Why straddling cells could not be computed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LatticeError {
    /// Borders of different full volumes were mixed.
    #[error("the pieces' borders belong to volumes of different dimensions")]
    MixedVolumes,
    /// A straddling cell lacks a child (a piece's border is missing).
    #[error("a border is missing: cell {idx:?} of level {level} has no child {child:?}")]
    MissingChild {
        /// The cell's level.
        level: usize,
        /// The cell's index.
        idx: [u32; 3],
        /// The missing child's index (one level down).
        child: [u32; 3],
    },
}

/// The offset `(x, y, z)`, each 0 or 1, of child `b` (`0..8`, x slowest) of a cell.
#[inline]
fn octant(b: usize) -> [usize; 3] {
    [b >> 2 & 1, b >> 1 & 1, b & 1]
}

/// The voxel range `[lo, hi)` of cell `p` of a level whose cells are `2^shift` voxels,
/// clipped to `full` voxels (one axis).
#[inline]
fn span(p: usize, shift: usize, full: usize) -> (usize, usize) {
    ((p << shift).min(full), ((p + 1) << shift).min(full))
}

impl SampleVolume {
    /// Full-lattice index of this sample volume's cell `(0, 0, 0)` of level `l`: zero for a
    /// whole volume, `origin >> (L − l)` for a piece (see the module docs).
    #[inline]
    pub fn level_origin(&self, l: usize) -> [usize; 3] {
        let shift = self.depth.saturating_sub(l);
        self.placement.origin.map(|o| o >> shift.min(63))
    }

    /// Whether cell `p` (full-lattice index) of level `l` lies inside this sample volume's
    /// brick, clipped to the full volume: computed here, not straddling.
    fn owns(&self, l: usize, p: [usize; 3]) -> bool {
        let shift = self.depth - l;
        let o = self.placement.origin;
        let full = self.placement.full.dims;
        (0..3).all(|a| {
            let (lo, hi) = span(p[a], shift, full[a]);
            lo >= o[a] && hi <= o[a] + self.grid.dims[a]
        })
    }

    /// A piece's sample volume from its leaves (the brick's, local indices): every coarse
    /// level of the full lattice cut to the cells meeting the brick, the piece's own cells
    /// computed, the straddling ones unknown (module docs). `grid` is the brick's grid.
    pub(super) fn from_piece_leaves(
        grid: Grid,
        leaves: Level,
        placement: super::Placement,
    ) -> Self {
        let (depth, full_dims) = Self::level_dims(placement.full.dims);
        let mut sv = SampleVolume {
            grid,
            depth,
            levels: Vec::with_capacity(depth + 1),
            placement,
            halo: None,
            straddling_known: false,
            coarse: None,
        };
        let end = [0, 1, 2].map(|a| placement.origin[a] + grid.dims[a]);
        let mut levels = vec![leaves];
        for l in (0..depth).rev() {
            let shift = depth - l;
            let lo = sv.level_origin(l);
            let clo = sv.level_origin(l + 1);
            let dims = [0, 1, 2].map(|a| {
                let hi = ((end[a] - 1) >> shift) + 1;
                hi.min(full_dims[l][a]) - lo[a]
            });
            let cfull = full_dims[l + 1];
            let child = levels.last().expect("the leaves");
            let owns = |p: [usize; 3]| sv.owns(l, p);
            let parent = Level::from_bricks(dims, |first, out| {
                for i in first[0]..(first[0] + super::BRICK).min(dims[0]) {
                    for j in first[1]..(first[1] + super::BRICK).min(dims[1]) {
                        for k in first[2]..(first[2] + super::BRICK).min(dims[2]) {
                            let p = [lo[0] + i, lo[1] + j, lo[2] + k];
                            out[super::brick_local(i, j, k)] = if owns(p) {
                                let mut kids = [Cell::default(); 8];
                                let mut upper = [false; 3];
                                for (b, kid) in kids.iter_mut().enumerate() {
                                    let c = [0, 1, 2].map(|a| 2 * p[a] + (b >> (2 - a) & 1));
                                    if (0..3).any(|a| c[a] >= cfull[a]) {
                                        continue; // padding
                                    }
                                    for (u, o) in upper.iter_mut().zip(octant(b)) {
                                        *u |= o == 1;
                                    }
                                    *kid = *child
                                        .get(c[0] - clo[0], c[1] - clo[1], c[2] - clo[2])
                                        .expect("an owned cell's children lie in the piece");
                                }
                                combine8(&kids, upper)
                            } else {
                                UNKNOWN
                            };
                        }
                    }
                }
            });
            levels.push(parent);
        }
        levels.reverse();
        sv.levels = levels;
        sv.piece_max_alpha();
        sv
    }

    /// The max-alpha summaries of a piece's coarse levels, as
    /// [`SampleVolume::update_max_alpha`] keeps them (none for the leaves and the level
    /// above them), 255 for straddling cells not yet known.
    fn piece_max_alpha(&mut self) {
        let depth = self.depth;
        for l in (0..depth).rev() {
            let lo = self.level_origin(l);
            let clo = self.level_origin(l + 1);
            let cfull = Self::level_dims(self.placement.full.dims).1[l + 1];
            let (coarse, fine) = self.levels.split_at_mut(l + 1);
            let child = &fine[0];
            let child_is_leaf = l + 1 == depth;
            let parent = &mut coarse[l];
            let mut out = vec![0u8; parent.cells.len()];
            let dims = parent.dims;
            for i in 0..dims[0] {
                for j in 0..dims[1] {
                    for k in 0..dims[2] {
                        let n = parent.index(i, j, k);
                        let p = [lo[0] + i, lo[1] + j, lo[2] + k];
                        if parent.cells[n] == UNKNOWN {
                            out[n] = 255;
                            continue;
                        }
                        let mut m = 0u8;
                        for b in 0..8 {
                            let c = [0, 1, 2].map(|a| 2 * p[a] + (b >> (2 - a) & 1));
                            if (0..3).any(|a| c[a] >= cfull[a]) {
                                continue;
                            }
                            let Some(ci) = (0..3)
                                .map(|a| c[a].checked_sub(clo[a]))
                                .collect::<Option<Vec<_>>>()
                            else {
                                continue;
                            };
                            if let Some(cell) = child.get(ci[0], ci[1], ci[2]) {
                                let v = if child_is_leaf {
                                    cell.rgba.a()
                                } else {
                                    child.max_alpha[child.index(ci[0], ci[1], ci[2])]
                                };
                                m = m.max(v);
                            }
                        }
                        out[n] = m;
                    }
                }
            }
            parent.max_alpha = out;
            if l + 2 == depth {
                fine[0].max_alpha = Vec::new();
            }
        }
    }

    /// Whether this is a piece whose straddling cells have not been installed (its walk
    /// descends them; see the module docs). Always false for a whole volume.
    pub fn straddling_pending(&self) -> bool {
        !self.placement.is_whole(self.grid.dims) && !self.straddling_known
    }

    /// The largest leaf alpha below local cell `c` of level `l` (its alpha for a leaf).
    fn max_below(&self, l: usize, c: [usize; 3]) -> u8 {
        let lv = &self.levels[l];
        let n = lv.index(c[0], c[1], c[2]);
        if l == self.depth {
            return lv.cells[n].rgba.a();
        }
        if let Some(m) = lv.max_alpha() {
            return m[n];
        }
        // The level above the leaves keeps no summary: its leaves' alphas.
        let leaves = &self.levels[l + 1];
        let mut m = 0;
        for b in 0..8 {
            let q = [0, 1, 2].map(|a| 2 * (c[a] + self.level_origin(l)[a]) + (b >> (2 - a) & 1));
            let lo = self.level_origin(l + 1);
            if (0..3).all(|a| q[a] >= lo[a]) {
                if let Some(cell) = leaves.get(q[0] - lo[0], q[1] - lo[1], q[2] - lo[2]) {
                    m = m.max(cell.rgba.a());
                }
            }
        }
        m
    }

    /// Calls `f(local index)` once for each cell of level `l` within two cells of the
    /// window's faces (where every straddling cell and every cell with a straddling parent
    /// lies).
    fn for_each_edge_cell(&self, l: usize, mut f: impl FnMut([usize; 3])) {
        let d = self.levels[l].dims;
        let edge = |i: usize, n: usize| i < 2 || i + 2 >= n;
        for i in 0..d[0] {
            for j in 0..d[1] {
                if edge(i, d[0]) || edge(j, d[1]) {
                    for k in 0..d[2] {
                        f([i, j, k]);
                    }
                } else {
                    let mut ks: Vec<usize> = (0..d[2].min(2)).collect();
                    ks.extend((d[2].saturating_sub(2)).max(2)..d[2]);
                    for k in ks {
                        f([i, j, k]);
                    }
                }
            }
        }
    }

    /// This piece's border: its own cells (levels 2 to L) whose parent straddles. Empty
    /// for a whole volume.
    pub fn border(&self) -> Border {
        let mut cells = Vec::new();
        if !self.placement.is_whole(self.grid.dims) {
            for l in 2..=self.depth {
                let lo = self.level_origin(l);
                self.for_each_edge_cell(l, |c| {
                    let p = [0, 1, 2].map(|a| lo[a] + c[a]);
                    if self.owns(l, p) && !self.owns(l - 1, p.map(|x| x >> 1)) {
                        let lv = &self.levels[l];
                        cells.push(LatticeCell {
                            level: l as u8,
                            idx: p.map(|x| x as u32),
                            cell: lv.cells[lv.index(c[0], c[1], c[2])],
                            max_alpha: self.max_below(l, c),
                        });
                    }
                });
            }
        }
        let mut coarse = Vec::new();
        if !self.placement.is_whole(self.grid.dims) {
            for l in 1..=coarse_levels(self.depth).min(self.depth) {
                let lo = self.level_origin(l);
                let lv = &self.levels[l];
                let d = lv.dims();
                for i in 0..d[0] {
                    for j in 0..d[1] {
                        for k in 0..d[2] {
                            let p = [lo[0] + i, lo[1] + j, lo[2] + k];
                            if self.owns(l, p) {
                                coarse.push(LatticeCell {
                                    level: l as u8,
                                    idx: p.map(|x| x as u32),
                                    cell: lv.cells[lv.index(i, j, k)],
                                    max_alpha: self.max_below(l, [i, j, k]),
                                });
                            }
                        }
                    }
                }
            }
        }
        Border {
            full_dims: self.placement.full.dims,
            cells,
            coarse,
        }
    }

    /// Sets this piece's straddling cells (and their max-alpha summaries) from `s`; returns
    /// how many were set. Cells `s` lacks stay unknown. Marks the straddling cells known
    /// when none was lacking.
    pub fn install_straddling(&mut self, s: &Straddling) -> usize {
        if self.placement.is_whole(self.grid.dims) || s.full_dims != self.placement.full.dims {
            return 0;
        }
        let map: HashMap<(u8, [u32; 3]), &LatticeCell> =
            s.cells.iter().map(|c| ((c.level, c.idx), c)).collect();
        let (mut set, mut missing) = (0, 0);
        for l in 1..self.depth {
            let lo = self.level_origin(l);
            let mut todo = Vec::new();
            self.for_each_edge_cell(l, |c| {
                let p = [0, 1, 2].map(|a| lo[a] + c[a]);
                if !self.owns(l, p) {
                    todo.push((c, p));
                }
            });
            let lv = &mut self.levels[l];
            for (c, p) in todo {
                let Some(found) = map.get(&(l as u8, p.map(|x| x as u32))) else {
                    missing += 1;
                    continue;
                };
                *lv.cell_mut(c[0], c[1], c[2]) = found.cell;
                if lv.max_alpha.len() == lv.cells.len() {
                    let n = lv.index(c[0], c[1], c[2]);
                    lv.max_alpha[n] = found.max_alpha;
                }
                set += 1;
            }
        }
        self.straddling_known = missing == 0;
        self.coarse = s.coarse.clone();
        set
    }

    /// Computes and installs the straddling cells of `pieces`, all the pieces of one split
    /// volume, in process (what the renderer tree does with messages).
    pub fn share_straddling(pieces: &mut [SampleVolume]) -> Result<(), LatticeError> {
        let borders: Vec<Border> = pieces.iter().map(SampleVolume::border).collect();
        let s = Straddling::resolve(&borders)?;
        for p in pieces {
            p.install_straddling(&s);
        }
        Ok(())
    }
}

/// How a straddling cell reads before it is known: never accepted (error 255), never
/// skipped as empty (alpha plus error at least any Opacity Minimum).
const UNKNOWN: Cell = Cell {
    rgba: crate::color::Rgba8([0; 4]),
    grad: [0; 3],
    err: 255,
};

impl Straddling {
    /// Every straddling cell above `borders`, the borders of all pieces of one split volume
    /// (module docs). Errors when the borders disagree on the volume or one is missing.
    pub fn resolve(borders: &[Border]) -> Result<Self, LatticeError> {
        let Some(first) = borders.first() else {
            return Ok(Straddling::default());
        };
        let full_dims = first.full_dims;
        if borders.iter().any(|b| b.full_dims != full_dims) {
            return Err(LatticeError::MixedVolumes);
        }
        let (depth, dims) = SampleVolume::level_dims(full_dims);
        let mut known: HashMap<(u8, [u32; 3]), (Cell, u8)> = HashMap::new();
        for b in borders {
            for c in &b.cells {
                known.insert((c.level, c.idx), (c.cell, c.max_alpha));
            }
        }
        let mut out = Vec::new();
        for l in (1..depth).rev() {
            let mut parents: Vec<[u32; 3]> = known
                .keys()
                .filter(|(cl, _)| *cl as usize == l + 1)
                .map(|(_, i)| i.map(|x| x >> 1))
                .collect();
            parents.sort_unstable();
            parents.dedup();
            let cfull = dims[l + 1];
            for p in parents {
                if known.contains_key(&(l as u8, p)) {
                    continue;
                }
                let mut kids = [Cell::default(); 8];
                let mut upper = [false; 3];
                let mut max_alpha = 0u8;
                for (b, kid) in kids.iter_mut().enumerate() {
                    let c = [0, 1, 2].map(|a| 2 * p[a] + (b as u32 >> (2 - a) & 1));
                    if (0..3).any(|a| c[a] as usize >= cfull[a]) {
                        continue;
                    }
                    for (u, o) in upper.iter_mut().zip(octant(b)) {
                        *u |= o == 1;
                    }
                    let Some(&(cell, m)) = known.get(&((l + 1) as u8, c)) else {
                        return Err(LatticeError::MissingChild {
                            level: l,
                            idx: p,
                            child: c,
                        });
                    };
                    *kid = cell;
                    max_alpha = max_alpha.max(m);
                }
                let cell = combine8(&kids, upper);
                known.insert((l as u8, p), (cell, max_alpha));
                out.push(LatticeCell {
                    level: l as u8,
                    idx: p,
                    cell,
                    max_alpha,
                });
            }
        }
        out.sort_unstable_by_key(|c| (c.level, c.idx));
        let coarse = CoarseSummary::from_cells(
            depth,
            full_dims,
            borders.iter().flat_map(|b| &b.coarse).chain(&out),
        )
        .map(std::sync::Arc::new);
        Ok(Straddling {
            full_dims,
            cells: out,
            coarse,
        })
    }
}
