//! A piece of a split volume's share of each ray's walk: which piece starts or takes up
//! a walk, and where it hands it on (see [`super::RayState::walk`]).

use super::*;

/// Where a piece's walk of one ray starts and stops ([`Tracer::claim`]).
pub(super) struct Claim {
    /// A paused walk taken up: `(t, level, index)`.
    pub(super) resume: Option<PausePoint>,
    /// A piece rendered on its own starts the walk here, descending from the root.
    pub(super) start_t: Option<f32>,
    /// Where the walk leaves the piece.
    pub(super) t_stop: f32,
}

/// Four lanes of `f32` on a 16-byte boundary: one per axis, and a fourth that takes no
/// part ([`FreshBounds`]).
#[derive(Copy, Clone, Debug)]
#[repr(C, align(16))]
struct Lanes([f32; 4]);

/// The start points whose start leaf lies in a piece's brick, as closed bounds on the
/// start point itself per axis and per sign of the ray's direction there: what
/// [`Tracer::claim`] once decided for a fresh walk with floors, a clamp and comparisons,
/// decided by two comparisons per axis (the brick's bounds are whole leaves, so
/// `⌊x⌋ ≥ lo ⇔ x ≥ lo` and `⌊x⌋ < hi ⇔ x ≤ hi⁻`, the float below `hi`; a face on the
/// full volume's side takes every number, as the clamp to the volume's leaves does). NaN
/// passes no bound. Laid out for the three axes at once ([`FreshBounds::claim`]).
#[derive(Copy, Clone, Debug)]
pub(super) struct FreshBounds {
    /// By case: the lowest start accepted per axis, case 0 for a ray heading up the axis,
    /// 1 for one parallel to it, 2 for one heading down; the fourth lane −∞.
    lo: [Lanes; 3],
    /// The highest start accepted, by the same cases; the fourth lane +∞.
    hi: [Lanes; 3],
    /// The brick's low faces, per axis (leaf voxels of the full volume).
    brick_lo: Lanes,
    /// The brick's high faces.
    brick_hi: Lanes,
}

impl FreshBounds {
    /// The bounds of the brick `[origin, origin + dims)` (leaf voxels) of a volume of
    /// `full` leaves per axis.
    pub(super) fn of_brick(origin: [usize; 3], dims: [usize; 3], full: [usize; 3]) -> Self {
        let below = |x: f32| f32::from_bits(x.to_bits() - 1); // the float below x > 0
        let above = |x: f32| {
            if x == 0.0 {
                f32::from_bits(1)
            } else {
                f32::from_bits(x.to_bits() + 1)
            }
        };
        let mut b = FreshBounds {
            lo: [Lanes([f32::NEG_INFINITY; 4]); 3],
            hi: [Lanes([f32::INFINITY; 4]); 3],
            brick_lo: Lanes([0.0; 4]),
            brick_hi: Lanes([0.0; 4]),
        };
        for a in 0..3 {
            let (lo, hi) = (origin[a] as f32, (origin[a] + dims[a]) as f32);
            let (first, last) = (origin[a] == 0, origin[a] + dims[a] >= full[a]);
            b.brick_lo.0[a] = lo;
            b.brick_hi.0[a] = hi;
            // Heading up: the start leaf is ⌊x⌋, clamped to the volume's leaves.
            if !first {
                b.lo[0].0[a] = lo;
            }
            if !last && hi > 0.0 {
                b.hi[0].0[a] = below(hi);
            }
            // Parallel: as heading up, and the unclamped leaf must be the brick's too.
            b.lo[1].0[a] = lo;
            b.hi[1].0[a] = if hi > 0.0 {
                below(hi)
            } else {
                f32::NEG_INFINITY
            };
            // Heading down: the leaf is ⌈x⌉ − 1, so `x > lo` and `x ≤ hi`.
            if !first {
                b.lo[2].0[a] = above(lo);
            }
            if !last {
                b.hi[2].0[a] = hi;
            }
        }
        b
    }

    /// For a fresh walk from `o` along `d` (leaf-voxel units of the full volume) in a
    /// piece of a tree: `Some(t_out)`, where the ray leaves the brick by its nearest far
    /// face (per axis `(far − o)·(1/d)` as the walker computes a cell's exit, the least of
    /// the axes whose `d` is not 0, as a chain of `<`), when the walk's start leaf is the
    /// brick's; `None` when it is another piece's. The three axes at once on x86-64
    /// (SSE2), one after another elsewhere: the same values.
    #[inline(always)]
    pub(super) fn claim(&self, o: [f32; 3], d: [f32; 3]) -> Option<f32> {
        #[cfg(target_arch = "x86_64")]
        {
            self.claim_sse2(o, d)
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            self.claim_lanes(o, d)
        }
    }

    /// [`FreshBounds::claim`] axis by axis.
    #[cfg_attr(target_arch = "x86_64", allow(dead_code))]
    #[inline(always)]
    fn claim_lanes(&self, o: [f32; 3], d: [f32; 3]) -> Option<f32> {
        let mut inside = true;
        let mut t_out = f32::INFINITY;
        for a in 0..3 {
            let case = if d[a] > 0.0 {
                0
            } else if d[a] == 0.0 {
                1
            } else {
                2
            };
            inside &= (o[a] >= self.lo[case].0[a]) & (o[a] <= self.hi[case].0[a]);
            let far = if d[a] > 0.0 {
                self.brick_hi.0[a]
            } else {
                self.brick_lo.0[a]
            };
            let tf = (far - o[a]) * (1.0 / d[a]);
            if d[a] != 0.0 && tf < t_out {
                t_out = tf;
            }
        }
        inside.then_some(t_out)
    }

    /// [`FreshBounds::claim`], the three axes in the lanes of SSE2 registers.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn claim_sse2(&self, o: [f32; 3], d: [f32; 3]) -> Option<f32> {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of x86-64; the loads are of 16-byte aligned lanes.
        unsafe {
            let ov = _mm_set_ps(0.0, o[2], o[1], o[0]);
            // The fourth lane heads up, inside its infinite bounds.
            let dv = _mm_set_ps(1.0, d[2], d[1], d[0]);
            let zero = _mm_setzero_ps();
            let up = _mm_cmpgt_ps(dv, zero);
            let flat = _mm_cmpeq_ps(dv, zero);
            let pick =
                |m: __m128, a: __m128, b: __m128| _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b));
            let load = |l: &Lanes| _mm_load_ps(l.0.as_ptr());
            let by_case =
                |c: &[Lanes; 3]| pick(up, load(&c[0]), pick(flat, load(&c[1]), load(&c[2])));
            let ok = _mm_and_ps(
                _mm_cmpge_ps(ov, by_case(&self.lo)),
                _mm_cmple_ps(ov, by_case(&self.hi)),
            );
            if _mm_movemask_ps(ok) != 0xF {
                return None;
            }
            let far = pick(up, load(&self.brick_hi), load(&self.brick_lo));
            let tf = _mm_mul_ps(_mm_sub_ps(far, ov), _mm_div_ps(_mm_set1_ps(1.0), dv));
            let inf = _mm_set1_ps(f32::INFINITY);
            let tf = pick(flat, inf, tf);
            // `if tf < t { t = tf }` axis after axis: `minss(a, b)` is `a < b ? a : b`.
            let t = _mm_min_ss(tf, inf);
            let t = _mm_min_ss(_mm_shuffle_ps::<0b01_01_01_01>(tf, tf), t);
            let t = _mm_min_ss(_mm_shuffle_ps::<0b10_10_10_10>(tf, tf), t);
            Some(_mm_cvtss_f32(t))
        }
    }
}

impl Tracer<'_> {
    /// Whether this piece starts or takes up the walk `walk` of the ray from `o` along `d`
    /// (the full volume's leaf-voxel units), and where the walk leaves the piece:
    /// `Some((resume point, t_stop))`, `None` when the walk is another piece's.
    ///
    /// The pieces of a split volume agree on this exactly, with the arithmetic of the walk
    /// itself: a walk not yet started belongs to the piece holding the leaf the walk
    /// descends to at its start (per axis the leaf holding the start, or, on a plane between
    /// two leaves, the one the ray heads into; decided by [`FreshBounds::claim`]), and a paused walk at `t` to the piece whose stretch of the
    /// ray `[t_in, t_out)` holds `t`, both ends being crossing parameters of the piece's
    /// faces computed as the walker computes a cell's exit. Neighbouring pieces compute
    /// the same parameter for the face they share, so the stretches of all pieces tile the
    /// ray without gap or overlap.
    /// `V3`: the code is compiled for x86-64-v3 ([`floor_in`]).
    #[inline(always)]
    pub(super) fn claim<const V3: bool>(
        &self,
        o: [f32; 3],
        d: [f32; 3],
        walk: &WalkPoint,
    ) -> Option<Claim> {
        // Borrowed, not copied: most rays read only a few of the nine bounds.
        let (lo, hi) = match &self.brick {
            Some((lo, hi)) => (lo, hi),
            None => return None,
        };
        // Where the ray enters the piece matters to a paused walk and to a piece on its
        // own; a fresh walk in a tree is decided by its start leaf.
        let need_in = match walk.phase {
            WalkPhase::Ended => return None,
            WalkPhase::Paused => true,
            WalkPhase::Fresh => self.alone,
        };
        if walk.phase == WalkPhase::Fresh && !self.alone {
            // Most fresh rays a piece sees are its own: decided without branches.
            return self.fresh.claim(o, d).map(|t_stop| Claim {
                resume: None,
                start_t: None,
                t_stop,
            });
        }
        let (mut t_in, mut t_out) = (f32::NEG_INFINITY, f32::INFINITY);
        for a in 0..3 {
            if d[a] == 0.0 {
                if !(o[a].is_finite()
                    && floor_in::<V3>(o[a]) >= lo[a]
                    && floor_in::<V3>(o[a]) < hi[a])
                {
                    return None;
                }
                continue;
            }
            // The walker's reciprocal and exit arithmetic (`Walker::new_at`, `step_to`).
            let inv = 1.0 / d[a];
            let (near, far) = if d[a] > 0.0 {
                (lo[a], hi[a])
            } else {
                (hi[a], lo[a])
            };
            let tf = (far - o[a]) * inv;
            if tf < t_out {
                t_out = tf;
            }
            if need_in {
                let tn = (near - o[a]) * inv;
                if tn > t_in {
                    t_in = tn;
                }
            }
        }
        match walk.phase {
            WalkPhase::Ended => None,
            WalkPhase::Fresh if self.alone => {
                // On its own: from where the ray enters the piece (the original's way).
                (t_in <= t_out && t_out > 0.0).then_some(Claim {
                    resume: None,
                    start_t: Some(t_in.max(0.0)),
                    t_stop: t_out,
                })
            }
            WalkPhase::Fresh => {
                // Its start leaf is this piece's (checked above).
                Some(Claim {
                    resume: None,
                    start_t: None,
                    t_stop: t_out,
                })
            }
            WalkPhase::Paused => {
                let t = walk.t;
                if !(t >= t_in && t < t_out) {
                    return None;
                }
                let idx = walk.idx.map(|x| x.min(i32::MAX as u32) as i32);
                Some(Claim {
                    resume: Some((t, walk.level as usize, idx)),
                    start_t: None,
                    t_stop: t_out,
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether the start leaf [`Tracer::claim`] gave a fresh walk before [`FreshBounds`]
    /// is the brick's: per axis the leaf holding the start (on a plane between two
    /// leaves, the upper one, or the lower one when the ray heads down), clamped to the
    /// volume's leaves; a ray parallel to the axis also needs its unclamped leaf in the
    /// brick.
    fn leaf_is_the_bricks(o: f32, d: f32, lo: f32, hi: f32, full: f32) -> bool {
        let leaf = if d >= 0.0 {
            o.floor()
        } else {
            -(-o).floor() - 1.0
        };
        let leaf = leaf.clamp(0.0, full - 1.0);
        let inside = leaf >= lo && leaf < hi;
        if d == 0.0 {
            return inside && o.is_finite() && o.floor() >= lo && o.floor() < hi;
        }
        inside
    }

    /// The bounds decide as the floors did, for every sign of the direction, at and
    /// beside every face of bricks that touch the volume's faces or not, and for the
    /// numbers that are not ordinary (NaN, infinities, both zeros).
    #[test]
    fn fresh_bounds_are_the_start_leaf_test() {
        let full = 12usize;
        let mut starts = vec![
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            0.0,
            -0.0,
            -1e-30,
            1e-30,
            -3.5,
            40.0,
        ];
        for k in 0..=(full as i32 + 1) {
            let x = k as f32;
            starts.extend([
                x,
                f32::from_bits(x.to_bits().wrapping_sub(1)),
                f32::from_bits(x.to_bits() + 1),
                x + 0.5,
                x - 0.5,
            ]);
        }
        for (origin, dims) in [(0, 12), (0, 5), (5, 7), (3, 4), (11, 1), (0, 1)] {
            let b = FreshBounds::of_brick([origin; 3], [dims; 3], [full; 3]);
            let (lo, hi) = (origin as f32, (origin + dims) as f32);
            for &o in &starts {
                for (case, d) in [(0, 0.3f32), (1, 0.0), (1, -0.0), (2, -0.3)] {
                    let fast = o >= b.lo[case].0[0] && o <= b.hi[case].0[0];
                    assert_eq!(
                        fast,
                        leaf_is_the_bricks(o, d, lo, hi, full as f32),
                        "brick [{lo}, {hi}) of {full}, start {o:e}, direction {d}"
                    );
                    // All three axes at once give what they give one by one, the exit
                    // included, bit for bit.
                    for (o3, d3) in [([o, 2.5, 7.0], [d, 0.3, -0.2]), ([3.0, o, o], [0.0, d, -d])] {
                        let (a, b2) = (b.claim(o3, d3), b.claim_lanes(o3, d3));
                        assert_eq!(a.map(f32::to_bits), b2.map(f32::to_bits), "{o3:?} {d3:?}");
                    }
                }
            }
        }
    }
}
