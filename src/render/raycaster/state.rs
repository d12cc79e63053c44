//! The state of a ray between the pieces of a split volume, and of every ray of a view.

use super::corners::CornerCache;
use crate::color::Rgba8;
use crate::image::Image;

/// The state of one ray where it leaves a piece of a split volume: the premultiplied
/// colour and opacity accumulated so far (each in `[0, 1]`, not yet rounded to bytes),
/// whether the Opacity Limit has stopped it, and where its walk stands. A ray continued
/// through the next piece from this state takes up the walk where it paused, and so takes
/// exactly the steps the unsplit ray would take there: the pieces of a split volume
/// rendered front to back give the unsplit picture, bit for bit.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RayState {
    /// Accumulated premultiplied red, green, blue and opacity.
    pub rgba: [f32; 4],
    /// The ray was stopped by the Opacity Limit (it is rescaled to full opacity when it
    /// becomes a pixel).
    pub terminated: bool,
    /// Where the ray's walk through the full volume's pyramid stands.
    pub walk: WalkPoint,
    /// Trilinear mode with the original's corners (quirk T-1): the ray's corner cache,
    /// which the next piece takes up (`None`: a fresh ray's, or another mode).
    pub corners: Option<CornerCache>,
}

/// How far a ray's walk has come ([`RayState::walk`]).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum WalkPhase {
    /// Not started: the first piece the ray meets starts it where the ray enters the full
    /// volume's box.
    #[default]
    Fresh,
    /// Paused where the ray left a piece: the piece holding that point takes it up.
    Paused,
    /// Ended: the ray left the volume, passed yon or was stopped by the Opacity Limit.
    Ended,
}

/// Where a paused walk stands: the cell it was about to enter and the ray parameter there,
/// in the full volume's lattice (so any piece can take it up).
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WalkPoint {
    /// Fresh, paused or ended.
    pub phase: WalkPhase,
    /// Pyramid level of the cell (0 = root).
    pub level: u8,
    /// Index of the cell at that level, in the full volume's lattice.
    pub idx: [u32; 3],
    /// World units along the ray from where it enters the full volume's box (the walk's
    /// start, on the fixed-point lattice).
    pub t: f32,
}

impl WalkPoint {
    /// A walk not yet started.
    pub const FRESH: WalkPoint = WalkPoint {
        phase: WalkPhase::Fresh,
        level: 0,
        idx: [0; 3],
        t: 0.0,
    };
}

impl RayState {
    /// A ray that has met nothing yet.
    pub const CLEAR: RayState = RayState {
        rgba: [0.0; 4],
        terminated: false,
        walk: WalkPoint::FRESH,
        corners: None,
    };

    /// The pixel of a finished ray: a ray stopped by the Opacity Limit is divided by its
    /// opacity and made opaque (semantics §5.6), then every channel is truncated to a byte.
    #[inline]
    pub fn to_pixel(self) -> Rgba8 {
        let [mut r, mut g, mut b, mut a] = self.rgba;
        if self.terminated {
            let inv = 1.0 / a;
            r = (r * inv).clamp(0.0, 1.0);
            g = (g * inv).clamp(0.0, 1.0);
            b = (b * inv).clamp(0.0, 1.0);
            a = 1.0;
        }
        bytes_of([r, g, b, a])
    }
}

/// [`trn8`](crate::color::trn8) of each channel, the four at once on x86-64 (SSE2): `max` with 0 first (which
/// also turns a NaN into 0, as the cast in `trn8` does), then `min` with 1, ×255 and the
/// truncating conversion; the same bytes as `trn8` for every input.
#[inline(always)]
fn bytes_of(c: [f32; 4]) -> Rgba8 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of x86-64; the loads and stores are of local arrays.
        unsafe {
            let v = _mm_loadu_ps(c.as_ptr());
            // `maxps` returns its second operand when either is NaN.
            let v = _mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), _mm_set1_ps(1.0));
            let i = _mm_cvttps_epi32(_mm_mul_ps(v, _mm_set1_ps(255.0)));
            let w = _mm_packs_epi32(i, i);
            let b = _mm_packus_epi16(w, w);
            Rgba8((_mm_cvtsi128_si32(b) as u32).to_le_bytes())
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    Rgba8(c.map(crate::color::trn8))
}

/// The state of every ray of a view (row 0 at the top, as in [`Image`]), passed from each
/// piece of a split volume to the piece behind it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RayStates {
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
    /// One state per pixel, row-major.
    pub states: Vec<RayState>,
}

impl RayStates {
    /// Rays that have met nothing yet.
    pub fn new(width: usize, height: usize) -> Self {
        RayStates {
            width,
            height,
            states: vec![RayState::CLEAR; width * height],
        }
    }

    /// Makes every ray one that has met nothing yet (keeping the allocation).
    pub fn clear(&mut self) {
        self.states.fill(RayState::CLEAR);
    }

    /// The finished image.
    pub fn to_image(&self) -> Image {
        let mut img = Image::new(self.width, self.height);
        self.write_rows(&mut img, 0);
        img
    }

    /// Writes these finished rays, a band of the view whose top row is image row `y0`,
    /// as pixels into rows `y0 ..` of `img` (clipped to the image; nothing is written when
    /// the widths differ).
    pub fn write_rows(&self, img: &mut Image, y0: usize) {
        if img.width != self.width {
            return;
        }
        let at = (y0 * img.width).min(img.pixels.len());
        for (p, s) in img.pixels[at..].iter_mut().zip(&self.states) {
            *p = s.to_pixel();
        }
    }

    /// [`RayStates::write_rows`], then [`RayStates::clear`], in one pass over the states
    /// (a tree's root keeps a tile's states for the next frame's tiles once it has its
    /// pixels: at 512² a tile of 64 rows is 2.4 MB of states, more than a core's cache,
    /// so a second pass read them all from memory again).
    pub fn write_rows_and_clear(&mut self, img: &mut Image, y0: usize) {
        let rows = self.states.len().div_ceil(self.width.max(1));
        self.write_rows_and_clear_part(img, y0, 0..rows);
    }

    /// [`RayStates::write_rows_and_clear`] for rows `rows` of this band only (its row 0
    /// being image row `y0`): their pixels written where they lie in the image, their
    /// states cleared, the other rows left as they are. A band's rows written part after
    /// part give what one call gives.
    pub fn write_rows_and_clear_part(
        &mut self,
        img: &mut Image,
        y0: usize,
        rows: std::ops::Range<usize>,
    ) {
        let w = self.width;
        if img.width != w {
            return self.clear_rows(rows);
        }
        let part = self.rows_mut(rows.clone());
        let at = ((y0 + rows.start) * w).min(img.pixels.len());
        let n = (img.pixels.len() - at).min(part.len());
        for (p, s) in img.pixels[at..].iter_mut().zip(part.iter_mut()) {
            *p = s.to_pixel();
            *s = RayState::CLEAR;
        }
        part[n..].fill(RayState::CLEAR);
    }

    /// Makes the rays of rows `rows` of this band ones that have met nothing yet.
    pub fn clear_rows(&mut self, rows: std::ops::Range<usize>) {
        self.rows_mut(rows).fill(RayState::CLEAR);
    }

    /// The states of rows `rows` of this band (clipped to the band).
    fn rows_mut(&mut self, rows: std::ops::Range<usize>) -> &mut [RayState] {
        let n = self.states.len();
        let s0 = (rows.start * self.width).min(n);
        let s1 = (rows.end * self.width).clamp(s0, n);
        &mut self.states[s0..s1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Writing a band's pixels and clearing its states in one pass gives the pixels
    /// `write_rows` gives and the states `clear` gives, also for a band that runs past
    /// the image's last row.
    #[test]
    fn write_rows_and_clear_is_write_rows_then_clear() {
        let mut band = RayStates::new(3, 2);
        for (k, s) in band.states.iter_mut().enumerate() {
            s.rgba = [0.1 * k as f32, 0.2, 0.05 * k as f32, 0.5];
            s.terminated = k % 2 == 0;
            s.walk.phase = WalkPhase::Paused;
        }
        for y0 in [0, 1, 2] {
            let (mut a, mut b) = (Image::new(3, 3), Image::new(3, 3));
            let mut kept = band.clone();
            band.write_rows(&mut a, y0);
            kept.write_rows_and_clear(&mut b, y0);
            assert_eq!(a, b, "y0 = {y0}");
            assert!(kept.states.iter().all(|s| *s == RayState::CLEAR));
            assert_ne!(a, Image::new(3, 3));
        }
    }

    /// A band written and cleared a few rows at a time gives the pixels and states one
    /// pass gives, also past the image's last row.
    #[test]
    fn a_band_written_in_parts_is_written_whole() {
        let mut band = RayStates::new(3, 5);
        for (k, s) in band.states.iter_mut().enumerate() {
            s.rgba = [0.05 * k as f32, 0.2, 0.01 * k as f32, 0.6];
            s.terminated = k % 3 == 0;
        }
        for y0 in [0, 2, 4] {
            let (mut a, mut b) = (Image::new(3, 6), Image::new(3, 6));
            let mut whole = band.clone();
            whole.write_rows_and_clear(&mut a, y0);
            let mut parts = band.clone();
            for r in (0..5).step_by(2) {
                parts.write_rows_and_clear_part(&mut b, y0, r..r + 2);
            }
            assert_eq!(a, b, "y0 = {y0}");
            assert_eq!(whole, parts);
        }
    }

    /// The four-at-once conversion gives `trn8`'s byte for every kind of value: NaN,
    /// infinities, both zeros, negatives, values above 1, and a sweep over `[0, 1]` that
    /// meets every byte boundary.
    #[test]
    fn bytes_of_matches_trn8() {
        let mut values = vec![
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            0.0,
            -0.0,
            -1e-30,
            -2.5,
            1.0,
            1.0 + f32::EPSILON,
            7.0,
            f32::MIN_POSITIVE,
        ];
        for k in 0..=255u32 {
            let x = k as f32 / 255.0;
            values.extend([
                x,
                f32::from_bits(x.to_bits().saturating_sub(1)),
                f32::from_bits(x.to_bits() + 1),
            ]);
        }
        for (n, &x) in values.iter().enumerate() {
            let c = [
                x,
                values[(n + 1) % values.len()],
                0.5,
                values[(n + 7) % values.len()],
            ];
            assert_eq!(bytes_of(c).0, c.map(crate::color::trn8), "{c:?}");
        }
    }
}
