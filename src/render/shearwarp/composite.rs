//! Front-to-back compositing of the sheared slices into the intermediate image.
//!
//! Intermediate scanline `v` crosses slice `k` along one line `b = y(v)` of the slice, which
//! lies between two voxel scanlines: the sample of pixel `u` is the bilinear blend of the
//! four voxels around `(x(u), y(v))`. Both skips of the method are taken:
//!
//! * **transparent voxels**: only the pixels the runs of stored voxels of the two
//!   scanlines reach are visited, and a scanline without runs is not even held;
//! * **opaque pixels**: a pixel whose opacity reaches the Opacity Limit is linked to the
//!   next pixel of its scanline (links followed with path compression), so later slices
//!   pass over runs of opaque pixels in one step. A held scanline is only its voxels'
//!   classification numbers ([`Row`]); with a table of samples (few distinct
//!   classifications, see [`super::shade::Shader`]) a pixel looks its taps up as it is
//!   composited, and without one voxels are shaded lazily, eight slots at a time, when a
//!   segment of pixels that are not opaque first needs them: either way the voxels hidden
//!   behind opaque pixels cost little more than their number.
//!
//! Each segment of pixels that are not opaque is composited by [`super::segment`].
//!
//! Work is split into bands of intermediate scanlines (a few per thread, at least
//! [`BAND_ROWS`] scanlines each), each composited through all slices by one thread, slice
//! after slice, so that a band reads the encoding in its order. A scanline's arithmetic
//! does not depend on the band it is in nor on the thread, so the image is the same bits
//! for any thread count.

use super::encode::Encoding;
use super::factor::Factorization;
use super::scanline::{Computed, Looked, Row};
use super::segment::{composite_taps, Line};
use super::shade::Shader;
use crate::render::ScreenRect;
use glam::Vec4;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// The fewest intermediate scanlines per unit of parallel work.
pub(crate) const BAND_ROWS: usize = 8;

/// Bands per thread. The bands' estimated work ([`band_starts`]) does not foresee opaque
/// pixels: measured with callgrind on the 256³ demo in perspective, 6 bands of rows held
/// 0.65–1.35× their mean instructions (uniform bands: 0.4–1.8×). A few per thread let a
/// thread that ends early take another; 12 bands cost 2 % more instructions than 6.
const BANDS_PER_THREAD: usize = 4;

/// The intermediate image a compositing pass made.
pub(crate) struct Intermediate {
    /// `f.width × f.height` premultiplied RGBA, row `v` along `b`, pixel `u` along `a`.
    pub pixels: Vec<[f32; 4]>,
    /// The intermediate pixels that took a sample lie within this rectangle (`x` along
    /// `u`, `y` along `v`); `None` if none did. All others are transparent black.
    pub drawn: Option<ScreenRect>,
    /// Per intermediate row, the runs of pixels that took a sample.
    pub runs: DrawnRuns,
    /// The pass's counters.
    pub counts: Counts,
    /// `abort` stopped the pass.
    pub aborted: bool,
}

/// Pixels that took no sample between two that did, fewer than this many, are taken into
/// their run of [`DrawnRuns`] (a run costs the warp a few divisions; a short gap saves it
/// less).
const RUN_GAP: u32 = 16;

/// Per intermediate row `v`, the runs `x0 .. x1` of pixels (along `u`, increasing, apart)
/// outside which every pixel of the row took no sample, so is transparent black: the
/// pixels that did, with gaps shorter than [`RUN_GAP`] pixels taken in.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct DrawnRuns {
    /// Row `v`'s runs are `runs[at[v] .. at[v + 1]]`; empty when none are known.
    at: Vec<u32>,
    /// The runs, row after row.
    runs: Vec<(u32, u32)>,
}

impl DrawnRuns {
    /// Rows known (0: none, and then no pixel is known to be transparent).
    #[inline]
    pub fn rows(&self) -> usize {
        self.at.len().saturating_sub(1)
    }

    /// The runs of row `v` (< [`DrawnRuns::rows`]).
    #[inline]
    pub fn row(&self, v: usize) -> &[(u32, u32)] {
        &self.runs[self.at[v] as usize..self.at[v + 1] as usize]
    }

    /// Adds the next row, from the opacities of its pixels.
    fn push_row(&mut self, alpha: impl Iterator<Item = f32>) {
        if self.at.is_empty() {
            self.at.push(0);
        }
        let first = *self.at.last().expect("pushed") as usize;
        for (u, a) in (0u32..).zip(alpha) {
            if a > 0.0 {
                match self.runs[first..].last_mut() {
                    Some(r) if u < r.1 + RUN_GAP => r.1 = u + 1,
                    _ => self.runs.push((u, u + 1)),
                }
            }
        }
        self.at.push(self.runs.len() as u32);
    }

    /// Appends the rows of `other`.
    fn append(&mut self, other: &DrawnRuns) {
        if self.at.is_empty() {
            self.at.push(0);
        }
        let base = self.runs.len() as u32;
        self.runs.extend_from_slice(&other.runs);
        self.at.extend(other.at.iter().skip(1).map(|a| a + base));
    }
}

/// Counters of one compositing pass (sums over all bands; deterministic).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Counts {
    /// Intermediate pixels that received at least one sample.
    pub pixels_hit: u64,
    /// Intermediate pixels stopped by the Opacity Limit.
    pub pixels_terminated: u64,
    /// Stored voxels shaded (each at most once per band that needs it).
    pub voxels_shaded: u64,
    /// Samples composited into a pixel.
    pub samples: u64,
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
/// as the ray caster does. `abort` is checked before each band (a band it stops stays
/// transparent). The counters' `voxels_shaded` depends on the band size, so on the thread
/// count; the image does not. The image is made in `pixels`, a buffer of any size and
/// content (an earlier render's, to reuse its memory).
pub(crate) fn composite(
    enc: &Encoding,
    f: &Factorization,
    shader: &Shader,
    opacity_limit: u8,
    abort: &AtomicBool,
    mut pixels: Vec<[f32; 4]>,
) -> Intermediate {
    let (w, h) = (f.width, f.height);
    // (Each band clears its own part of the reused buffer.)
    pixels.resize(w * h, [0.0; 4]);
    if w == 0 || h == 0 || f.slices.is_empty() {
        pixels.fill([0.0; 4]);
        return Intermediate {
            pixels,
            drawn: None,
            runs: DrawnRuns::default(),
            counts: Counts::default(),
            aborted: false,
        };
    }
    let aborted = AtomicBool::new(false);
    let v3 = crate::render::raycaster::has_x86_64_v3();
    let starts = band_starts(enc, f, BANDS_PER_THREAD * rayon::current_num_threads());
    let mut parts = Vec::with_capacity(starts.len());
    let mut rest = &mut pixels[..];
    for band in starts.windows(2) {
        let (px, more) = rest.split_at_mut((band[1] - band[0]) * w);
        parts.push((band[0], px));
        rest = more;
    }
    let bands: Vec<(Counts, Option<ScreenRect>, DrawnRuns)> = parts
        .into_par_iter()
        .map(|(v0, px)| {
            px.fill([0.0; 4]);
            if abort.load(Ordering::Relaxed) {
                aborted.store(true, Ordering::Relaxed);
                return (Counts::default(), None, DrawnRuns::default());
            }
            let limit = opacity_limit as f32;
            #[cfg(target_arch = "x86_64")]
            if v3 {
                // SAFETY: the processor has the instructions `composite_band_v3` is
                // compiled for.
                return unsafe { composite_band_v3(enc, f, shader, limit, v0, px) };
            }
            composite_band(enc, f, shader, limit, v0, px, false)
        })
        .collect();
    let (mut counts, mut drawn, mut runs) = (Counts::default(), None, DrawnRuns::default());
    let aborted = aborted.load(Ordering::Relaxed);
    for (c, rect, band_runs) in &bands {
        counts.pixels_hit += c.pixels_hit;
        counts.pixels_terminated += c.pixels_terminated;
        counts.voxels_shaded += c.voxels_shaded;
        counts.samples += c.samples;
        drawn = ScreenRect::union(drawn, *rect);
        runs.append(band_runs);
    }
    if aborted {
        runs = DrawnRuns::default();
    }
    Intermediate {
        pixels,
        drawn,
        runs,
        counts,
        aborted,
    }
}

/// Scanlines of a slice whose stored voxels [`band_starts`] counts together: a slice's
/// voxels are taken as spread evenly over each eighth of its scanlines.
const PIECES: usize = 8;

/// Where the bands of intermediate scanlines start (the first at 0, then increasing, with
/// `f.height` at the end): about `bands` of them, of about the same work, each at least
/// [`BAND_ROWS`] scanlines. A slice's scanline of `n` stored voxels, at `scale`
/// intermediate pixels per voxel, covers `scale` intermediate scanlines of `n·scale`
/// pixels: `n·scale²` of work, spread over the scanlines it covers. Opaque pixels are not
/// foreseen (the bands' work is then less even, and a thread that ends early takes
/// another band). Uniform bands where nothing is stored.
pub(super) fn band_starts(enc: &Encoding, f: &Factorization, bands: usize) -> Vec<usize> {
    let h = f.height;
    let nb = f.n[1];
    // The work per intermediate scanline, as a difference array.
    let mut diff = vec![0.0f64; h + 1];
    for s in &f.slices {
        for p in 0..PIECES {
            let (j0, j1) = (p * nb / PIECES, (p + 1) * nb / PIECES);
            let n = if j0 < j1 {
                enc.voxels_between(s.k, j0, j1)
            } else {
                0
            };
            if n == 0 {
                continue;
            }
            let row = |j: usize| j as f32 * s.scale + s.tb;
            let r0 = row(j0).floor().clamp(0.0, h as f32) as usize;
            let r1 = row(j1).ceil().clamp(0.0, h as f32) as usize;
            if r0 < r1 {
                let d = n as f64 * (s.scale * s.scale) as f64 / (r1 - r0) as f64;
                diff[r0] += d;
                diff[r1] -= d;
            }
        }
    }
    // `before[r]`: the work of scanlines `0 .. r`.
    let mut before = Vec::with_capacity(h + 1);
    let (mut rate, mut sum) = (0.0f64, 0.0f64);
    before.push(0.0);
    for d in &diff[..h] {
        rate += d;
        sum += rate.max(0.0);
        before.push(sum);
    }
    let mut starts = vec![0];
    if sum <= 0.0 {
        let band = h.div_ceil(bands.max(1)).max(BAND_ROWS);
        starts.extend((band..h).step_by(band));
    } else {
        let mut r = 0;
        for i in 1..bands {
            let target = sum * i as f64 / bands as f64;
            while r < h && before[r] < target {
                r += 1;
            }
            let at = r.max(starts.last().expect("0") + BAND_ROWS);
            if at + BAND_ROWS > h {
                break;
            }
            starts.push(at);
        }
    }
    starts.push(h);
    starts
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
) -> (Counts, Option<ScreenRect>, DrawnRuns) {
    composite_band(enc, f, shader, opacity_limit, v0, px, true)
}

/// Composites scanlines `v0 ..` (as many as `px` holds) through all slices; returns the
/// counters, the rectangle of the pixels that took a sample and each scanline's runs of
/// them (see [`Intermediate::runs`]). `wide`: the processor has the x86-64-v3
/// instructions (and the caller is compiled for them).
#[inline(always)]
fn composite_band(
    enc: &Encoding,
    f: &Factorization,
    shader: &Shader,
    opacity_limit: f32,
    v0: usize,
    px: &mut [[f32; 4]],
    wide: bool,
) -> (Counts, Option<ScreenRect>, DrawnRuns) {
    let w = f.width;
    let rows = px.len() / w;
    let [na, nb, _] = f.n;
    let mut next: Vec<u32> = Vec::with_capacity(rows * (w + 1));
    for _ in 0..rows {
        next.extend(0..=w as u32);
    }
    let mut bufs = [Row::new(na), Row::new(na)];
    let table = shader.table();
    // Every held slot value (a classification's index plus one, or 0) indexes the table:
    // the unchecked lookups of `composite_scaled` rely on it.
    if let Some(t) = table {
        assert_eq!(
            t.len(),
            enc.classes.len() + 1,
            "a shader of another encoding"
        );
    }
    // The taps of a voxel scanline outside the slice.
    let zero = vec![[0.0f32; 4]; na + 2];
    let zero_slots = vec![0u32; na + 2];
    let mut spans: Vec<(usize, usize)> = Vec::new();
    let mut row_ranges: Vec<(usize, usize)> = Vec::new();
    let mut counts = Counts::default();
    for (si, s) in f.slices.iter().enumerate() {
        let inv = 1.0 / s.scale;
        let xb = (0.5 - s.ta) * inv - 0.5;
        let z = s.k as f32 + 0.5;
        // Only the scanlines that meet the slice's scanlines holding runs: `y` within
        // `[first − 1, last + 1)` of a group of them (a margin of a pixel each side), each
        // scanline once.
        let v_at = |y: f32| (y + 0.5) * s.scale + s.tb - 0.5;
        row_ranges.clear();
        for &(first, last) in enc.line_groups(s.k) {
            let done = row_ranges.last().map_or(0, |r: &(usize, usize)| r.1);
            let r_lo = (v_at(first as f32 - 1.0).floor() - 1.0 - v0 as f32).max(0.0) as usize;
            let r_hi =
                (v_at(last as f32 + 1.0).ceil() + 2.0 - v0 as f32).clamp(0.0, rows as f32) as usize;
            let r_lo = r_lo.max(done);
            if r_lo < r_hi {
                row_ranges.push((r_lo, r_hi));
            }
        }
        for r in row_ranges.iter().flat_map(|&(a, b)| a..b) {
            let v = v0 + r;
            // Samples outside the slice's box are not taken (the ray caster's rays do not
            // meet the volume there); within its outer half voxels the edge voxels are
            // extended.
            let y = (v as f32 + 0.5 - s.tb) * inv - 0.5;
            if !(y >= -0.5 && y <= nb as f32 - 0.5) {
                continue;
            }
            let yc = y.clamp(0.0, nb as f32 - 1.0);
            let yf = (yc as i32) as f32; // `yc ≥ 0`: truncation is its floor
            let j0 = yf as isize;
            let wy = yc - yf;
            // The two voxel scanlines (kept from the previous scanline if shared); 2: none.
            // At a whole-voxel offset (`wy` 0: a view along an axis) the second has no
            // weight and is left out: its zero weight would add exact zeros.
            let js = [j0, if wy > 0.0 { j0 + 1 } else { -1 }];
            let single = js[1] < 0;
            let mut pick = [2usize; 2];
            for (m, j) in js.into_iter().enumerate() {
                if j < 0 || j >= nb as isize {
                    continue;
                }
                let tag = (si, j as usize);
                if let Some(b) = bufs.iter().position(|b| b.tag == Some(tag)) {
                    pick[m] = b;
                }
            }
            for (m, j) in js.into_iter().enumerate() {
                // (An empty scanline is not held: its taps are the transparent ones.)
                if pick[m] != 2 || j < 0 || j >= nb as isize || !enc.holds_runs(s.k, j as usize) {
                    continue;
                }
                let other = pick[1 - m];
                let b = if other == 0 { 1 } else { 0 };
                let held = bufs[b].hold(enc, s.k, j as usize, (si, j as usize));
                if table.is_some() {
                    counts.voxels_shaded += held;
                }
                pick[m] = b;
            }
            let no_runs = |p: usize| p == 2 || bufs[p].runs.is_empty();
            if no_runs(pick[0]) && no_runs(pick[1]) {
                continue;
            }
            // The pixels the runs reach, merged.
            spans.clear();
            let to_pixels = |&(s0, e0): &(u32, u32)| -> (usize, usize) {
                let lo = (s.scale * (s0 as f32 - 0.5) + s.ta - 0.5).floor();
                let hi = (s.scale * (e0 as f32 + 0.5) + s.ta - 0.5).ceil() + 1.0;
                (
                    lo.clamp(0.0, w as f32) as i32 as usize,
                    hi.clamp(0.0, w as f32) as i32 as usize,
                )
            };
            let empty: &[(u32, u32)] = &[];
            let runs_of = |p: usize| if p == 2 { empty } else { &bufs[p].runs[..] };
            let (mut ia, mut ib) = (
                runs_of(pick[0]).iter().peekable(),
                runs_of(pick[1]).iter().peekable(),
            );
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
            let line = Line {
                s,
                inv,
                xb,
                y,
                z,
                w0: Vec4::splat(1.0 - wy),
                w1: Vec4::splat(wy),
                na,
            };
            let links = &mut next[r * (w + 1)..(r + 1) * (w + 1)];
            let out = &mut px[r * w..(r + 1) * w];
            for &(lo, hi) in &spans {
                let mut a = find(links, lo);
                while a < hi {
                    // A segment of pixels that are not opaque.
                    let mut b = a + 1;
                    // Eight pixels at a time while none of them is opaque (a pixel that
                    // is not links to itself), then one at a time.
                    while b + 8 <= hi {
                        let own = (links[b..b + 8].iter().zip(b as u32..))
                            .fold(true, |own, (&l, i)| own & (l == i));
                        if !own {
                            break;
                        }
                        b += 8;
                    }
                    while b < hi && links[b] as usize == b {
                        b += 1;
                    }
                    // Its taps: from the first pixel's left one to the last pixel's right
                    // one (the slots grow with the pixel); all of them with a table.
                    let (first, last) = if table.is_some() {
                        (Some((0, 0.0)), Some((na, 0.0)))
                    } else {
                        (
                            (a..b).find_map(|u| line.tap(u)),
                            (a..b).rev().find_map(|u| line.tap(u)),
                        )
                    };
                    if let (Some((lo_slot, _)), Some((hi_slot, _))) = (first, last) {
                        let (out, links) = (&mut *out, &mut *links);
                        let limit = opacity_limit;
                        counts.samples += match table {
                            Some(table) => {
                                let looked = |p: usize| Looked {
                                    slot: if p == 2 { &zero_slots } else { &bufs[p].slot },
                                    table,
                                };
                                let (ta, tb) = (looked(pick[0]), looked(pick[1]));
                                composite_taps(f, &line, single, ta, tb, out, links, limit, a, b)
                            }
                            None => {
                                // One slot more on each side: the interior's constant
                                // weights may round a pixel's taps one voxel over from
                                // `tap`'s.
                                let (lo_slot, hi_slot) =
                                    (lo_slot.saturating_sub(1), (hi_slot + 2).min(na + 1));
                                for p in pick {
                                    if p != 2 {
                                        counts.voxels_shaded +=
                                            bufs[p].ensure(shader, lo_slot, hi_slot, wide);
                                    }
                                }
                                let computed = |p: usize| {
                                    Computed(if p == 2 { &zero } else { bufs[p].samples() })
                                };
                                let (ta, tb) = (computed(pick[0]), computed(pick[1]));
                                composite_taps(f, &line, single, ta, tb, out, links, limit, a, b)
                            }
                        };
                    }
                    a = if b < hi { find(links, b) } else { hi };
                }
            }
        }
    }
    // Pixels stopped by the Opacity Limit: rescaled to full opacity.
    let mut drawn: Option<ScreenRect> = None;
    let mut runs = DrawnRuns::default();
    for r in 0..rows {
        let (mut x0, mut x1) = (usize::MAX, 0);
        for u in 0..w {
            let n = r * w + u;
            let p = &mut px[n];
            if p[3] > 0.0 {
                counts.pixels_hit += 1;
                x0 = x0.min(u);
                x1 = u + 1;
            }
            if next[r * (w + 1) + u] as usize != u {
                counts.pixels_terminated += 1;
                let inv = 1.0 / p[3];
                for c in p.iter_mut().take(3) {
                    *c = (*c * inv).clamp(0.0, 1.0);
                }
                p[3] = 1.0;
            }
        }
        runs.push_row(px[r * w..(r + 1) * w].iter().map(|p| p[3]));
        if x0 < x1 {
            let row = ScreenRect {
                x0,
                y0: v0 + r,
                x1,
                y1: v0 + r + 1,
            };
            drawn = ScreenRect::union(drawn, Some(row));
        }
    }
    (counts, drawn, runs)
}
