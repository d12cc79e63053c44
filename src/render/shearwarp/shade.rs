//! Shading of encoded voxels for one render: the ray caster's lighting
//! ([`crate::render::light`]) and its per-cell extinction, turned into the opacity of one
//! slice step (the opacity correction of shear-warp).

use super::encode::Class;
use crate::color::{b2f, clamp01, min1, trn8};
use crate::render::light::{fast_bin, FastLight, Light, AMBIENT};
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
/// few against the voxels that hold them, [`Encoding::tabled`](super::encode::Encoding::tabled)) or for each voxel as it
/// is needed.
pub(crate) struct Shader {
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
}

/// Voxels shaded at once by [`Shader::shade_lanes`].
pub(crate) const LANES: usize = 8;

impl Shader {
    /// A shader for `lighting` (with specular highlights if `specular`, seen along the
    /// viewing direction `view`, object space, unit), with optical depth `tau` per unit
    /// opacity and slice step (the ray caster's `size_scale` per world unit times the
    /// world length of the step), with a table of the samples of `table`'s
    /// classifications when it is `Some` (else samples are computed as needed). Every
    /// voxel gets the sample the ray caster's arithmetic gives its cell, the same whether
    /// it comes from the table or not.
    pub(crate) fn new(
        lighting: Lighting,
        specular: bool,
        view: Vec3,
        tau: f32,
        table: Option<&[Class]>,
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
        };
        if let Some(classes) = table {
            let mut samples = vec![[0.0f32; 4]; classes.len() + 1];
            #[cfg(target_arch = "x86_64")]
            let wide = crate::render::raycaster::has_x86_64_v3() && shader.lanes();
            #[cfg(not(target_arch = "x86_64"))]
            let wide = false;
            let sh = &shader;
            samples[1..]
                .par_chunks_mut(LANES)
                .zip(classes.par_chunks(LANES))
                .for_each(|(out, c)| {
                    #[cfg(target_arch = "x86_64")]
                    if wide {
                        let mut lanes = [Class::default(); LANES];
                        lanes[..c.len()].copy_from_slice(c);
                        let mut o = [[0.0f32; 4]; LANES];
                        // SAFETY: the processor has the instructions, the shader can.
                        unsafe { sh.shade_lanes(&lanes, &mut o) };
                        out.copy_from_slice(&o[..c.len()]);
                        return;
                    }
                    for (o, c) in out.iter_mut().zip(c) {
                        *o = sh.shade(c);
                    }
                });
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

    /// Whether [`Shader::shade_lanes`] can shade voxels: diffuse light, exact or fast per
    /// gradient, without specular highlights, or no light (the bin-centre table and
    /// specular highlights shade one voxel at a time).
    #[inline(always)]
    pub(crate) fn lanes(&self) -> bool {
        !self.specular
            && matches!(
                self.lighting,
                Lighting::Exact(_) | Lighting::FastPerGradient(_) | Lighting::Off
            )
    }

    /// Into `out`, the samples of [`LANES`] voxels of classifications `c`, each the same
    /// bits as [`Shader::shade`] gives it: the same IEEE operations in the same order, lane
    /// by lane (the quotients that [`b2f`] and the light read from tables are computed).
    ///
    /// # Safety
    /// Only where the processor has the x86-64-v3 instructions
    /// ([`crate::render::raycaster::has_x86_64_v3`]), and only when [`Shader::lanes`].
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,avx2,fma")]
    #[inline]
    pub(crate) unsafe fn shade_lanes(&self, c: &[Class; LANES], out: &mut [[f32; 4]; LANES]) {
        // SAFETY: the caller's promise.
        unsafe { self.shade_lanes_where(c, &[1; LANES], out) }
    }

    /// As [`Shader::shade_lanes`], but lane `i`'s sample is all zeros (`+0.0`) where
    /// `slots[i]` is 0 (a transparent voxel, whose classification is ignored).
    ///
    /// # Safety
    /// As [`Shader::shade_lanes`].
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,avx2,fma")]
    #[inline]
    pub(crate) unsafe fn shade_lanes_where(
        &self,
        c: &[Class; LANES],
        slots: &[u32; LANES],
        out: &mut [[f32; 4]; LANES],
    ) {
        use std::arch::x86_64::*;
        let set = _mm256_set1_ps;
        let p = c.as_ptr() as *const __m256i;
        // SAFETY: `c` is 8 classifications of 8 bytes each, every byte initialised.
        let (lo, hi) = unsafe { (_mm256_loadu_si256(p), _mm256_loadu_si256(p.add(1))) };
        let (lo, hi) = (_mm256_castsi256_ps(lo), _mm256_castsi256_ps(hi));
        // The colour words (bytes 0–3 of each) and gradient words (4–7), in voxel order:
        // the shuffle takes voxels 0, 1, 4, 5 | 2, 3, 6, 7, the permutation reorders them.
        let order = |v: __m256| {
            _mm256_castpd_si256(_mm256_permute4x64_pd::<0b11_01_10_00>(_mm256_castps_pd(v)))
        };
        let rgba = order(_mm256_shuffle_ps::<0b10_00_10_00>(lo, hi));
        let grad = order(_mm256_shuffle_ps::<0b11_01_11_01>(lo, hi));
        let byte = _mm256_set1_epi32(0xff);
        let over = |v: __m256i, d: f32| _mm256_div_ps(_mm256_cvtepi32_ps(v), set(d));
        let fr = over(_mm256_and_si256(rgba, byte), 255.0);
        let fg = over(_mm256_and_si256(_mm256_srli_epi32::<8>(rgba), byte), 255.0);
        let fb = over(_mm256_and_si256(_mm256_srli_epi32::<16>(rgba), byte), 255.0);
        let a = _mm256_srli_epi32::<24>(rgba);
        let f = match &self.lighting {
            Lighting::Exact(light) | Lighting::FastPerGradient(light) => {
                // `Light::diffuse_grad`: `min1(AMBIENT + max0((g/127)·l / √3))`, the dot
                // product as `Vec3::dot` orders it, `(x·x' + y·y') + z·z'`.
                let nx = over(
                    _mm256_srai_epi32::<24>(_mm256_slli_epi32::<24>(grad)),
                    127.0,
                );
                let ny = over(
                    _mm256_srai_epi32::<24>(_mm256_slli_epi32::<16>(grad)),
                    127.0,
                );
                let nz = over(_mm256_srai_epi32::<24>(_mm256_slli_epi32::<8>(grad)), 127.0);
                let d = light.dir;
                let dot = _mm256_add_ps(
                    _mm256_add_ps(_mm256_mul_ps(nx, set(d.x)), _mm256_mul_ps(ny, set(d.y))),
                    _mm256_mul_ps(nz, set(d.z)),
                );
                // `max(x, 0)` is `max0` (0 for NaN), `min(x, 1)` is `min1` (1 for NaN).
                let cos = _mm256_max_ps(_mm256_div_ps(dot, set(3f32.sqrt())), _mm256_setzero_ps());
                let f = _mm256_min_ps(_mm256_add_ps(set(AMBIENT), cos), set(1.0));
                if let Lighting::FastPerGradient(_) = self.lighting {
                    // Stored as a byte: `b2f(trn8(f))`, `trn8` truncating `255·clamp01(f)`
                    // (0 for NaN, which `max` gives).
                    let c = _mm256_min_ps(_mm256_max_ps(f, _mm256_setzero_ps()), set(1.0));
                    over(_mm256_cvttps_epi32(_mm256_mul_ps(set(255.0), c)), 255.0)
                } else {
                    f
                }
            }
            // `x · 1` is `x`.
            _ => set(1.0),
        };
        // SAFETY: every index is a byte, below the table's 256 entries.
        let o = unsafe { _mm256_i32gather_ps::<4>(self.corr.as_ptr(), a) };
        // A transparent lane's opacity is +0, so its colours are too (`min(c·f, 1)` is
        // finite and not negative).
        // SAFETY: `slots` is 8 `u32`s, 32 bytes.
        let held = unsafe { _mm256_loadu_si256(slots.as_ptr() as *const __m256i) };
        let clear = _mm256_castsi256_ps(_mm256_cmpeq_epi32(held, _mm256_setzero_si256()));
        let o = _mm256_andnot_ps(clear, o);
        let lit = |c: __m256| _mm256_mul_ps(_mm256_min_ps(_mm256_mul_ps(c, f), set(1.0)), o);
        let (r, g, b) = (lit(fr), lit(fg), lit(fb));
        // Channels to samples: 4 × 8 transposed to 8 × 4.
        let (t0, t1) = (_mm256_unpacklo_ps(r, g), _mm256_unpackhi_ps(r, g));
        let (t2, t3) = (_mm256_unpacklo_ps(b, o), _mm256_unpackhi_ps(b, o));
        let (u0, u1) = (
            _mm256_shuffle_ps::<0x44>(t0, t2),
            _mm256_shuffle_ps::<0xee>(t0, t2),
        );
        let (u2, u3) = (
            _mm256_shuffle_ps::<0x44>(t1, t3),
            _mm256_shuffle_ps::<0xee>(t1, t3),
        );
        let q = out.as_mut_ptr() as *mut __m256;
        // SAFETY: `out` is 8 samples of 16 bytes, 4 × 32 bytes.
        unsafe {
            _mm256_storeu_ps(q as *mut f32, _mm256_permute2f128_ps::<0x20>(u0, u1));
            _mm256_storeu_ps(q.add(1) as *mut f32, _mm256_permute2f128_ps::<0x20>(u2, u3));
            _mm256_storeu_ps(q.add(2) as *mut f32, _mm256_permute2f128_ps::<0x31>(u0, u1));
            _mm256_storeu_ps(q.add(3) as *mut f32, _mm256_permute2f128_ps::<0x31>(u2, u3));
        }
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

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;

    #[test]
    fn eight_at_a_time_shade_the_same_bits_as_one_at_a_time() {
        if !crate::render::raycaster::has_x86_64_v3() {
            eprintln!("skipped: this processor lacks the x86-64-v3 instructions");
            return;
        }
        // Every byte value in every position (xorshift), and the extremes.
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut classes: Vec<Class> = (0..40_000)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                let b = x.to_le_bytes();
                Class {
                    rgba: [b[0], b[1], b[2], b[3]],
                    grad: [b[4] as i8, b[5] as i8, b[6] as i8],
                    pad: 0,
                }
            })
            .collect();
        for v in [0u8, 1, 127, 128, 254, 255] {
            classes.push(Class {
                rgba: [v; 4],
                grad: [v as i8; 3],
                pad: 0,
            });
        }
        classes.truncate(classes.len() / LANES * LANES);
        let turned = glam::Mat3::from_rotation_y(0.5) * glam::Mat3::from_rotation_x(0.35);
        for model in [glam::Mat3::IDENTITY, turned] {
            let light = Light::for_model(&model);
            for (name, lighting) in [
                ("exact", Lighting::Exact(light.clone())),
                ("fast", Lighting::FastPerGradient(light.clone())),
                ("off", Lighting::Off),
            ] {
                let shader = Shader::new(lighting, false, Vec3::Z, 0.37, None);
                assert!(shader.lanes());
                let mut out = [[0.0f32; 4]; LANES];
                for c in classes.chunks_exact(LANES) {
                    // SAFETY: checked above that the processor has the instructions.
                    unsafe { shader.shade_lanes(c.try_into().unwrap(), &mut out) };
                    for (c, got) in c.iter().zip(out) {
                        let want = shader.shade(c);
                        assert_eq!(
                            got.map(f32::to_bits),
                            want.map(f32::to_bits),
                            "{name} {c:?}"
                        );
                    }
                    // Lanes whose slot is 0 are all zeros (+0.0), the others as before.
                    let slots = [0, 1, 7, 0, 0, 3, 9, 0];
                    // SAFETY: as above.
                    unsafe { shader.shade_lanes_where(c.try_into().unwrap(), &slots, &mut out) };
                    for ((c, got), s) in c.iter().zip(out).zip(slots) {
                        let want = if s == 0 { [0.0; 4] } else { shader.shade(c) };
                        assert_eq!(got.map(f32::to_bits), want.map(f32::to_bits), "{name}");
                    }
                }
            }
        }
    }
}
