//! A walk in a piece of a split volume: paused where its ray leaves the piece's brick
//! ([`Walker::stop_at`]), taken up by the piece holding the point where it paused
//! ([`Walker::resume`]), or taken on at once through the cells behind the brick that the
//! unsplit walk passes by itself ([`Walker::resume_on_stack`], [`Walker::pass_beyond`]).

use super::pyramid::{CLASS_EMPTY, CLASS_FORCED};
use super::{Pyramid, WalkStack, Walker};

/// Where a paused walk stands, as a piece takes it up: the ray parameter `t` (world units
/// from the walk's start), the level, and the cell's index at that level in the full
/// volume's lattice (see [`crate::render::WalkPoint`]).
pub(crate) type PausePoint = (f32, usize, [i32; 3]);

/// What [`Walker::new`] derives from the ray alone (its start point and direction, and
/// the pyramid), the same wherever the walk stands: kept by a walk that pauses, so that
/// the walk resumed on its stack at once ([`Walker::resume_on_stack`]) takes it up
/// instead of computing it again. Units as in [`Walker`].
#[derive(Copy, Clone, Default)]
pub(super) struct WalkHead {
    pub(super) o: [f32; 3],
    pub(super) inv: [f32; 3],
    pub(super) o_exit: [f32; 3],
    pub(super) t_end: f32,
    pub(super) step: [i32; 3],
    pub(super) up: [i32; 3],
    pub(super) start: usize,
}

impl<'p, 'a, 's> Walker<'p, 'a, 's> {
    /// Keeps the ray's part of this walker on its stack ([`WalkStack`]), for a walk
    /// resumed there ([`Walker::resume_on_stack`]).
    #[inline(always)]
    pub(super) fn keep_head(&mut self) {
        self.stack.head = WalkHead {
            o: self.o,
            inv: self.inv,
            o_exit: self.o_exit,
            t_end: self.t_end,
            step: self.step,
            up: self.up,
            start: self.start,
        };
    }

    /// The walk of a ray from `o` along `d` (as for [`Walker::new`]) taken up where another
    /// walk of the same ray paused ([`Walker::paused`]): at `at` ([`PausePoint`]). Every
    /// exit parameter is recomputed from the cell indices with the same expressions the
    /// walk itself uses, so the resumed walk goes on bit for bit as the paused one would
    /// have. `None` when the point is not a walk's (a level below the start level or
    /// beyond the pyramid, a negative index).
    #[inline(always)]
    pub(crate) fn resume(
        pyr: &'p Pyramid<'a>,
        o: [f32; 3],
        d: [f32; 3],
        at: PausePoint,
        stack: &'s mut WalkStack,
    ) -> Option<Self> {
        let w = Walker::new_at(pyr, o, d, stack);
        if w.done {
            return Some(w);
        }
        w.taken_up::<true>(at)
    }

    /// [`Walker::resume`] on the stack of a walk of the same ray on the same pyramid that
    /// has just paused at exactly `at`, and whose stack this is: the ray's part of the
    /// walker ([`WalkHead`]) and the exit parameters of the cells above were kept there by
    /// that walk, the same values [`Walker::resume`] would compute again, so only the
    /// current cell's are. `None` as for [`Walker::resume`].
    #[inline]
    pub(crate) fn resume_on_stack(
        pyr: &'p Pyramid<'a>,
        at: PausePoint,
        stack: &'s mut WalkStack,
    ) -> Option<Self> {
        let head = stack.head;
        // A walk that paused had a finite ray (`new_at`'s `done`).
        let w = Walker::from_head(pyr, &head, stack, false);
        w.taken_up::<false>(at)
    }

    /// This walker at the root moved to cell `idx` of `level` at parameter `t` (`FILL`:
    /// the exit parameters of the cells above are computed onto the stack, else they
    /// are there already); `None` when that is not a walk's point.
    #[inline(always)]
    fn taken_up<const FILL: bool>(mut self, (t, level, idx): PausePoint) -> Option<Self> {
        let pyr = self.pyr;
        if level < self.start || level > pyr.depth || idx.iter().any(|&i| i < 0) || !t.is_finite() {
            return None;
        }
        if FILL {
            for l in self.start..level {
                let at = idx.map(|i| i >> (level - l));
                self.stack.exits[l] = self.exits_of(at, pyr.levels[l].size);
            }
        }
        self.level = level;
        self.idx = idx;
        self.size = pyr.levels[level].size;
        self.texit = self.exits_of(idx, self.size);
        self.t = t;
        Some(self)
    }

    /// Pauses the walk where the ray reaches parameter `t_stop` (world units from the
    /// start): [`Walker::current`] then returns `None` at the first cell entered at or
    /// beyond it, and [`Walker::paused`] says so.
    #[inline]
    pub(crate) fn stop_at(&mut self, t_stop: f32) {
        self.t_stop = t_stop;
    }

    /// Whether the walk ended by pausing ([`Walker::stop_at`]) rather than by leaving the
    /// volume: [`Walker::level`], [`Walker::index`] and [`Walker::t`] are then where
    /// [`Walker::resume`] takes it up.
    #[inline]
    pub(crate) fn paused(&self) -> bool {
        self.paused
    }

    /// Takes a walk in a piece of a split volume on from a cell past its pause point
    /// ([`Walker::stop_at`]; the walker resumed there, [`Walker::resume`]) through the
    /// cells the unsplit walk passes by itself: the empty ones, and down through the
    /// forced ones ([`Walker::force_descent`], which must be set, with an Opacity Minimum
    /// above 0), read from the whole volume's coarse cells the pyramid holds
    /// ([`crate::sample::CoarseSummary`]), cell after cell, exactly as
    /// [`Walker::current`] passes them; the pyramid's classes of those cells must have been
    /// made for this walk's `force_descent` ([`Pyramid::with_tables`]'s `force`).
    /// Returns true once the walk has ended or left the
    /// real voxels, false at the first cell that walk would yield, or one of a level the
    /// summary does not hold: the walk pauses there ([`Walker::level`], [`Walker::index`],
    /// [`Walker::t`]), for the piece holding it. The caller must make no use of the cells
    /// passed (no primitives' hits between them).
    #[inline(always)]
    pub(crate) fn pass_beyond(&mut self) -> bool {
        debug_assert_eq!(self.pyr.force, (self.force_err, self.force_om));
        loop {
            if self.done || self.t >= self.t_end {
                return true;
            }
            let Some(&(dims, cells)) = self
                .level
                .checked_sub(1)
                .and_then(|l| self.pyr.coarse.get(l))
            else {
                return false;
            };
            let [i, j, k] = self.idx;
            if i < dims[0] && j < dims[1] && k < dims[2] {
                // `current`'s tests, in its order, decided beforehand (`CoarseClasses`,
                // made for this walk's `force_descent`; the summary holds no leaf: it
                // stops two levels above them).
                let Some(class) = cells.get(((i * dims[1] + j) * dims[2] + k) as usize) else {
                    return false;
                };
                // A forced cell: on with its child.
                if class == CLASS_FORCED {
                    self.descend_forced();
                    continue;
                }
                // A cell the walk yields: the piece it lies in takes the walk up there.
                if class != CLASS_EMPTY {
                    return false;
                }
                // Empty: passed.
                self.set_exit();
                self.forced_pending = true;
                self.skipped += 1;
            } else {
                // The padding beyond the real voxels: passed without length, as there.
                self.set_exit();
            }
            self.advance();
        }
    }
}
