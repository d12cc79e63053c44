//! The trilinear corners of a ray as the original kept them (semantics §5.9): the eight
//! cells whose centres surround a sample, cached from one sample to the next along the
//! ray and shifted when the sample moves on to a neighbouring "frame" of eight.
//!
//! # Quirk T-1: stale corners at the volume's low faces (Either; the original's by default)
//!
//! The original's per-ray cache of the eight lit, premultiplied corner colours is keyed
//! by the frame's lower and upper cell index on each axis (`llf`, `trb`; equal on an axis
//! where a sample lies beyond the last cell centre, so that both corners are the face
//! cell). When the frame changes it decides per axis, in this order, whether the frame
//! stayed (`llf` unchanged), moved up (`llf` is the old `trb`) or moved down (`trb` is the
//! old `llf`), keeps the corners the two frames share, and reads the others anew; a frame
//! equal to the one before the current one is restored whole. The test "`llf`
//! unchanged" also holds when only `trb` changed, which happens on the low faces of the
//! volume only (index 0: the frame `(0, 0)` of a sample below the first centre, and
//! `(0, 1)` above it): there the upper corners are *not* read again, and keep the colours
//! of the frame before. On the high faces the change is a move up or down, which reads the
//! right cells.
//!
//! The effect is visible on the bounding box's lines in the low faces: a ray that crosses
//! the first cell centre along x, y or z inside the face layer interpolates towards the
//! cells of the layer above it (usually transparent) instead of the face cell. Measured
//! against the original's trilinear picture (`shared/reference/`, within 2 levels): 93.9 %
//! with exact corners, 99.6 % with this cache. [`TrilinearCorners::Original`] (the
//! default) reproduces it, [`TrilinearCorners::Exact`] reads the right cells.
//!
//! The cache's state is part of a ray's state between the pieces of a split volume
//! ([`CornerCache`] in [`RayState`](super::RayState)), compactly: which cell each corner
//! holds, not its colour (the piece behind computes the colours again from its own cells,
//! which equal the whole volume's there), so the split picture stays the unsplit one.
//!
//! [`TrilinearCorners::Original`]: crate::render::TrilinearCorners::Original
//! [`TrilinearCorners::Exact`]: crate::render::TrilinearCorners::Exact

/// One frame of trilinear corners: the 2×2×2 cells of one pyramid level whose centres
/// surround a sample, and which cell each of the eight cached corners actually holds.
///
/// Corner `s` (0..8) has bit 2 for the upper x cell, bit 1 for y, bit 0 for z, as the
/// original's `c000 … c111`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CornerFrame {
    /// Pyramid level of the cells (0, the root, means no frame yet).
    level: u8,
    /// Lower cell index per axis, in the full volume's lattice of that level (−1: none).
    llf: [i16; 3],
    /// Bit `a` set: the upper index on axis `a` is `llf + 1`; clear: equal to `llf` (a
    /// clamped face, or no frame yet).
    span: u8,
    /// Per corner and axis, two bits: the held cell's index minus `llf`, plus 1 (0 ..= 2);
    /// 48 bits, little-endian (six bytes keep the state small: it travels with every ray
    /// of a split trilinear render).
    held: [u8; 6],
}

impl CornerFrame {
    /// No frame yet: the original's starting state (level 0, every index −1).
    const NONE: CornerFrame = CornerFrame {
        level: 0,
        llf: [-1; 3],
        span: 0,
        held: [0; 6],
    };

    /// The frame of lower indices `llf`, upper indices `trb` (each `llf` or `llf + 1`) at
    /// `level`, with every corner holding its own cell.
    fn new(level: usize, llf: [i32; 3], trb: [i32; 3]) -> Self {
        let mut f = CornerFrame {
            level: level as u8,
            llf: llf.map(|x| x as i16),
            span: 0,
            held: [0; 6],
        };
        for a in 0..3 {
            if trb[a] != llf[a] {
                f.span |= 1 << a;
            }
        }
        for s in 0..8 {
            for a in 0..3 {
                let own = if corner_bit(s, a) {
                    f.upper(a) - f.lower(a)
                } else {
                    0
                };
                f.set_held(s, a, own);
            }
        }
        f
    }

    fn lower(&self, a: usize) -> i32 {
        self.llf[a] as i32
    }

    fn upper(&self, a: usize) -> i32 {
        self.llf[a] as i32 + ((self.span >> a) & 1) as i32
    }

    fn same_place(&self, o: &CornerFrame) -> bool {
        self.level == o.level && self.llf == o.llf && self.span == o.span
    }

    /// The held cell's offset from `llf` on axis `a` for corner `s` (−1 ..= 1).
    fn held(&self, s: usize, a: usize) -> i32 {
        ((self.held_bits() >> (6 * s + 2 * a)) & 3) as i32 - 1
    }

    fn set_held(&mut self, s: usize, a: usize, off: i32) {
        let sh = 6 * s + 2 * a;
        let bits = (self.held_bits() & !(3 << sh)) | (((off + 1) as u64 & 3) << sh);
        self.held.copy_from_slice(&bits.to_le_bytes()[..6]);
    }

    fn held_bits(&self) -> u64 {
        let mut b = [0u8; 8];
        b[..6].copy_from_slice(&self.held);
        u64::from_le_bytes(b)
    }

    /// The cell (at [`CornerFrame::level`]) corner `s` holds.
    fn cell(&self, s: usize) -> [i32; 3] {
        [0, 1, 2].map(|a| self.lower(a) + self.held(s, a))
    }
}

/// Whether corner `s` is the upper cell on axis `a`.
fn corner_bit(s: usize, a: usize) -> bool {
    (s >> (2 - a)) & 1 == 1
}

/// A ray's trilinear corner cache (the original's, with quirk T-1): the current frame and
/// the one before it. [`CornerCache::default`] is a fresh ray's.
#[derive(Copy, Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CornerCache {
    cur: CornerFrame,
    old: CornerFrame,
}

impl Default for CornerCache {
    fn default() -> Self {
        CornerCache {
            cur: CornerFrame::NONE,
            old: CornerFrame::NONE,
        }
    }
}

/// The colours of a [`CornerCache`]'s corners, computed as they are needed (they are not
/// part of the ray's state: any piece computes them again from the cells the cache holds).
pub(super) struct CornerColours {
    cur: [[f32; 4]; 8],
    old: [[f32; 4]; 8],
    have_cur: bool,
    have_old: bool,
}

impl CornerColours {
    /// None computed yet.
    pub(super) fn new() -> Self {
        CornerColours {
            cur: [[0.0; 4]; 8],
            old: [[0.0; 4]; 8],
            have_cur: false,
            have_old: false,
        }
    }
}

impl CornerCache {
    /// Moves the cache to the frame `llf`/`trb` at `level` as the original's cache does
    /// (quirk T-1) and returns the eight corner colours; `colour(level, cell)` is a
    /// cell's lit premultiplied colour.
    pub(super) fn corners<'c>(
        &mut self,
        colours: &'c mut CornerColours,
        level: usize,
        llf: [i32; 3],
        trb: [i32; 3],
        mut colour: impl FnMut(usize, [i32; 3]) -> [f32; 4],
    ) -> &'c [[f32; 4]; 8] {
        let new = CornerFrame::new(level, llf, trb);
        if new.same_place(&self.cur) {
            Self::fill(
                &self.cur,
                &mut colours.cur,
                &mut colours.have_cur,
                &mut colour,
            );
            return &colours.cur;
        }
        if new.same_place(&self.old) {
            // Back to the frame before: restored whole.
            std::mem::swap(&mut self.cur, &mut self.old);
            std::mem::swap(&mut colours.cur, &mut colours.old);
            std::mem::swap(&mut colours.have_cur, &mut colours.have_old);
            Self::fill(
                &self.cur,
                &mut colours.cur,
                &mut colours.have_cur,
                &mut colour,
            );
            return &colours.cur;
        }
        Self::fill(
            &self.cur,
            &mut colours.cur,
            &mut colours.have_cur,
            &mut colour,
        );
        if new.level == self.cur.level && new.llf == self.cur.llf {
            // "The frame stayed": only the upper indices changed (a low face, T-1). Every
            // corner keeps the cell it held; the frame before is not replaced.
            let held = self.cur.held;
            self.cur = new;
            self.cur.held = held;
            return &colours.cur;
        }
        self.old = self.cur;
        colours.old = colours.cur;
        colours.have_old = true;
        // Per axis: 0 stayed, 1 moved up, 2 moved down, 3 elsewhere (all read anew).
        let mut shift = [3u8; 3];
        if new.level == self.cur.level {
            for (a, s) in shift.iter_mut().enumerate() {
                *s = if new.lower(a) == self.cur.lower(a) {
                    0
                } else if new.lower(a) == self.cur.upper(a) {
                    1
                } else if new.upper(a) == self.cur.lower(a) {
                    2
                } else {
                    3
                };
            }
            if shift.contains(&3) {
                shift = [3; 3];
            }
        }
        let prev = self.cur;
        let prev_colours = colours.cur;
        let mut next = new;
        for s in 0..8 {
            // The corner of the previous frame this one is kept from, if any.
            let mut from = Some(0usize);
            for (a, &sh) in shift.iter().enumerate() {
                let bit = corner_bit(s, a);
                let src_bit = match (sh, bit) {
                    (0, b) => b,
                    (1, false) => true,
                    (2, true) => false,
                    _ => {
                        from = None;
                        break;
                    }
                };
                from = from.map(|f| f | (src_bit as usize) << (2 - a));
            }
            match from {
                Some(f) => {
                    for (a, c) in prev.cell(f).into_iter().enumerate() {
                        let off = c - next.lower(a);
                        debug_assert!((-1..=1).contains(&off), "corner {s} holds {c} on axis {a}");
                        next.set_held(s, a, off);
                    }
                    colours.cur[s] = prev_colours[f];
                }
                None => {
                    let cell = next.cell(s);
                    colours.cur[s] = colour(level, cell);
                }
            }
        }
        self.cur = next;
        &colours.cur
    }

    /// Computes `vals` from the cells `frame` holds, unless `have`.
    fn fill(
        frame: &CornerFrame,
        vals: &mut [[f32; 4]; 8],
        have: &mut bool,
        colour: &mut impl FnMut(usize, [i32; 3]) -> [f32; 4],
    ) {
        if *have || frame.level == 0 {
            return;
        }
        for (s, v) in vals.iter_mut().enumerate() {
            *v = colour(frame.level as usize, frame.cell(s));
        }
        *have = true;
    }
}

/// The trilinear blend of eight corners (corner order as in [`CornerFrame`]) with weights
/// `w` (the upper corners' share per axis), x first, then y, then z, as the original
/// blends; clamped to [0, 1].
pub(super) fn blend(c: &[[f32; 4]; 8], w: [f32; 3]) -> [f32; 4] {
    let lerp = |a: [f32; 4], b: [f32; 4], t: f32| [0, 1, 2, 3].map(|i| (b[i] - a[i]) * t + a[i]);
    let x00 = lerp(c[0], c[4], w[0]);
    let x01 = lerp(c[1], c[5], w[0]);
    let x10 = lerp(c[2], c[6], w[0]);
    let x11 = lerp(c[3], c[7], w[0]);
    let y0 = lerp(x00, x10, w[1]);
    let y1 = lerp(x01, x11, w[1]);
    lerp(y0, y1, w[2]).map(|x| x.clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A colour that names its cell, so tests see which cell a corner holds.
    fn colour(level: usize, c: [i32; 3]) -> [f32; 4] {
        [level as f32, c[0] as f32, c[1] as f32, c[2] as f32]
    }

    fn at(
        cache: &mut CornerCache,
        col: &mut CornerColours,
        llf: [i32; 3],
        trb: [i32; 3],
    ) -> [[f32; 4]; 8] {
        *cache.corners(col, 6, llf, trb, colour)
    }

    #[test]
    fn corners_inside_the_volume_hold_their_own_cells() {
        let (mut c, mut col) = (CornerCache::default(), CornerColours::new());
        for (llf, trb) in [
            ([3, 4, 5], [4, 5, 6]),
            ([4, 4, 5], [5, 5, 6]),
            ([4, 4, 4], [5, 5, 5]),
            ([3, 3, 3], [4, 4, 4]),
            ([4, 4, 4], [5, 5, 5]),
            ([47, 4, 4], [47, 5, 5]),
            ([46, 4, 4], [47, 5, 5]),
        ] {
            let v = at(&mut c, &mut col, llf, trb);
            for (s, v) in v.iter().enumerate() {
                let want = [0, 1, 2].map(|a| if corner_bit(s, a) { trb[a] } else { llf[a] });
                assert_eq!(*v, colour(6, want), "frame {llf:?}-{trb:?} corner {s}");
            }
        }
    }

    #[test]
    fn a_low_face_keeps_the_upper_corners_of_the_frame_before() {
        let (mut c, mut col) = (CornerCache::default(), CornerColours::new());
        // Above the first centre on x: the frame (0, 1); then below it: (0, 0), whose
        // upper x corners keep cell 1 (quirk T-1).
        at(&mut c, &mut col, [0, 23, 46], [1, 24, 47]);
        let v = at(&mut c, &mut col, [0, 23, 46], [0, 24, 47]);
        assert_eq!(v[0b100], colour(6, [1, 23, 46]));
        assert_eq!(v[0b000], colour(6, [0, 23, 46]));
        // A move down in z keeps the stale x corners of the lower z layer.
        let v = at(&mut c, &mut col, [0, 23, 45], [0, 24, 46]);
        assert_eq!(v[0b101], colour(6, [1, 23, 46]));
        assert_eq!(v[0b100], colour(6, [0, 23, 45]));
    }

    #[test]
    fn the_state_alone_gives_the_same_colours_in_another_piece() {
        let (mut c, mut col) = (CornerCache::default(), CornerColours::new());
        at(&mut c, &mut col, [0, 2, 2], [1, 3, 3]);
        at(&mut c, &mut col, [0, 2, 2], [0, 3, 3]);
        at(&mut c, &mut col, [0, 2, 1], [0, 3, 2]);
        // A piece behind gets the cache without colours, and continues.
        let mut handed = c;
        let mut fresh = CornerColours::new();
        for (llf, trb) in [
            ([0, 2, 1], [0, 3, 2]),
            ([0, 2, 2], [0, 3, 3]),
            ([0, 2, 0], [0, 3, 1]),
        ] {
            assert_eq!(
                at(&mut c, &mut col, llf, trb),
                at(&mut handed, &mut fresh, llf, trb)
            );
        }
    }

    #[test]
    fn the_state_is_small() {
        assert_eq!(std::mem::size_of::<CornerCache>(), 28);
    }

    #[test]
    fn blend_weights_the_upper_corners() {
        let mut c = [[0.0; 4]; 8];
        c[0b111] = [1.0; 4];
        assert_eq!(blend(&c, [1.0, 1.0, 1.0]), [1.0; 4]);
        assert_eq!(blend(&c, [0.5, 1.0, 1.0]), [0.5; 4]);
        assert_eq!(blend(&c, [0.0, 1.0, 1.0]), [0.0; 4]);
    }
}
