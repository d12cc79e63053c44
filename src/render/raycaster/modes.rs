//! The walk of the rendering modes: trilinear interpolation (semantics §5.9) and 3D
//! mipmapping (§5.7), with the accuracy test still applied (quirk C-35 kept).

use super::corners::{blend, CornerCache, CornerColours};
use super::*;

/// The mipmap state of one ray (§5.7), in this sample volume's levels.
#[derive(Copy, Clone, Debug)]
pub(super) struct Mip {
    /// `m_min`: the coarser level blended.
    min: usize,
    /// `m_max`: the finer level blended; the walk goes no deeper.
    max: usize,
    /// Blend factor: the weight of the coarser level's colour.
    phi: f32,
    /// Growth of `phi` per world unit along the ray.
    dphi: f32,
}

/// The cell a ray's trilinear samples lie in, and where their corners come from: the lit
/// premultiplied colours of the up to 27 cells around it, computed when first needed
/// ([`TrilinearCorners::Exact`]), or the original's per-ray corner cache
/// ([`TrilinearCorners::Original`], quirk T-1).
struct Neighbourhood {
    level: usize,
    idx: [i32; 3],
    /// Edge of a cell of `level` in leaf-voxel units.
    size: f32,
    vals: [[f32; 4]; 27],
    have: u32,
    /// The original's corner cache and its colours, when it is used.
    original: Option<(CornerCache, CornerColours)>,
}

impl Neighbourhood {
    /// An empty cache; `original`: the original's corner cache in that state instead.
    fn new(original: Option<CornerCache>) -> Self {
        Neighbourhood {
            level: usize::MAX,
            idx: [0; 3],
            size: 1.0,
            vals: [[0.0; 4]; 27],
            have: 0,
            original: original.map(|c| (c, CornerColours::new())),
        }
    }

    /// Re-centres the cache on cell `idx` of `level` (edge `size` leaf voxels), keeping the
    /// corners it shares with the previous centre when that was a neighbour on the same
    /// level.
    #[inline]
    fn move_to(&mut self, level: usize, idx: [i32; 3], size: f32) {
        let d = [
            idx[0] - self.idx[0],
            idx[1] - self.idx[1],
            idx[2] - self.idx[2],
        ];
        if self.level == level && d == [0; 3] {
            return;
        }
        let mut have = 0u32;
        if self.level == level && d.iter().all(|x| x.abs() <= 1) {
            let old = self.vals;
            let mut bits = self.have;
            while bits != 0 {
                let m = bits.trailing_zeros() as i32;
                bits &= bits - 1;
                // Old offset o (−1..=1 per axis) is new offset o − d.
                let o = [m / 9 - 1 - d[0], m / 3 % 3 - 1 - d[1], m % 3 - 1 - d[2]];
                if o.iter().all(|x| x.abs() <= 1) {
                    let n = ((o[0] + 1) * 9 + (o[1] + 1) * 3 + o[2] + 1) as usize;
                    self.vals[n] = old[m as usize];
                    have |= 1 << n;
                }
            }
        }
        self.level = level;
        self.idx = idx;
        self.size = size;
        self.have = have;
    }
}

impl<'a> Tracer<'a> {
    /// Whether a cell with error byte `err` passes the accuracy test at ray opacity `a`.
    #[inline(always)]
    fn passes(&self, err: u8, a: f32) -> bool {
        let err = err as f32;
        if self.loosen {
            err * (1.0 - a) <= self.tolerance
        } else {
            err <= (1.0 - a) * self.tolerance
        }
    }

    /// The mipmap set-up of a ray whose walk starts at distance `t0` (§5.7), or `None` when
    /// its spacing there, `s = initial_separation + t0·divergence`, is at most the mean
    /// voxel edge `S₀` (then the whole ray is walked without mipmapping).
    pub(super) fn mip_setup(&self, t0: f32) -> Option<Mip> {
        let s = self.rays.initial_separation + t0 * self.rays.divergence;
        if s.is_nan() || s <= self.mip_s0 || self.full_depth == 0 {
            return None;
        }
        let mut m = self.full_depth;
        let mut size = self.mip_s0;
        while size < s && m > 0 {
            m -= 1;
            size *= 2.0;
        }
        let phi = match self.mip_blend {
            MipmapBlend::Original => 2.0 * (1.0 - s / size),
            MipmapBlend::Consistent => 2.0 * s / size - 1.0,
        };
        // Levels are counted in the full volume; a piece's pyramid may be shallower.
        let coarse = self.full_depth - m; // ≥ 1: the coarser level is `coarse` above the leaves
        let max = (self.sv.depth as isize - coarse as isize + 1).max(1) as usize;
        Some(Mip {
            min: max - 1,
            max,
            phi,
            dphi: 2.0 * self.rays.divergence / size,
        })
    }

    /// Integrates a constant cell of lit straight colour `(c, a)` over `len` world units
    /// (§5.6) into `acc`.
    #[inline(always)]
    pub(super) fn splat(&self, acc: &mut Acc, c: [f32; 3], a: f32, len: f32) {
        let seg = clamp01(1.0 - (-a * self.size_scale * len).exp());
        let w = 1.0 - acc[3];
        acc[0] += w * min1(c[0] * seg);
        acc[1] += w * min1(c[1] * seg);
        acc[2] += w * min1(c[2] * seg);
        acc[3] = acc[3] + seg - acc[3] * seg;
    }

    /// The walk with trilinear interpolation and/or 3D mipmapping (§5.7, §5.9). `mip` is
    /// the ray's mipmap state, `None` when mipmapping is off or not needed for this ray;
    /// `corners` the ray's trilinear corner cache so far (quirk T-1; `None`: fresh).
    pub(super) fn walk_modes<H: prims::HitSink>(
        &self,
        e: &Entry,
        mut mip: Option<Mip>,
        init: Acc,
        corners: Option<CornerCache>,
        hits: &mut H,
    ) -> (RayState, RayResult) {
        let mut stack = WalkStack::new();
        let Some(mut walker) = self.walker(e, &mut stack) else {
            return Self::unwalked(init);
        };
        if mip.is_none() && !self.loosen {
            // Cells with err > E fail at any opacity; without mipmapping nothing is kept
            // from them (trilinear corners come from the leaves), so the walker may descend
            // them at once, empty or not.
            walker.force_descent(self.tolerance as u8, 0);
        }
        let mut acc: Acc = init;
        // The coarser level's lit straight colour, and its trilinear increment with the
        // length it was taken over (trilinear + mipmap).
        let mut c_up = [0.0f32; 4];
        let mut up_inc: Acc = [0.0; 4];
        let mut up_len = 0.0f32;
        // Lit trilinear corners, kept from one interpolated cell to the next along the ray
        // (one cache for the finest cells, one for the mipmap parents).
        // The original's cache of the finest cells travels with the ray from piece to
        // piece; the mipmap parents' (as the mipmapped walk, not exact across pieces)
        // starts afresh in each.
        let original = self.original_corners.then(|| corners.unwrap_or_default());
        let mut nb = Neighbourhood::new(original);
        let mut nb_up = Neighbourhood::new(self.original_corners.then(CornerCache::default));
        let (mut terminated, mut visited, mut integrated) = (false, 0u32, 0u32);
        while let Some((cell, len, leaf, _)) = walker.current() {
            visited += 1;
            // The primitives' hits in front of the cell.
            let entry = e.t_base + walker.t();
            if H::ACTIVE && hits.before(entry, &mut acc) {
                terminated = true;
                break;
            }
            if 255.0 * acc[3] + 0.5 >= self.opacity_limit {
                terminated = true;
                break;
            }
            // Yon at the distance where the cell is entered, as in the basic walk.
            if e.t_base + walker.t() >= self.yon {
                break;
            }
            let level = walker.level();
            let passes = self.passes(cell.err, acc[3]);
            let at_max = leaf || mip.is_some_and(|m| level >= m.max);
            if !passes && !at_max {
                if let Some(m) = mip {
                    if level == m.min {
                        let (c, a) = self.shade(cell, e.d);
                        c_up = [c[0], c[1], c[2], a];
                        if self.trilinear {
                            let u0 = walker.t();
                            let after = self.tri_segment(
                                &mut nb_up,
                                acc,
                                e,
                                level,
                                walker.index(),
                                u0,
                                u0 + len,
                            );
                            up_inc = [0, 1, 2, 3].map(|c| after[c] - acc[c]);
                            up_len = len;
                        }
                    }
                }
                walker.descend();
                continue;
            }
            if let Some(m) = mip.as_mut() {
                m.phi += len * m.dphi;
            }
            match mip {
                None if passes => {
                    // Constant cell with the Opacity-Minimum skip.
                    if cell.rgba.a() >= self.opacity_min {
                        let (c, a) = self.shade(cell, e.d);
                        integrated += 1;
                        if H::ACTIVE && hits.next_depth() < entry + len {
                            if prims::through_cell(hits, &mut acc, entry, len, |acc, _, l| {
                                self.splat(acc, c, a, l)
                            }) {
                                terminated = true;
                                break;
                            }
                        } else {
                            self.splat(&mut acc, c, a, len);
                        }
                    }
                }
                None => {
                    // A failing leaf: trilinear, no Opacity-Minimum test.
                    let u0 = walker.t();
                    let idx = walker.index();
                    integrated += 1;
                    if H::ACTIVE && hits.next_depth() < entry + len {
                        let nb = &mut nb;
                        if prims::through_cell(hits, &mut acc, entry, len, |acc, off, l| {
                            *acc = self.tri_segment(nb, *acc, e, level, idx, u0 + off, u0 + off + l)
                        }) {
                            terminated = true;
                            break;
                        }
                    } else {
                        acc = self.tri_segment(&mut nb, acc, e, level, idx, u0, u0 + len);
                    }
                }
                Some(m) if at_max => {
                    if passes || !self.trilinear {
                        let own = if cell.rgba.a() >= self.opacity_min {
                            let (c, a) = self.shade(cell, e.d);
                            [c[0], c[1], c[2], a]
                        } else {
                            [0.0; 4]
                        };
                        let b = [0, 1, 2, 3]
                            .map(|c| (m.phi * c_up[c] + (1.0 - m.phi) * own[c]).clamp(0.0, 1.0));
                        if b[3] > 0.0 {
                            self.splat(&mut acc, [b[0], b[1], b[2]], b[3], len);
                            integrated += 1;
                        }
                    } else {
                        let u0 = walker.t();
                        let after =
                            self.tri_segment(&mut nb, acc, e, level, walker.index(), u0, u0 + len);
                        let share = if up_len > 0.0 { len / up_len } else { 0.0 };
                        acc = [0, 1, 2, 3].map(|c| {
                            (acc[c]
                                + m.phi * up_inc[c] * share
                                + (1.0 - m.phi) * (after[c] - acc[c]))
                                .clamp(0.0, 1.0)
                        });
                        integrated += 1;
                    }
                }
                Some(_) => {
                    // Accepted above m_max: its own colour; the Opacity-Minimum skip applies
                    // only in trilinear mode.
                    if !self.trilinear || cell.rgba.a() >= self.opacity_min {
                        let (c, a) = self.shade(cell, e.d);
                        if a > 0.0 {
                            integrated += 1;
                            if H::ACTIVE && hits.next_depth() < entry + len {
                                if prims::through_cell(hits, &mut acc, entry, len, |acc, _, l| {
                                    self.splat(acc, c, a, l)
                                }) {
                                    terminated = true;
                                    break;
                                }
                            } else {
                                self.splat(&mut acc, c, a, len);
                            }
                        }
                    }
                }
            }
            walker.advance();
            if let Some(m) = mip.as_mut() {
                if m.phi > 1.0 && walker.level() != m.max {
                    m.phi = (m.phi - 1.0) / 2.0;
                    m.dphi /= 2.0;
                    c_up = [0.0; 4];
                    up_inc = [0.0; 4];
                    up_len = 0.0;
                    if m.min > 0 {
                        m.min -= 1;
                        m.max -= 1;
                    }
                }
            }
        }
        // The hits after the last cell before that check, as in the basic walk.
        if H::ACTIVE && !terminated {
            terminated = prims::after_walk(hits, &walker, e.t_base, &mut acc);
        }
        if !terminated && walker.forced_pending() && 255.0 * acc[3] + 0.5 >= self.opacity_limit {
            terminated = true;
        }
        let (mut state, result) = Self::finish(acc, terminated, &walker, visited, integrated);
        if state.walk.phase == WalkPhase::Paused {
            state.corners = nb.original.map(|(c, _)| c);
        }
        (state, result)
    }

    /// Trilinear integration (§5.9) of the ray from walk position `u0` to `u1` (world units
    /// from the walk's start) inside cell `idx` of `level`, starting from `acc`; the
    /// result is clamped to [0, 1].
    /// `nb` holds the corners of the ray's previous cell of that kind and keeps those the
    /// two cells share.
    #[allow(clippy::too_many_arguments)]
    fn tri_segment(
        &self,
        nb: &mut Neighbourhood,
        acc: Acc,
        e: &Entry,
        level: usize,
        idx: [i32; 3],
        u0: f32,
        u1: f32,
    ) -> Acc {
        if u1.is_nan() || u1 <= u0 {
            return acc;
        }
        nb.move_to(level, idx, (1u64 << (self.sv.depth - level).min(62)) as f32);
        let guess = self.tri_step(nb, e, acc, u0, u1);
        self.refine(nb, e, acc, u0, u1, guess, 0)
            .map(|x| x.clamp(0.0, 1.0))
    }

    /// One midpoint step of `dA/ds = a(1 − A)` (and `dC/ds = c(1 − A)`) over walk positions
    /// `u0..u1`, with the interpolated premultiplied colour at the midpoint.
    #[inline]
    fn tri_step(&self, nb: &mut Neighbourhood, e: &Entry, acc: Acc, u0: f32, u1: f32) -> Acc {
        let p = e.start + e.dv * (0.5 * (u0 + u1));
        let c = self.interpolate(nb, p, e.d);
        let h = self.size_scale * (u1 - u0);
        let half = 0.5 * c[3] * h;
        let am = (acc[3] + half) / (1.0 + half);
        let w = (1.0 - am) * h;
        [
            acc[0] + c[0] * w,
            acc[1] + c[1] * w,
            acc[2] + c[2] * w,
            acc[3] + c[3] * w,
        ]
    }

    /// The adaptive refinement of §5.9: two half steps against the guess, recursing into
    /// the halves (at most 5 deep) while the relative change in alpha exceeds `tri_tol`.
    #[allow(clippy::too_many_arguments)]
    fn refine(
        &self,
        nb: &mut Neighbourhood,
        e: &Entry,
        a0: Acc,
        u0: f32,
        u1: f32,
        guess: Acc,
        depth: u32,
    ) -> Acc {
        fn ratio(num: f32, den: f32) -> f32 {
            if den == 0.0 {
                0.0
            } else {
                (num / den).abs()
            }
        }
        let mid = 0.5 * (u0 + u1);
        let half = self.tri_step(nb, e, a0, u0, mid);
        let two = self.tri_step(nb, e, half, mid, u1);
        if ratio(two[3] - guess[3], two[3] - a0[3]) < self.tri_tol || depth >= 5 {
            return two;
        }
        let r = self.refine(nb, e, a0, u0, mid, half, depth + 1);
        let j = self.tri_step(nb, e, r, mid, u1);
        if ratio(j[3] - two[3], j[3] - r[3]) < self.tri_tol {
            return j;
        }
        self.refine(nb, e, r, mid, u1, j, depth + 1)
    }

    /// The trilinearly interpolated lit premultiplied colour at `p` (leaf-voxel units),
    /// a point inside `nb`'s cell, on the lattice of that level's cell centres; clamped.
    #[inline]
    fn interpolate(&self, nb: &mut Neighbourhood, p: Vec3, d: Vec3) -> [f32; 4] {
        let q = p / nb.size;
        if nb.original.is_some() {
            return self.interpolate_original(nb, q, d);
        }
        let mut lo = [0i32; 3];
        let mut w = [0.0f32; 3];
        for a in 0..3 {
            let o = (q[a] - nb.idx[a] as f32 - 0.5).clamp(-0.5, 0.5);
            if o < 0.0 {
                lo[a] = -1;
                w[a] = 1.0 + o;
            } else {
                w[a] = o;
            }
        }
        let mut out = [0.0f32; 4];
        for corner in 0..8 {
            let bit = [corner >> 2 & 1, corner >> 1 & 1, corner & 1];
            let mut wt = 1.0;
            for a in 0..3 {
                wt *= if bit[a] == 1 { w[a] } else { 1.0 - w[a] };
            }
            if wt == 0.0 {
                continue;
            }
            let off = [lo[0] + bit[0], lo[1] + bit[1], lo[2] + bit[2]];
            let n = ((off[0] + 1) * 9 + (off[1] + 1) * 3 + off[2] + 1) as usize;
            if nb.have & (1 << n) == 0 {
                let cell = self.corner_cell(
                    nb.level,
                    [nb.idx[0] + off[0], nb.idx[1] + off[1], nb.idx[2] + off[2]],
                );
                let (c, a) = self.shade(cell, d);
                nb.vals[n] = [c[0] * a, c[1] * a, c[2] * a, a];
                nb.have |= 1 << n;
            }
            let v = nb.vals[n];
            for c in 0..4 {
                out[c] += wt * v[c];
            }
        }
        out.map(|x| x.clamp(0.0, 1.0))
    }

    /// [`Tracer::interpolate`] with the original's corner cache (quirk T-1): the frame of
    /// the sample at `q` (cell units of `nb`'s level) as the original forms it (per axis,
    /// the cells below and above the sample's position, both the face cell beyond the
    /// first or last centre), its weights, and the corners the cache holds for it.
    fn interpolate_original(&self, nb: &mut Neighbourhood, q: Vec3, d: Vec3) -> [f32; 4] {
        // Levels in the full volume's numbering (the cache's state is piece-independent).
        let shallower = self.full_depth - self.sv.depth;
        let full_level = nb.level + shallower;
        let dims = self.full_level_dims[full_level];
        let (mut llf, mut trb, mut w) = ([0i32; 3], [0i32; 3], [0f32; 3]);
        for a in 0..3 {
            let i = nb.idx[a];
            let o = (q[a] - i as f32 - 0.5).clamp(-0.5, 0.5);
            if o < 0.0 {
                w[a] = 1.0 + o;
                (llf[a], trb[a]) = if i > 0 { (i - 1, i) } else { (i, i) };
            } else {
                w[a] = o;
                (llf[a], trb[a]) = if i + 1 < dims[a] as i32 {
                    (i, i + 1)
                } else {
                    (i, i)
                };
            }
        }
        let (cache, colours) = nb.original.as_mut().expect("the original's cache");
        let c = cache.corners(colours, full_level, llf, trb, |level, cell| {
            let (c, a) = self.shade(self.corner_cell(level - shallower, cell), d);
            [c[0] * a, c[1] * a, c[2] * a, a]
        });
        blend(c, w)
    }

    /// The cell used as trilinear corner `idx` of `level` (which may lie one step outside
    /// the level): leaves through [`SampleVolume::interp_leaf`] (a piece's halo, else the
    /// nearest leaf), coarse cells clamped to the level.
    #[inline]
    fn corner_cell(&self, level: usize, idx: [i32; 3]) -> &'a Cell {
        let sv = self.sv;
        // `idx` is in the full volume's lattice, the levels hold the piece's cells.
        if level == sv.depth {
            let o = self.origin;
            sv.interp_leaf(
                (idx[0] - o[0]) as isize,
                (idx[1] - o[1]) as isize,
                (idx[2] - o[2]) as isize,
            )
        } else {
            let lv = &sv.levels[level];
            let lo = sv.level_origin(level);
            let c =
                [0, 1, 2].map(|a| ((idx[a] - lo[a] as i32).max(0) as usize).min(lv.dims()[a] - 1));
            &lv.cells()[lv.index(c[0], c[1], c[2])]
        }
    }
}
