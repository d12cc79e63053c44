//! Colours: the byte colour ([`Rgba8`]) used by transfer functions, sample-volume cells and
//! pixels, the float colour used for lighting and accumulation, and the original's
//! conversion helpers between them (semantics §0.2). Each helper is used at exactly the
//! sites where the original used it, because byte-level agreement depends on it.

use serde::{Deserialize, Serialize};

/// Four unsigned bytes `(r, g, b, a)`, 0..=255.
///
/// Transfer-function outputs and sample-volume cells hold *straight* (not premultiplied)
/// colour; image pixels hold *premultiplied* colour.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(C)]
pub struct Rgba8(pub [u8; 4]);

impl Rgba8 {
    /// Fully transparent black `(0, 0, 0, 0)`.
    pub const CLEAR: Rgba8 = Rgba8([0, 0, 0, 0]);

    /// Builds a colour from its four channels.
    #[inline]
    pub const fn new(r: u8, g: u8, b: u8, a: u8) -> Self {
        Rgba8([r, g, b, a])
    }
    /// Red channel.
    #[inline]
    pub const fn r(self) -> u8 {
        self.0[0]
    }
    /// Green channel.
    #[inline]
    pub const fn g(self) -> u8 {
        self.0[1]
    }
    /// Blue channel.
    #[inline]
    pub const fn b(self) -> u8 {
        self.0[2]
    }
    /// Alpha (opacity) channel.
    #[inline]
    pub const fn a(self) -> u8 {
        self.0[3]
    }
    /// The colour as four floats `c/255` (the original's `b2f`).
    #[inline]
    pub fn to_f32(self) -> [f32; 4] {
        self.0.map(b2f)
    }
}

/// Byte → float: `c / 255` (read from a table of those quotients, so no division runs).
#[inline]
pub fn b2f(c: u8) -> f32 {
    B2F[c as usize]
}

/// `c as f32 / 255.0` for every byte `c`, computed at compile time (the same IEEE
/// quotients as at run time).
static B2F: [f32; 256] = {
    let mut t = [0.0f32; 256];
    let mut c = 0;
    while c < 256 {
        t[c] = c as f32 / 255.0;
        c += 1;
    }
    t
};

/// Float → byte by rounding: `⌊255·x + 0.5⌋`, clamped to 0..=255 (the original left out of
/// range values undefined; clamping is what a user expects). Used for SSum outputs,
/// GradTable alpha and quality bytes.
#[inline]
pub fn rnd8(x: f32) -> u8 {
    let v = (255.0f32 * x + 0.5).floor();
    v.clamp(0.0, 255.0) as u8
}

/// Float → byte by truncation after clamping to [0, 1]: `⌊255·clamp(x)⌋`. Used for pixels
/// and fast-lighting table entries.
#[inline]
pub fn trn8(x: f32) -> u8 {
    (255.0f32 * clamp01(x)) as u8
}

/// `x.min(1.0)`, NaN included (→ 1), as two plain instructions: the standard library's
/// `min` spends several more on its NaN rule.
#[inline(always)]
pub fn min1(x: f32) -> f32 {
    if x < 1.0 {
        x
    } else {
        1.0
    }
}

/// `x.max(0.0)`, NaN included (→ 0); a zero of either sign may come back as `+0` (as
/// `f32::max` allows).
#[inline(always)]
pub fn max0(x: f32) -> f32 {
    if x > 0.0 {
        x
    } else {
        0.0
    }
}

/// `x.clamp(0.0, 1.0)`, NaN included (stays NaN), without the standard library's checks.
#[inline(always)]
#[allow(clippy::manual_clamp)] // the point: `clamp` adds checks this does not need
pub fn clamp01(x: f32) -> f32 {
    if x > 1.0 {
        1.0
    } else if x < 0.0 {
        0.0
    } else {
        x
    }
}

/// Integer → byte colour component: values above 255 saturate at 255; negative values wrap
/// modulo 256, as in the original.
#[inline]
pub fn sat8(v: i64) -> u8 {
    if v > 255 {
        255
    } else {
        (v & 0xff) as u8
    }
}

/// Weighted colour: per channel `sat8(trunc(w·c))` (truncation toward zero). A negative
/// weight gives 0 (quirk C-5 fixed: the original wrapped).
#[inline]
pub fn bmul(c: Rgba8, w: f32) -> Rgba8 {
    if w == 1.0 {
        return c; // exact, and by far the most common weight
    }
    // `as u8` truncates toward zero and saturates (NaN → 0): exactly sat8(trunc(·)) with
    // negatives clamped, without a call to `truncf`.
    Rgba8(c.0.map(|x| (w * x as f32) as u8))
}

/// Saturating per-channel sum `min(c1 + c2, 255)`.
#[inline]
pub fn badd(c1: Rgba8, c2: Rgba8) -> Rgba8 {
    Rgba8([
        c1.0[0].saturating_add(c2.0[0]),
        c1.0[1].saturating_add(c2.0[1]),
        c1.0[2].saturating_add(c2.0[2]),
        c1.0[3].saturating_add(c2.0[3]),
    ])
}

/// Alpha scaling: `a ← trunc(a·f)`, colour untouched (Mask).
#[inline]
pub fn ascale(c: Rgba8, f: f32) -> Rgba8 {
    let a = (c.0[3] as f32 * f) as u8; // truncates toward zero, saturates
    Rgba8([c.0[0], c.0[1], c.0[2], a])
}

/// "Alpha scaled" view: `(r·a >> 8, g·a >> 8, b·a >> 8, a)`.
#[inline]
pub fn aweight(c: Rgba8) -> Rgba8 {
    let a = c.0[3] as u32;
    Rgba8([
        ((c.0[0] as u32 * a) >> 8) as u8,
        ((c.0[1] as u32 * a) >> 8) as u8,
        ((c.0[2] as u32 * a) >> 8) as u8,
        c.0[3],
    ])
}

#[cfg(test)]
mod fast_min_max_tests {
    use super::*;

    #[test]
    fn fast_min_max_agree_with_the_library() {
        let xs = [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -0.0,
            0.0,
            1.0,
            -1.0,
            0.5,
            1.0 + f32::EPSILON,
            -f32::MIN_POSITIVE,
            f32::MIN_POSITIVE,
            3e38,
        ];
        for x in xs {
            assert_eq!(min1(x).to_bits(), x.min(1.0).to_bits(), "min1({x})");
            assert_eq!(max0(x), x.max(0.0), "max0({x})");
            let (a, b) = (clamp01(x), x.clamp(0.0, 1.0));
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "clamp01({x})"
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quality_bytes_match_the_original() {
        assert_eq!(rnd8(0.9), 230);
        assert_eq!(rnd8(0.05), 13);
    }

    #[test]
    fn sat8_saturates_high_and_wraps_low() {
        assert_eq!(sat8(300), 255);
        assert_eq!(sat8(-1), 255);
        assert_eq!(sat8(12), 12);
    }

    #[test]
    fn bmul_truncates_and_badd_saturates() {
        let c = Rgba8::new(255, 3, 100, 7);
        assert_eq!(bmul(c, 0.5), Rgba8::new(127, 1, 50, 3));
        assert_eq!(bmul(c, 1.0), c);
        assert_eq!(bmul(c, -1.0), Rgba8::CLEAR);
        assert_eq!(
            badd(c, Rgba8::new(1, 1, 200, 1)),
            Rgba8::new(255, 4, 255, 8)
        );
    }

    #[test]
    fn trn8_truncates() {
        assert_eq!(trn8(0.999), 254);
        assert_eq!(trn8(1.5), 255);
        assert_eq!(trn8(-0.2), 0);
    }
}
