//! Lighting (semantics §5.8): the program's fixed directional light, diffuse shading with
//! the unnormalised opacity gradient, optional specular highlights, and the fast-lighting
//! cache.
//!
//! All vectors here are in **object space** unless said otherwise. Gradients are the
//! stored signed bytes of a [`Cell`](crate::sample::Cell): the opacity gradient, which
//! points *into* denser material (the negative surface normal).
//!
//! The light is white, the ambient term grey, so a light "colour" is one factor applied
//! to r, g and b alike.

use crate::color::{b2f, max0, min1, trn8};
use glam::{Mat3, Vec3};

/// The light's direction of travel in world space: `normalize(0, −10, −10)` (from above and
/// from the default viewer's side). Not user-settable in the original.
pub const WORLD_LIGHT_TRAVEL: Vec3 = Vec3::new(
    0.0,
    -std::f32::consts::FRAC_1_SQRT_2,
    -std::f32::consts::FRAC_1_SQRT_2,
);

/// The ambient light level (grey).
pub const AMBIENT: f32 = 0.6;

/// Specular highlights are applied only when `cos β` exceeds this.
pub const SPECULAR_MIN_COS: f32 = 0.75;

/// Entries of the fast-lighting cache: 5 bits per gradient component.
pub const FAST_BINS: usize = 1 << 15;

/// The original's byte vector (`gBVector`): each component stored as `trunc(127·x)`.
#[inline]
pub fn quantise_dir(v: Vec3) -> [i32; 3] {
    [
        (127.0 * v.x) as i32,
        (127.0 * v.y) as i32,
        (127.0 * v.z) as i32,
    ]
}

/// The fast-lighting bin of a gradient: the top 5 bits of each component's two's-complement
/// byte, x at bits 10–14, y at 5–9, z at 0–4.
#[inline]
pub fn fast_bin(g: [i8; 3]) -> usize {
    ((g[0] as u8 as usize >> 3) << 10)
        | ((g[1] as u8 as usize >> 3) << 5)
        | (g[2] as u8 as usize >> 3)
}

/// The centre of a bin along one component: bytes `b·8 ..= b·8+7` read as two's
/// complement, so the centre is `lo + 3.5`.
#[inline]
fn bin_centre(b: usize) -> f32 {
    (((b << 3) as u8) as i8) as f32 + 3.5
}

/// `(b as i8) as f32 / 127.0` for every byte `b` (a gradient component's two's-complement
/// byte), computed at compile time.
static OVER_127: [f32; 256] = {
    let mut t = [0.0f32; 256];
    let mut b = 0;
    while b < 256 {
        t[b] = (b as u8 as i8) as f32 / 127.0;
        b += 1;
    }
    t
};

/// The light as the ray caster uses it for one model rotation: the quantised direction of
/// travel in object space and the specular table.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// The direction of travel in object space, quantised: `q/127` with
    /// `q = trunc(127·x)` of the renormalised, rotated direction.
    pub dir: Vec3,
    /// `K[i] ≈ 2·(i/255)^20`, the specular weight for `cos β = i/255`.
    pub k_table: [f32; 256],
}

/// The specular table `K` of [`Light::k_table`], the same for every light: computed once
/// (256 `powf`s, which every render's light, and every tile of a split tree's, repeated).
fn specular_table() -> &'static [f32; 256] {
    static TABLE: std::sync::OnceLock<[f32; 256]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let mut k_table = [0.0f32; 256];
        let mut x = 0.0f32;
        for (i, k) in k_table.iter_mut().enumerate() {
            if i > 0 {
                x = (x + 1.0 / 255.0).min(1.0);
            }
            *k = 2.0 * x.powf(20.0);
        }
        k_table
    })
}

impl Light {
    /// The program's light for model rotation `model` (object → world): the world
    /// direction is quantised as a byte vector, read back as `q/127`, rotated by `Mᵀ`,
    /// renormalised and quantised again.
    pub fn for_model(model: &Mat3) -> Self {
        let q0 = quantise_dir(Vec3::new(0.0, -10.0, -10.0).normalize());
        let w = Vec3::new(
            q0[0] as f32 / 127.0,
            q0[1] as f32 / 127.0,
            q0[2] as f32 / 127.0,
        );
        let o = (model.transpose() * w).normalize_or_zero();
        let q = quantise_dir(o);
        let dir = Vec3::new(
            q[0] as f32 / 127.0,
            q[1] as f32 / 127.0,
            q[2] as f32 / 127.0,
        );
        Light {
            dir,
            k_table: *specular_table(),
        }
    }

    /// The diffuse light factor for gradient `n` (integer units, may be fractional for bin
    /// centres): `min(1, ambient + max(0, (n/127)·l/√3))` – `n` is not normalised, so
    /// brightness grows with gradient strength (quirk C-39 kept).
    #[inline]
    pub fn diffuse(&self, n: Vec3) -> f32 {
        let cos = ((n / 127.0).dot(self.dir) / 3f32.sqrt()).max(0.0);
        (AMBIENT + cos).min(1.0)
    }

    /// [`Light::diffuse`] of a stored gradient, bit for bit, with the three divisions
    /// `g/127` read from a table.
    #[inline]
    pub fn diffuse_grad(&self, g: [i8; 3]) -> f32 {
        let n = Vec3::new(
            OVER_127[g[0] as u8 as usize],
            OVER_127[g[1] as u8 as usize],
            OVER_127[g[2] as u8 as usize],
        );
        let cos = max0(n.dot(self.dir) / 3f32.sqrt());
        min1(AMBIENT + cos)
    }

    /// The specular term for gradient `n` seen along unit ray direction `v` (object space),
    /// added to all four channels (alpha too, quirk C-6 kept): zero if `n = 0` or `n·l < 0`;
    /// else with `n̂ = n/|n|`, `μ = |n/127|/√3`, `r = l − 2(l·n̂)n̂`, `cos β = −v·r`,
    /// `min(1, μ·K[⌊255·cos β⌋])` when `cos β > 0.75`, 0 otherwise.
    #[inline]
    pub fn specular(&self, n: Vec3, v: Vec3) -> f32 {
        let len = n.length();
        if len == 0.0 || n.dot(self.dir) < 0.0 {
            return 0.0;
        }
        let nh = n / len;
        let mu = (len / 127.0) / 3f32.sqrt();
        let r = self.dir - nh * (2.0 * self.dir.dot(nh));
        let cos_b = -v.dot(r);
        if cos_b > SPECULAR_MIN_COS {
            let i = ((255.0 * cos_b) as usize).min(255);
            (mu * self.k_table[i]).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

/// The original's fast-lighting table made deterministic
/// ([`FastLightCache::BinCentre`](super::FastLightCache::BinCentre)): every one of the 32768
/// bins is evaluated once per render at the bin's **centre** gradient and stored as a byte
/// (`trn8`), as the original stored its entries. (The original filled a bin with the first gradient that
/// happened to fall in it, which depends on trace order and threads – quirk C-12 fixed.)
/// The specular table uses one view direction for the whole image: the camera's viewing
/// direction mapped into object space (the original used the unrotated world direction,
/// also part of C-12, fixed).
#[derive(Clone, Debug)]
pub struct FastLight {
    /// Diffuse factors `b2f(trn8(diffuse(centre)))`, indexed by [`fast_bin`].
    pub diffuse: Vec<f32>,
    /// Specular terms `b2f(trn8(specular(centre, view)))`, or empty when specular is off.
    pub specular: Vec<f32>,
}

impl FastLight {
    /// Builds the tables for `light`; `view` is the object-space viewing direction used for
    /// the specular table, which is built only when `specular` is set.
    pub fn new(light: &Light, view: Vec3, specular: bool) -> Self {
        let centre = |bin: usize| {
            Vec3::new(
                bin_centre(bin >> 10),
                bin_centre((bin >> 5) & 31),
                bin_centre(bin & 31),
            )
        };
        let diffuse = (0..FAST_BINS)
            .map(|b| b2f(trn8(light.diffuse(centre(b)))))
            .collect();
        let specular = if specular {
            (0..FAST_BINS)
                .map(|b| b2f(trn8(light.specular(centre(b), view))))
                .collect()
        } else {
            Vec::new()
        };
        FastLight { diffuse, specular }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn light_direction_is_quantised_twice() {
        let l = Light::for_model(&Mat3::IDENTITY);
        assert_eq!(quantise_dir(WORLD_LIGHT_TRAVEL), [0, -89, -89]);
        assert_eq!(l.dir, Vec3::new(0.0, -89.0 / 127.0, -89.0 / 127.0));
        // Rotating the model by 90° about x turns the object-space light.
        let m = crate::camera::Orientation::rotation(90.0, Vec3::X).0;
        let r = Light::for_model(&m);
        assert_eq!(quantise_dir(r.dir * 1.0001), [0, -89, 89]);
    }

    /// The table form equals the division form bit for bit, for every stored gradient
    /// under a few light directions; and `b2f` equals `c / 255`.
    #[test]
    fn diffuse_grad_is_diffuse_bit_for_bit() {
        for axis in [
            Vec3::X,
            Vec3::new(0.3, 1.0, -0.2),
            Vec3::new(-1.0, 0.2, 0.7),
        ] {
            let m = crate::camera::Orientation::rotation(37.0, axis).0;
            let l = Light::for_model(&m);
            for x in (-128i32..128).step_by(3) {
                for y in -128i32..128 {
                    for z in (-128i32..128).step_by(5) {
                        let g = [x as i8, y as i8, z as i8];
                        let n = Vec3::new(x as f32, y as f32, z as f32);
                        assert_eq!(l.diffuse_grad(g).to_bits(), l.diffuse(n).to_bits(), "{g:?}");
                    }
                }
            }
        }
        for c in 0..=255u8 {
            assert_eq!(b2f(c).to_bits(), (c as f32 / 255.0).to_bits());
        }
    }

    #[test]
    fn diffuse_uses_the_unnormalised_gradient() {
        let l = Light::for_model(&Mat3::IDENTITY);
        assert_eq!(l.diffuse(Vec3::ZERO), AMBIENT);
        // Gradient pointing along the light's travel: cos = |n|·|l|/(127·√3).
        let n = Vec3::new(0.0, -50.0, -50.0);
        let expect = AMBIENT + (50.0 * 2.0 * 89.0 / 127.0) / 127.0 / 3f32.sqrt();
        assert!((l.diffuse(n) - expect).abs() < 1e-6);
        assert_eq!(l.diffuse(-n), AMBIENT);
        assert_eq!(l.diffuse(Vec3::new(0.0, -127.0, -127.0)), 1.0);
    }

    #[test]
    fn specular_peaks_on_the_mirror_direction() {
        let l = Light::for_model(&Mat3::IDENTITY);
        assert!((l.k_table[255] - 2.0).abs() < 1e-3 && l.k_table[0] == 0.0);
        // Surface facing +z (gradient −z): light from (0,+y,+z) reflects to (0,+y,...)...
        let n = Vec3::new(0.0, 0.0, -100.0);
        let nh = Vec3::new(0.0, 0.0, -1.0);
        let r = l.dir - nh * (2.0 * l.dir.dot(nh));
        let v = -r.normalize();
        let s = l.specular(n, v);
        let mu = 100.0 / 127.0 / 3f32.sqrt();
        assert!(s > 0.9 * mu && s <= 1.0, "{s}");
        assert_eq!(l.specular(n, Vec3::Z), 0.0);
        assert_eq!(l.specular(-n, v), 0.0);
        assert_eq!(l.specular(Vec3::ZERO, v), 0.0);
    }

    #[test]
    fn fast_bins_and_centres() {
        assert_eq!(fast_bin([0, 0, 0]), 0);
        assert_eq!(fast_bin([7, 7, 7]), 0);
        assert_eq!(fast_bin([-1, 0, 8]), (31 << 10) | 1);
        assert_eq!(bin_centre(0), 3.5);
        assert_eq!(bin_centre(31), -4.5);
        assert_eq!(bin_centre(16), -124.5);
        let l = Light::for_model(&Mat3::IDENTITY);
        let f = FastLight::new(&l, -Vec3::Z, true);
        assert_eq!(f.diffuse.len(), FAST_BINS);
        assert_eq!(f.specular.len(), FAST_BINS);
        assert_eq!(
            f.diffuse[fast_bin([0, 0, 0])],
            b2f(trn8(l.diffuse(Vec3::splat(3.5))))
        );
    }
}
