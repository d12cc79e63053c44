//! The front-to-back walk through the oct-pyramid (semantics §4.1, §5.4): an exact
//! floating-point hierarchical traversal standing in for the original's fixed-point
//! Spackman–Willis "SMART" walker.
//!
//! Coordinates are **leaf-voxel units of object space**: voxel `(i, j, k)` is the unit cube
//! at `(i, j, k)`, so the pyramid's extended box is `[0, N]³` with `N = 2^L`, and a cell of
//! level ℓ is a cube of edge `2^{L−ℓ}`. The ray parameter `t` stays in world units (the
//! object-space direction is a unit vector; only its components are rescaled by the voxel
//! spacing), measured from the walk's starting point.
//!
//! Every cell boundary crossing is computed as `(plane − o)·(1/d)` from the integer index
//! of the plane, so a parent and its children agree exactly on shared faces.
//!
//! The walker keeps the exit parameter of the current cell per axis, so each step computes
//! only the planes that changed: a step to a sibling one plane, a descent none beyond the
//! mid planes it compares anyway (a child's far face is its parent's or the mid plane),
//! and a return to the parent restores the parent's three from a per-level stack. Each
//! value is the same expression of the same plane as a fresh computation would give, so
//! the walk is bit for bit the one that recomputed all three planes at every cell.

use crate::color::max0;
use crate::sample::Cell;
use std::cmp::Ordering;

mod pyramid;
mod split;
#[cfg(test)]
mod tests;

use pyramid::OUTSIDE;
pub(crate) use pyramid::{AxisTables, CoarseClasses, Pyramid};
pub(crate) use split::PausePoint;
use split::WalkHead;

/// Levels the walker's per-level stack holds (a pyramid of up to `2^31` leaves per axis).
const MAX_LEVELS: usize = 32;

/// The exit parameters of the cells above a walk's current one: entry `ℓ` is that of the
/// level-ℓ cell the walk descended from (restored when the walk returns to it).
///
/// Kept apart from [`Walker`] and lent to it: indexed by level, it has to live in memory,
/// while the walker's own few fields can then stay in registers.
pub(crate) struct WalkStack {
    /// Entry `ℓ`: the exit parameters of the level-`ℓ` cell above the current one.
    exits: [[f32; 3]; MAX_LEVELS],
    /// The ray's part of the walker of the last walk that paused on this stack
    /// ([`Walker::keep_head`]), for [`Walker::resume_on_stack`].
    head: WalkHead,
}

impl WalkStack {
    /// A stack for one walk at a time.
    #[inline(always)]
    pub(crate) fn new() -> Self {
        WalkStack {
            exits: [[0.0; 3]; MAX_LEVELS],
            head: WalkHead::default(),
        }
    }
}

/// The state of one ray's walk. Protocol: call [`Walker::current`] to get the current
/// existing cell and the length of the ray inside it from the current position; then
/// either [`Walker::descend`] into its children or [`Walker::advance`] past it.
pub(crate) struct Walker<'p, 'a, 's> {
    pyr: &'p Pyramid<'a>,
    /// Starting point (leaf-voxel units).
    o: [f32; 3],
    /// `1/d` per axis (leaf-voxel units per world unit); +∞ for zero components.
    inv: [f32; 3],
    /// The start point as used for exit planes: `o`, except `−1e30` for a zero direction
    /// component, so that `(plane − o)·inv` is +∞ there (the ray never crosses those planes).
    o_exit: [f32; 3],
    /// Where the ray leaves the box of real voxels (world units from the start): cells
    /// entered from there on lie in the padding beyond the +faces and end the walk.
    t_end: f32,
    /// Where the walk pauses ([`Walker::stop_at`]): a piece of a split volume hands the
    /// walk on to the piece behind it from there.
    t_stop: f32,
    /// Whether the walk ended by pausing at `t_stop` (see [`Walker::paused`]).
    paused: bool,
    /// Sign of each direction component: +1, −1, or 0.
    step: [i32; 3],
    /// `1` where the direction component is positive (the exit face of a cell is then its
    /// upper one, at index `idx + 1`), else `0`.
    up: [i32; 3],
    /// Edge of a cell at the current level, in leaf-voxel units.
    size: f32,
    /// Per axis, the parameter at which the ray crosses the exit face of the current cell,
    /// `(plane − o_exit)·inv` (+∞ for a zero direction component).
    texit: [f32; 3],
    /// `texit` of the cells above the current one (and the head a pause keeps).
    stack: &'s mut WalkStack,
    /// Current level.
    level: usize,
    /// Current cell index at `level`.
    idx: [i32; 3],
    /// Current position along the ray (world units from the start).
    t: f32,
    /// Exit parameter and axis of the current cell (set by `current`).
    exit: f32,
    exit_axis: usize,
    done: bool,
    start: usize,
    /// Coarse cells whose error byte is above this and that are not empty (see
    /// [`Walker::force_descent`]) are descended at once; 255 disables it.
    force_err: u8,
    /// The Opacity Minimum used for the emptiness part of that test.
    force_om: u8,
    /// Whether cells were descended at once or passed as empty since the last cell
    /// yielded.
    forced_pending: bool,
    /// Empty cells passed without being yielded ([`Walker::force_descent`]).
    skipped: u32,
    /// The aimed descent set by [`Walker::aim`]: forced cells above `target_level` are
    /// entered on the way to cell `target` of that level (0: none).
    target_level: usize,
    target: [i32; 3],
    /// The exit parameters of the cell the walk left at `target_level`.
    target_keep: [f32; 3],
    /// The axis of the face crossed.
    target_axis: usize,
}

/// Whether a coarse cell (alpha `a`, error `err`, largest leaf alpha `max` below) is one
/// a walk forced above error `force_err` with the Opacity Minimum `force_om` descends into
/// at once ([`Walker::force_descent`]): not empty, and its error above `force_err`.
#[inline(always)]
pub(crate) fn forced_cell(a: u8, err: u8, max: u8, force_err: u8, force_om: u8) -> bool {
    err > force_err && max >= force_om && a as u16 + err as u16 >= force_om as u16
}

/// Whether a cell (as for [`forced_cell`]) is one the walker passes as empty under the
/// Opacity Minimum `force_om`.
#[inline(always)]
pub(crate) fn empty_cell(a: u8, err: u8, max: u8, force_om: u8) -> bool {
    max < force_om || (a as u16 + err as u16) < force_om as u16
}

impl<'p, 'a, 's> Walker<'p, 'a, 's> {
    /// A walk from `o` (leaf-voxel units, inside or on the extended box) along the
    /// object-space direction whose components in leaf-voxel units are `d`.
    #[inline(always)]
    pub(crate) fn new(
        pyr: &'p Pyramid<'a>,
        o: [f32; 3],
        d: [f32; 3],
        stack: &'s mut WalkStack,
    ) -> Self {
        let mut w = Walker::new_at(pyr, o, d, stack);
        // Enter level 1 exactly as a descent from the (never visited) root would.
        if w.start == 1 {
            w.descend();
        }
        w
    }

    /// The walker at the root, before its first descent.
    #[inline(always)]
    fn new_at(pyr: &'p Pyramid<'a>, o: [f32; 3], d: [f32; 3], stack: &'s mut WalkStack) -> Self {
        // A NaN or infinite start or direction could make no progress (a NaN component has
        // no sign to step by): such a walk ends before it begins. With both finite, every
        // step crosses a face of a cell in the box, so the walk ends after at most the
        // cells the ray can cross.
        let done = pyr.is_empty() || !(o.iter().chain(d.iter()).all(|x| x.is_finite()));
        let head = Walker::head_of(pyr, o, d);
        let size = pyr.levels.first().map_or(1.0, |l| l.size);
        let mut w = Walker::from_head(pyr, &head, stack, done);
        w.size = size;
        w.texit = w.exits_of([0; 3], size);
        w
    }

    /// The ray's part of the walker ([`WalkHead`]).
    #[inline(always)]
    fn head_of(pyr: &Pyramid<'_>, o: [f32; 3], d: [f32; 3]) -> WalkHead {
        let mut inv = [f32::INFINITY; 3];
        let mut step = [0i32; 3];
        let mut o_exit = [-1e30f32; 3];
        for a in 0..3 {
            if d[a] != 0.0 {
                o_exit[a] = o[a];
            }
            if d[a] > 0.0 {
                step[a] = 1;
                inv[a] = 1.0 / d[a];
            } else if d[a] < 0.0 {
                step[a] = -1;
                inv[a] = 1.0 / d[a];
            }
        }
        // Where the ray leaves the box of real voxels `[0, dims]` (the same arithmetic as a
        // cell's exit through that face, so a walk leaving by it ends bit-exactly there).
        let mut t_end = f32::INFINITY;
        if !pyr.levels.is_empty() {
            for a in 0..3 {
                if step[a] != 0 {
                    let far = if step[a] > 0 {
                        pyr.full_dims[a] as f32
                    } else {
                        0.0
                    };
                    // `min`, of values that are never NaN.
                    let ta = (far - o_exit[a]) * inv[a];
                    if ta < t_end {
                        t_end = ta;
                    }
                }
            }
        }
        WalkHead {
            o,
            inv,
            o_exit,
            t_end,
            step,
            up: step.map(|s| (s > 0) as i32),
            start: pyr.start_level(),
        }
    }

    /// A walker of the ray `head` at the root, its current cell's edge and exit
    /// parameters still to be set.
    #[inline(always)]
    fn from_head(
        pyr: &'p Pyramid<'a>,
        head: &WalkHead,
        stack: &'s mut WalkStack,
        done: bool,
    ) -> Self {
        Walker {
            pyr,
            o: head.o,
            t_end: head.t_end,
            t_stop: f32::INFINITY,
            paused: false,
            inv: head.inv,
            o_exit: head.o_exit,
            step: head.step,
            up: head.up,
            size: 1.0,
            texit: [f32::INFINITY; 3],
            stack,
            level: 0,
            idx: [0; 3],
            t: 0.0,
            exit: 0.0,
            exit_axis: 0,
            done,
            start: head.start,
            force_err: 255,
            force_om: 0,
            forced_pending: false,
            skipped: 0,
            target_level: 0,
            target: [0; 3],
            target_keep: [0.0; 3],
            target_axis: 0,
        }
    }

    /// The walk of a ray from `o` along `d` (as for [`Walker::new`]) started at parameter
    /// `t` instead of 0, descending from the root there: a piece of a split volume rendered
    /// on its own, from where the ray enters it.
    #[inline]
    pub(crate) fn starting_at(
        pyr: &'p Pyramid<'a>,
        o: [f32; 3],
        d: [f32; 3],
        t: f32,
        stack: &'s mut WalkStack,
    ) -> Self {
        let mut w = Walker::new_at(pyr, o, d, stack);
        w.t = t;
        if w.start == 1 {
            w.descend();
        }
        w
    }

    /// The exit parameters of cell `idx` of edge `size` (leaf-voxel units): per axis
    /// `(plane − o_exit)·inv` of the face the ray leaves by, as `step_to` computes them.
    #[inline]
    fn exits_of(&self, idx: [i32; 3], size: f32) -> [f32; 3] {
        let mut t = [0.0; 3];
        for (a, ta) in t.iter_mut().enumerate() {
            let plane = (idx[a] + self.up[a]) as f32 * size;
            *ta = (plane - self.o_exit[a]) * self.inv[a];
        }
        t
    }

    /// Lets the walker itself descend into every coarse cell that the ray caster would
    /// descend into whatever the ray's opacity: a cell that is not empty (largest leaf alpha
    /// below it and `alpha + error` both at least `opacity_min`) and whose error byte is
    /// above `err_above`, which fails the accuracy test `err ≤ (1 − A)·E` for every
    /// `A ≥ 0` when `err_above = E`. Such a cell contributes nothing and changes neither
    /// `t` nor the ray, so yielding it only costs its exit planes; the picture is the same.
    ///
    /// Cells that are **empty** for the ray caster (largest leaf alpha below, or
    /// `alpha + error`, under `opacity_min`) are passed without being yielded too, and
    /// counted ([`Walker::skipped`]): the caster would skip them, and the checks it makes
    /// before each cell (the Opacity Limit, yon) see the same opacity at the next cell it
    /// is given, and a distance no shorter; where the walk ends first,
    /// [`Walker::forced_pending`] reports them. With `opacity_min = 0` none is empty.
    #[inline]
    pub(crate) fn force_descent(&mut self, err_above: u8, opacity_min: u8) {
        self.force_err = err_above;
        self.force_om = opacity_min;
    }

    /// The empty cells passed without being yielded ([`Walker::force_descent`]).
    #[inline]
    pub(crate) fn skipped(&self) -> u32 {
        self.skipped
    }

    /// Whether the walk passed cells through [`Walker::force_descent`] after the last cell
    /// it yielded. When the walk then ends, the ray caster owes those cells the checks it
    /// makes at the start of every cell (the Opacity Limit).
    #[inline]
    pub(crate) fn forced_pending(&self) -> bool {
        self.forced_pending
    }

    /// The parameter at which the ray crosses plane `p` of axis `a` (world units from the
    /// start), or +∞ for a ray parallel to that axis.
    #[inline(always)]
    fn plane_t(&self, a: usize, p: f32) -> f32 {
        if self.step[a] == 0 {
            f32::INFINITY
        } else {
            (p - self.o[a]) * self.inv[a]
        }
    }

    /// The current existing cell, its length from the current position to its exit
    /// (world units), whether it is a leaf, and the largest leaf alpha below it (its own
    /// alpha for a leaf, 255 when unknown); `None` once the ray has left the extended box.
    /// Cells in the padding beyond the +faces are skipped (they contribute no length), and
    /// the walk ends once the ray has left the box of real voxels: a coarse cell entered
    /// there (one that reaches real voxels elsewhere) is not visited, so a ray that leaves
    /// the volume right after crossing the Opacity Limit is not rescaled (semantics §5.5).
    /// A cell entered inside still yields its whole length, padding part included.
    #[inline(always)]
    pub(crate) fn current(&mut self) -> Option<(&'a Cell, f32, bool, u8)> {
        loop {
            if self.done {
                return None;
            }
            if self.t >= self.t_end {
                // Past the real voxels: what is left is padding. Ending here also gives
                // every piece of a split volume the unsplit walk's end (a piece's own
                // padding lies over its neighbours' voxels).
                self.done = true;
                return None;
            }
            if self.t >= self.t_stop {
                // The cell entered here belongs to the piece behind this one (but see
                // `Walker::pass_beyond`).
                self.paused = true;
                self.done = true;
                self.keep_head();
                return None;
            }
            debug_assert!(self.level <= self.pyr.depth && self.pyr.depth < self.pyr.levels.len());
            // SAFETY: `level` only grows in `descend`, which stops at `depth`, and
            // `Pyramid::new` keeps `depth + 1` levels.
            let lv = unsafe { self.pyr.levels.get_unchecked(self.level) };
            let [i, j, k] = self.idx;
            // Indices below the start level are never negative (`advance` ends the walk
            // there), so these tests put the cell inside the level.
            let place = lv.place(i, j, k);
            let mut found = None;
            if place < OUTSIDE {
                let n = lv.slot_of(place);
                debug_assert!(n < lv.cells.len());
                // SAFETY: `(i, j, k)` lies inside the level, so `n` is a stored cell (a
                // `Level` invariant: table entries are below the stored bricks).
                let cell = unsafe { lv.cells.get_unchecked(n) };
                let leaf = self.level == self.pyr.depth;
                let max = if leaf {
                    cell.rgba.a()
                } else if lv.max.is_empty() {
                    255
                } else {
                    // SAFETY: a non-empty summary has one byte per stored cell (a `Level` invariant).
                    unsafe { *lv.max.get_unchecked(n) }
                };
                if !leaf && self.is_forced(cell.rgba.a(), cell.err, max) {
                    // A forced cell: go on with its child (the loop checks that one).
                    self.descend_forced();
                    continue;
                }
                found = Some((cell, leaf, max));
            }
            let exit = self.set_exit();
            if let Some((cell, leaf, max)) = found {
                if self.is_empty_cell(cell.rgba.a(), cell.err, max) {
                    // Empty (see `force_descent`): passed here, as the ray caster would
                    // pass it.
                    self.forced_pending = true;
                    self.skipped += 1;
                    self.advance();
                    continue;
                }
                self.forced_pending = false;
                return Some((cell, max0(exit - self.t), leaf, max));
            }
            // Padding: skip without length.
            self.advance();
        }
    }

    /// Whether a coarse cell of alpha `a`, error byte `err` and largest leaf alpha `max`
    /// below is one the walker descends by itself ([`Walker::force_descent`]).
    #[inline(always)]
    fn is_forced(&self, a: u8, err: u8, max: u8) -> bool {
        forced_cell(a, err, max, self.force_err, self.force_om)
    }

    /// Whether a cell (alpha `a`, error `err`, largest leaf alpha `max` below) is one the
    /// walker passes as empty ([`Walker::force_descent`]).
    #[inline(always)]
    fn is_empty_cell(&self, a: u8, err: u8, max: u8) -> bool {
        empty_cell(a, err, max, self.force_om)
    }

    /// Enters the child of a forced cell: toward the aimed target ([`Walker::aim`]) while
    /// above its level, else by the mid planes.
    #[inline(always)]
    fn descend_forced(&mut self) {
        self.forced_pending = true;
        if self.level < self.target_level {
            self.descend_toward();
        } else {
            self.descend_at();
        }
    }

    /// Sets the current cell's exit parameter and axis ([`Walker::advance`] steps
    /// through that face) and returns the parameter.
    #[inline(always)]
    fn set_exit(&mut self) -> f32 {
        // The first axis of the smallest exit parameter. None is NaN for a finite start
        // and a direction without subnormal components (a subnormal one could give
        // 0·∞ on a plane through the start; the walk assumes none).
        let [tx, ty, tz] = self.texit;
        let (mut exit, mut axis) = (tx, 0);
        if ty < exit {
            exit = ty;
            axis = 1;
        }
        if tz < exit {
            exit = tz;
            axis = 2;
        }
        self.exit = exit;
        self.exit_axis = axis;
        exit
    }

    /// Moves past the current cell to the next one along the ray, returning to coarser
    /// levels when the children of a parent are exhausted.
    #[inline(always)]
    pub(crate) fn advance(&mut self) {
        // One body per exit axis, so that the axis's index and exit parameter are known
        // places rather than looked up per step.
        match self.exit_axis {
            0 => self.advance_on::<0>(),
            1 => self.advance_on::<1>(),
            _ => self.advance_on::<2>(),
        }
    }

    /// [`Walker::advance`] through the exit face on axis `A`.
    ///
    /// Stepping from index `old` to `old ± 1` leaves the parent when `old` is odd (going
    /// up) or even (going down), and the grandparent when the parent's index is too, and
    /// so on: the levels left are the trailing one bits of `old` (or its trailing zero
    /// bits), up to the start level, where a step out of the level's range ends the walk.
    #[inline(always)]
    fn advance_on<const A: usize>(&mut self) {
        if self.exit == f32::INFINITY {
            self.done = true;
            return;
        }
        let t_prev = self.t;
        // `max` of two numbers that are never NaN.
        if self.exit > self.t {
            self.t = self.exit;
        }
        self.target_level = 0;
        let from = self.level;
        let old = self.idx[A];
        let s = self.step[A];
        let needed = if s > 0 {
            old.trailing_ones()
        } else {
            old.trailing_zeros()
        } as usize;
        let room = from.saturating_sub(self.start);
        let pops = needed.min(room);
        if pops == 0 && from > self.start {
            // A sibling.
            self.step_to(A, old + s);
            return;
        }
        let (old_idx, old_texit) = (self.idx, self.texit);
        if pops > 0 {
            self.level = from - pops;
            self.idx = old_idx.map(|x| x >> pops);
            // SAFETY: `level < from ≤ depth`, and `Pyramid::new` keeps `depth + 1` levels.
            self.size = unsafe { self.pyr.levels.get_unchecked(self.level) }.size;
            self.texit = self.stacked(self.level);
        }
        let new = self.idx[A] + s;
        if self.level <= self.start && (new < 0 || new >= (1 << self.level)) {
            self.done = true;
            return;
        }
        self.step_to(A, new);
        if pops > 0 && self.force_err < 255 && self.exit >= t_prev {
            self.aim::<A>(from, old_idx, old_texit);
        }
    }

    /// After `advance` stepped out of a cell of level `from` (index `old_idx`, exit
    /// parameters `old_texit`) through a face of its parent on axis `A` (the walk is now at
    /// a coarser level, on the neighbouring cell there), aims the forced descents that
    /// follow ([`Walker::force_descent`]) at the left cell's neighbour at level `from`:
    /// [`Walker::current`] then passes down through forced cells by
    /// [`Walker::descend_toward`], without the mid-plane comparisons of
    /// [`Walker::descend`], until it meets a cell that is missing or not forced, or
    /// reaches level `from`.
    ///
    /// This is exactly the walk `descend` would make, because its comparisons are decided:
    /// `t` is the parameter of the crossed plane `p` (the caller checks that the step did
    /// not start behind it), every mid plane on the crossing axis lies at least one leaf
    /// beyond `p`, so its parameter is strictly larger (the planes are integers below
    /// `2^22` and `(plane − o)·inv` is monotonic and cannot merge values that far apart);
    /// and on each other axis the left cell's chain of children holds, because where it
    /// took a lower-side child the mid plane's parameter is at least that cell's exit
    /// parameter there, checked here to be strictly above `t` (otherwise the ray leaves
    /// through an edge or corner, and the walk takes the general path). The exit
    /// parameters set are those the same planes give in `descend` or `step_to`.
    #[inline(always)]
    fn aim<const A: usize>(&mut self, from: usize, old_idx: [i32; 3], old_texit: [f32; 3]) {
        for (b, &tb) in old_texit.iter().enumerate() {
            // Not strictly above `t` (a NaN included): a tie, take the general path.
            if b != A && self.step[b] != 0 && tb.partial_cmp(&self.t) != Some(Ordering::Greater) {
                return;
            }
        }
        self.target_level = from;
        self.target = old_idx;
        self.target[A] += self.step[A];
        self.target_keep = old_texit;
        self.target_axis = A;
    }

    /// Enters the child of the current (forced) cell on the way to the target set by
    /// [`Walker::aim`] (the current level is below the target's).
    #[inline(always)]
    fn descend_toward(&mut self) {
        match self.target_axis {
            0 => self.descend_toward_on::<0>(),
            1 => self.descend_toward_on::<1>(),
            _ => self.descend_toward_on::<2>(),
        }
    }

    /// [`Walker::descend_toward`] for a face crossed on axis `A`.
    #[inline(always)]
    fn descend_toward_on<const A: usize>(&mut self) {
        let a = A;
        self.push();
        self.level += 1;
        self.size *= 0.5;
        let shift = self.target_level - self.level;
        self.idx = self.target.map(|x| x >> shift);
        // On the other axes the exit planes are those of the cells the walk left: the
        // target's own at its level, above it the ancestors' (still on the stack).
        let keep = if shift == 0 {
            self.target_keep
        } else {
            self.stacked(self.level)
        };
        for (b, &kb) in keep.iter().enumerate() {
            if b != a {
                self.texit[b] = kb;
            }
        }
        let plane = (self.idx[a] + self.up[a]) as f32 * self.size;
        self.texit[a] = (plane - self.o_exit[a]) * self.inv[a];
    }

    /// Saves the current cell's exit parameters on the stack (before entering a child).
    #[inline(always)]
    fn push(&mut self) {
        debug_assert!(self.level < MAX_LEVELS);
        // SAFETY: `level ≤ depth < MAX_LEVELS` (`Pyramid::new`).
        *unsafe { self.stack.exits.get_unchecked_mut(self.level) } = self.texit;
    }

    /// The exit parameters saved for the level-`level` cell above the current one.
    #[inline(always)]
    fn stacked(&self, level: usize) -> [f32; 3] {
        debug_assert!(level < MAX_LEVELS);
        // SAFETY: as in `push`.
        *unsafe { self.stack.exits.get_unchecked(level) }
    }

    /// Moves to the sibling at index `new` along axis `a` (the direction of the ray on
    /// that axis), updating that axis's exit parameter.
    #[inline(always)]
    fn step_to(&mut self, a: usize, new: i32) {
        self.idx[a] = new;
        let plane = (new + self.up[a]) as f32 * self.size;
        self.texit[a] = (plane - self.o_exit[a]) * self.inv[a];
    }

    /// Continues with the children of the current cell, starting with the child that
    /// contains the current position (on a shared face: the one the ray is heading into).
    ///
    /// A child's exit face on each axis is either its parent's or the mid plane, whose
    /// parameter the choice of child has just computed.
    #[inline(always)]
    pub(crate) fn descend(&mut self) {
        self.target_level = 0;
        self.descend_at();
    }

    /// [`Walker::descend`] without ending an aimed descent (the walker's own forced
    /// descents, which [`Walker::aim`] leaves to the mid-plane comparisons from the
    /// target's level on).
    #[inline(always)]
    fn descend_at(&mut self) {
        if self.level >= self.pyr.depth {
            return;
        }
        self.push();
        let half = self.size * 0.5;
        for a in 0..3 {
            let mid = (2 * self.idx[a] + 1) as f32 * half;
            let upper = match self.step[a] {
                1 => {
                    let tm = self.plane_t(a, mid);
                    let upper = tm <= self.t;
                    if !upper {
                        self.texit[a] = tm;
                    }
                    upper
                }
                -1 => {
                    let tm = self.plane_t(a, mid);
                    let upper = tm > self.t;
                    if upper {
                        self.texit[a] = tm;
                    }
                    upper
                }
                _ => self.o[a] >= mid,
            };
            self.idx[a] = 2 * self.idx[a] + upper as i32;
        }
        self.size = half;
        self.level += 1;
    }

    /// The current level (0 = root).
    #[inline]
    pub(crate) fn level(&self) -> usize {
        self.level
    }

    /// The index of the current cell at its level.
    #[inline]
    pub(crate) fn index(&self) -> [i32; 3] {
        self.idx
    }

    /// The current position along the ray: world units from the walk's starting point
    /// (the entry of the cell [`Walker::current`] last yielded, or a point inside it where
    /// the walk started).
    #[inline]
    pub(crate) fn t(&self) -> f32 {
        self.t
    }
}
