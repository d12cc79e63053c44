//! One ray traced: its entry taken, its walk started or taken up where the piece in front
//! paused it, and the basic walk (§5.5: no mipmap, no trilinear; the modes' walk is in
//! `modes`) integrating its cells front to back into the ray's state.

use super::*;

impl<'a> Tracer<'a> {
    /// The walker of a ray that met the box: started, or taken up where it paused.
    #[inline(always)]
    pub(super) fn walker<'s>(
        &self,
        e: &Entry,
        stack: &'s mut WalkStack,
    ) -> Option<Walker<'_, 'a, 's>> {
        let (o, d) = (e.start.to_array(), e.dv.to_array());
        let mut w = match (e.resume, e.start_t) {
            (Some((t, level, idx)), _) => self.resume(o, d, t, level, idx, stack)?,
            (None, Some(t)) => Walker::starting_at(&self.pyr, o, d, t, stack),
            (None, None) => Walker::new(&self.pyr, o, d, stack),
        };
        w.stop_at(e.t_stop);
        Some(w)
    }

    /// [`Walker::resume`] on this tracer's pyramid, out of line (the x86-64-v3 copy where
    /// [`Tracer::v3`] says so): kept out of the walks that call it, whose loops keep their
    /// walkers in registers (measured: inlined, it cost the split walk 40 M instructions
    /// more in two frames of `tree_bench --profile bands 8 2`).
    #[inline(always)]
    fn resume<'s>(
        &self,
        o: [f32; 3],
        d: [f32; 3],
        t: f32,
        level: usize,
        idx: [i32; 3],
        stack: &'s mut WalkStack,
    ) -> Option<Walker<'_, 'a, 's>> {
        #[cfg(target_arch = "x86_64")]
        if self.v3 {
            // SAFETY: `v3` is set only where the processor has the instructions.
            return unsafe { cpu::resume_v3(&self.pyr, o, d, t, level, idx, stack) };
        }
        self.resume_baseline(o, d, t, level, idx, stack)
    }

    /// [`Tracer::resume`] in the baseline instruction set.
    #[inline(never)]
    fn resume_baseline<'s>(
        &self,
        o: [f32; 3],
        d: [f32; 3],
        t: f32,
        level: usize,
        idx: [i32; 3],
        stack: &'s mut WalkStack,
    ) -> Option<Walker<'_, 'a, 's>> {
        Walker::resume(&self.pyr, o, d, (t, level, idx), stack)
    }

    /// The state of a ray whose paused walk could not be taken up (a state that no walk
    /// leaves): ended where it stands.
    #[cold]
    pub(super) fn unwalked(acc: Acc) -> (RayState, RayResult) {
        let st = RayState {
            rgba: acc,
            terminated: false,
            walk: WalkPoint {
                phase: WalkPhase::Ended,
                ..WalkPoint::FRESH
            },
            corners: None,
        };
        (st, RayResult::MISS)
    }

    /// The state of a ray that met the box when its walk ended or paused.
    #[inline]
    pub(super) fn finish(
        acc: Acc,
        terminated: bool,
        walker: &Walker<'_, '_, '_>,
        visited: u32,
        integrated: u32,
    ) -> (RayState, RayResult) {
        let walk = if walker.paused() && !terminated {
            WalkPoint {
                phase: WalkPhase::Paused,
                level: walker.level() as u8,
                idx: walker.index().map(|x| x as u32),
                t: walker.t(),
            }
        } else {
            WalkPoint {
                phase: WalkPhase::Ended,
                ..WalkPoint::FRESH
            }
        };
        (
            RayState {
                rgba: acc,
                terminated,
                walk,
                corners: None,
            },
            RayResult {
                hit: true,
                drawn: false,
                terminated,
                visited,
                integrated,
            },
        )
    }

    /// Traces the ray of pixel column `i`, row-from-bottom `j`, continuing from `init`
    /// (a ray that misses the box keeps `init`). `stack` is lent to the basic walk (its
    /// contents on entry do not matter): one stack serves a whole row of rays, instead of
    /// one cleared per walk.
    #[inline(always)]
    pub(super) fn trace(
        &self,
        i: usize,
        j: usize,
        init: RayState,
        stack: &mut WalkStack,
    ) -> (RayState, RayResult) {
        if let Some(scene) = &self.scene {
            return self.trace_with(scene, i, j, init);
        }
        let e = match self.enter(i, j, &init.walk) {
            Ok(e) => e,
            // A ray that misses the full volume misses every piece: ended for all of them.
            Err(Miss::Volume) if self.brick.is_some() => {
                let mut st = init;
                st.walk.phase = WalkPhase::Ended;
                return (st, RayResult::MISS);
            }
            Err(_) => return (init, RayResult::MISS),
        };
        if !(self.trilinear || self.mipmap) {
            let (mut st, mut res) = self.walk_basic_alone(&e, init.rgba, stack);
            if st.walk.phase == WalkPhase::Paused && self.pyr.has_coarse() {
                self.walk_beyond(&mut st, &mut res, stack);
            }
            return (st, res);
        }
        self.walk(&e, init.rgba, init.corners, &mut prims::NoHits)
    }

    /// Takes a ray of a piece of a split volume whose basic walk (no primitives, the
    /// original's accuracy rule) has just paused where the ray leaves the piece's brick on
    /// through the cells behind it that the unsplit walk passes by itself
    /// ([`Walker::pass_beyond`]), so that it pauses only at a cell that walk yields, for
    /// the piece holding it, or ends. Out of the basic walk itself, whose loop keeps its
    /// walker in registers only as long as nothing else touches it (measured: the same
    /// work done at the end of that walk cost local mode 5–12 % more instructions).
    /// `stack` must be the one that basic walk ran on: the exit parameters it saved for
    /// the cells above the pause point are taken up, not computed again. Compiled once,
    /// out of line, for x86-64-v3 where [`Tracer::v3`] says so, as the basic walk is.
    #[inline(always)]
    fn walk_beyond(&self, st: &mut RayState, res: &mut RayResult, stack: &mut WalkStack) {
        #[cfg(target_arch = "x86_64")]
        if self.v3 {
            // SAFETY: `v3` is set only where the processor has the instructions.
            return unsafe { cpu::walk_beyond_v3(self, st, res, stack) };
        }
        self.walk_beyond_baseline(st, res, stack)
    }

    /// [`Tracer::walk_beyond`] in the baseline instruction set, out of line.
    #[inline(never)]
    fn walk_beyond_baseline(&self, st: &mut RayState, res: &mut RayResult, stack: &mut WalkStack) {
        self.walk_beyond_on(st, res, stack)
    }

    /// The body of [`Tracer::walk_beyond`].
    #[inline(always)]
    pub(super) fn walk_beyond_on(
        &self,
        st: &mut RayState,
        res: &mut RayResult,
        stack: &mut WalkStack,
    ) {
        if self.loosen || self.alone || st.terminated {
            return;
        }
        let p = st.walk;
        let idx = p.idx.map(|x| x.min(i32::MAX as u32) as i32);
        // The basic walk that has just paused here ran on `stack`: the ray's part of its
        // walker and the exit parameters of the cells above the pause point are there.
        let Some(mut w) = Walker::resume_on_stack(&self.pyr, (p.t, p.level as usize, idx), stack)
        else {
            return;
        };
        w.force_descent(self.tolerance as u8, self.opacity_min);
        let ended = w.pass_beyond();
        res.visited += w.skipped();
        if ended {
            st.walk = WalkPoint {
                phase: WalkPhase::Ended,
                ..WalkPoint::FRESH
            };
        } else {
            st.walk = WalkPoint {
                phase: WalkPhase::Paused,
                level: w.level() as u8,
                idx: w.index().map(|x| x as u32),
                t: w.t(),
            };
        }
        // The cells passed are cells the ray entered: as at the end of the basic walk, the
        // Opacity Limit check they owe is made now (the piece behind would make it at its
        // first cell: the same decision).
        if w.forced_pending() && 255.0 * st.rgba[3] + 0.5 >= self.opacity_limit {
            st.terminated = true;
            st.walk = WalkPoint {
                phase: WalkPhase::Ended,
                ..WalkPoint::FRESH
            };
            res.terminated = true;
        }
    }

    /// The basic walk without primitives, compiled once, out of line (the x86-64-v3 copy
    /// where [`Tracer::v3`] says so): the loop every ray of a default render runs, kept
    /// out of the large per-pixel functions so that its registers are its own. Its code
    /// is then the same whichever loop calls it (an image's pixels or a split volume's
    /// ray states).
    #[inline(always)]
    pub(super) fn walk_basic_alone(
        &self,
        e: &Entry,
        init: Acc,
        stack: &mut WalkStack,
    ) -> (RayState, RayResult) {
        #[cfg(target_arch = "x86_64")]
        if self.v3 {
            // SAFETY: `v3` is set only where the processor has the instructions.
            return unsafe { cpu::walk_basic_v3(self, e, init, stack) };
        }
        self.walk_basic_baseline(e, init, stack)
    }

    /// [`Tracer::walk_basic`] without primitives, out of line.
    #[inline(never)]
    pub(super) fn walk_basic_baseline(
        &self,
        e: &Entry,
        init: Acc,
        stack: &mut WalkStack,
    ) -> (RayState, RayResult) {
        self.walk_basic_on(e, init, &mut prims::NoHits, stack)
    }

    /// The basic walk (§5.5: no mipmap, no trilinear), on a stack of its own.
    #[inline(always)]
    pub(super) fn walk_basic<H: prims::HitSink>(
        &self,
        e: &Entry,
        init: Acc,
        hits: &mut H,
    ) -> (RayState, RayResult) {
        self.walk_basic_on(e, init, hits, &mut WalkStack::new())
    }

    /// The basic walk on the lent `stack` (whatever it holds on entry).
    #[inline(always)]
    pub(super) fn walk_basic_on<H: prims::HitSink>(
        &self,
        e: &Entry,
        init: Acc,
        hits: &mut H,
        stack: &mut WalkStack,
    ) -> (RayState, RayResult) {
        let (d, t_base, yon) = (e.d, e.t_base, self.yon);
        let Some(mut walker) = self.walker(e, stack) else {
            return Self::unwalked(init);
        };
        if !self.loosen {
            // Under the original's rule `err ≤ (1 − A)·E` a cell with err > E always fails.
            walker.force_descent(self.tolerance as u8, self.opacity_min);
        }
        let [mut cr, mut cg, mut cb, mut ca] = init;
        let mut terminated = false;
        let mut visited = 0u32;
        let mut integrated = 0u32;
        while let Some((cell, len, leaf, max_alpha)) = walker.current() {
            visited += 1;
            if leaf {
                prefetch_next_ray(cell, self.next_ray_stride);
            }
            // 0. The primitives' hits in front of the cell.
            if H::ACTIVE {
                let mut acc = [cr, cg, cb, ca];
                let opaque = hits.before(t_base + walker.t(), &mut acc);
                [cr, cg, cb, ca] = acc;
                if opaque {
                    terminated = true;
                    break;
                }
            }
            // 1. Opacity Limit, before each cell.
            // `trunc(255·A + 0.5) ≥ OL` ⇔ `255·A + 0.5 ≥ OL` for an integer OL and A ≥ 0.
            if 255.0 * ca + 0.5 >= self.opacity_limit {
                terminated = true;
                break;
            }
            // 2. Yon, checked per cell (quirk C-34 kept), at the distance where the cell is
            // entered: the walk's own position, which counts the empty cells the walker
            // passed itself, and is the same for the pieces of a split volume.
            if t_base + walker.t() >= yon {
                break;
            }
            // Empty-space skip (a speed-up with the same result): the error byte bounds how
            // far every cell below differs from this one in every channel, alpha included,
            // so if `alpha + error` is below the Opacity Minimum every cell the walk could
            // reach inside it would be skipped. Pass over it whole.
            // Exact skip: no leaf below has alpha ≥ the Opacity Minimum, and a coarse alpha
            // (a sum over children / 8) never exceeds the largest leaf alpha below it.
            if max_alpha < self.opacity_min
                || (cell.rgba.a() as u16 + cell.err as u16) < self.opacity_min as u16
            {
                walker.advance();
                continue;
            }
            // 3. Accuracy test; leaves are always accepted.
            if !leaf {
                let err = cell.err as f32;
                let ok = if self.loosen {
                    err * (1.0 - ca) <= self.tolerance
                } else {
                    err <= (1.0 - ca) * self.tolerance
                };
                if !ok {
                    walker.descend();
                    continue;
                }
            }
            // 4. Integrate unless below the Opacity Minimum.
            if cell.rgba.a() >= self.opacity_min {
                let (c, alpha) = self.shade(cell, d);
                let entry = t_base + walker.t();
                if H::ACTIVE && hits.next_depth() < entry + len {
                    // Hits inside the cell: the cell in stretches between them.
                    let mut acc = [cr, cg, cb, ca];
                    let opaque = prims::through_cell(hits, &mut acc, entry, len, |acc, _, l| {
                        self.splat(acc, c, alpha, l)
                    });
                    [cr, cg, cb, ca] = acc;
                    integrated += 1;
                    if opaque {
                        terminated = true;
                        break;
                    }
                    walker.advance();
                    continue;
                }
                let tau = self.size_scale * len;
                let seg = 1.0 - (-alpha * tau).exp();
                let seg = clamp01(seg);
                let wgt = 1.0 - ca;
                cr += wgt * min1(c[0] * seg);
                cg += wgt * min1(c[1] * seg);
                cb += wgt * min1(c[2] * seg);
                ca = ca + seg - ca * seg;
                integrated += 1;
            }
            walker.advance();
        }
        // Cells the walker descended into on its own were still cells the ray entered:
        // if the walk ended right after them, the Opacity Limit check they would have
        // made is made now (same opacity, so the same decision).
        // The hits after the last cell come before that check: they lie in front of the
        // cells the walker descended into on its own (or the piece behind would take them
        // before its own check).
        if H::ACTIVE && !terminated {
            let mut acc = [cr, cg, cb, ca];
            terminated = prims::after_walk(hits, &walker, t_base, &mut acc);
            [cr, cg, cb, ca] = acc;
        }
        if !terminated && walker.forced_pending() && 255.0 * ca + 0.5 >= self.opacity_limit {
            terminated = true;
        }
        // The empty cells the walker passed itself count as visited, as those skipped here.
        let visited = visited + walker.skipped();
        Self::finish([cr, cg, cb, ca], terminated, &walker, visited, integrated)
    }
}
