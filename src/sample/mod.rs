//! The sample volume: the transfer function applied to every voxel, with the oct-pyramid
//! of averaged cells the ray caster walks (semantics §4).
//!
//! Levels are numbered as in the original: level `L = ⌈log₂ max(nx, ny, nz)⌉` holds the
//! leaves (one cell per voxel), level `ℓ < L` has `⌈w_{ℓ+1}/2⌉` cells per axis, level 0
//! is the single root cell. Cell `(i, j, k)` of level ℓ covers voxels
//! `[i·2^{L−ℓ}, (i+1)·2^{L−ℓ})` per axis; its children are `(2i+a, 2j+b, 2k+c)` where
//! those exist.
//!
//! [`SampleVolume::build`] fills a new pyramid from a transfer function and its data
//! volumes; [`SampleVolume::regenerate`] refills an existing one in place. Both run in
//! parallel (rayon) and give identical cells whatever the thread count.

use crate::color::Rgba8;
use crate::grid::Grid;

mod build;
mod leaf;
mod piece;
pub use build::{gradient_scale, SampleError};
pub use piece::{Halo, Placement};

/// One cell of the oct-pyramid: 8 bytes.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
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

/// One level of the pyramid: a dense grid of cells, x slowest, z fastest.
///
/// Equality compares `dims` and `cells` only (the max-alpha summary is derived from them).
#[derive(Clone, Debug)]
pub struct Level {
    /// Cells per axis.
    pub dims: [usize; 3],
    /// `dims[0]·dims[1]·dims[2]` cells, index `(i*dims[1] + j)*dims[2] + k`.
    pub cells: Vec<Cell>,
    /// Per cell (same index), the largest alpha byte of the leaves below it: filled by
    /// [`SampleVolume::update_max_alpha`] (called by build and regenerate) for the coarse
    /// levels; empty for the leaves and for levels filled by hand.
    max_alpha: Vec<u8>,
}

impl PartialEq for Level {
    fn eq(&self, other: &Self) -> bool {
        self.dims == other.dims && self.cells == other.cells
    }
}

impl Eq for Level {}

impl Level {
    /// A level of `dims` default (all-zero) cells.
    ///
    /// The memory comes zeroed from the allocator (`calloc`-style), so a large level costs
    /// no up-front pass over its pages; they are first touched by whoever fills them.
    pub fn new(dims: [usize; 3]) -> Self {
        Level {
            dims,
            cells: zeroed_cells(dims[0] * dims[1] * dims[2]),
            max_alpha: Vec::new(),
        }
    }
    /// Drops the max-alpha summary (for tests of the paths without it).
    #[cfg(test)]
    pub(crate) fn clear_max_alpha(&mut self) {
        self.max_alpha = Vec::new();
    }
    /// Per cell, the largest alpha byte of the leaves below it (the ray caster's exact
    /// empty-space skip), or `None` when it has not been computed for this level (the
    /// leaves, or a level filled by hand without [`SampleVolume::update_max_alpha`]).
    ///
    /// It is only as current as the last build, regenerate or `update_max_alpha`: after
    /// editing `cells` of any level by hand, call `update_max_alpha` again.
    #[inline]
    pub fn max_alpha(&self) -> Option<&[u8]> {
        (self.max_alpha.len() == self.cells.len()).then_some(&self.max_alpha[..])
    }
    /// Linear index of cell `(i, j, k)`.
    #[inline]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        (i * self.dims[1] + j) * self.dims[2] + k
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
}

/// `n` default cells from zeroed memory.
fn zeroed_cells(n: usize) -> Vec<Cell> {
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

    /// Bytes held by the pyramid: the cells of all levels plus the max-alpha summaries.
    pub fn cell_bytes(&self) -> usize {
        self.levels
            .iter()
            .map(|l| l.cells.len() * std::mem::size_of::<Cell>() + l.max_alpha.len())
            .sum()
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
        use crate::tfun::{EvalRegion, Table, TransferFunction};
        let mut spec = DemoSpec::cube(dims[0], Kind::Mixed);
        spec.dims = dims;
        let vol = crate::demo::volume(&spec, crate::grid::BBox::UNIT).unwrap();
        let mut t = Table::new(0);
        for (v, e) in t.entries.iter_mut().enumerate() {
            let x = v as u8;
            *e = if v < 90 {
                Rgba8::CLEAR
            } else {
                Rgba8::new(x, 255 - x, 90, x / 5)
            };
        }
        let tf = TransferFunction::Table(t);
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
