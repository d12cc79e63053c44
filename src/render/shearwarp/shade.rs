//! Shading of encoded voxels for one render: the ray caster's lighting
//! ([`crate::render::light`]) and its per-cell extinction, turned into the opacity of one
//! slice step (the opacity correction of shear-warp).

use super::encode::EncodedVoxel;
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

/// The shading of one render.
pub(crate) struct Shader {
    /// Whether voxels are lit (not [`Lighting::Off`]).
    lit: bool,
    /// Specular highlights (they add opacity too, as in the ray caster: quirk C-6).
    pub specular: bool,
    /// Optical depth of one slice step per unit of opacity: the ray caster's
    /// `size_scale` (per world unit) times the world length of the step.
    pub tau: f32,
    /// `1 − exp(−(a/255)·tau)` per alpha byte `a`.
    corr: [f32; 256],
    /// Per distinct gradient of the encoding ([`EncodedVoxel::gradient`]): the diffuse
    /// factor and the specular term of the lighting mode (empty when unlit).
    factors: Vec<(f32, f32)>,
}

impl Shader {
    /// A shader for `lighting` (the viewing direction `view` in object space, unit, for
    /// specular), with optical depth `tau` per unit opacity and slice step, for voxels
    /// whose gradients index `gradients`: each distinct gradient is lit once here, with
    /// the same arithmetic the ray caster uses per cell, so every voxel's light is the one
    /// it would get on its own.
    pub(crate) fn new(
        lighting: Lighting,
        specular: bool,
        view: Vec3,
        tau: f32,
        gradients: &[[i8; 3]],
    ) -> Self {
        let mut corr = [0.0f32; 256];
        for (a, c) in corr.iter_mut().enumerate() {
            *c = clamp01(1.0 - (-b2f(a as u8) * tau).exp());
        }
        let factor = |&grad: &[i8; 3]| -> (f32, f32) {
            let n = || Vec3::new(grad[0] as f32, grad[1] as f32, grad[2] as f32);
            match &lighting {
                Lighting::Off => (1.0, 0.0),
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
            }
        };
        let lit = !matches!(lighting, Lighting::Off);
        let factors = if lit {
            gradients.par_iter().map(factor).collect()
        } else {
            Vec::new()
        };
        Shader {
            lit,
            specular,
            tau,
            corr,
            factors,
        }
    }

    /// The premultiplied colour and opacity of a voxel over one slice step: the lit
    /// straight colour `c` (clamped to 1) times the step's opacity `1 − exp(−a·tau)`, as
    /// the ray caster integrates a constant cell.
    #[inline(always)]
    pub(crate) fn shade(&self, v: &EncodedVoxel) -> [f32; 4] {
        let [r, g, b, a] = v.rgba;
        let (fr, fg, fb) = (b2f(r), b2f(g), b2f(b));
        if !self.lit {
            let o = self.corr[a as usize];
            return [min1(fr) * o, min1(fg) * o, min1(fb) * o, o];
        }
        let (f, s) = self.factors[v.gradient as usize];
        let c = [min1(fr * f), min1(fg * f), min1(fb * f)];
        if self.specular && s > 0.0 {
            let alpha = min1(b2f(a) + s);
            let o = clamp01(1.0 - (-alpha * self.tau).exp());
            [
                min1(c[0] + s) * o,
                min1(c[1] + s) * o,
                min1(c[2] + s) * o,
                o,
            ]
        } else {
            let o = self.corr[a as usize];
            [c[0] * o, c[1] * o, c[2] * o, o]
        }
    }
}
