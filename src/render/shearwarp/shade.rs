//! Shading of encoded voxels for one render: the ray caster's lighting
//! ([`crate::render::light`]) and its per-cell extinction, turned into the opacity of one
//! slice step (the opacity correction of shear-warp).

use super::encode::Class;
use crate::color::{b2f, clamp01, min1, trn8};
use crate::render::light::{fast_bin, FastLight, Light};
use glam::Vec3;
use rayon::prelude::*;

/// How voxels are lit in one render (as the ray caster's lighting modes).
pub(crate) enum Lighting {
    /// Colours unchanged.
    Off,
    /// Exact diffuse light, specular with the image's one viewing direction.
    Exact(Light),
    /// Fast lighting, per-gradient factors stored as bytes
    /// ([`crate::render::FastLightCache::PerGradient`]; `FirstCome` too, whose trace-order
    /// bins have no meaning without rays).
    FastPerGradient(Light),
    /// Fast lighting from the bin-centre table.
    FastBins(FastLight),
}

/// The shading of one render: the premultiplied sample of every classification of an
/// encoding over one slice step, either computed for all of them up front (when they are
/// few against the voxels that hold them) or for each voxel as it is needed.
pub(crate) struct Shader<'e> {
    /// Per slot value — 0 for a transparent voxel, `1 + c` for classification `c`
    /// ([`Encoding::classes`](super::encode::Encoding::classes)) — its sample; empty when
    /// samples are computed as needed.
    samples: Vec<[f32; 4]>,
    /// What computing a sample needs.
    lighting: Lighting,
    specular: bool,
    view: Vec3,
    tau: f32,
    /// `1 − exp(−(a/255)·tau)` per alpha byte `a`.
    corr: [f32; 256],
    /// The classifications.
    classes: &'e [Class],
}

/// The classifications are shaded up front, into a table, when the stored voxels number at
/// least this many times the classifications (`classes · TABLE_RATIO ≤ voxels`): then the
/// table costs less than shading each voxel a frame needs (about half of them, measured on
/// the demo volumes and synth256, the others lying behind opaque pixels).
const TABLE_RATIO: usize = 4;

impl<'e> Shader<'e> {
    /// A shader for `lighting` (with specular highlights if `specular`, seen along the
    /// viewing direction `view`, object space, unit), with optical depth `tau` per unit
    /// opacity and slice step (the ray caster's `size_scale` per world unit times the
    /// world length of the step), for the classifications `classes` of `voxels` stored
    /// voxels. Every voxel gets the sample the ray caster's arithmetic gives its cell, the
    /// same whether it comes from the table or not.
    pub(crate) fn new(
        lighting: Lighting,
        specular: bool,
        view: Vec3,
        tau: f32,
        classes: &'e [Class],
        voxels: usize,
    ) -> Self {
        let mut corr = [0.0f32; 256];
        for (a, c) in corr.iter_mut().enumerate() {
            *c = clamp01(1.0 - (-b2f(a as u8) * tau).exp());
        }
        let mut shader = Shader {
            samples: Vec::new(),
            lighting,
            specular,
            view,
            tau,
            corr,
            classes,
        };
        if classes.len() * TABLE_RATIO <= voxels {
            let mut samples = Vec::with_capacity(classes.len() + 1);
            samples.push([0.0; 4]);
            samples.par_extend(classes.par_iter().map(|c| shader.shade(c)));
            shader.samples = samples;
        }
        shader
    }

    /// The samples of all classifications when they were computed up front, indexed by
    /// slot value: entry 0 is the transparent sample (all zeros), entry `1 + c` the sample
    /// of classification `c`.
    #[inline(always)]
    pub(crate) fn table(&self) -> Option<&[[f32; 4]]> {
        (!self.samples.is_empty()).then_some(&self.samples[..])
    }

    /// Classification `class`.
    #[inline(always)]
    pub(crate) fn class(&self, class: u32) -> Class {
        self.classes[class as usize]
    }

    /// The sample of a voxel of classification `c`.
    #[inline(always)]
    pub(crate) fn shade(&self, c: &Class) -> [f32; 4] {
        shade(
            &self.lighting,
            self.specular,
            self.view,
            self.tau,
            &self.corr,
            c,
        )
    }
}

/// The premultiplied colour and opacity of a voxel of classification `c` over one slice
/// step: the lit straight colour (clamped to 1) times the step's opacity
/// `1 − exp(−a·tau)` (`corr` per alpha byte), as the ray caster integrates a constant
/// cell. Specular highlights add to colour and opacity (quirk C-6).
#[inline(always)]
fn shade(
    lighting: &Lighting,
    specular: bool,
    view: Vec3,
    tau: f32,
    corr: &[f32; 256],
    c: &Class,
) -> [f32; 4] {
    let [r, g, b, a] = c.rgba;
    let (fr, fg, fb) = (b2f(r), b2f(g), b2f(b));
    let grad = c.grad;
    let n = || Vec3::new(grad[0] as f32, grad[1] as f32, grad[2] as f32);
    let (f, s) = match lighting {
        Lighting::Off => {
            let o = corr[a as usize];
            return [min1(fr) * o, min1(fg) * o, min1(fb) * o, o];
        }
        Lighting::Exact(light) => {
            let s = if specular {
                light.specular(n(), view)
            } else {
                0.0
            };
            (light.diffuse_grad(grad), s)
        }
        Lighting::FastPerGradient(light) => {
            let s = if specular {
                b2f(trn8(light.specular(n(), view)))
            } else {
                0.0
            };
            (b2f(trn8(light.diffuse_grad(grad))), s)
        }
        Lighting::FastBins(fast) => {
            let bin = fast_bin(grad);
            let s = if specular { fast.specular[bin] } else { 0.0 };
            (fast.diffuse[bin], s)
        }
    };
    let col = [min1(fr * f), min1(fg * f), min1(fb * f)];
    if specular && s > 0.0 {
        let alpha = min1(b2f(a) + s);
        let o = clamp01(1.0 - (-alpha * tau).exp());
        [
            min1(col[0] + s) * o,
            min1(col[1] + s) * o,
            min1(col[2] + s) * o,
            o,
        ]
    } else {
        let o = corr[a as usize];
        [col[0] * o, col[1] * o, col[2] * o, o]
    }
}
