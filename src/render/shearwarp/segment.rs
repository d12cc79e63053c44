//! One segment of an intermediate scanline composited with one slice's taps: pixels
//! that are not opaque, each blending its two (or one) voxel scanlines' taps into a
//! sample and compositing it over the pixel, front to back.
//!
//! A slice at one pixel per voxel (parallel projection) gives every interior pixel the
//! same tap weights (Lacroute's constant per-slice weights); other scales compute each
//! pixel's; the pixels within half a voxel of the slice's box (where the edge voxels are
//! extended) and those of slices cut by hither or yon are tested one by one.

use super::factor::{Factorization, SliceMap};
use super::scanline::{One, Scan, Taps, Two};
use glam::{Vec3, Vec4};

/// What the pixels of one intermediate scanline need to composite one slice.
pub(super) struct Line<'a> {
    /// The slice.
    pub s: &'a SliceMap,
    /// `1 / s.scale`, and `x` of pixel 0's centre: pixel `u` samples the slice at
    /// `x = u·inv + xb` (voxel centres at integers).
    pub inv: f32,
    pub xb: f32,
    /// `y` of the scanline in the slice, its `c`, and the weights of the two voxel
    /// scanlines (`1 − wy`, `wy`).
    pub y: f32,
    pub z: f32,
    pub w0: Vec4,
    pub w1: Vec4,
    /// Voxels along `a`.
    pub na: usize,
}

impl Line<'_> {
    /// The slot of the left tap and the weight of the right one for pixel `u`, or `None`
    /// when the pixel lies outside the slice's box. Within its outer half voxels the edge
    /// voxels are extended (constant extrapolation, as the ray caster's trilinear
    /// corners).
    #[inline(always)]
    pub(super) fn tap(&self, u: usize) -> Option<(usize, f32)> {
        let x = u as f32 * self.inv + self.xb;
        if x >= -0.5 && x <= self.na as f32 - 0.5 {
            // `xc ≥ 0`: truncation is its floor.
            let xc = x.clamp(0.0, self.na as f32 - 1.0);
            let xt = xc as i32 as usize; // (`i32`: fewer instructions than `usize`)
            Some((xt + 1, xc - xt as f32))
        } else {
            None
        }
    }
}

/// [`composite_segment`] over the taps of one voxel scanline, `ta`, when `single` (`wy` 0),
/// else over those of two, `ta` and `tb`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn composite_taps<T: Taps>(
    f: &Factorization,
    l: &Line,
    single: bool,
    ta: T,
    tb: T,
    out: &mut [[f32; 4]],
    links: &mut [u32],
    opacity_limit: f32,
    a: usize,
    b: usize,
) -> u64 {
    if single {
        composite_segment(f, l, One(ta), out, links, opacity_limit, a, b)
    } else {
        composite_segment(f, l, Two(ta, tb), out, links, opacity_limit, a, b)
    }
}

/// Composites pixels `a .. b` (none of them opaque when the segment began) of one
/// scanline with the taps of `sc` (computed where the segment's taps fall); returns the
/// samples taken.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn composite_segment<S: Scan>(
    f: &Factorization,
    l: &Line,
    sc: S,
    out: &mut [[f32; 4]],
    links: &mut [u32],
    opacity_limit: f32,
    a: usize,
    b: usize,
) -> u64 {
    let mut samples = 0;
    // The slice's interior pixels at one pixel per voxel: constant weights.
    let (c, d) = if l.s.scale == 1.0 && !l.s.clipped {
        let off = crate::render::shearwarp::warp::floor(l.xb);
        let wx = l.xb - off.0;
        // Pixel u's left tap is voxel u + off, inside the box for x in [0, na − 1].
        let c = (-l.xb).ceil().max(a as f32) as usize;
        let d = ((l.na as f32 - 1.0 - l.xb).floor() + 1.0).clamp(c as f32, b as f32) as usize;
        let c = c.min(d);
        if c < d {
            // The same arithmetic as `take`, over slices walked together (no bounds
            // tests), each pixel's right tap the next one's left.
            let i0 = (c as isize + off.1 + 1) as usize;
            let n = d - c;
            let sc = sc.window(i0, n + 1);
            let (vx, ux) = (Vec4::splat(wx), Vec4::splat(1.0 - wx));
            let mut t0 = sc.load(0);
            let pixels = out[c..d].iter_mut().zip(links[c..d].iter_mut());
            for (k, (o, link)) in pixels.enumerate() {
                let t1 = sc.load(k + 1);
                let smp = S::blend((l.w0, l.w1), t0, t1, ux, vx);
                t0 = t1;
                samples += over(o, link, smp, opacity_limit, c + k);
            }
        }
        (c, d)
    } else if !l.s.clipped {
        // Any other scale: the interior pixels (`x` within `[0, na − 1]`, a pixel's margin
        // each side, the edges left to `take`) with `take`'s arithmetic, without its bounds
        // tests nor a branch on the sample.
        let lo = (-l.xb / l.inv).ceil() + 1.0;
        let hi = ((l.na as f32 - 1.0 - l.xb) / l.inv).floor();
        let c = lo.clamp(a as f32, b as f32) as usize;
        let d = hi.clamp(c as f32, b as f32) as usize;
        samples += composite_scaled(l, sc, out, links, opacity_limit, c, d);
        (c, d)
    } else {
        (a, a)
    };
    let mut take = |u: usize, i: usize, wx: f32, x: f32| {
        let (vx, ux) = (Vec4::splat(wx), Vec4::splat(1.0 - wx));
        let smp = S::blend((l.w0, l.w1), sc.load(i), sc.load(i + 1), ux, vx);
        let keep = smp.w > 0.0
            && (!l.s.clipped || f.in_range(f.distance(Vec3::new(x + 0.5, l.y + 0.5, l.z))));
        if keep {
            let acc = Vec4::from_array(out[u]);
            let acc = acc + Vec4::splat(1.0 - acc.w) * smp;
            out[u] = acc.to_array();
            samples += 1;
            if 255.0 * acc.w + 0.5 >= opacity_limit {
                links[u] = u as u32 + 1;
            }
        }
    };
    for u in (a..c).chain(d..b) {
        if let Some((i, wx)) = l.tap(u) {
            let x = u as f32 * l.inv + l.xb;
            take(u, i, wx, x);
        }
    }
    samples
}

/// `x` truncated towards zero: `x as i32` for `x` within `i32`'s range (elsewhere
/// `i32::MIN` on x86-64), without the saturation `as` adds.
#[inline(always)]
fn trunc(x: f32) -> i32 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_cvttss_si32, _mm_set_ss};
        // SAFETY: SSE is part of every x86-64 processor.
        unsafe { _mm_cvttss_si32(_mm_set_ss(x)) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        x as i32
    }
}

/// Composites the premultiplied sample `smp` over pixel `u`'s `o`, linking the pixel past
/// itself (`link`) when its opacity reaches the Opacity Limit; returns 1 if it took the
/// sample, else 0. Without a branch on the sample: a transparent sample is all zeros (its
/// colour is premultiplied), and adding it leaves the pixel's bits as they are; a pixel
/// that took none is never made opaque.
#[inline(always)]
fn over(o: &mut [f32; 4], link: &mut u32, smp: Vec4, opacity_limit: f32, u: usize) -> u64 {
    let taken = smp.w > 0.0;
    let acc = Vec4::from_array(*o);
    let acc = acc + Vec4::splat(1.0 - acc.w) * smp;
    *o = acc.to_array();
    if taken & (255.0 * acc.w + 0.5 >= opacity_limit) {
        *link = u as u32 + 1;
    }
    taken as u64
}

/// Composites the interior pixels `c .. d` of a scanline of a slice at a scale other
/// than 1 (pixel `u` samples `x = u·inv + xb`, within `[0, na − 1]` give or take its
/// rounding); returns the samples taken. The taps are read without bounds tests: `x`
/// grows with `u`, so the first and last pixels' taps bound every pixel's.
#[inline(always)]
fn composite_scaled<S: Scan>(
    l: &Line,
    sc: S,
    out: &mut [[f32; 4]],
    links: &mut [u32],
    opacity_limit: f32,
    c: usize,
    d: usize,
) -> u64 {
    if c >= d {
        return 0;
    }
    let x_of = |u: f32| u * l.inv + l.xb;
    let (first, last) = (trunc(x_of(c as f32)), trunc(x_of((d - 1) as f32)));
    let mut samples = 0;
    let (out, links) = (&mut out[c..d], &mut links[c..d]);
    // (The interior's bounds keep `x` in `[0, na − 1]` give or take a rounding: a tap
    // outside the scanline would be a fault of theirs.)
    assert!(
        first >= 0 && (last as usize) + 2 < sc.len(),
        "interior taps {first} ..= {last} outside a scanline of {} slots",
        sc.len()
    );
    // (`u` is far below 2²⁴: counting it in floating point gives `u as f32`.)
    let mut uf = c as f32;
    for (k, (o, link)) in out.iter_mut().zip(links.iter_mut()).enumerate() {
        let x = x_of(uf);
        uf += 1.0;
        // `x > 0`: truncation is its floor.
        let xt = trunc(x);
        let wx = x - xt as f32;
        let (vx, ux) = (Vec4::splat(wx), Vec4::splat(1.0 - wx));
        let i = xt as usize;
        // SAFETY: `first ≤ xt ≤ last` and `last + 2 < sc.len()`; the slots' values index
        // the table (`composite_band`'s assertion).
        let (t0, t1) = unsafe { (sc.load_unchecked(i + 1), sc.load_unchecked(i + 2)) };
        let smp = S::blend((l.w0, l.w1), t0, t1, ux, vx);
        samples += over(o, link, smp, opacity_limit, c + k);
    }
    samples
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::shearwarp::scanline::{Computed, Looked};

    /// A small deterministic generator (xorshift) for the test's samples.
    fn rng(seed: &mut u32) -> f32 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 17;
        *seed ^= *seed << 5;
        (*seed >> 8) as f32 / (1 << 24) as f32
    }

    /// The scaled interior without bounds tests gives the bits of the per-pixel
    /// arithmetic with them, over one and two scanlines, computed and looked-up taps.
    #[test]
    fn the_scaled_interior_composites_the_bits_of_the_per_pixel_arithmetic() {
        let mut seed = 0x2545_f491;
        for case in 0..60 {
            let na = 20 + case * 7;
            let scale = 0.55 + 0.9 * rng(&mut seed);
            let s = SliceMap {
                k: 0,
                scale,
                ta: 3.0 * rng(&mut seed) - 1.0,
                tb: 0.0,
                clipped: false,
            };
            let inv = 1.0 / s.scale;
            let wy = if case % 3 == 0 { 0.0 } else { rng(&mut seed) };
            let l = Line {
                s: &s,
                inv,
                xb: (0.5 - s.ta) * inv - 0.5,
                y: 0.0,
                z: 0.5,
                w0: Vec4::splat(1.0 - wy),
                w1: Vec4::splat(wy),
                na,
            };
            let w = (na as f32 * scale) as usize + 4;
            let lo = (-l.xb / l.inv).ceil() + 1.0;
            let hi = ((l.na as f32 - 1.0 - l.xb) / l.inv).floor();
            let c = lo.clamp(0.0, w as f32) as usize;
            let d = hi.clamp(c as f32, w as f32) as usize;
            // Taps: a table of premultiplied samples, half of the slots transparent.
            let table: Vec<[f32; 4]> = (0..9)
                .map(|i| {
                    let a = if i == 0 { 0.0 } else { rng(&mut seed) * 0.4 };
                    [
                        a * rng(&mut seed),
                        a * rng(&mut seed),
                        a * rng(&mut seed),
                        a,
                    ]
                })
                .collect();
            let slots = |seed: &mut u32| -> Vec<u32> {
                (0..na + 2)
                    .map(|_| (rng(seed) * 16.0) as u32)
                    .map(|v| if v >= 9 { 0 } else { v })
                    .collect()
            };
            let (s0, s1) = (slots(&mut seed), slots(&mut seed));
            let data =
                |s: &[u32]| -> Vec<[f32; 4]> { s.iter().map(|&v| table[v as usize]).collect() };
            let (d0, d1) = (data(&s0), data(&s1));
            let start: Vec<[f32; 4]> = (0..w)
                .map(|_| {
                    let a = rng(&mut seed) * 0.9;
                    [a * 0.5, a * 0.25, a * 0.75, a]
                })
                .collect();
            let limit = 240.0;
            // The per-pixel arithmetic, with bounds tests.
            let mut want = start.clone();
            let mut want_links: Vec<u32> = (0..=w as u32).collect();
            let mut want_samples = 0;
            for u in c..d {
                let x = u as f32 * l.inv + l.xb;
                let xt = x as i32 as usize;
                let wx = x - xt as f32;
                let (vx, ux) = (Vec4::splat(wx), Vec4::splat(1.0 - wx));
                let tap = |d: &[[f32; 4]], i: usize| Vec4::from_array(d[i]);
                let smp = l.w0 * (ux * tap(&d0, xt + 1) + vx * tap(&d0, xt + 2))
                    + l.w1 * (ux * tap(&d1, xt + 1) + vx * tap(&d1, xt + 2));
                let smp = if wy == 0.0 {
                    ux * tap(&d0, xt + 1) + vx * tap(&d0, xt + 2)
                } else {
                    smp
                };
                let taken = smp.w > 0.0;
                let acc = Vec4::from_array(want[u]);
                let acc = acc + Vec4::splat(1.0 - acc.w) * smp;
                want[u] = acc.to_array();
                want_samples += taken as u64;
                if taken && 255.0 * acc.w + 0.5 >= limit {
                    want_links[u] = u as u32 + 1;
                }
            }
            let bits = |p: &[[f32; 4]]| -> Vec<[u32; 4]> {
                p.iter().map(|q| q.map(f32::to_bits)).collect()
            };
            let check = |got_samples: u64, got: &[[f32; 4]], links: &[u32], what: &str| {
                assert_eq!(got_samples, want_samples, "case {case} {what}: samples");
                let differ = bits(got).iter().zip(bits(&want)).position(|(g, w)| *g != w);
                assert_eq!(
                    differ, None,
                    "case {case} {what}: the first pixel that differs"
                );
                assert_eq!(links, &want_links[..], "case {case} {what}: links");
            };
            type Compositing<'a> = &'a dyn Fn(&mut [[f32; 4]], &mut [u32]) -> u64;
            let run = |sc: Compositing| {
                let (mut out, mut links) = (start.clone(), (0..=w as u32).collect::<Vec<_>>());
                let n = sc(&mut out, &mut links);
                (n, out, links)
            };
            fn looked<'a>(slot: &'a [u32], table: &'a [[f32; 4]]) -> Looked<'a> {
                Looked { slot, table }
            }
            let (n, out, links) = if wy == 0.0 {
                run(&|o, k| composite_scaled(&l, One(Computed(&d0)), o, k, limit, c, d))
            } else {
                run(&|o, k| {
                    composite_scaled(&l, Two(Computed(&d0), Computed(&d1)), o, k, limit, c, d)
                })
            };
            check(n, &out, &links, "computed");
            let (n, out, links) = if wy == 0.0 {
                run(&|o, k| composite_scaled(&l, One(looked(&s0, &table)), o, k, limit, c, d))
            } else {
                run(&|o, k| {
                    composite_scaled(
                        &l,
                        Two(looked(&s0, &table), looked(&s1, &table)),
                        o,
                        k,
                        limit,
                        c,
                        d,
                    )
                })
            };
            check(n, &out, &links, "looked up");
        }
    }
}
