//! Geometric primitives along the rays (see [`crate::primitives`] for the rules): each
//! ray's hits, lit, composited between the volume's cells in depth order.
//!
//! The walks take their hits through [`HitSink`]: without primitives that is
//! [`NoHits`], whose calls compile to nothing, so the default render is the walk it was.
//! With primitives a ray composites, before each cell the walk enters at depth `e`, the
//! hits not yet composited with depth `< e`; when its walk pauses at the face of a piece
//! of a split volume, those before the pause point (the piece behind starts after it);
//! when its walk is over, the rest. The sequence of operations on the ray's colour is
//! then the same whether the volume is split or not.

use super::*;
use crate::primitives::hit::{PixelSize, Prepared};
use crate::primitives::{Hit, Primitives};
use std::cell::RefCell;

/// The primitives of one render, prepared for its rays.
pub(super) struct Scene {
    prepared: Prepared,
    px: PixelSize,
    /// The light when lighting is on.
    light: Option<Light>,
    specular: bool,
}

impl Scene {
    /// The scene of `set` seen through `rays` with model rotation `to_object = Mᵀ`;
    /// `None` when the set is empty.
    pub(super) fn new(
        set: &Primitives,
        rays: &PixelRays,
        to_object: &Mat3,
        light: Option<Light>,
        specular: bool,
    ) -> Option<Scene> {
        if set.is_empty() {
            return None;
        }
        let xmag = rays.screen_x.length();
        let px = if rays.parallel {
            PixelSize {
                at_eye: xmag,
                per_depth: 0.0,
                look: *to_object * rays.basis.look,
            }
        } else {
            PixelSize {
                at_eye: 0.0,
                per_depth: xmag / rays.basis.distance,
                look: *to_object * rays.basis.look,
            }
        };
        Some(Scene {
            prepared: Prepared::new(set),
            px,
            light,
            specular,
        })
    }

    /// The lit straight colour and alpha of hit `h` seen along unit direction `d`
    /// (object space): a surface as a cell with a full-strength gradient against its
    /// normal (the gradient points into the material), exact light factors; the specular
    /// term brightens the colour only. Lines, and everything with lighting off, keep their
    /// colour.
    fn shade(&self, h: &Hit, d: Vec3) -> [f32; 4] {
        let [r, g, b, a] = h.rgba;
        let (Some(light), Some(n)) = (&self.light, h.normal) else {
            return h.rgba;
        };
        let grad = -n * (127.0 * 3f32.sqrt());
        let f = light.diffuse(grad);
        let s = if self.specular {
            light.specular(grad, d)
        } else {
            0.0
        };
        [
            min1(min1(r * f) + s),
            min1(min1(g * f) + s),
            min1(min1(b * f) + s),
            a,
        ]
    }
}

/// What a walk tells the primitives of its ray.
pub(super) trait HitSink {
    /// Whether there are hits at all (false: every call does nothing).
    const ACTIVE: bool;

    /// Composites into `acc` the hits not yet composited with depth `< t`; true when one
    /// of them was opaque (the ray is then fully opaque and stops).
    fn before(&mut self, t: f32, acc: &mut Acc) -> bool;

    /// The depth of the next hit not yet composited (+∞: none).
    fn next_depth(&self) -> f32;

    /// Composites the next hit; true when it was opaque.
    fn composite_next(&mut self, acc: &mut Acc) -> bool;
}

/// No primitives.
pub(super) struct NoHits;

impl HitSink for NoHits {
    const ACTIVE: bool = false;

    #[inline(always)]
    fn before(&mut self, _: f32, _: &mut Acc) -> bool {
        false
    }

    #[inline(always)]
    fn next_depth(&self) -> f32 {
        f32::INFINITY
    }

    #[inline(always)]
    fn composite_next(&mut self, _: &mut Acc) -> bool {
        false
    }
}

/// One ray's hits, lit, in depth order, and how many have been composited.
pub(super) struct RayHits<'b> {
    hits: &'b [(f32, [f32; 4])],
    next: usize,
    /// The Opacity Limit byte: a ray that has reached it takes no more hits.
    limit: f32,
    /// Whether any hit was composited.
    pub(super) drawn: bool,
}

impl HitSink for RayHits<'_> {
    const ACTIVE: bool = true;

    #[inline]
    fn before(&mut self, t: f32, acc: &mut Acc) -> bool {
        while self.next_depth() < t {
            if self.composite_next(acc) {
                return true;
            }
        }
        false
    }

    #[inline]
    fn next_depth(&self) -> f32 {
        self.hits.get(self.next).map_or(f32::INFINITY, |h| h.0)
    }

    #[inline]
    fn composite_next(&mut self, acc: &mut Acc) -> bool {
        let Some(&(_, [r, g, b, a])) = self.hits.get(self.next) else {
            return false;
        };
        if 255.0 * acc[3] + 0.5 >= self.limit {
            // At the Opacity Limit: the ray would stop before its next cell, so it sees
            // no more hits, wherever the walk's pieces make that check.
            self.next = self.hits.len();
            return false;
        }
        self.next += 1;
        self.drawn = true;
        let w = 1.0 - acc[3];
        if a >= 1.0 {
            acc[0] += w * r;
            acc[1] += w * g;
            acc[2] += w * b;
            acc[3] = 1.0;
            return true;
        }
        acc[0] += w * (r * a);
        acc[1] += w * (g * a);
        acc[2] += w * (b * a);
        acc[3] = acc[3] + a - acc[3] * a;
        false
    }
}

/// Integrates a cell entered at depth `entry` over `len` world units with the hits
/// inside it put in their places: `add(acc, offset, length)` integrates the stretch of
/// the cell from `offset` (world units past its entry) over `length`, and each hit is
/// composited between the stretches in front of and behind it. True when a hit was
/// opaque (the ray stops there). Whether any hit lies inside is the caller's test.
#[inline]
pub(super) fn through_cell<H: HitSink>(
    hits: &mut H,
    acc: &mut Acc,
    entry: f32,
    len: f32,
    mut add: impl FnMut(&mut Acc, f32, f32),
) -> bool {
    let exit = entry + len;
    let mut at = 0.0f32;
    while hits.next_depth() < exit {
        let off = (hits.next_depth() - entry).clamp(at, len);
        add(acc, at, off - at);
        at = off;
        if hits.composite_next(acc) {
            return true;
        }
    }
    add(acc, at, len - at);
    false
}

/// One ray's hits as found, and as composited: depth and lit straight colour with alpha.
type Scratch = (Vec<Hit>, Vec<(f32, [f32; 4])>);

thread_local! {
    /// Per-thread scratch for one ray's hits.
    static SCRATCH: RefCell<Scratch> = const { RefCell::new((Vec::new(), Vec::new())) };
}

impl Tracer<'_> {
    /// [`Tracer::trace`] with primitives: the ray of pixel column `i`, row-from-bottom
    /// `j`, continuing from `init`.
    pub(super) fn trace_with(
        &self,
        scene: &Scene,
        i: usize,
        j: usize,
        init: RayState,
    ) -> (RayState, RayResult) {
        let (ow, dw) = self.rays.ray(i, j);
        let (o, d) = (self.to_object * ow, self.to_object * dw);
        SCRATCH.with(|s| {
            let mut s = s.borrow_mut();
            let (raw, lit) = &mut *s;
            scene
                .prepared
                .hits(o, d, self.hither, self.yon, &scene.px, raw);
            lit.clear();
            lit.extend(raw.iter().map(|h| (h.t, scene.shade(h, d))));
            let mut hits = RayHits {
                hits: lit,
                next: 0,
                limit: self.opacity_limit,
                drawn: false,
            };
            let e = match self.enter(i, j, &init.walk) {
                Ok(e) => e,
                Err(Miss::Piece) => return (init, RayResult::MISS),
                Err(Miss::Volume) => {
                    // No piece walks this ray: whoever meets it first draws all its hits.
                    let mut st = init;
                    if st.walk.phase == WalkPhase::Fresh && !st.terminated {
                        st.terminated = hits.before(f32::INFINITY, &mut st.rgba);
                        st.walk.phase = WalkPhase::Ended;
                    }
                    let res = RayResult {
                        drawn: hits.drawn,
                        ..RayResult::MISS
                    };
                    return (st, res);
                }
            };
            if let Some((t, _, _)) = e.resume {
                // The pieces in front composited the hits before the pause point.
                let from = e.t_base + t;
                hits.next = hits.hits.partition_point(|h| h.0 < from);
            }
            let (st, mut res) = self.walk(&e, init.rgba, init.corners, &mut hits);
            res.drawn |= hits.drawn;
            (st, res)
        })
    }

    /// The ray's walk (basic or a mode's) with `hits` composited along it, and the hits
    /// after it once it is over or paused.
    #[inline(always)]
    pub(super) fn walk<H: HitSink>(
        &self,
        e: &Entry,
        init: Acc,
        corners: Option<CornerCache>,
        hits: &mut H,
    ) -> (RayState, RayResult) {
        if self.trilinear || self.mipmap {
            let mip = if self.mipmap {
                self.mip_setup(e.t0)
            } else {
                None
            };
            if self.trilinear || mip.is_some() {
                return self.walk_modes(e, mip, init, corners, hits);
            }
        }
        self.walk_basic(e, init, hits)
    }
}

/// The hits after a walk that was not stopped: those before the pause point when it
/// paused at a piece's face, else all the rest. True when one was opaque.
#[inline(always)]
pub(super) fn after_walk<H: HitSink>(
    hits: &mut H,
    walker: &Walker<'_, '_, '_>,
    t_base: f32,
    acc: &mut Acc,
) -> bool {
    if !H::ACTIVE {
        return false;
    }
    let end = if walker.paused() {
        t_base + walker.t()
    } else {
        f32::INFINITY
    };
    hits.before(end, acc)
}
