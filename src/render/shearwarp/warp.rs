//! The 2-D warp: every final pixel's ray meets the base plane at one point of the
//! intermediate image, which is resampled there bilinearly. In parallel projection that
//! map is affine, in perspective projective; both come from the pixel's own ray.

use super::factor::Factorization;
use crate::color::{trn8, Rgba8};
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

/// Writes the final `rays.width × rays.height` image (premultiplied, row 0 at the top)
/// from the intermediate image `inter` of `f`; returns the rectangle of the pixels it
/// drew (not transparent black), or `None` if none: everything outside it is clear.
pub(crate) fn warp(f: &Factorization, inter: &[[f32; 4]], out: &mut Image) -> Option<ScreenRect> {
    let (w, h) = (out.width, out.height);
    let v3 = crate::render::raycaster::has_x86_64_v3();
    let rows: Vec<Option<(usize, usize)>> = out
        .pixels
        .par_chunks_mut(w.max(1))
        .enumerate()
        .map(|(y, line)| {
            #[cfg(target_arch = "x86_64")]
            if v3 {
                // SAFETY: the processor has the instructions `row_v3` is compiled for.
                return unsafe { row_v3(f, inter, y, h, line) };
            }
            row(f, inter, y, h, line)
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
    y: usize,
    h: usize,
    line: &mut [Rgba8],
) -> Option<(usize, usize)> {
    row(f, inter, y, h, line)
}

/// Row `y` (0 at the top) of the final `line.len() × h` image, `line`, from the intermediate image `inter`
/// of `f`; returns the columns `[x0, x1)` it drew (not transparent black), if any.
#[inline(always)]
fn row(
    f: &Factorization,
    inter: &[[f32; 4]],
    y: usize,
    h: usize,
    line: &mut [Rgba8],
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
    let j = (h - 1 - y) as f32;
    // The rays of a row are linear in the column.
    let (o0, d0) = f.ray(0.0, j);
    let (o1, d1) = f.ray(1.0, j);
    let (od, dd) = (o1 - o0, d1 - d0);
    let mut span: Option<(usize, usize)> = None;
    line.fill(Rgba8::CLEAR);
    if inter.is_empty() {
        return None;
    }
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
    if let Some(((u, v), (du, dv))) = affine {
        let mut lo = 0.0f32;
        let mut hi = w as f32;
        for (p, dp, n) in [(u, du, iw as f32), (v, dv, ih as f32)] {
            // −0.5 < p + x·dp < n + 0.5
            if dp.abs() < 1e-12 {
                if !(p > -0.5 && p < n + 0.5) {
                    hi = lo;
                }
            } else {
                let (a, b) = ((-0.5 - p) / dp, (n + 0.5 - p) / dp);
                lo = lo.max(a.min(b).floor() - 1.0);
                hi = hi.min(a.max(b).ceil() + 1.0);
            }
        }
        x0 = lo.clamp(0.0, w as f32) as usize;
        x1 = hi.clamp(0.0, w as f32) as usize;
    }
    for (x, p) in line.iter_mut().enumerate().take(x1).skip(x0) {
        let xf = x as f32;
        let uv = match affine {
            Some(((u, v), (du, dv))) => Some((u + du * xf, v + dv * xf)),
            None => f.to_intermediate(o0 + od * xf, d0 + dd * xf),
        };
        let Some((uc, vc)) = uv else {
            continue;
        };
        let (xu, yv) = (uc - 0.5, vc - 0.5);
        if !(xu > -1.0 && yv > -1.0 && xu < iw as f32 && yv < ih as f32) {
            continue;
        }
        let (fu, u0) = floor(xu);
        let (fv, v0) = floor(yv);
        let (wu, wv) = (xu - fu, yv - fv);
        // Inside the image all four taps are two pairs of neighbours; at its
        // border the taps outside are transparent.
        let (a, b, c, e) = if u0 >= 0 && v0 >= 0 && u0 + 1 < iw && v0 + 1 < ih {
            let at = (v0 * iw + u0) as usize;
            let (r0, r1) = (
                &inter[at..at + 2],
                &inter[at + iw as usize..at + iw as usize + 2],
            );
            (r0[0], r0[1], r1[0], r1[1])
        } else {
            (
                fetch(u0, v0),
                fetch(u0 + 1, v0),
                fetch(u0, v0 + 1),
                fetch(u0 + 1, v0 + 1),
            )
        };
        // Four channels at once, each the same arithmetic as one at a time.
        let (a, b, c, e) = (
            Vec4::from_array(a),
            Vec4::from_array(b),
            Vec4::from_array(c),
            Vec4::from_array(e),
        );
        let (wu, wv) = (Vec4::splat(wu), Vec4::splat(wv));
        let top = (Vec4::ONE - wu) * a + wu * b;
        let bot = (Vec4::ONE - wu) * c + wu * e;
        let q = ((Vec4::ONE - wv) * top + wv * bot).to_array();
        let px = q.map(trn8);
        if px != [0; 4] {
            span = Some(span.map_or((x, x + 1), |(a, _)| (a, x + 1)));
        }
        *p = Rgba8(px);
    }
    span
}

#[cfg(test)]
mod tests {
    use super::floor;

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
