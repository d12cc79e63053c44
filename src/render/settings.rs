//! The renderer's settings (semantics §5.10): option flags, quality bytes, opacity scale,
//! and the view (camera, model rotation, image size) a render is made for.

use crate::camera::Camera;
use glam::Mat3;

/// The option flags of the original's Renderer dialog (`set_control`). The defaults are the
/// GUI's: lighting and fast lighting on, everything else off (option word 6).
#[derive(Copy, Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct RenderOptions {
    /// Shade cells with the fixed directional light (option bit 2).
    pub use_light: bool,
    /// Use the per-gradient-bin lighting cache instead of exact lighting (bit 4).
    pub fast_light: bool,
    /// Add specular highlights (bit 32); they add opacity too (quirk C-6).
    pub specular: bool,
    /// 3D mipmapping (bit 64, semantics §5.7): where rays are farther apart than voxels,
    /// cells of two levels matching the ray spacing are blended and the walk goes no
    /// deeper (see [`MipmapBlend`] for the blend factor's start value).
    pub mipmap: bool,
    /// Trilinear interpolation (bit 16, semantics §5.9): leaves that fail the accuracy
    /// test are integrated with trilinearly interpolated lit colours (adaptive midpoint
    /// rule); cells that pass it stay constant (quirk C-35 kept).
    pub trilinear: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            use_light: true,
            fast_light: true,
            specular: false,
            mipmap: false,
            trilinear: false,
        }
    }
}

impl RenderOptions {
    /// All options off (option word 0).
    pub const NONE: RenderOptions = RenderOptions {
        use_light: false,
        fast_light: false,
        specular: false,
        mipmap: false,
        trilinear: false,
    };

    /// The original's option word: 2 lighting, 4 fast lighting, 16 trilinear, 32 specular,
    /// 64 mipmap.
    pub fn bits(&self) -> u32 {
        (self.use_light as u32) << 1
            | (self.fast_light as u32) << 2
            | (self.trilinear as u32) << 4
            | (self.specular as u32) << 5
            | (self.mipmap as u32) << 6
    }

    /// Options from the original's option word (unknown bits ignored).
    pub fn from_bits(bits: u32) -> Self {
        RenderOptions {
            use_light: bits & 2 != 0,
            fast_light: bits & 4 != 0,
            trilinear: bits & 16 != 0,
            specular: bits & 32 != 0,
            mipmap: bits & 64 != 0,
        }
    }
}

/// The quality bytes (Quality dialog; not scriptable in the original).
#[derive(Copy, Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Quality {
    /// Opacity Limit: a ray stops before a cell once `round(255·A) ≥` this (0.90 → 230).
    pub opacity_limit: u8,
    /// Color Comp Error `E` in byte levels (0.05 → 13): a cell is accepted when its error
    /// byte is `≤ (1 − A)·E` (see [`AccuracyRule`]).
    pub color_comp_error: u8,
    /// Opacity Minimum: accepted cells whose alpha byte is below this are skipped.
    pub opacity_min: u8,
}

impl Default for Quality {
    fn default() -> Self {
        Quality {
            opacity_limit: 230,
            color_comp_error: 13,
            opacity_min: 3,
        }
    }
}

/// How the colour-error tolerance depends on the ray's accumulated opacity `A` (quirk C-1).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum AccuracyRule {
    /// The original's behaviour: accept when `error ≤ (1 − A)·E` (tightens as the ray
    /// becomes opaque).
    #[default]
    Tighten,
    /// The user's guide's intent (Danskin & Hanrahan): accept when `error·(1 − A) ≤ E`,
    /// i.e. `error ≤ E/(1 − A)` (loosens as the ray becomes opaque).
    Loosen,
}

/// How fast lighting (`fast_light`) caches its light factors. The original filled each of
/// 32768 gradient bins with the first gradient traced into it (quirk C-12: it depends on
/// the trace order); its renderer was single-threaded and traced rows from the bottom,
/// each left to right, so that order is a fact of its pictures, and [`FirstCome`]
/// reproduces it. Every choice is deterministic.
///
/// Measured against the original's pictures (`shared/reference/`, share of pixels within
/// 2 levels in every channel, mean of the largest channel difference):
///
/// | reference | `PerGradient` | `FirstCome` | `BinCentre` |
/// |---|---|---|---|
/// | vortices, default | 99.55 %, 0.18 | 99.92 %, 0.07 | 97.08 %, 0.28 |
/// | vortices, specular | 98.50 %, 0.28 | 99.83 %, 0.08 | 95.59 %, 0.43 |
/// | synthetic 256³, default, 512² | 95.69 %, 0.26 | 99.42 %, 0.08 | — |
///
/// `PerGradient` stays the default because its picture is independent of how the volume
/// is split: `FirstCome`'s bins depend on the order of every shaded cell of the frame,
/// which a renderer tree (`-n N`) changes (each piece of a split volume fills its own
/// table in the original's order, as each of the original's processes did), so only
/// local mode gives the original's picture with it. Its speed in local mode without
/// specular equals `PerGradient`'s (`render_bench --cache first`); with specular it
/// renders on one thread.
///
/// [`FirstCome`]: FastLightCache::FirstCome
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FastLightCache {
    /// A perfect cache: every gradient's own exact light factor, stored as the original's
    /// table stored its entries (a byte, `trn8`). The specular term uses one view
    /// direction per image (the camera's viewing direction in object space), as the
    /// original's fast specular table did. The default (best match).
    #[default]
    PerGradient,
    /// The original's 32768-bin table, each bin evaluated once per render at its centre
    /// gradient.
    BinCentre,
    /// The original's 32768-bin table filled as the original filled it: each bin holds
    /// the light of the first gradient shaded into it during the render (a specular
    /// result of zero is not kept), with the rays traced one at a time in the original's
    /// order — rows from the bottom, each left to right. Deterministic, but a render in
    /// this mode runs on one thread.
    FirstCome,
}

/// Which cells trilinear interpolation (§5.9) blends at a sample. Quirk T-1 (see
/// the ray caster's `corners` module): the original's per-ray corner cache keeps stale
/// upper corners where a ray crosses the first cell centre in a low face layer of the
/// volume (index 0 on an axis), which dims the bounding box's lines in the low faces.
/// Registered as Either; the original's picture is the default.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum TrilinearCorners {
    /// The original's cache, stale corners included (99.6 % of the original's trilinear
    /// picture within 2 levels, against 93.9 % with [`TrilinearCorners::Exact`]).
    #[default]
    Original,
    /// The eight cells around every sample, read right (constant extrapolation at every
    /// face).
    Exact,
}

/// How 3D mipmapping starts its blend factor `φ` (the weight of the coarser level's
/// colour) for a ray whose spacing at its entry point is `s`, with `S` the cell size of the
/// coarser of the two levels blended (`S/2 < s ≤ S`, world units). Quirk C-2.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum MipmapBlend {
    /// The original's `φ = 2·(1 − s/S)`: pure finer level when the rays are exactly as far
    /// apart as the coarser cells, which runs against the later growth of `φ` along the ray.
    #[default]
    Original,
    /// Consistent with the growth and the step-up rule: `φ = 2s/S − 1` (0 at `s = S/2`,
    /// 1 at `s = S`).
    Consistent,
}

/// Which renderer draws the frames (`set_control renderer raycast|shearwarp`).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Renderer {
    /// The ray caster ([`crate::render::RayCaster`]): the original's renderer, exact
    /// continued rays through a split volume. The default.
    #[default]
    RayCast,
    /// The shear-warp renderer ([`crate::render::ShearWarp`]): fast previews from the same
    /// sample volume; see its module for what the quality settings mean there.
    ShearWarp,
}

impl Renderer {
    /// The names `set_control renderer` takes, with the renderer each means.
    pub const NAMES: [(&'static str, Renderer); 2] = [
        ("raycast", Renderer::RayCast),
        ("shearwarp", Renderer::ShearWarp),
    ];

    /// The renderer's `set_control` name.
    pub fn name(self) -> &'static str {
        match self {
            Renderer::RayCast => "raycast",
            Renderer::ShearWarp => "shearwarp",
        }
    }

    /// The renderer named `name` (one of [`Renderer::NAMES`]).
    pub fn from_name(name: &str) -> Option<Renderer> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, r)| *r)
    }
}

/// Everything that controls a render except the view and the volume.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RenderSettings {
    /// Which renderer draws the frames.
    #[serde(default)]
    pub renderer: Renderer,
    /// Option flags.
    pub options: RenderOptions,
    /// Quality bytes.
    pub quality: Quality,
    /// Opacity Scale (0.1 ..= 10.0 in the GUI): multiplies `size_scale`.
    pub opacity_scale: f32,
    /// Colour-error tolerance rule (quirk C-1); the original's by default.
    pub accuracy: AccuracyRule,
    /// How fast lighting caches light factors.
    pub fast_light_cache: FastLightCache,
    /// The start value of the mipmap blend factor (quirk C-2); the original's by default.
    pub mipmap_blend: MipmapBlend,
    /// The corners trilinear interpolation blends (quirk T-1); the original's by default.
    pub trilinear_corners: TrilinearCorners,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            renderer: Renderer::RayCast,
            options: RenderOptions::default(),
            quality: Quality::default(),
            opacity_scale: 1.0,
            accuracy: AccuracyRule::Tighten,
            fast_light_cache: FastLightCache::PerGradient,
            mipmap_blend: MipmapBlend::Original,
            trilinear_corners: TrilinearCorners::Original,
        }
    }
}

/// What a render looks at: the camera (world space), the model rotation `M` (object →
/// world, `world = M · p`) and the image size in pixels.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct View {
    /// The camera (world space).
    pub camera: Camera,
    /// The model rotation (object → world).
    pub model: Mat3,
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
}

impl View {
    /// A view with the identity model rotation.
    pub fn new(camera: Camera, width: usize, height: usize) -> Self {
        View {
            camera,
            model: Mat3::IDENTITY,
            width,
            height,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn option_word_round_trips() {
        assert_eq!(RenderOptions::default().bits(), 6);
        assert_eq!(RenderOptions::from_bits(6), RenderOptions::default());
        assert_eq!(RenderOptions::from_bits(0), RenderOptions::NONE);
        for b in [0u32, 2, 4, 16, 32, 64, 118] {
            assert_eq!(RenderOptions::from_bits(b).bits(), b);
        }
    }
}
