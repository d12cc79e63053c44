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

impl Tracer<'_> {
    /// Whether this piece starts or takes up the walk `walk` of the ray from `o` along `d`
    /// (the full volume's leaf-voxel units), and where the walk leaves the piece:
    /// `Some((resume point, t_stop))`, `None` when the walk is another piece's.
    ///
    /// The pieces of a split volume agree on this exactly, with the arithmetic of the walk
    /// itself: a walk not yet started belongs to the piece holding the leaf the walk
    /// descends to at its start (per axis the leaf below the start, or above it on a plane
    /// when the ray heads up), and a paused walk at `t` to the piece whose stretch of the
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
        let (lo, hi, full) = match &self.brick {
            Some((lo, hi, full)) => (lo, hi, full),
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
            // A fresh walk that starts in another piece is turned away before the faces'
            // parameters are computed.
            for a in 0..3 {
                let leaf = if d[a] >= 0.0 {
                    floor_in::<V3>(o[a])
                } else {
                    -floor_in::<V3>(-o[a]) - 1.0
                };
                let leaf = leaf.clamp(0.0, full[a] - 1.0);
                if !(leaf >= lo[a] && leaf < hi[a]) {
                    return None;
                }
            }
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
