//! The 2-D warp: every final pixel's ray meets the base plane at one point of the
//! intermediate image, which is resampled there bilinearly. In parallel projection that
//! map is affine, in perspective projective; both come from the pixel's own ray.

use super::factor::Factorization;
use crate::color::{trn8, Rgba8};
use crate::image::Image;
use crate::render::ScreenRect;
use glam::Vec3;
use rayon::prelude::*;

/// Writes the final `rays.width × rays.height` image (premultiplied, row 0 at the top)
/// from the intermediate image `inter` of `f`; returns the pixels whose rays meet the
/// grid box (permuted voxel space `[0, n]`), or `None` if none does.
pub(crate) fn warp(f: &Factorization, inter: &[[f32; 4]], out: &mut Image) -> Option<ScreenRect> {
    let (w, h) = (out.width, out.height);
    let (iw, ih) = (f.width as isize, f.height as isize);
    let nbox = Vec3::new(f.n[0] as f32, f.n[1] as f32, f.n[2] as f32);
    let fetch = |u: isize, v: isize| -> [f32; 4] {
        if u < 0 || v < 0 || u >= iw || v >= ih {
            [0.0; 4]
        } else {
            inter[(v * iw + u) as usize]
        }
    };
    let rows: Vec<Option<(usize, usize)>> = out
        .pixels
        .par_chunks_mut(w.max(1))
        .enumerate()
        .map(|(y, line)| {
            let j = (h - 1 - y) as f32;
            let mut span: Option<(usize, usize)> = None;
            for (x, p) in line.iter_mut().enumerate() {
                let (o, d) = f.ray(x as f32, j);
                if meets_box(o, d, nbox) {
                    span = Some(span.map_or((x, x + 1), |(a, _)| (a, x + 1)));
                }
                let Some((uc, vc)) = f.to_intermediate(o, d) else {
                    *p = Rgba8::CLEAR;
                    continue;
                };
                let (xu, yv) = (uc - 0.5, vc - 0.5);
                if !(xu > -1.0 && yv > -1.0 && xu < iw as f32 && yv < ih as f32) {
                    *p = Rgba8::CLEAR;
                    continue;
                }
                let (fu, fv) = (xu.floor(), yv.floor());
                let (wu, wv) = (xu - fu, yv - fv);
                let (u0, v0) = (fu as isize, fv as isize);
                let (a, b, c, e) = (
                    fetch(u0, v0),
                    fetch(u0 + 1, v0),
                    fetch(u0, v0 + 1),
                    fetch(u0 + 1, v0 + 1),
                );
                let mut px = [0u8; 4];
                for ch in 0..4 {
                    let top = (1.0 - wu) * a[ch] + wu * b[ch];
                    let bot = (1.0 - wu) * c[ch] + wu * e[ch];
                    px[ch] = trn8((1.0 - wv) * top + wv * bot);
                }
                *p = Rgba8(px);
            }
            span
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

/// Whether the ray `o + t·d`, `t ≥ 0` in perspective (any `t` is allowed for a parallel
/// ray's line, whose hither clip is the samples' business), meets the box `[0, n]`.
#[inline]
fn meets_box(o: Vec3, d: Vec3, n: Vec3) -> bool {
    let (mut t0, mut t1) = (f32::NEG_INFINITY, f32::INFINITY);
    for a in 0..3 {
        if d[a] == 0.0 {
            if o[a] < 0.0 || o[a] > n[a] {
                return false;
            }
        } else {
            let (p, q) = ((0.0 - o[a]) / d[a], (n[a] - o[a]) / d[a]);
            t0 = t0.max(p.min(q));
            t1 = t1.min(p.max(q));
        }
    }
    t0 <= t1 && t1 >= 0.0
}
