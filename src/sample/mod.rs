//! The sample volume: the transfer function applied to every voxel, with the oct-pyramid
//! of averaged cells the ray caster walks (semantics §4).
//!
//! Levels are numbered as in the original: level `L = ⌈log₂ max(nx, ny, nz)⌉` holds the
//! leaves (one cell per voxel), level `ℓ < L` has `⌈w_{ℓ+1}/2⌉` cells per axis, level 0
//! is the single root cell. Cell `(i, j, k)` of level ℓ covers voxels
//! `[i·2^{L−ℓ}, (i+1)·2^{L−ℓ})` per axis; its children are `(2i+a, 2j+b, 2k+c)` where
//! those exist.
//!
//! Each level is stored in bricks of 8×8×8 cells ([`Level`]); bricks whose cells are all
//! zero (empty space: transparent, no gradient, no error) share one stored zero brick, so
//! a pyramid costs 8 bytes per cell of the bricks that hold something, plus 4 bytes per
//! brick for the table. A dense volume costs about what the original's dense pyramid did
//! (9.2 bytes per voxel); a volume that is mostly transparent under its transfer function
//! costs far less (about 1 byte per voxel for the demo volume's tubes under the bench
//! table).
//!
//! [`SampleVolume::build`] makes a new pyramid from a transfer function and its data
//! volumes, the leaves a slab of x-planes at a time (no full-size scratch array);
//! [`SampleVolume::regenerate`] replaces an existing one. Both run in parallel (rayon) and
//! give identical cells whatever the thread count.

use crate::color::Rgba8;
use crate::grid::Grid;

mod build;
mod lattice;
mod leaf;
mod piece;
pub use build::{gradient_scale, SampleError};
pub use lattice::{coarse_levels, Border, CoarseSummary, LatticeCell, LatticeError, Straddling};
pub use piece::{Halo, Placement};

/// One cell of the oct-pyramid: 8 bytes.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[repr(C, align(8))]
pub struct Cell {
    /// Straight (not premultiplied) colour and opacity.
    pub rgba: Rgba8,
    /// Opacity gradient `(x, y, z)` in integer units (points into denser material).
    pub grad: [i8; 3],
    /// Colour-accuracy measure: how far (per channel, in byte levels) voxels under this
    /// cell may differ from its colour (semantics §4.5).
    pub err: u8,
}

/// Edge of a brick, in cells, as a shift: bricks are `8×8×8` cells.
pub const BRICK_SHIFT: usize = 3;
/// Edge of a brick, in cells.
pub const BRICK: usize = 1 << BRICK_SHIFT;
/// Cells per brick (`8³ = 512`: 4 KiB, one page).
pub const BRICK_CELLS: usize = BRICK * BRICK * BRICK;

/// The cells of one brick; cell `(i, j, k)` of the brick (each `0..8`) is at
/// [`brick_local`]`(i, j, k)`.
pub type BrickCells = [Cell; BRICK_CELLS];

/// Index within a brick of the cell whose level indices are `(i, j, k)` (only their low
/// three bits count): `((i mod 8)·8 + j mod 8)·8 + k mod 8`.
#[inline(always)]
pub fn brick_local(i: usize, j: usize, k: usize) -> usize {
    const M: usize = BRICK - 1;
    ((i & M) << (2 * BRICK_SHIFT)) | ((j & M) << BRICK_SHIFT) | (k & M)
}

/// One level of the pyramid: a grid of cells stored in bricks of `8×8×8`
/// ([`BRICK_CELLS`] cells, 4 KiB) that hold a cube of neighbouring cells each, so a ray
/// crossing a level in any direction stays within few pages.
///
/// Cell `(i, j, k)` lies in brick `(i >> 3, j >> 3, k >> 3)`; a table gives each brick its
/// *slot* in the cell store, and the cell sits at `slot·512 + `[`brick_local`]`(i, j, k)`
/// ([`Level::index`]). A level made by [`Level::new`] stores every brick; the levels of a
/// built pyramid ([`Level::from_bricks`]) store one shared all-zero brick, after the
/// others, and point every brick whose cells are all zero (transparent, no gradient, no
/// error: empty space) at it. That costs nothing in accuracy: such a brick reads exactly
/// as a stored one would. Cells of a partial brick beyond `dims` (padding) are zero.
///
/// Invariants the ray caster's unchecked reads rely on (the fields are private for them):
/// the table has one entry per brick, every entry is below the number of stored bricks,
/// and the max-alpha summary is empty or has one byte per stored cell.
///
/// Equality compares `dims` and the cells (not how they are stored, nor the summary).
#[derive(Clone, Debug)]
pub struct Level {
    /// Cells per axis.
    dims: [usize; 3],
    /// Bricks per axis: `⌈dims / 8⌉`.
    bricks: [usize; 3],
    /// Per brick (x slowest, z fastest), its slot in `cells`.
    table: Vec<u32>,
    /// The stored bricks, 512 cells each, one after another.
    cells: Vec<Cell>,
    /// The slot of the all-zero brick shared by every empty brick, if any (a brick
    /// there is given a slot of its own before a cell of it is written).
    zero_slot: Option<u32>,
    /// Per stored cell (same index as `cells`), the largest alpha byte of the leaves below
    /// it: filled by [`SampleVolume::update_max_alpha`] (called by build and regenerate)
    /// for the coarse levels; empty for the leaves and for levels filled by hand.
    max_alpha: Vec<u8>,
}

impl PartialEq for Level {
    fn eq(&self, other: &Self) -> bool {
        self.dims == other.dims
            && (0..self.table.len()).all(|b| self.brick_cells(b) == other.brick_cells(b))
    }
}

impl Eq for Level {}

impl Level {
    /// A level of `dims` zero cells (`Cell::default()`), every brick stored: for filling by
    /// hand through [`Level::get_mut`].
    ///
    /// The memory comes zeroed from the allocator (`calloc`-style), so a large level costs
    /// no up-front pass over its pages; they are first touched by whoever fills them.
    pub fn new(dims: [usize; 3]) -> Self {
        let bricks = dims.map(|d| d.div_ceil(BRICK));
        let n = bricks.iter().product::<usize>();
        Level {
            dims,
            bricks,
            table: (0..n as u32).collect(),
            cells: zeroed_cells(n * BRICK_CELLS),
            zero_slot: None,
            max_alpha: Vec::new(),
        }
    }

    /// A level of `dims` cells computed brick by brick, in parallel: `fill(first, out)`
    /// writes the cells of the brick whose first cell is `first` (level indices, multiples
    /// of 8) into `out`, zeroed beforehand, at [`brick_local`] positions; it need not write
    /// the padding beyond `dims` (it is zeroed afterwards). Bricks that come out all zero
    /// are not stored. The result does not depend on the number of threads.
    pub fn from_bricks<F>(dims: [usize; 3], fill: F) -> Self
    where
        F: Fn([usize; 3], &mut BrickCells) + Sync,
    {
        Self::from_bricks_skipping(dims, fill, |_| false)
    }

    /// [`Level::from_bricks`], not calling `fill` for the bricks `known_empty(first)` says
    /// `fill` would leave all zero.
    pub(crate) fn from_bricks_skipping<F, E>(dims: [usize; 3], fill: F, known_empty: E) -> Self
    where
        F: Fn([usize; 3], &mut BrickCells) + Sync,
        E: Fn([usize; 3]) -> bool + Sync,
    {
        let mut b = LevelBuilder::new(dims);
        while !b.is_complete() {
            b.push_slab(&fill, &known_empty);
        }
        b.finish()
    }

    /// Cells per axis.
    #[inline]
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Bricks per axis (`⌈dims / 8⌉`).
    #[inline]
    pub fn bricks(&self) -> [usize; 3] {
        self.bricks
    }

    /// Per brick (x slowest, z fastest), its slot in [`Level::cells`]: the brick's cells
    /// are `cells[slot·512 ..][..512]`.
    #[inline]
    pub fn table(&self) -> &[u32] {
        &self.table
    }

    /// The stored cells, brick after brick (see [`Level::index`]).
    #[inline]
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// Bricks stored (the shared zero brick included).
    pub fn stored_bricks(&self) -> usize {
        self.cells.len() / BRICK_CELLS
    }

    /// The 512 cells of brick number `b` (x slowest, z fastest).
    #[inline]
    fn brick_cells(&self, b: usize) -> &BrickCells {
        let s = self.table[b] as usize * BRICK_CELLS;
        self.cells[s..s + BRICK_CELLS]
            .try_into()
            .expect("brick-sized")
    }

    /// Per stored cell, the largest alpha byte of the leaves below it (the ray caster's
    /// exact empty-space skip), or `None` when it has not been computed for this level (the
    /// leaves, or a level filled by hand without [`SampleVolume::update_max_alpha`]).
    ///
    /// It is only as current as the last build, regenerate or `update_max_alpha`: after
    /// editing cells of any level by hand, call `update_max_alpha` again.
    #[inline]
    pub fn max_alpha(&self) -> Option<&[u8]> {
        (self.max_alpha.len() == self.cells.len()).then_some(&self.max_alpha[..])
    }

    /// Drops the max-alpha summary (for tests of the paths without it).
    #[cfg(test)]
    pub(crate) fn clear_max_alpha(&mut self) {
        self.max_alpha = Vec::new();
    }

    /// Index in [`Level::cells`] (and [`Level::max_alpha`]) of cell `(i, j, k)`, which
    /// must lie inside the level.
    #[inline]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        debug_assert!(i < self.dims[0] && j < self.dims[1] && k < self.dims[2]);
        let b = ((i >> BRICK_SHIFT) * self.bricks[1] + (j >> BRICK_SHIFT)) * self.bricks[2]
            + (k >> BRICK_SHIFT);
        self.table[b] as usize * BRICK_CELLS + brick_local(i, j, k)
    }

    /// The cell `(i, j, k)`, or `None` outside the level (in the padding).
    #[inline]
    pub fn get(&self, i: usize, j: usize, k: usize) -> Option<&Cell> {
        if i < self.dims[0] && j < self.dims[1] && k < self.dims[2] {
            Some(&self.cells[self.index(i, j, k)])
        } else {
            None
        }
    }

    /// Every cell with its indices `(i, j, k)`, x slowest, z fastest.
    pub fn iter(&self) -> impl Iterator<Item = ([usize; 3], &Cell)> + '_ {
        let [nx, ny, nz] = self.dims;
        (0..nx).flat_map(move |i| {
            (0..ny).flat_map(move |j| {
                (0..nz).map(move |k| ([i, j, k], &self.cells[self.index(i, j, k)]))
            })
        })
    }

    /// The cell `(i, j, k)` for writing, or `None` outside the level. A brick that shared
    /// the zero brick gets a slot of its own first. Drops the max-alpha summary (call
    /// [`SampleVolume::update_max_alpha`] after editing).
    pub fn get_mut(&mut self, i: usize, j: usize, k: usize) -> Option<&mut Cell> {
        if !(i < self.dims[0] && j < self.dims[1] && k < self.dims[2]) {
            return None;
        }
        self.max_alpha = Vec::new();
        let b = ((i >> BRICK_SHIFT) * self.bricks[1] + (j >> BRICK_SHIFT)) * self.bricks[2]
            + (k >> BRICK_SHIFT);
        self.unshare(b);
        let n = self.index(i, j, k);
        Some(&mut self.cells[n])
    }

    /// The cell `(i, j, k)` (inside the level) for an edit that keeps the max-alpha
    /// summary valid (one that changes no alpha byte).
    fn cell_mut(&mut self, i: usize, j: usize, k: usize) -> &mut Cell {
        let b = ((i >> BRICK_SHIFT) * self.bricks[1] + (j >> BRICK_SHIFT)) * self.bricks[2]
            + (k >> BRICK_SHIFT);
        self.unshare(b);
        let n = self.index(i, j, k);
        &mut self.cells[n]
    }

    /// Gives brick `b` a slot of its own (zero cells, zero summary) if it shares the zero
    /// brick.
    fn unshare(&mut self, b: usize) {
        if self.zero_slot == Some(self.table[b]) {
            let synced = self.max_alpha.len() == self.cells.len();
            self.table[b] = (self.cells.len() / BRICK_CELLS) as u32;
            self.cells
                .resize(self.cells.len() + BRICK_CELLS, Cell::default());
            if synced {
                self.max_alpha.resize(self.cells.len(), 0);
            }
        }
    }

    /// Bytes held: the stored cells, the brick table and the max-alpha summary.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(&self.cells[..])
            + std::mem::size_of_val(&self.table[..])
            + self.max_alpha.len()
    }
}

/// Copies into `out` the cells of the brick whose first cell is `first` from dense cells
/// `dense` (x slowest, z fastest) of a level of `dims` cells, holding its x-planes from
/// plane `first_plane` on.
pub(crate) fn copy_dense_brick(
    dense: &[Cell],
    first_plane: usize,
    dims: [usize; 3],
    first: [usize; 3],
    out: &mut BrickCells,
) {
    let [_, ny, nz] = dims;
    let k1 = (first[2] + BRICK).min(nz);
    for i in first[0]..(first[0] + BRICK).min(dims[0]) {
        for j in first[1]..(first[1] + BRICK).min(ny) {
            let row = &dense[((i - first_plane) * ny + j) * nz + first[2]..][..k1 - first[2]];
            let at = brick_local(i, j, first[2]);
            out[at..at + row.len()].copy_from_slice(row);
        }
    }
}

/// Builds a [`Level`] one x-slab of bricks (eight x-planes of cells) at a time, in order,
/// storing only the bricks that are not all zero. Each slab's bricks are computed in
/// parallel; the result does not depend on the number of threads.
pub(crate) struct LevelBuilder {
    dims: [usize; 3],
    bricks: [usize; 3],
    /// Per brick pushed so far, its slot, or [`EMPTY`] for an all-zero brick.
    table: Vec<u32>,
    cells: Vec<Cell>,
    /// One slab of bricks being computed, and which of them came out all zero.
    slab: Vec<Cell>,
    empty: Vec<bool>,
    /// The next slab to push.
    next: usize,
}

impl LevelBuilder {
    /// A builder of a level of `dims` cells.
    pub(crate) fn new(dims: [usize; 3]) -> Self {
        let bricks = dims.map(|d| d.div_ceil(BRICK));
        let per_slab = bricks[1] * bricks[2];
        LevelBuilder {
            dims,
            bricks,
            table: vec![EMPTY; bricks.iter().product::<usize>()],
            cells: Vec::new(),
            slab: zeroed_cells(per_slab * BRICK_CELLS),
            empty: vec![false; per_slab],
            next: 0,
        }
    }

    /// The first x-plane of cells of the next slab.
    pub(crate) fn next_plane(&self) -> usize {
        self.next * BRICK
    }

    /// Whether every slab has been pushed.
    pub(crate) fn is_complete(&self) -> bool {
        self.next >= self.bricks[0]
    }

    /// Computes and stores the next slab: `fill(first, out)` as for [`Level::from_bricks`],
    /// except for the bricks `known_empty(first)` says are all zero (it must only say so
    /// of bricks that `fill` would leave all zero: the result is the same, found faster).
    pub(crate) fn push_slab<F, E>(&mut self, fill: F, known_empty: E)
    where
        F: Fn([usize; 3], &mut BrickCells) + Sync,
        E: Fn([usize; 3]) -> bool + Sync,
    {
        use rayon::prelude::*;
        assert!(
            !self.is_complete(),
            "every slab of the level is already built"
        );
        let (bx, bz, dims) = (self.next, self.bricks[2], self.dims);
        self.slab
            .par_chunks_mut(BRICK_CELLS)
            .zip(self.empty.par_iter_mut())
            .enumerate()
            .for_each(|(n, (out, empty))| {
                let out: &mut BrickCells = out.try_into().expect("brick-sized chunk");
                let first = [bx, n / bz, n % bz].map(|b| b * BRICK);
                if known_empty(first) {
                    *empty = true;
                    return;
                }
                out.fill(Cell::default());
                fill(first, out);
                zero_padding(out, first, dims);
                *empty = out.iter().all(|c| *c == Cell::default());
            });
        let stored = self.empty.iter().filter(|e| !**e).count();
        self.cells.reserve(stored * BRICK_CELLS);
        let per_slab = self.empty.len();
        for (n, out) in self.slab.chunks_exact(BRICK_CELLS).enumerate() {
            if !self.empty[n] {
                self.table[bx * per_slab + n] = (self.cells.len() / BRICK_CELLS) as u32;
                self.cells.extend_from_slice(out);
            }
        }
        self.next += 1;
    }

    /// The level, once every slab is pushed: the shared zero brick is stored last, if any
    /// brick needs it.
    pub(crate) fn finish(self) -> Level {
        assert!(self.is_complete(), "slabs of the level are missing");
        let (mut table, mut cells) = (self.table, self.cells);
        let mut zero_slot = None;
        if table.contains(&EMPTY) {
            let slot = (cells.len() / BRICK_CELLS) as u32;
            cells.resize(cells.len() + BRICK_CELLS, Cell::default());
            for t in table.iter_mut().filter(|t| **t == EMPTY) {
                *t = slot;
            }
            zero_slot = Some(slot);
        }
        cells.shrink_to_fit();
        advise_huge_pages(&cells);
        Level {
            dims: self.dims,
            bricks: self.bricks,
            table,
            cells,
            zero_slot,
            max_alpha: Vec::new(),
        }
    }
}

/// A brick table entry of [`LevelBuilder`]: an all-zero brick, not stored.
const EMPTY: u32 = u32::MAX;

/// Zeroes the cells of brick `out` (first cell `first`) that lie beyond `dims`.
fn zero_padding(out: &mut BrickCells, first: [usize; 3], dims: [usize; 3]) {
    let n = [0, 1, 2].map(|a| dims[a].saturating_sub(first[a]).min(BRICK));
    if n == [BRICK; 3] {
        return;
    }
    for i in 0..BRICK {
        for j in 0..BRICK {
            for k in 0..BRICK {
                if i >= n[0] || j >= n[1] || k >= n[2] {
                    out[brick_local(i, j, k)] = Cell::default();
                }
            }
        }
    }
}

/// `n` default cells from zeroed memory.
pub(crate) fn zeroed_cells(n: usize) -> Vec<Cell> {
    // `vec![0u64; n]` is allocated zeroed; `u64` and `Cell` have the same size (8) and
    // alignment (8), checked below at compile time.
    const _: () = assert!(
        std::mem::size_of::<Cell>() == std::mem::size_of::<u64>()
            && std::mem::align_of::<Cell>() == std::mem::align_of::<u64>()
    );
    let mut raw = std::mem::ManuallyDrop::new(vec![0u64; n]);
    let (ptr, len, cap) = (raw.as_mut_ptr(), raw.len(), raw.capacity());
    // SAFETY: the allocation came from a `Vec<u64>` with an identical layout per element,
    // so `Vec<Cell>` may own and free it; every field of `Cell` is a byte or byte array,
    // for which all-zero bits are a valid value (the same as `Cell::default()`).
    let cells = unsafe { Vec::from_raw_parts(ptr.cast::<Cell>(), len, cap) };
    advise_huge_pages(&cells);
    cells
}

/// Asks the kernel to back the 2 MiB-aligned interior of a large cell array with
/// transparent huge pages (Linux, where THP is in `madvise` mode). The ray caster reaches
/// a leaf level of hundreds of MiB in an order that touches a new 4 KiB page on nearly
/// every cell (neighbouring image columns are a whole `x` slab apart), so with small pages
/// most cell loads also miss the TLB. A hint only: the contents and the byte count are
/// unchanged, and nothing happens on other systems or when the kernel declines.
fn advise_huge_pages(cells: &[Cell]) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let bytes = std::mem::size_of_val(cells);
        if bytes < 2 * HUGE {
            return;
        }
        let start = cells.as_ptr() as usize;
        let lo = start.next_multiple_of(HUGE);
        let hi = (start + bytes) / HUGE * HUGE;
        if hi > lo {
            // SAFETY: `[lo, hi)` lies inside the allocation that `cells` owns; MADV_HUGEPAGE
            // only changes how the kernel backs those pages, never their contents.
            unsafe {
                libc::madvise(lo as *mut libc::c_void, hi - lo, libc::MADV_HUGEPAGE);
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = cells;
}

/// The transfer function's colours on a grid, with the full oct-pyramid above them.
///
/// A sample volume covers either a whole data volume or, in a split renderer, one brick of
/// it ([`SampleVolume::build_piece`]); [`SampleVolume::placement`] says which.
#[derive(Clone, Debug, PartialEq)]
pub struct SampleVolume {
    /// The voxel grid of the leaves (dims and world box).
    pub grid: Grid,
    /// `L`: the number of levels below the root.
    pub depth: usize,
    /// `levels[ℓ]` for `ℓ = 0 (root) ..= L (leaves)`.
    pub levels: Vec<Level>,
    /// Where the leaves sit in the full volume (the whole of it unless this is a piece).
    pub placement: Placement,
    /// A piece's ghost leaves one voxel around it (trilinear corners at split faces).
    pub halo: Option<Halo>,
    /// For a piece: whether its straddling cells have been installed
    /// ([`SampleVolume::install_straddling`]); unused for a whole volume.
    straddling_known: bool,
    /// For a piece: the whole volume's coarse cells as the walk's empty-space test reads
    /// them, installed with the straddling cells ([`CoarseSummary`]); `None` for a whole
    /// volume or until installed.
    pub coarse: Option<std::sync::Arc<CoarseSummary>>,
}

impl SampleVolume {
    /// A whole-volume sample volume from hand-filled levels (`levels[0]` the root, the last
    /// the leaves, with the widths of [`SampleVolume::level_dims`] for `grid.dims`). Call
    /// [`SampleVolume::update_max_alpha`] afterwards for the walker's empty-space skip.
    pub fn from_levels(grid: Grid, levels: Vec<Level>) -> Self {
        SampleVolume {
            grid,
            depth: levels.len().saturating_sub(1),
            levels,
            placement: Placement::whole(grid),
            halo: None,
            straddling_known: true,
            coarse: None,
        }
    }

    /// Level widths for a grid of `dims` voxels: `(L, [w_0, …, w_L])`.
    pub fn level_dims(dims: [usize; 3]) -> (usize, Vec<[usize; 3]>) {
        let n = dims.iter().copied().max().unwrap_or(1).max(1);
        let depth = n.next_power_of_two().trailing_zeros() as usize;
        let mut out = vec![dims; depth + 1];
        for l in (0..depth).rev() {
            out[l] = out[l + 1].map(|w| w.div_ceil(2));
        }
        (depth, out)
    }

    /// The leaf level.
    #[inline]
    pub fn leaves(&self) -> &Level {
        &self.levels[self.depth]
    }

    /// Recomputes every coarse level's max-alpha summary ([`Level::max_alpha`]) from the
    /// leaves, bottom-up, in parallel (deterministic). The leaf level keeps none, and
    /// neither does the level just above it once the level above that has been computed:
    /// it would cost 1/8 byte per voxel (pushing the pyramid past the original's 9.2 bytes
    /// per voxel) for a skip the walker mostly gets from `alpha + error` there anyway.
    pub fn update_max_alpha(&mut self) {
        let depth = self.depth.min(self.levels.len().saturating_sub(1));
        if let Some(leaves) = self.levels.get_mut(depth) {
            leaves.max_alpha = Vec::new();
        }
        for l in (0..depth).rev() {
            let (coarse, fine) = self.levels.split_at_mut(l + 1);
            build::coarsen_max_alpha(&fine[0], l + 1 == depth, &mut coarse[l]);
            if l + 2 == depth {
                fine[0].max_alpha = Vec::new();
            }
        }
    }

    /// Bytes held by the pyramid: the stored cells of all levels, their brick tables and
    /// the max-alpha summaries ([`Level::bytes`]).
    pub fn cell_bytes(&self) -> usize {
        self.levels.iter().map(Level::bytes).sum()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn level_widths_round_up() {
        let (l, d) = SampleVolume::level_dims([48, 48, 48]);
        assert_eq!(l, 6);
        assert_eq!(d[6], [48, 48, 48]);
        assert_eq!(d[5], [24, 24, 24]);
        assert_eq!(d[3], [6, 6, 6]);
        assert_eq!(d[2], [3, 3, 3]);
        assert_eq!(d[1], [2, 2, 2]);
        assert_eq!(d[0], [1, 1, 1]);
        let (l, d) = SampleVolume::level_dims([5, 3, 9]);
        assert_eq!(l, 4);
        assert_eq!(d[3], [3, 2, 5]);
        assert_eq!(std::mem::size_of::<Cell>(), 8);
    }

    /// A demo volume (odd dims, so coarse levels have partial children) coloured by a
    /// table with many transparent entries.
    pub(crate) fn sparse_demo(dims: [usize; 3]) -> SampleVolume {
        use crate::demo::{DemoSpec, Kind};
        use crate::tfun::{EvalRegion, TransferFunction};
        let mut spec = DemoSpec::cube(dims[0], Kind::Mixed);
        spec.dims = dims;
        let vol = crate::demo::volume(&spec, crate::grid::BBox::UNIT).unwrap();
        let tf = TransferFunction::Table(crate::demo::ramp_table(90, 90, 5));
        SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims())).unwrap()
    }

    #[test]
    fn max_alpha_is_the_largest_leaf_alpha_below() {
        let sv = sparse_demo([19, 12, 23]);
        let leaves = sv.leaves();
        assert!(leaves.max_alpha().is_none());
        // The level above the leaves keeps no summary (memory); the others do.
        assert!(sv.levels[sv.depth - 1].max_alpha().is_none());
        for l in 0..sv.depth - 1 {
            let lv = &sv.levels[l];
            let max = lv.max_alpha().expect("coarse levels have the summary");
            let s = 1usize << (sv.depth - l);
            for i in 0..lv.dims[0] {
                for j in 0..lv.dims[1] {
                    for k in 0..lv.dims[2] {
                        let mut want = 0u8;
                        for x in i * s..((i + 1) * s).min(leaves.dims[0]) {
                            for y in j * s..((j + 1) * s).min(leaves.dims[1]) {
                                for z in k * s..((k + 1) * s).min(leaves.dims[2]) {
                                    want = want.max(leaves.get(x, y, z).unwrap().rgba.a());
                                }
                            }
                        }
                        assert_eq!(max[lv.index(i, j, k)], want, "level {l} ({i},{j},{k})");
                        assert!(lv.get(i, j, k).unwrap().rgba.a() <= want);
                    }
                }
            }
        }
        // Some coarse cells are empty and some are not, so the test means something.
        let l2 = sv.levels[2].max_alpha().unwrap();
        assert!(l2.contains(&0) && l2.iter().any(|&m| m > 10));
        // A hand edit is followed by `update_max_alpha`; equality ignores the summary.
        let mut copy = sv.clone();
        for l in &mut copy.levels {
            l.clear_max_alpha();
        }
        assert_eq!(copy, sv);
        copy.update_max_alpha();
        for (a, b) in copy.levels.iter().zip(&sv.levels) {
            assert_eq!(a.max_alpha(), b.max_alpha());
        }
    }
}
