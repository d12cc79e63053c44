//! The 2-D warp: every final pixel's ray meets the base plane at one point of the
//! intermediate image, which is resampled there bilinearly. In parallel projection that
//! map is affine, in perspective projective; both come from the pixel's own ray.

use super::composite::DrawnRuns;
use super::factor::Factorization;
#[cfg(not(target_arch = "x86_64"))]
use crate::color::trn8;
use crate::color::Rgba8;
use crate::image::Image;
use crate::render::ScreenRect;
use glam::Vec4;
use rayon::prelude::*;

/// `⌊x⌋` as a float and as an integer, for `x` within `(−2³¹, 2³¹)` (the same value as
/// `f32::floor`, without its library call on CPUs lacking a rounding instruction).
#[inline(always)]
pub(crate) fn floor(x: f32) -> (f32, isize) {
    let t = x as i32;
    let tf = t as f32;
    if tf > x {
        (tf - 1.0, t as isize - 1)
    } else {
        (tf, t as isize)
    }
}

/// Draws the final `rays.width × rays.height` image (premultiplied, row 0 at the top),
/// `out`, which comes transparent black (as [`Image::new`] makes it), from the
/// intermediate image `inter` of `f`, whose pixels outside `drawn` (intermediate pixel
/// coordinates; `None`: all of them) and outside each row's runs of `runs` (as
/// [`Intermediate::runs`](super::composite::Intermediate::runs); no rows: none known) are
/// transparent black; returns the rectangle of the pixels it drew (not transparent black),
/// or `None` if none: everything outside it is clear. Only the final pixels whose taps can
/// reach drawn pixels are resampled.
pub(crate) fn warp(
    f: &Factorization,
    inter: &[[f32; 4]],
    drawn: Option<ScreenRect>,
    runs: &DrawnRuns,
    out: &mut Image,
) -> Option<ScreenRect> {
    let (w, h) = (out.width, out.height);
    let v3 = crate::render::raycaster::has_x86_64_v3();
    let rows: Vec<Option<(usize, usize)>> = out
        .pixels
        .par_chunks_mut(w.max(1))
        .enumerate()
        .map_init(Scratch::default, |scratch, (y, line)| {
            #[cfg(target_arch = "x86_64")]
            if v3 {
                // SAFETY: the processor has the instructions `row_v3` is compiled for.
                return unsafe { row_v3(f, inter, drawn, runs, h - 1 - y, line, scratch) };
            }
            row(f, inter, drawn, runs, h - 1 - y, line, scratch)
        })
        .collect();
    let mut rect: Option<ScreenRect> = None;
    for (y, r) in rows.iter().enumerate() {
        if let Some((x0, x1)) = *r {
            let row = ScreenRect {
                x0,
                y0: y,
                x1,
                y1: y + 1,
            };
            rect = ScreenRect::union(rect, Some(row));
        }
    }
    rect
}

/// [`row`] compiled for the x86-64-v3 instruction set, as the ray caster's tracing loop
/// ([`crate::render::use_wide_instructions`]): the same IEEE operations, so the same bits.
///
/// # Safety
/// Only where [`crate::render::raycaster::has_x86_64_v3`] is true.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,bmi1,bmi2,fma,lzcnt,movbe,popcnt")]
unsafe fn row_v3(
    f: &Factorization,
    inter: &[[f32; 4]],
    drawn: Option<ScreenRect>,
    runs: &DrawnRuns,
    j: usize,
    line: &mut [Rgba8],
    scratch: &mut Scratch,
) -> Option<(usize, usize)> {
    row(f, inter, drawn, runs, j, line, scratch)
}

/// Row `j` (0 at the bottom) of the final image, `line` (`line.len()` pixels), from the
/// intermediate image `inter` of `f`, transparent outside `drawn` and `runs` (see
/// [`warp`]); returns the columns `[x0, x1)` it drew (not transparent black), if any.
#[inline(always)]
fn row(
    f: &Factorization,
    inter: &[[f32; 4]],
    drawn: Option<ScreenRect>,
    runs: &DrawnRuns,
    j: usize,
    line: &mut [Rgba8],
    scratch: &mut Scratch,
) -> Option<(usize, usize)> {
    let w = line.len();
    let (iw, ih) = (f.width as isize, f.height as isize);
    let fetch = |u: isize, v: isize| -> [f32; 4] {
        if u < 0 || v < 0 || u >= iw || v >= ih {
            [0.0; 4]
        } else {
            inter[(v * iw + u) as usize]
        }
    };
    let j = j as f32;
    // The rays of a row are linear in the column.
    let (o0, d0) = f.ray(0.0, j);
    let (o1, d1) = f.ray(1.0, j);
    let (od, dd) = (o1 - o0, d1 - d0);
    // (`out` comes transparent black: only the pixels drawn are written.)
    debug_assert!(line.iter().all(|p| *p == Rgba8::CLEAR));
    let drawn = drawn.filter(|_| !inter.is_empty())?;
    // The taps that can be other than transparent: pixels `rx0 .. rx1`, `ry0 .. ry1`.
    let (mut rx0, mut rx1) = (drawn.x0 as f32, drawn.x1.min(f.width) as f32);
    let (ry0, ry1) = (drawn.y0 as f32, drawn.y1.min(f.height) as f32);
    // In parallel projection the row's points on the base plane are affine in the
    // column: only the columns that land on the intermediate image are visited,
    // and without a division each.
    let affine = if f.parallel {
        match (f.to_intermediate(o0, d0), f.to_intermediate(o1, d1)) {
            (Some(a), Some(b)) => Some((a, (b.0 - a.0, b.1 - a.1))),
            _ => None,
        }
    } else {
        None
    };
    let (mut x0, mut x1) = (0usize, w);
    // Columns `xi0 .. xi1` whose four taps all lie inside the intermediate image (a
    // pixel's margin left on each side for rounding): no bounds tests there.
    let (mut xi0, mut xi1) = (0usize, 0usize);
    let Scratch {
        cols,
        intervals,
        general,
    } = scratch;
    let general_only = *general;
    intervals.clear();
    // Whether `intervals` holds the columns that can draw (else all of `x0 .. x1` can).
    let mut narrowed = false;
    if let Some(((u, v), (du, dv))) = affine {
        let mut lo = 0.0f32;
        let mut hi = w as f32;
        for (p, dp, n0, n) in [(u, du, rx0, rx1), (v, dv, ry0, ry1)] {
            // n0 − 0.5 < p + x·dp < n + 0.5
            if dp.abs() < 1e-12 {
                if !(p > n0 - 0.5 && p < n + 0.5) {
                    hi = lo;
                }
            } else {
                let (a, b) = ((n0 - 0.5 - p) / dp, (n + 0.5 - p) / dp);
                lo = lo.max(a.min(b).floor() - 1.0);
                hi = hi.min(a.max(b).ceil() + 1.0);
            }
        }
        x0 = lo.clamp(0.0, w as f32) as usize;
        x1 = hi.clamp(0.0, w as f32) as usize;
        // Narrower still: the drawn columns of the intermediate rows this row's taps fall in.
        if x0 < x1 {
            let (va, vb) = (v + dv * x0 as f32, v + dv * (x1 - 1) as f32);
            if drawn_columns(runs, va, vb, cols) {
                narrowed = true;
                run_intervals(cols, (&mut rx0, &mut rx1), intervals, |c0, c1| {
                    if du.abs() < 1e-12 {
                        (u > c0 - 0.5 && u < c1 + 0.5).then_some((x0, x1))
                    } else {
                        let (a, b) = ((c0 - 0.5 - u) / du, (c1 + 0.5 - u) / du);
                        let lo = (a.min(b).floor() - 1.0).clamp(0.0, w as f32) as usize;
                        let hi = (a.max(b).ceil() + 1.0).clamp(0.0, w as f32) as usize;
                        Some((x0.max(lo), x1.min(hi)))
                    }
                });
            }
        }
        let (mut ilo, mut ihi) = (x0 as f32, x1 as f32);
        for (p, dp, n) in [(u, du, iw as f32), (v, dv, ih as f32)] {
            // 0.5 ≤ p + x·dp < n − 0.5
            if dp.abs() < 1e-12 {
                if !(p > 1.0 && p < n - 1.0) {
                    ihi = ilo;
                }
            } else {
                let (a, b) = ((0.5 - p) / dp, (n - 0.5 - p) / dp);
                ilo = ilo.max(a.min(b).ceil() + 1.0);
                ihi = ihi.min(a.max(b).floor() - 1.0);
            }
        }
        if ilo < ihi {
            xi0 = ilo as usize;
            xi1 = ihi as usize;
        }
    }
    if !f.parallel && od == glam::Vec3::ZERO {
        // Perspective: the same restriction, from the row's projective map.
        if let Some((lo, hi)) = projective_columns(f, o0, d0, dd, w, [rx0, rx1, ry0, ry1]) {
            (x0, x1) = (lo, hi);
            // Narrower still, as in parallel projection: the row's base-plane points are
            // monotonic between its ends.
            if x0 < x1 {
                let at = |x: usize| f.to_intermediate(o0, d0 + dd * x as f32).map(|p| p.1);
                if let (Some(va), Some(vb)) = (at(x0), at(x1 - 1)) {
                    if drawn_columns(runs, va, vb, cols) {
                        narrowed = true;
                        run_intervals(cols, (&mut rx0, &mut rx1), intervals, |c0, c1| {
                            Some(
                                match projective_columns(f, o0, d0, dd, w, [c0, c1, ry0, ry1]) {
                                    Some((lo, hi)) => (x0.max(lo), x1.min(hi)),
                                    None => (x0, x1),
                                },
                            )
                        });
                    }
                }
            }
        }
    }
    // Perspective: the columns whose four taps all lie inside the intermediate image (a
    // pixel's margin left on each side), from the row's projective map, checked at both
    // ends (the map is monotonic between them).
    let mut projective_interior = false;
    if !f.parallel && od == glam::Vec3::ZERO && !general_only {
        if let Some((lo, hi)) = projective_interior_columns(f, o0, d0, dd, w) {
            (xi0, xi1) = (lo, hi);
            projective_interior = true;
        }
    }
    if narrowed {
        // Increasing and apart (a run's columns map to decreasing ones where `u`
        // decreases along the row, and neighbouring runs' columns may overlap).
        intervals.retain(|i| i.0 < i.1);
        intervals.sort_unstable();
        let mut merged = 0;
        for i in 0..intervals.len() {
            if merged > 0 && intervals[i].0 <= intervals[merged - 1].1 {
                intervals[merged - 1].1 = intervals[merged - 1].1.max(intervals[i].1);
            } else {
                intervals[merged] = intervals[i];
                merged += 1;
            }
        }
        intervals.truncate(merged);
    } else if x0 < x1 {
        intervals.push((x0, x1));
    }
    // The columns drawn: `span_lo .. span_hi` (none while `span_lo == usize::MAX`).
    let (mut span_lo, mut span_hi) = (usize::MAX, 0usize);
    let mut mark = |x: usize, px: Rgba8| {
        if px != Rgba8::CLEAR {
            span_lo = span_lo.min(x);
            span_hi = span_hi.max(x + 1);
        }
    };
    for &(a, b) in intervals.iter() {
        // Its columns whose taps all lie inside the image (parallel projection).
        let (ia, ib) = if (affine.is_some() || projective_interior) && !general_only {
            (a.max(xi0), b.min(xi1))
        } else {
            (a, a)
        };
        if let (Some(((u, v), (du, dv))), true) = (affine, ia < ib) {
            let iw = iw as usize;
            for (x, p) in line.iter_mut().enumerate().take(ib).skip(ia) {
                let xf = x as f32;
                *p = interior_pixel(inter, iw, u + du * xf - 0.5, v + dv * xf - 0.5);
                mark(x, *p);
            }
        } else if projective_interior && ia < ib {
            // The same arithmetic as the general columns' below, without their tests (outside
            // the drawn pixels the taps are transparent black, which draws nothing, as the
            // test it saves).
            let iw = iw as usize;
            for (x, p) in line.iter_mut().enumerate().take(ib).skip(ia) {
                let xf = x as f32;
                let Some((uc, vc)) = f.to_intermediate(o0 + od * xf, d0 + dd * xf) else {
                    continue;
                };
                *p = interior_pixel(inter, iw, uc - 0.5, vc - 0.5);
                mark(x, *p);
            }
        }
        let general = if ia < ib {
            (a..ia).chain(ib..b)
        } else {
            (a..b).chain(b..b)
        };
        for x in general {
            let xf = x as f32;
            let uv = match affine {
                Some(((u, v), (du, dv))) => Some((u + du * xf, v + dv * xf)),
                None => f.to_intermediate(o0 + od * xf, d0 + dd * xf),
            };
            let Some((uc, vc)) = uv else {
                continue;
            };
            let (xu, yv) = (uc - 0.5, vc - 0.5);
            if !(xu > rx0 - 1.0 && yv > ry0 - 1.0 && xu < rx1 && yv < ry1) {
                continue;
            }
            let (fu, u0) = floor(xu);
            let (fv, v0) = floor(yv);
            let (wu, wv) = (xu - fu, yv - fv);
            // Inside the image all four taps are two pairs of neighbours; at its
            // border the taps outside are transparent.
            let taps = if u0 >= 0 && v0 >= 0 && u0 + 1 < iw && v0 + 1 < ih {
                let at = (v0 * iw + u0) as usize;
                let (r0, r1) = (
                    &inter[at..at + 2],
                    &inter[at + iw as usize..at + iw as usize + 2],
                );
                [r0[0], r0[1], r1[0], r1[1]]
            } else {
                [
                    fetch(u0, v0),
                    fetch(u0 + 1, v0),
                    fetch(u0, v0 + 1),
                    fetch(u0 + 1, v0 + 1),
                ]
            };
            line[x] = to_bytes(bilinear(taps, wu, wv));
            mark(x, line[x]);
        }
    }
    (span_lo < span_hi).then_some((span_lo, span_hi))
}

/// The columns `x0 .. x1` of a perspective row that can draw: every ray of the row starts at
/// the eye `o` (permuted voxel space) and travels along `d0 + dd·x` for column `x`, so its
/// point on the base plane, `(U(x), V(x))`, is a ratio of linear functions of `x`, monotonic
/// on the row when every ray travels forward to the base plane (no pole between its ends).
/// A column can draw only where `U` lies within `(rx0 − ½, rx1 + ½)` and `V` within
/// `(ry0 − ½, ry1 + ½)` (`bounds = [rx0, rx1, ry0, ry1]`): that is one interval per
/// coordinate, ended by the row's ends or by the crossings of the bounds, widened here by
/// two columns for rounding (the columns outside it are tested again anyway). `None`
/// when the row does not allow the argument (the caller then visits every column).
fn projective_columns(
    f: &Factorization,
    o: glam::Vec3,
    d0: glam::Vec3,
    dd: glam::Vec3,
    w: usize,
    bounds: [f32; 4],
) -> Option<(usize, usize)> {
    if w == 0 {
        return None;
    }
    let last = (w - 1) as f32;
    let d1 = d0 + dd * last;
    if !(d0.z * f.forward > 0.0 && d1.z * f.forward > 0.0) {
        return None;
    }
    let (p0, p1) = (f.to_intermediate(o, d0)?, f.to_intermediate(o, d1)?);
    let z = f.z_base - o.z;
    let (mut lo, mut hi) = (0.0f32, last);
    for (axis, (b0, b1), (e0, e1), off) in [
        (0, (bounds[0], bounds[1]), (p0.0, p1.0), f.u0),
        (1, (bounds[2], bounds[3]), (p0.1, p1.1), f.v0),
    ] {
        let (blo, bhi) = (b0 - 0.5, b1 + 0.5);
        let inside = |p: f32| p > blo && p < bhi;
        // Where the coordinate crosses bound `b`: o_a + z·d_a(x)/d_z(x) = (b + off)/g.
        let (oa, ca, cd) = (o[axis], d0[axis], dd[axis]);
        let cross = |b: f32| -> Option<f32> {
            let k = (b + off) / f.g - oa;
            let x = (k * d0.z - z * ca) / (z * cd - k * dd.z);
            (x.is_finite() && (0.0..=last).contains(&x)).then_some(x)
        };
        let crossings: Vec<f32> = [cross(blo), cross(bhi)].into_iter().flatten().collect();
        // Neither end inside and no crossing: the row misses the drawn pixels.
        let none = Some((0, 0));
        let Some(start) = (if inside(e0) {
            Some(0.0)
        } else {
            crossings.iter().copied().reduce(f32::min)
        }) else {
            return none;
        };
        let Some(end) = (if inside(e1) {
            Some(last)
        } else {
            crossings.iter().copied().reduce(f32::max)
        }) else {
            return none;
        };
        lo = lo.max(start);
        hi = hi.min(end);
    }
    let x0 = (lo.floor() - 2.0).clamp(0.0, w as f32) as usize;
    let x1 = (hi.ceil() + 3.0).clamp(0.0, w as f32) as usize;
    Some((x0, x1.max(x0)))
}

/// The columns `x0 .. x1` (not empty) of a perspective row (rays from the eye `o` along
/// `d0 + dd·x`, as [`projective_columns`]) whose four taps all lie inside the intermediate
/// image with a pixel's margin on each side: from the row's projective map, checked at
/// both ends with the per-column arithmetic (the map is monotonic between them). `None`
/// when there are none or the row does not allow the argument.
fn projective_interior_columns(
    f: &Factorization,
    o: glam::Vec3,
    d0: glam::Vec3,
    dd: glam::Vec3,
    w: usize,
) -> Option<(usize, usize)> {
    let (wf, hf) = (f.width as f32, f.height as f32);
    let inside = |x: usize| {
        f.to_intermediate(o, d0 + dd * x as f32)
            .is_some_and(|(uc, vc)| {
                let (xu, yv) = (uc - 0.5, vc - 0.5);
                xu >= 1.0 && yv >= 1.0 && xu < wf - 2.0 && yv < hf - 2.0
            })
    };
    let (lo, hi) = projective_columns(f, o, d0, dd, w, [2.0, wf - 2.0, 2.0, hf - 2.0])?;
    // (Widened by two or three columns each side: narrowed back.)
    let (lo, hi) = (lo + 3, hi.saturating_sub(4));
    (lo < hi && inside(lo) && inside(hi - 1)).then_some((lo, hi))
}

/// The most intermediate rows whose runs [`drawn_columns`] merges; a final row whose taps
/// fall in more (a view turned about the principal axis) is narrowed to their union.
const MERGED_ROWS: usize = 12;

/// Into `cols`, the runs of columns (intermediate pixels along `u`, increasing, apart)
/// holding every drawn pixel of the intermediate rows that a final row's taps can fall in,
/// when its points on the base plane have `v` between `va` and `vb` (either order; a row's
/// margin each side for rounding): none when none of those rows holds a drawn pixel, their
/// union when they are more than [`MERGED_ROWS`]. False (and `cols` untouched) when no runs
/// are known or `va`, `vb` are not finite: no narrowing.
fn drawn_columns(runs: &DrawnRuns, va: f32, vb: f32, cols: &mut Vec<(f32, f32)>) -> bool {
    if runs.rows() == 0 || !va.is_finite() || !vb.is_finite() {
        return false;
    }
    // A pixel at `v` takes rows `⌊v − ½⌋` and the one after.
    let (lo, hi) = (va.min(vb) - 0.5, va.max(vb) - 0.5);
    let n = runs.rows() as f32;
    let r0 = (lo.floor() - 1.0).clamp(0.0, n) as usize;
    let r1 = (hi.floor() + 3.0).clamp(0.0, n) as usize;
    cols.clear();
    let rows = r0.min(r1)..r1;
    if rows.len() > MERGED_ROWS {
        let mut union: Option<(u32, u32)> = None;
        for r in rows {
            if let (Some(a), Some(b)) = (runs.row(r).first(), runs.row(r).last()) {
                union = Some(union.map_or((a.0, b.1), |(c, d)| (c.min(a.0), d.max(b.1))));
            }
        }
        cols.extend(union.map(|(a, b)| (a as f32, b as f32)));
        return true;
    }
    for r in rows {
        cols.extend(runs.row(r).iter().map(|&(a, b)| (a as f32, b as f32)));
    }
    cols.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    // Runs a pixel or two apart share the final columns between them: one run.
    let mut merged = 0;
    for i in 0..cols.len() {
        if merged > 0 && cols[i].0 <= cols[merged - 1].1 + 2.0 {
            cols[merged - 1].1 = cols[merged - 1].1.max(cols[i].1);
        } else {
            cols[merged] = cols[i];
            merged += 1;
        }
    }
    cols.truncate(merged);
    true
}

/// Into `intervals`, for each run of drawn columns of `cols` (as [`drawn_columns`] gives
/// them) within the drawn columns `rx.0 .. rx.1`, the final columns that can draw from it
/// (`columns` of the run's first and end column; `None`: none); then narrows `rx` to
/// `cols`, when there are any.
fn run_intervals(
    cols: &[(f32, f32)],
    rx: (&mut f32, &mut f32),
    intervals: &mut Vec<(usize, usize)>,
    mut columns: impl FnMut(f32, f32) -> Option<(usize, usize)>,
) {
    for &(c0, c1) in cols {
        let (c0, c1) = (rx.0.max(c0), rx.1.min(c1));
        if c0 < c1 {
            intervals.extend(columns(c0, c1));
        }
    }
    if let (Some(a), Some(b)) = (cols.first(), cols.last()) {
        (*rx.0, *rx.1) = (rx.0.max(a.0), rx.1.min(b.1));
    }
}

/// A warping thread's buffers, kept from row to row.
#[derive(Default)]
struct Scratch {
    /// The drawn columns of the rows a final row's taps fall in ([`drawn_columns`]).
    cols: Vec<(f32, f32)>,
    /// The final row's intervals of columns that can draw.
    intervals: Vec<(usize, usize)>,
    /// Every column by the general arithmetic, with all its tests (no interior fast
    /// paths): what the tests compare the fast paths with.
    general: bool,
}

/// The final pixel at intermediate point `(xu, yv)` (pixel centres at integers) of an
/// intermediate image `iw` pixels wide, where its four taps lie inside the image: `xu`, `yv`
/// at least 0, so truncation (through `i32`, whose conversion costs fewer instructions
/// than `usize`'s) is their floor.
#[inline(always)]
fn interior_pixel(inter: &[[f32; 4]], iw: usize, xu: f32, yv: f32) -> Rgba8 {
    let (ut, vt) = (xu as i32, yv as i32);
    let (wu, wv) = (xu - ut as f32, yv - vt as f32);
    let at = vt as usize * iw + ut as usize;
    let (r0, r1) = (&inter[at..at + 2], &inter[at + iw..at + iw + 2]);
    to_bytes(bilinear([r0[0], r0[1], r1[0], r1[1]], wu, wv))
}

/// The bilinear blend of taps `[(0, 0), (1, 0), (0, 1), (1, 1)]` at weights `wu` (along
/// `u`) and `wv`: four channels at once, each the same arithmetic as one at a time.
#[inline(always)]
fn bilinear(taps: [[f32; 4]; 4], wu: f32, wv: f32) -> Vec4 {
    let [a, b, c, e] = taps.map(Vec4::from_array);
    let (wu, wv) = (Vec4::splat(wu), Vec4::splat(wv));
    let top = (Vec4::ONE - wu) * a + wu * b;
    let bot = (Vec4::ONE - wu) * c + wu * e;
    (Vec4::ONE - wv) * top + wv * bot
}

/// The bytes of a premultiplied pixel: [`trn8`](crate::color::trn8) of each channel, the four at once where
/// the processor allows (clamped to `[0, 1]` with NaN → 0, times 255, truncated: the
/// same bytes).
#[inline(always)]
fn to_bytes(q: Vec4) -> Rgba8 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        let v: __m128 = q.into();
        // SAFETY: SSE2 is part of every x86-64 processor.
        #[allow(unused_unsafe)]
        let bytes = unsafe {
            // `max(v, 0)` gives 0 for a NaN `v`, as `clamp01` then `as u8` do.
            let c = _mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), _mm_set1_ps(1.0));
            let i = _mm_cvttps_epi32(_mm_mul_ps(_mm_set1_ps(255.0), c));
            let w = _mm_packs_epi32(i, i);
            _mm_cvtsi128_si32(_mm_packus_epi16(w, w)) as u32
        };
        Rgba8(bytes.to_le_bytes())
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        Rgba8(q.to_array().map(trn8))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::shearwarp::tests::test_views;
    use crate::render::shearwarp::ShearWarp;
    use crate::render::RenderSettings;
    use std::sync::atomic::AtomicBool;

    /// The interior columns' fast paths (parallel and perspective) draw the bits the
    /// general per-column arithmetic draws, and the perspective one serves most rows.
    #[test]
    fn the_interior_fast_paths_draw_what_the_general_columns_draw() {
        let sv = crate::sample::tests::sparse_demo([90, 76, 84]);
        let settings = RenderSettings::default();
        let abort = AtomicBool::new(false);
        let mut sw = ShearWarp::new();
        for (parallel, view) in test_views(&sv) {
            let model = view.model;
            let (f, inter) = sw.intermediate(&sv, &view, &settings, &abort).unwrap();
            let inter = inter.expect("in view");
            let mut fast = Image::new(view.width, view.height);
            warp(&f, &inter.pixels, inter.drawn, &inter.runs, &mut fast);
            let (w, h) = (view.width, view.height);
            let mut general = Image::new(w, h);
            let mut scratch = Scratch {
                general: true,
                ..Scratch::default()
            };
            let mut interior_rows = 0;
            for (y, line) in general.pixels.chunks_mut(w).enumerate() {
                let j = h - 1 - y;
                row(
                    &f,
                    &inter.pixels,
                    inter.drawn,
                    &inter.runs,
                    j,
                    line,
                    &mut scratch,
                );
                let (o0, d0) = f.ray(0.0, j as f32);
                let (_, d1) = f.ray(1.0, j as f32);
                if projective_interior_columns(&f, o0, d0, d1 - d0, w).is_some() {
                    interior_rows += 1;
                }
            }
            assert!(
                fast.pixels == general.pixels,
                "parallel {parallel}, {model}"
            );
            assert!(fast.pixels.iter().any(|p| *p != Rgba8::CLEAR));
            if !parallel {
                assert!(interior_rows > h / 2, "{interior_rows} of {h} rows");
            }
        }
    }

    #[test]
    fn floor_is_the_library_floor() {
        for x in [
            -1.0f32,
            -0.999_999_9,
            -0.5,
            -0.0,
            0.0,
            1e-9,
            0.5,
            0.999_999_9,
            1.0,
            2.5,
            511.999_97,
            -7.25,
            1e6 + 0.5,
        ] {
            let (f, i) = floor(x);
            assert_eq!(f, x.floor(), "{x}");
            assert_eq!(i as f32, x.floor(), "{x}");
        }
    }
}
