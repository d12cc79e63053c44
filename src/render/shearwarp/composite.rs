//! Front-to-back compositing of the sheared slices into the intermediate image.
//!
//! Intermediate scanline `v` crosses slice `k` along one line `b = y(v)` of the slice, which
//! lies between two voxel scanlines: the sample of pixel `u` is the bilinear blend of the
//! four voxels around `(x(u), y(v))`. Both skips of the method are taken:
//!
//! * **transparent voxels**: only the runs of stored voxels of the two scanlines are
//!   shaded, and only the pixels those runs reach are visited;
//! * **opaque pixels**: a pixel whose opacity reaches the Opacity Limit is linked to the
//!   next pixel of its scanline (links followed with path compression), so later slices
//!   pass over runs of opaque pixels in one step.
//!
//! Work is split into bands of intermediate scanlines (a few per thread, at least
//! [`BAND_ROWS`] scanlines each), each composited through all slices by one thread, slice
//! after slice, so that a band reads the encoding in its order. A scanline's arithmetic
//! does not depend on the band it is in nor on the thread, so the image is the same bits
//! for any thread count.

use super::encode::Encoding;
use super::factor::Factorization;
use super::shade::Shader;
use glam::{Vec3, Vec4};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// The fewest intermediate scanlines per unit of parallel work.
pub(crate) const BAND_ROWS: usize = 8;

/// Bands per thread (a few, for balance).
const BANDS_PER_THREAD: usize = 3;

/// Counters of one compositing pass (sums over all bands; deterministic).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Counts {
    /// Intermediate pixels that received at least one sample.
    pub pixels_hit: u64,
    /// Intermediate pixels stopped by the Opacity Limit.
    pub pixels_terminated: u64,
    /// Voxels shaded (a voxel scanline is shaded once per band that needs it).
    pub voxels_shaded: u64,
    /// Samples composited into a pixel.
    pub samples: u64,
}

/// One shaded voxel scanline: premultiplied samples at `1 + i` for voxel `i` (zero
/// elsewhere, one zero of padding at each end) and the runs written.
struct Row {
    /// Which scanline it holds: `(slice position, scanline)`.
    tag: Option<(usize, usize)>,
    data: Vec<[f32; 4]>,
    /// Written runs `[start, end)` of voxel indices.
    runs: Vec<(u32, u32)>,
}

impl Row {
    fn new(na: usize) -> Self {
        Row {
            tag: None,
            data: vec![[0.0; 4]; na + 2],
            runs: Vec::new(),
        }
    }

    /// Zeroes what was written.
    fn clear(&mut self) {
        for &(s, e) in &self.runs {
            self.data[s as usize + 1..e as usize + 1].fill([0.0; 4]);
        }
        self.runs.clear();
        self.tag = None;
    }

    /// Shades scanline `j` of slice `k` into the row.
    fn fill(
        &mut self,
        enc: &Encoding,
        shader: &Shader,
        k: usize,
        j: usize,
        tag: (usize, usize),
    ) -> u64 {
        self.clear();
        self.tag = Some(tag);
        let (spans, voxels) = enc.scanline(k, j);
        let mut at = 0usize;
        for s in spans {
            let (s0, n) = (s.start as usize, s.len as usize);
            let out = &mut self.data[s0 + 1..s0 + 1 + n];
            for (o, v) in out.iter_mut().zip(&voxels[at..at + n]) {
                *o = shader.shade(v);
            }
            at += n;
            self.runs.push((s0 as u32, (s0 + n) as u32));
        }
        at as u64
    }
}

/// The first pixel at or after `u` that is not opaque (`next[u] == u`), compressing the
/// path followed.
#[inline(always)]
fn find(next: &mut [u32], u: usize) -> usize {
    let mut r = u;
    while next[r] as usize != r {
        r = next[r] as usize;
    }
    let mut p = u;
    while next[p] as usize != r {
        let n = next[p] as usize;
        next[p] = r as u32;
        p = n;
    }
    r
}

/// Composites every slice of `f` into a `f.width × f.height` intermediate image of
/// premultiplied RGBA (row `v` along `b`, pixel `u` along `a`): pixels stopped by the
/// Opacity Limit (`opacity_limit`, a byte) are divided by their opacity and made opaque,
/// as the ray caster does. `abort` is checked before each band; returns whether it
/// stopped the pass. The counters' `voxels_shaded` depends on the band size, so on the
/// thread count; the image does not.
pub(crate) fn composite(
    enc: &Encoding,
    f: &Factorization,
    shader: &Shader,
    opacity_limit: u8,
    abort: &AtomicBool,
) -> (Vec<[f32; 4]>, Counts, bool) {
    let (w, h) = (f.width, f.height);
    let mut image = vec![[0.0f32; 4]; w * h];
    if w == 0 || h == 0 || f.slices.is_empty() {
        return (image, Counts::default(), false);
    }
    let aborted = AtomicBool::new(false);
    let v3 = crate::render::raycaster::has_x86_64_v3();
    let band = h
        .div_ceil(BANDS_PER_THREAD * rayon::current_num_threads())
        .max(BAND_ROWS);
    let counts = image
        .par_chunks_mut(band * w)
        .enumerate()
        .map(|(b, px)| {
            if abort.load(Ordering::Relaxed) {
                aborted.store(true, Ordering::Relaxed);
                return Counts::default();
            }
            let limit = opacity_limit as f32;
            #[cfg(target_arch = "x86_64")]
            if v3 {
                // SAFETY: the processor has the instructions `composite_band_v3` is
                // compiled for.
                return unsafe { composite_band_v3(enc, f, shader, limit, b * band, px) };
            }
            composite_band(enc, f, shader, limit, b * band, px)
        })
        .reduce(Counts::default, |a, b| Counts {
            pixels_hit: a.pixels_hit + b.pixels_hit,
            pixels_terminated: a.pixels_terminated + b.pixels_terminated,
            voxels_shaded: a.voxels_shaded + b.voxels_shaded,
            samples: a.samples + b.samples,
        });
    (image, counts, aborted.load(Ordering::Relaxed))
}

/// [`composite_band`] compiled for the x86-64-v3 instruction set, as the ray caster's
/// tracing loop ([`crate::render::use_wide_instructions`]): the same IEEE operations, so
/// the same bits.
///
/// # Safety
/// Only where [`crate::render::raycaster::has_x86_64_v3`] is true.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,bmi1,bmi2,fma,lzcnt,movbe,popcnt")]
unsafe fn composite_band_v3(
    enc: &Encoding,
    f: &Factorization,
    shader: &Shader,
    opacity_limit: f32,
    v0: usize,
    px: &mut [[f32; 4]],
) -> Counts {
    composite_band(enc, f, shader, opacity_limit, v0, px)
}

/// Composites scanlines `v0 ..` (as many as `px` holds) through all slices.
#[inline(always)]
fn composite_band(
    enc: &Encoding,
    f: &Factorization,
    shader: &Shader,
    opacity_limit: f32,
    v0: usize,
    px: &mut [[f32; 4]],
) -> Counts {
    let w = f.width;
    let rows = px.len() / w;
    let [na, nb, _] = f.n;
    let mut next: Vec<u32> = (0..rows).flat_map(|_| 0..=w as u32).collect();
    let mut bufs = [Row::new(na), Row::new(na)];
    let zero = Row::new(na);
    let mut spans: Vec<(usize, usize)> = Vec::new();
    let mut counts = Counts::default();
    let mut hit = vec![false; rows * w];
    for (si, s) in f.slices.iter().enumerate() {
        let inv = 1.0 / s.scale;
        let xb = (0.5 - s.ta) * inv - 0.5;
        let z = s.k as f32 + 0.5;
        for r in 0..rows {
            let v = v0 + r;
            // Samples outside the slice's box are not taken (the ray caster's rays do not
            // meet the volume there); within its outer half voxels the edge voxels are
            // extended (constant extrapolation, as the ray caster's trilinear corners).
            let y = (v as f32 + 0.5 - s.tb) * inv - 0.5;
            if !(y >= -0.5 && y <= nb as f32 - 0.5) {
                continue;
            }
            let yc = y.clamp(0.0, nb as f32 - 1.0);
            let yf = (yc as usize) as f32; // `yc ≥ 0`: truncation is its floor
            let j0 = yf as isize;
            let wy = yc - yf;
            // The two voxel scanlines, shaded (kept from the previous scanline if shared).
            let mut pick = [2usize; 2];
            for (m, j) in [j0, j0 + 1].into_iter().enumerate() {
                if j < 0 || j >= nb as isize {
                    continue;
                }
                let tag = (si, j as usize);
                if let Some(b) = bufs.iter().position(|b| b.tag == Some(tag)) {
                    pick[m] = b;
                }
            }
            for (m, j) in [j0, j0 + 1].into_iter().enumerate() {
                if pick[m] != 2 || j < 0 || j >= nb as isize {
                    continue;
                }
                let other = pick[1 - m];
                let b = if other == 0 { 1 } else { 0 };
                counts.voxels_shaded +=
                    bufs[b].fill(enc, shader, s.k, j as usize, (si, j as usize));
                pick[m] = b;
            }
            let row = |p: usize| if p == 2 { &zero } else { &bufs[p] };
            let (ra, rb) = (row(pick[0]), row(pick[1]));
            if ra.runs.is_empty() && rb.runs.is_empty() {
                continue;
            }
            // The pixels the runs reach, merged.
            spans.clear();
            let to_pixels = |&(s0, e0): &(u32, u32)| -> (usize, usize) {
                let lo = (s.scale * (s0 as f32 - 0.5) + s.ta - 0.5).floor();
                let hi = (s.scale * (e0 as f32 + 0.5) + s.ta - 0.5).ceil() + 1.0;
                (
                    lo.clamp(0.0, w as f32) as usize,
                    hi.clamp(0.0, w as f32) as usize,
                )
            };
            let (mut ia, mut ib) = (ra.runs.iter().peekable(), rb.runs.iter().peekable());
            loop {
                let next_run = match (ia.peek(), ib.peek()) {
                    (Some(a), Some(b)) => {
                        if a.0 <= b.0 {
                            ia.next()
                        } else {
                            ib.next()
                        }
                    }
                    (Some(_), None) => ia.next(),
                    (None, Some(_)) => ib.next(),
                    (None, None) => break,
                };
                let (lo, hi) = to_pixels(next_run.expect("peeked"));
                if lo >= hi {
                    continue;
                }
                match spans.last_mut() {
                    Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                    _ => spans.push((lo, hi)),
                }
            }
            let (da, db) = (&ra.data, &rb.data);
            let links = &mut next[r * (w + 1)..(r + 1) * (w + 1)];
            let out = &mut px[r * w..(r + 1) * w];
            let hits = &mut hit[r * w..(r + 1) * w];
            let (w0, w1) = (Vec4::splat(1.0 - wy), Vec4::splat(wy));
            for &(lo, hi) in &spans {
                let mut u = find(links, lo);
                while u < hi {
                    let x = u as f32 * inv + xb;
                    if x >= -0.5 && x <= na as f32 - 0.5 {
                        // `xc ≥ 0`: truncation is its floor.
                        let xc = x.clamp(0.0, na as f32 - 1.0);
                        let xt = xc as usize;
                        let i = xt + 1;
                        let wx = xc - xt as f32;
                        let (a0, a1, b0, b1) = (
                            Vec4::from_array(da[i]),
                            Vec4::from_array(da[i + 1]),
                            Vec4::from_array(db[i]),
                            Vec4::from_array(db[i + 1]),
                        );
                        // Four channels at once, each the same arithmetic as one at a time.
                        let (vx, ux) = (Vec4::splat(wx), Vec4::splat(1.0 - wx));
                        let smp = w0 * (ux * a0 + vx * a1) + w1 * (ux * b0 + vx * b1);
                        let keep = smp.w > 0.0
                            && (!s.clipped
                                || f.in_range(f.distance(Vec3::new(x + 0.5, y + 0.5, z))));
                        if keep {
                            let acc = Vec4::from_array(out[u]);
                            let acc = acc + Vec4::splat(1.0 - acc.w) * smp;
                            out[u] = acc.to_array();
                            counts.samples += 1;
                            hits[u] = true;
                            if 255.0 * acc.w + 0.5 >= opacity_limit {
                                links[u] = u as u32 + 1;
                            }
                        }
                    }
                    u = find(links, u + 1);
                }
            }
        }
    }
    // Pixels stopped by the Opacity Limit: rescaled to full opacity.
    for r in 0..rows {
        for u in 0..w {
            let n = r * w + u;
            counts.pixels_hit += hit[n] as u64;
            if next[r * (w + 1) + u] as usize != u {
                counts.pixels_terminated += 1;
                let p = &mut px[n];
                let inv = 1.0 / p[3];
                for c in p.iter_mut().take(3) {
                    *c = (*c * inv).clamp(0.0, 1.0);
                }
                p[3] = 1.0;
            }
        }
    }
    counts
}
