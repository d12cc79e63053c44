//! The pyramid as the walker addresses it: per level, tables that turn a cell index into
//! its brick's slot and its place in the brick, so that a cell is found with additions.

use super::MAX_LEVELS;
use crate::sample::{Cell, SampleVolume, BRICK, BRICK_SHIFT};
use std::sync::Arc;

/// One level of the pyramid as the walker sees it.
#[derive(Copy, Clone, Debug)]
pub(crate) struct LevelView<'a> {
    /// Cells per axis.
    pub(super) dims: [i32; 3],
    /// Per axis, a table over the level's indices (owned by the [`Pyramid`]): for index
    /// `i` of axis `a`, its share of the brick number (`(i >> 3)` times the bricks of the
    /// faster axes) in the high 32 bits, and its share of the place within the brick
    /// (`(i & 7)` times the cells of the faster axes) in the low ones. The three sums add
    /// without carries, so a cell's brick and place come from three loads and two adds.
    pub(super) axis: [*const u64; 3],
    /// Per brick, its slot in `cells` ([`crate::sample::Level::table`]).
    pub(super) table: &'a [u32],
    /// The stored cells, 512 per brick.
    pub(super) cells: &'a [Cell],
    /// Per stored cell, the largest leaf alpha below it
    /// ([`crate::sample::Level::max_alpha`]); empty for the leaves or when not computed
    /// (then no cell is known to be empty).
    pub(super) max: &'a [u8],
    /// Cell edge in leaf-voxel units.
    pub(super) size: f32,
}

impl LevelView<'_> {
    /// The sum of the axis table entries of `(i, j, k)`, indices of the level's extended
    /// box (`0 ≤ i < 2^ℓ`, …): [`OUTSIDE`] or more when the cell lies beyond the level's
    /// cells (in the padding), else the cell's brick and place for [`LevelView::slot_of`].
    #[inline(always)]
    pub(super) fn place(&self, i: i32, j: i32, k: i32) -> u64 {
        debug_assert!(i >= 0 && j >= 0 && k >= 0);
        // SAFETY: each axis table has an entry per index of the extended box (`axis_tables`).
        unsafe {
            *self.axis[0].add(i as usize)
                + *self.axis[1].add(j as usize)
                + *self.axis[2].add(k as usize)
        }
    }

    /// The index in `cells` (and the alpha summary) of the cell whose
    /// [`LevelView::place`] is `sum` (below [`OUTSIDE`]): its brick's slot times 512 plus
    /// its place in the brick.
    #[inline(always)]
    pub(super) fn slot_of(&self, sum: u64) -> usize {
        debug_assert!(sum < OUTSIDE);
        let b = (sum >> 32) as usize;
        debug_assert!(b < self.table.len());
        // SAFETY: for a cell inside the level, `b` is below the number of bricks, which is
        // the table's length (a `Level` invariant).
        let base = (unsafe { *self.table.get_unchecked(b) } as usize) << (3 * BRICK_SHIFT);
        base | sum as u32 as usize
    }
}

// SAFETY: the `axis` pointers point into tables the `Pyramid` owns and never changes
// while its views exist; reading them from any thread is as safe as reading the slices
// beside them.
unsafe impl Send for LevelView<'_> {}
unsafe impl Sync for LevelView<'_> {}

/// The entry of [`LevelView::axis`] for an index beyond the level's cells; a sum of
/// three entries is at least this exactly when one of them is (brick numbers stay below
/// `2^32`, so the real parts never reach it).
pub(super) const OUTSIDE: u64 = 1 << 60;

/// The axis tables of [`LevelView::axis`] for a level of `dims` cells in `bricks`
/// bricks whose cell `(0, 0, 0)` is cell `lo` of the full lattice
/// ([`SampleVolume::level_origin`]), indexed by full-lattice index: per axis
/// `table_len(dims, lo, extent)` entries (the extended box, `2^ℓ` at level ℓ, at least),
/// one axis after another (x, then y, then z). Indices outside `lo .. lo + dims` are
/// [`OUTSIDE`].
pub(super) fn axis_tables(
    dims: [usize; 3],
    bricks: [usize; 3],
    lo: [usize; 3],
    extent: usize,
) -> Vec<u64> {
    let brick_stride = [bricks[1] * bricks[2], bricks[2], 1];
    let cell_stride = [BRICK * BRICK, BRICK, 1];
    let mut out = Vec::with_capacity(3 * extent);
    for a in 0..3 {
        out.extend((0..table_len(dims[a], lo[a], extent)).map(|g| {
            let Some(i) = g.checked_sub(lo[a]).filter(|&i| i < dims[a]) else {
                return OUTSIDE;
            };
            let brick = ((i >> BRICK_SHIFT) * brick_stride[a]) as u64;
            let place = ((i & (BRICK - 1)) * cell_stride[a]) as u64;
            brick << 32 | place
        }));
    }
    out
}

/// Entries of one axis table ([`axis_tables`]).
pub(super) fn table_len(dims: usize, lo: usize, extent: usize) -> usize {
    extent.max(lo + dims)
}

/// The axis tables of every level of a pyramid ([`axis_tables`]), with what they were
/// made from: they depend only on each level's shape and place in the full lattice, so a
/// renderer keeps them from one render to the next ([`Pyramid::with_tables`]) while
/// those stay the same (a tree's piece renders a frame in many bands of rows, each a
/// render of its own).
#[derive(Debug)]
pub(crate) struct AxisTables {
    /// Per level: its cells per axis, bricks per axis, full-lattice origin and extended
    /// extent (`2^ℓ`), the arguments of [`axis_tables`].
    shapes: Vec<LevelShape>,
    /// Per level, its tables.
    pub(super) tables: Vec<Vec<u64>>,
}

/// What a level's axis tables are made from ([`axis_tables`]'s arguments).
type LevelShape = ([usize; 3], [usize; 3], [usize; 3], usize);

impl AxisTables {
    /// The shapes of the first `depth + 1` levels of `sv`.
    fn shapes_of(sv: &SampleVolume, depth: usize) -> Vec<LevelShape> {
        sv.levels
            .iter()
            .take(depth + 1)
            .enumerate()
            .map(|(l, lv)| (lv.dims(), lv.bricks(), sv.level_origin(l), 1usize << l))
            .collect()
    }

    /// The tables of the levels `shapes`.
    fn build(shapes: Vec<LevelShape>) -> Self {
        let tables = shapes
            .iter()
            .map(|&(dims, bricks, lo, extent)| axis_tables(dims, bricks, lo, extent))
            .collect();
        AxisTables { shapes, tables }
    }
}

/// How the walk past a piece's brick ([`super::Walker::pass_beyond`]) treats each of the
/// whole volume's coarse cells ([`crate::sample::CoarseSummary`]) under one render's
/// accuracy and Opacity Minimum: one byte a cell instead of the summary's three, decided
/// once by the walker's own tests ([`super::forced_cell`], [`super::empty_cell`]), so the
/// walk reads a third of the memory and makes one test a cell. A renderer keeps the table
/// while the summary and those two settings stay the same ([`Pyramid::with_tables`]).
#[derive(Debug)]
pub(crate) struct CoarseClasses {
    /// The summary it was made from (compared by address) and the two settings.
    key: (usize, u8, u8),
    /// The summary, kept alive while the key names it.
    _summary: Arc<crate::sample::CoarseSummary>,
    /// Per level `ℓ = 1, 2, …`: its cells per axis and per cell (x slowest, z fastest)
    /// [`CLASS_EMPTY`], [`CLASS_FORCED`] or [`CLASS_YIELDS`].
    pub(super) levels: Vec<([i32; 3], Vec<u8>)>,
}

/// A coarse cell the walk passes as empty.
pub(super) const CLASS_EMPTY: u8 = 0;
/// A coarse cell the walk descends into at once (forced).
pub(super) const CLASS_FORCED: u8 = 1;
/// A coarse cell the walk yields to the ray caster.
pub(super) const CLASS_YIELDS: u8 = 2;

impl CoarseClasses {
    /// The classes of `summary`'s cells for cells forced above error `force_err` and the
    /// Opacity Minimum `force_om` ([`super::Walker::force_descent`]'s arguments).
    fn of(summary: &Arc<crate::sample::CoarseSummary>, force_err: u8, force_om: u8) -> Self {
        let levels = summary
            .levels
            .iter()
            .map(|(d, cells)| {
                let classes = cells
                    .iter()
                    .map(|&[a, err, max]| {
                        if super::forced_cell(a, err, max, force_err, force_om) {
                            CLASS_FORCED
                        } else if super::empty_cell(a, err, max, force_om) {
                            CLASS_EMPTY
                        } else {
                            CLASS_YIELDS
                        }
                    })
                    .collect();
                (d.map(|x| x as i32), classes)
            })
            .collect();
        CoarseClasses {
            key: Self::key_of(summary, force_err, force_om),
            _summary: summary.clone(),
            levels,
        }
    }

    /// The table of `summary` for `(force_err, force_om)`: the one another ray caster of
    /// this process already made, where one is alive, else a new one. The pieces of a
    /// tree in one process get the same summary (one `Arc`, from the root's straddling
    /// exchange), so they share one table instead of holding one each: at `-n 8` on the
    /// 256³ demo volume that is 0.3 MB read by every piece's walks instead of 2.4 MB,
    /// more than a core's L2 cache on the machines we measure on.
    pub(super) fn shared(
        summary: &Arc<crate::sample::CoarseSummary>,
        force_err: u8,
        force_om: u8,
    ) -> Arc<Self> {
        use std::sync::{Mutex, Weak};
        /// Tables alive somewhere in the process. A table keeps its summary alive, so a
        /// key (the summary's address) names the same summary for as long as the table
        /// can be upgraded.
        static SHARED: Mutex<Vec<Weak<CoarseClasses>>> = Mutex::new(Vec::new());
        let key = Self::key_of(summary, force_err, force_om);
        let mut shared = SHARED.lock().unwrap_or_else(|e| e.into_inner());
        shared.retain(|w| w.strong_count() > 0);
        if let Some(t) = shared
            .iter()
            .filter_map(Weak::upgrade)
            .find(|t| t.key == key)
        {
            return t;
        }
        let t = Arc::new(Self::of(summary, force_err, force_om));
        shared.push(Arc::downgrade(&t));
        t
    }

    /// What a table made from `summary` for `(err, om)` is known by.
    fn key_of(summary: &Arc<crate::sample::CoarseSummary>, err: u8, om: u8) -> (usize, u8, u8) {
        (Arc::as_ptr(summary) as usize, err, om)
    }
}

/// The levels of a sample volume, prepared once per render.
pub(crate) struct Pyramid<'a> {
    pub(super) levels: Vec<LevelView<'a>>,
    /// The levels' axis tables ([`LevelView::axis`] points into them; shared, never
    /// changed while a pyramid exists).
    pub(super) _axis: Arc<AxisTables>,
    /// `L`, the leaf level.
    pub(super) depth: usize,
    /// See [`Pyramid::is_empty`].
    pub(super) empty: bool,
    /// Leaves of the full volume per axis (the box of real voxels every walk ends at).
    pub(super) full_dims: [i32; 3],
    /// A piece's view of the whole volume's coarse cells, levels `1 ..= coarse.len()`
    /// (`coarse[ℓ − 1]`: the level's cells per axis and each cell's class,
    /// [`CoarseClasses`]); empty for a whole volume.
    pub(super) coarse: Vec<([i32; 3], ClassLevel)>,
    /// The classes `coarse` points into (shared, never changed while a pyramid exists).
    _classes: Option<Arc<CoarseClasses>>,
    /// The forced descent (error above, Opacity Minimum) the classes were made for.
    pub(super) force: (u8, u8),
}

/// One level of a [`CoarseClasses`] as the walk reads it: the classes' address and count
/// (the table is kept alive by the [`Pyramid`] that holds this).
#[derive(Copy, Clone)]
pub(super) struct ClassLevel {
    ptr: *const u8,
    len: usize,
}

// SAFETY: a `ClassLevel` only reads an immutable table the pyramid keeps alive (as a
// `&[u8]` would).
unsafe impl Send for ClassLevel {}
// SAFETY: as for `Send`.
unsafe impl Sync for ClassLevel {}

impl ClassLevel {
    /// The class of cell `n`, `None` beyond the level.
    #[inline(always)]
    pub(super) fn get(&self, n: usize) -> Option<u8> {
        // SAFETY: `ptr` and `len` are those of a `Vec` of the `CoarseClasses` the pyramid
        // holding this keeps alive and never changes.
        (n < self.len).then(|| unsafe { *self.ptr.add(n) })
    }
}

impl<'a> Pyramid<'a> {
    /// The pyramid of `sv`, its axis tables made afresh (coarse cells forced above error
    /// 255: none).
    #[cfg(test)]
    pub(crate) fn new(sv: &'a SampleVolume) -> Self {
        Pyramid::with_tables(sv, &mut None, &mut None, (255, 1))
    }

    /// The pyramid of `sv`, taking its axis tables from `cache` where they were made for
    /// levels of the same shapes, else making them and keeping them in `cache`; the same
    /// for the classes of the whole volume's coarse cells (`classes`), for a walk forced
    /// by `force` (error above, Opacity Minimum: [`super::Walker::force_descent`]).
    pub(crate) fn with_tables(
        sv: &'a SampleVolume,
        cache: &mut Option<Arc<AxisTables>>,
        classes: &mut Option<Arc<CoarseClasses>>,
        force: (u8, u8),
    ) -> Self {
        let depth = sv.depth.min(sv.levels.len().saturating_sub(1));
        let shapes = AxisTables::shapes_of(sv, depth);
        let axis = match cache {
            Some(t) if t.shapes == shapes => t.clone(),
            _ => {
                let t = Arc::new(AxisTables::build(shapes));
                *cache = Some(t.clone());
                t
            }
        };
        let levels = sv
            .levels
            .iter()
            .take(depth + 1)
            .enumerate()
            .map(|(l, lv)| LevelView {
                dims: lv.dims().map(|d| d as i32),
                axis: {
                    let lo = sv.level_origin(l);
                    let nx = table_len(lv.dims()[0], lo[0], 1 << l);
                    let ny = table_len(lv.dims()[1], lo[1], 1 << l);
                    let t = axis.tables[l].as_ptr();
                    [t, t.wrapping_add(nx), t.wrapping_add(nx + ny)]
                },
                table: lv.table(),
                cells: lv.cells(),
                max: lv.max_alpha().unwrap_or(&[]),
                size: (1u64 << (depth - l)) as f32,
            })
            .collect::<Vec<_>>();
        // A `Level` guarantees one table entry per brick, entries below its stored bricks
        // and a summary of one byte per stored cell or none.
        // The walker's stack holds `MAX_LEVELS` levels (`2^31` leaves per axis, more than
        // any volume's dimensions allow).
        let empty = levels.is_empty()
            || levels.len() > MAX_LEVELS
            || levels.iter().any(|l| l.dims.contains(&0));
        let table = match &sv.coarse {
            Some(c) if !sv.placement.is_whole(sv.grid.dims) => {
                let key = CoarseClasses::key_of(c, force.0, force.1);
                Some(match classes {
                    Some(t) if t.key == key => t.clone(),
                    _ => {
                        let t = CoarseClasses::shared(c, force.0, force.1);
                        *classes = Some(t.clone());
                        t
                    }
                })
            }
            _ => None,
        };
        let coarse = table.as_ref().map_or(Vec::new(), |t| {
            t.levels
                .iter()
                .take(depth.saturating_sub(1))
                .map(|(d, c)| {
                    let level = ClassLevel {
                        ptr: c.as_ptr(),
                        len: c.len(),
                    };
                    (*d, level)
                })
                .collect()
        });
        Pyramid {
            levels,
            _axis: axis,
            depth,
            empty,
            full_dims: sv.placement.full.dims.map(|d| d as i32),
            coarse,
            _classes: table,
            force,
        }
    }

    /// The level a walk starts at: 1 (the root is never visited), or 0 for a one-voxel
    /// pyramid.
    #[inline]
    pub(crate) fn start_level(&self) -> usize {
        self.depth.min(1)
    }

    /// Whether the pyramid holds the whole volume's coarse cells
    /// ([`super::Walker::pass_beyond`]).
    #[inline]
    pub(crate) fn has_coarse(&self) -> bool {
        !self.coarse.is_empty()
    }

    /// Whether the pyramid has no cell to walk: no level, or a level without cells.
    /// The walker's unchecked cell reads rely on this being false for every walk it makes.
    #[inline]
    pub(crate) fn is_empty(&self) -> bool {
        self.empty
    }
}
