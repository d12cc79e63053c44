//! Where a ray enters the volume: its pixel's ray in object space, clipped to the (full)
//! volume's box within `[hither, yon]` (semantics §5.3), the walk's start placed on the
//! original's fixed-point grid, and, in a piece of a split volume, whether the walk is this
//! piece's to start or take up (see [`Tracer::claim`]); the screen window a piece's rays
//! can meet.

use super::*;

/// A ray that met the box, ready to walk.
pub(super) struct Entry {
    /// Unit direction (object space).
    pub(super) d: Vec3,
    /// The walk's starting point (leaf-voxel units of the full volume): for a piece of a
    /// split volume, the unsplit walk's start, which may lie outside the piece.
    pub(super) start: Vec3,
    /// The direction in leaf-voxel units per world unit.
    pub(super) dv: Vec3,
    /// Distance along the ray where this sample volume's walk starts (world units).
    pub(super) t0: f32,
    /// Distance along the ray where the walk's `t` is 0 (world units): where the ray
    /// enters the (full) volume's box.
    pub(super) t_base: f32,
    /// Where a walk paused in the piece in front is taken up: `(t, level, index)`.
    pub(super) resume: Option<PausePoint>,
    /// Where a piece rendered on its own starts the walk (`None`: at 0).
    pub(super) start_t: Option<f32>,
    /// Where the walk pauses: the ray leaves this piece (+∞ for a whole volume).
    pub(super) t_stop: f32,
}

/// Why a ray has no walk in this sample volume ([`Tracer::enter`]).
pub(super) enum Miss {
    /// It misses the (full) volume's box within `[hither, yon]`.
    Volume,
    /// Its walk is another piece's ([`Tracer::claim`]).
    Piece,
}

/// `⌊x⌋`, exactly, for `|x| < 2³¹` (the start points of walks, in lattice steps) and NaN;
/// inline, where `f32::floor` is a library call on baseline x86-64.
#[inline(always)]
pub(super) fn floor(x: f32) -> f32 {
    if x.is_nan() || x.abs() >= 2_147_483_648.0 {
        return x.floor();
    }
    let t = x as i32 as f32; // truncation toward zero
    if t > x {
        t - 1.0
    } else if t == 0.0 {
        t.copysign(x) // −0 stays −0
    } else {
        t
    }
}

/// [`floor`], or `f32::floor` itself where the code is compiled for x86-64-v3 (`V3`),
/// whose SSE4.1 rounding instruction gives it in one step: the same values.
#[inline(always)]
pub(super) fn floor_in<const V3: bool>(x: f32) -> f32 {
    if V3 {
        x.floor()
    } else {
        floor(x)
    }
}

/// The pixels (columns `i0..i1`, rows-from-bottom `j0..j1`) that the projection of the
/// object-space box `bbox` under the model rotation `model` can cover, two pixels wider on
/// every side; `None` (every pixel) when part of the box is not in front of the eye.
pub(super) fn screen_window(
    rays: &PixelRays,
    model: &Mat3,
    bbox: &crate::grid::BBox,
) -> Option<[usize; 4]> {
    let (w, h) = (rays.width as f32, rays.height as f32);
    let (sx, sy) = (rays.screen_x, rays.screen_y);
    let (kx, ky) = (1.0 / sx.length_squared(), 1.0 / sy.length_squared());
    let (mut lo, mut hi) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
    for c in 0..8 {
        let pick = |bit: usize, a: usize| {
            if c & bit != 0 {
                bbox.max[a]
            } else {
                bbox.min[a]
            }
        };
        let p = *model * Vec3::new(pick(1, 0), pick(2, 1), pick(4, 2));
        let q = if rays.parallel {
            p - rays.parallel_origin
        } else {
            let v = p - rays.from;
            let depth = v.dot(rays.basis.look);
            if depth < 1e-3 * rays.basis.distance {
                return None;
            }
            v * (rays.basis.distance / depth) - rays.first_ray
        };
        let (i, j) = (q.dot(sx) * kx, q.dot(sy) * ky);
        if !(i.is_finite() && j.is_finite()) {
            return None;
        }
        lo = [lo[0].min(i), lo[1].min(j)];
        hi = [hi[0].max(i), hi[1].max(j)];
    }
    let clamp = |v: f32, n: f32| v.clamp(0.0, n) as usize;
    Some([
        clamp(lo[0].floor() - 2.0, w),
        clamp(hi[0].ceil() + 3.0, w),
        clamp(lo[1].floor() - 2.0, h),
        clamp(hi[1].ceil() + 3.0, h),
    ])
}

/// The image rows (row 0 at the top, `y0..y1`) that the rays of `view` meeting the
/// object-space box `bbox` can lie in: the rows of the screen window a piece of a split
/// volume whose grid box is `bbox` traces (see [`RayCaster::render_continue_rows`]),
/// widened by `margin` rows on each side and clipped to the image. A box holding that
/// box has a window holding its window. `None` when any row can: part of the box is not
/// in front of the eye, or the view gives no rays.
pub fn screen_rows(view: &View, bbox: &crate::grid::BBox, margin: usize) -> Option<(usize, usize)> {
    let rays = view.camera.rays(view.width, view.height).ok()?;
    let [_, _, j0, j1] = screen_window(&rays, &view.model, bbox)?;
    let h = view.height;
    // Rows from the bottom `j0..j1` are image rows `h − j1 .. h − j0`.
    Some((
        (h - j1).saturating_sub(margin),
        (h - j0).saturating_add(margin).min(h),
    ))
}

impl Tracer<'_> {
    /// Clips the ray of pixel column `i`, row-from-bottom `j` to the box within
    /// `[hither, yon]` (semantics §5.3) and places the walk's start; `None` if it misses,
    /// or, in a piece of a split volume, when the walk of `walk` is not this piece's to
    /// start or take up (see [`Tracer::claim`]).
    #[inline(always)]
    pub(super) fn enter(&self, i: usize, j: usize, walk: &WalkPoint) -> Result<Entry, Miss> {
        #[cfg(target_arch = "x86_64")]
        if self.v3 {
            // SAFETY: `v3` is set only where the processor has the instructions.
            return unsafe { cpu::enter_v3(self, i, j, walk) };
        }
        self.enter_baseline(i, j, walk)
    }

    /// [`Tracer::enter`] in the baseline instruction set, out of line.
    #[inline(never)]
    fn enter_baseline(&self, i: usize, j: usize, walk: &WalkPoint) -> Result<Entry, Miss> {
        self.enter_in::<false>(i, j, walk)
    }

    /// [`Tracer::enter`], for code compiled for x86-64-v3 or not (`V3`).
    #[inline(always)]
    pub(super) fn enter_in<const V3: bool>(
        &self,
        i: usize,
        j: usize,
        walk: &WalkPoint,
    ) -> Result<Entry, Miss> {
        let (ow, dw) = self.rays.ray(i, j);
        let o = self.to_object * ow;
        let d = self.to_object * dw;
        // A piece of a split volume clips to the full volume's box, as the unsplit walk
        // does.
        let (bmin, bmax) = self.full_box.unwrap_or((self.bmin, self.bmax));
        let t0 = self.enter_box(o, d, bmin, bmax).ok_or(Miss::Volume)?;
        // The original's walker holds positions in 15-bit fixed point over the extended
        // box (truncated); flooring the start point to that grid reproduces its pictures
        // measurably better (see the module docs). Flooring moves the point by less than one
        // grid step (1/512 voxel for N = 64) towards the box's minimum corner.
        let start = ((o + d * t0 - self.lattice_min) * self.inv_spacing * self.fixed_scale)
            .map(floor_in::<V3>)
            / self.fixed_scale;
        let dv = d * self.inv_spacing;
        let mut e = Entry {
            d,
            start,
            dv,
            t0,
            t_base: t0,
            resume: None,
            start_t: None,
            t_stop: f32::INFINITY,
        };
        if self.brick.is_some() {
            let c = self
                .claim::<V3>(start.to_array(), dv.to_array(), walk)
                .ok_or(Miss::Piece)?;
            e.resume = c.resume;
            e.start_t = c.start_t;
            e.t_stop = c.t_stop;
            if let Some(t) = c.resume.map(|r| r.0).or(c.start_t) {
                e.t0 = t0 + t;
            }
        }
        Ok(e)
    }

    /// Where the ray `o + t·d` (object space) enters the box `[bmin, bmax]` within
    /// `[hither, yon]`: `hither` itself when that point is inside, `None` when the ray
    /// misses.
    #[inline]
    fn enter_box(&self, o: Vec3, d: Vec3, bmin: Vec3, bmax: Vec3) -> Option<f32> {
        let (h, yon) = (self.hither, self.yon);
        let ph = o + d * h;
        if ph.cmpge(bmin).all() && ph.cmple(bmax).all() {
            return Some(h);
        }
        let mut tn = h;
        let mut tf = yon;
        for a in 0..3 {
            if d[a] != 0.0 {
                let inv = 1.0 / d[a];
                let (mut t1, mut t2) = ((bmin[a] - o[a]) * inv, (bmax[a] - o[a]) * inv);
                if t1 > t2 {
                    std::mem::swap(&mut t1, &mut t2);
                }
                // `tn.max(t1)` and `tf.min(t2)`, a NaN bound (a zero times an infinite
                // reciprocal) ignored as those do, without their NaN fix-ups.
                if t1 > tn {
                    tn = t1;
                }
                if t2 < tf {
                    tf = t2;
                }
            } else if o[a] < bmin[a] || o[a] > bmax[a] {
                return None;
            }
        }
        if tn > tf || tn.is_nan() {
            return None;
        }
        Some(tn)
    }
}
