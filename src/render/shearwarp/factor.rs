//! The shear-warp factorization of a view (Lacroute & Levoy 1994): the viewing
//! transformation split into a per-slice shear (and, in perspective, a per-slice scale)
//! that maps every slice of the volume onto a common *intermediate image* lying in the
//! base plane, and a 2-D warp of that image onto the final one.
//!
//! Coordinates:
//!
//! * **voxel space**: object space shifted to the grid's minimum corner and divided by the
//!   voxel spacing, so voxel `(i, j, k)` is the unit cube `[i, i+1) × …`, its centre at
//!   `(i + ½, j + ½, k + ½)`;
//! * **permuted voxel space** `(a, b, c)`: voxel space with its axes renamed so that `c` is
//!   the *principal axis* (the slices are the planes `c = k + ½`), `a` runs along an
//!   intermediate scanline and `b` across scanlines. The permutation is cyclic:
//!   `c = x → (a, b) = (y, z)`, `c = y → (z, x)`, `c = z → (x, y)`;
//! * **intermediate image**: continuous `(U, V)` with pixel `(u, v)`'s centre at
//!   `(u + ½, v + ½)`. Slice `k` maps to it by `U = scale_k·a + ta_k`,
//!   `V = scale_k·b + tb_k` (`scale_k` is the same for all slices in parallel projection:
//!   a pure shear).

use crate::camera::PixelRays;
use glam::{Mat3, Vec3};

/// Why a view cannot be factored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FactorError {
    /// The eye is inside the volume and the image's rays do not all travel forward along
    /// one of its axes.
    InsideView,
}

/// One slice to composite, in front-to-back order.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct SliceMap {
    /// Slice index along the principal axis (`0..n_c`).
    pub k: usize,
    /// Intermediate pixels per voxel of this slice.
    pub scale: f32,
    /// `U` of the slice's `a = 0` edge.
    pub ta: f32,
    /// `V` of the slice's `b = 0` edge.
    pub tb: f32,
    /// Whether hither or yon cut through this slice (each sample is then tested).
    pub clipped: bool,
}

/// A view factored for one volume.
#[derive(Clone, Debug)]
pub(crate) struct Factorization {
    /// The principal axis `c` (0 = x, 1 = y, 2 = z of object space).
    pub axis: usize,
    /// Object axes of `(a, b, c)`.
    pub perm: [usize; 3],
    /// Voxel counts along `(a, b, c)`.
    pub n: [usize; 3],
    /// The slices to composite, front to back (possibly none).
    pub slices: Vec<SliceMap>,
    /// Intermediate image width (along `a`) and height (along `b`), in pixels.
    pub width: usize,
    /// See `width`.
    pub height: usize,
    /// Parallel projection.
    pub parallel: bool,
    /// `+1` when the rays travel towards increasing `c`, `−1` otherwise.
    pub forward: f32,
    /// The base plane: `c` of the first slice composited (permuted voxel space).
    pub z_base: f32,
    /// Intermediate pixels per voxel on the base plane.
    pub g: f32,
    /// `(U, V)` of base-plane point `(0, 0)` is `(−u0, −v0)`.
    pub u0: f32,
    /// See `u0`.
    pub v0: f32,
    /// World length of a ray's step from one slice to the next (for opacity correction).
    pub step_len: f32,
    /// The final image's rays.
    pub rays: PixelRays,
    /// World → permuted voxel space, linear part (`perm ∘ diag(1/spacing) ∘ Mᵀ`).
    to_voxel: Mat3,
    /// Permuted voxel coordinates of the world origin.
    voxel_origin: Vec3,
    /// Permuted voxel → object space: object `= lo + q ⊙ spacing_perm` (unpermuted after).
    spacing_perm: Vec3,
    /// The eye (perspective) or the image plane's point `from` (parallel), in permuted
    /// voxel space scaled to world units (`q ⊙ spacing_perm`), for the clip distances.
    eye_w: Vec3,
    /// The viewing direction in the same scaled space (unit length).
    look_w: Vec3,
    /// Hither and yon (world units along the ray).
    hither: f32,
    yon: f32,
}

/// The axes `(a, b, c)` for principal axis `c`.
pub(crate) fn permutation(c: usize) -> [usize; 3] {
    [(c + 1) % 3, (c + 2) % 3, c]
}

/// Largest intermediate image edge, in pixels.
const MAX_EDGE: f32 = 8192.0;

impl Factorization {
    /// Factors the view of `rays` (world space; `model` maps object to world) for a grid of
    /// `dims` voxels of edge `spacing` from `bmin` (object space), clipped to
    /// `[hither, yon]` along the rays.
    pub(crate) fn new(
        rays: PixelRays,
        model: &Mat3,
        dims: [usize; 3],
        bmin: Vec3,
        spacing: Vec3,
        hither: f32,
        yon: f32,
    ) -> Result<Self, FactorError> {
        let mt = model.transpose();
        let inv = Vec3::ONE / spacing;
        let to_vox = |p: Vec3| (mt * p - bmin) * inv;
        let dir_vox = |d: Vec3| (mt * d) * inv;
        let nf = Vec3::new(dims[0] as f32, dims[1] as f32, dims[2] as f32);
        let parallel = rays.parallel;
        let look = dir_vox(rays.basis.look);
        let eye = to_vox(rays.from);
        // The principal axis and the direction of travel along it.
        let (axis, forward) = if parallel {
            let c = argmax(look.abs());
            (c, look[c].signum())
        } else {
            choose_perspective_axis(&rays, eye, nf, &dir_vox)?
        };
        let perm = permutation(axis);
        let pv = |v: Vec3| Vec3::new(v[perm[0]], v[perm[1]], v[perm[2]]);
        let n = perm.map(|a| dims[a]);
        let sp = pv(spacing);
        let e = pv(eye);
        let d = pv(look);
        // World-scaled permuted voxel space for the clip distances.
        let eye_w = e * sp;
        let look_w = (d * sp).normalize_or_zero();
        let mut f = Factorization {
            axis,
            perm,
            n,
            slices: Vec::new(),
            width: 0,
            height: 0,
            parallel,
            forward,
            z_base: 0.0,
            g: 1.0,
            u0: 0.0,
            v0: 0.0,
            step_len: 0.0,
            rays,
            to_voxel: Mat3::from_cols(
                pv(Vec3::new(mt.x_axis.x, mt.x_axis.y, mt.x_axis.z) * inv),
                pv(Vec3::new(mt.y_axis.x, mt.y_axis.y, mt.y_axis.z) * inv),
                pv(Vec3::new(mt.z_axis.x, mt.z_axis.y, mt.z_axis.z) * inv),
            ),
            voxel_origin: pv(-bmin * inv),
            spacing_perm: sp,
            eye_w,
            look_w,
            hither,
            yon,
        };
        // Slices front to back, those in front of the eye and not wholly outside
        // [hither, yon].
        let nc = n[2];
        let mut ks: Vec<(usize, bool)> = Vec::with_capacity(nc);
        for s in 0..nc {
            let k = if forward > 0.0 { s } else { nc - 1 - s };
            let z = k as f32 + 0.5;
            if !parallel && (z - e.z) * forward <= 1e-3 {
                continue;
            }
            let (tmin, tmax) = f.slice_range(z);
            if tmax < hither || tmin >= yon {
                continue;
            }
            ks.push((k, tmin < hither || tmax >= yon));
        }
        let Some(&(first, _)) = ks.first() else {
            return Ok(f);
        };
        f.z_base = first as f32 + 0.5;
        let (s_a, s_b) = (d.x / d.z, d.y / d.z);
        // Slice k → base plane: X = m·x + t (before the pixel scale g and offset).
        let base_map = |k: usize| -> (f32, f32, f32) {
            let z = k as f32 + 0.5;
            if parallel {
                let dz = z - f.z_base;
                (1.0, -s_a * dz, -s_b * dz)
            } else {
                let sc = (f.z_base - e.z) / (z - e.z);
                (sc, e.x * (1.0 - sc), e.y * (1.0 - sc))
            }
        };
        let last = ks.last().expect("not empty").0;
        // One intermediate pixel per voxel, as the method has it, unless the final image
        // magnifies the volume: then as many whole pixels per voxel as the final image
        // has (at most 8), so the warp does not blur a small volume.
        let pitch = rays.pitch().0;
        let pitch = if parallel {
            pitch
        } else {
            let centre = Vec3::new(nf[perm[0]], nf[perm[1]], nf[perm[2]]) * 0.5;
            pitch * ((centre - e) * sp).length() / rays.basis.distance
        };
        let voxel = (sp.x + sp.y) / 2.0;
        f.g = (voxel / pitch).floor().clamp(1.0, 8.0);
        if !parallel {
            // Farther slices shrink on the base plane; enlarge the intermediate image so
            // that none is sampled coarser than two voxels per pixel.
            let sc_min = base_map(last).0;
            f.g = f.g.max(0.5 / sc_min);
        }
        f.step_len = f.step_length(d, e, nf);
        // The intermediate image: the slices' union on the base plane, cut to the part the
        // final image sees.
        for _ in 0..2 {
            let mut lo = Vec3::splat(f32::INFINITY);
            let mut hi = Vec3::splat(f32::NEG_INFINITY);
            for k in [first, last] {
                let (m, ta, tb) = base_map(k);
                for (x, y) in [(0.0, 0.0), (n[0] as f32, n[1] as f32)] {
                    let p = Vec3::new(m * x + ta, m * y + tb, 0.0) * f.g;
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
            if let Some((flo, fhi)) = f.footprint() {
                lo = lo.max(flo);
                hi = hi.min(fhi);
            }
            if !(lo.x < hi.x && lo.y < hi.y) {
                return Ok(f);
            }
            f.u0 = lo.x.floor() - 1.0;
            f.v0 = lo.y.floor() - 1.0;
            let w = hi.x.ceil() - f.u0 + 1.0;
            let h = hi.y.ceil() - f.v0 + 1.0;
            if w.max(h) <= MAX_EDGE || f.g <= 1e-3 {
                f.width = w.min(MAX_EDGE) as usize;
                f.height = h.min(MAX_EDGE) as usize;
                break;
            }
            f.g *= MAX_EDGE / w.max(h);
        }
        f.slices = ks
            .into_iter()
            .map(|(k, clipped)| {
                let (m, ta, tb) = base_map(k);
                SliceMap {
                    k,
                    scale: m * f.g,
                    ta: ta * f.g - f.u0,
                    tb: tb * f.g - f.v0,
                    clipped,
                }
            })
            .collect();
        Ok(f)
    }

    /// World distance along the ray of permuted voxel point `q` (for hither and yon):
    /// from the eye in perspective, from the image plane in parallel projection.
    #[inline]
    pub(crate) fn distance(&self, q: Vec3) -> f32 {
        let p = q * self.spacing_perm - self.eye_w;
        if self.parallel {
            p.dot(self.look_w)
        } else {
            p.length()
        }
    }

    /// Whether a sample at distance `t` lies within `[hither, yon)`.
    #[inline]
    pub(crate) fn in_range(&self, t: f32) -> bool {
        t >= self.hither && t < self.yon
    }

    /// The nearest and farthest distance of the slice plane `c = z` inside the grid.
    fn slice_range(&self, z: f32) -> (f32, f32) {
        let (na, nb) = (self.n[0] as f32, self.n[1] as f32);
        let mut tmin = f32::INFINITY;
        let mut tmax = f32::NEG_INFINITY;
        for (x, y) in [(0.0, 0.0), (na, 0.0), (0.0, nb), (na, nb)] {
            let t = self.distance(Vec3::new(x, y, z));
            tmin = tmin.min(t);
            tmax = tmax.max(t);
        }
        if !self.parallel {
            // The nearest point of the rectangle to the eye.
            let e = self.eye_w / self.spacing_perm;
            let q = Vec3::new(e.x.clamp(0.0, na), e.y.clamp(0.0, nb), z);
            tmin = tmin.min(self.distance(q));
        }
        (tmin, tmax)
    }

    /// The world length of a ray's step between neighbouring slices: along the viewing
    /// direction in parallel projection; in perspective along the ray from the eye to the
    /// volume's centre (or the viewing direction, from inside the volume) — one length for
    /// the whole image, as the standard shear-warp opacity correction has it.
    fn step_length(&self, d: Vec3, e: Vec3, nf: Vec3) -> f32 {
        let r = if self.parallel {
            d
        } else {
            let centre = Vec3::new(nf[self.perm[0]], nf[self.perm[1]], nf[self.perm[2]]) * 0.5 - e;
            if centre.z * self.forward > 0.0 {
                centre
            } else {
                d
            }
        };
        let step = Vec3::new(r.x / r.z, r.y / r.z, 1.0) * self.spacing_perm;
        step.length()
    }

    /// The ray of (fractional) pixel column `fi`, row-from-bottom `fj`, in permuted voxel
    /// space: origin and (unnormalised) direction.
    #[inline]
    pub(crate) fn ray(&self, fi: f32, fj: f32) -> (Vec3, Vec3) {
        let r = &self.rays;
        let off = r.screen_x * fi + r.screen_y * fj;
        let (o, d) = if r.parallel {
            (r.parallel_origin + off, r.basis.look)
        } else {
            (r.from, r.first_ray + off)
        };
        (self.to_voxel * o + self.voxel_origin, self.to_voxel * d)
    }

    /// Where the ray `(o, d)` (permuted voxel space) meets the base plane, in intermediate
    /// coordinates `(U, V)`; `None` when it does not travel forward to it.
    #[inline]
    pub(crate) fn to_intermediate(&self, o: Vec3, d: Vec3) -> Option<(f32, f32)> {
        // (NaN travels nowhere.)
        if d.z * self.forward <= 0.0 || d.z.is_nan() {
            return None;
        }
        let t = (self.z_base - o.z) / d.z;
        if !self.parallel && t < 0.0 {
            return None;
        }
        Some((
            (o.x + t * d.x) * self.g - self.u0,
            (o.y + t * d.y) * self.g - self.v0,
        ))
    }

    /// The bounding box (on the base plane, scaled by `g`, before the offset) of the final
    /// image's footprint, when every corner ray reaches the base plane.
    fn footprint(&self) -> Option<(Vec3, Vec3)> {
        let (w, h) = (self.rays.width as f32, self.rays.height as f32);
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        let me = Factorization {
            u0: 0.0,
            v0: 0.0,
            slices: Vec::new(),
            ..self.clone()
        };
        for (fi, fj) in [(-1.0, -1.0), (w, -1.0), (-1.0, h), (w, h)] {
            let (o, d) = me.ray(fi, fj);
            let (u, v) = me.to_intermediate(o, d)?;
            let p = Vec3::new(u, v, 0.0);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let m = Vec3::new(2.0, 2.0, 0.0);
        Some((lo - m, hi + m))
    }
}

/// Index of the largest component.
fn argmax(v: Vec3) -> usize {
    if v.x >= v.y && v.x >= v.z {
        0
    } else if v.y >= v.z {
        1
    } else {
        2
    }
}

/// The principal axis of a perspective view and the rays' direction along it. An axis
/// serves when the eye lies outside the volume's slab along it (every ray that meets the
/// volume then travels towards it), or, from inside the slab, when every ray of the image
/// travels the same way along it (the slices behind the eye are then left out). Of the
/// axes that serve, the one closest to the direction from the eye to the volume's centre
/// (from inside the volume: the viewing direction) is taken.
fn choose_perspective_axis(
    rays: &PixelRays,
    eye: Vec3,
    nf: Vec3,
    dir_vox: &dyn Fn(Vec3) -> Vec3,
) -> Result<(usize, f32), FactorError> {
    let inside = (0..3).all(|a| eye[a] >= 0.0 && eye[a] <= nf[a]);
    let r = if inside {
        dir_vox(rays.basis.look)
    } else {
        nf * 0.5 - eye
    };
    let (w, h) = (rays.width as f32, rays.height as f32);
    let corners: Vec<Vec3> = [(-1.0, -1.0), (w, -1.0), (-1.0, h), (w, h)]
        .iter()
        .map(|&(i, j)| dir_vox(rays.first_ray + rays.screen_x * i + rays.screen_y * j))
        .collect();
    let mut best: Option<(usize, f32, f32)> = None;
    for c in 0..3 {
        let outside = eye[c] < 0.0 || eye[c] > nf[c];
        let fwd = if outside {
            if eye[c] < 0.0 {
                1.0
            } else {
                -1.0
            }
        } else {
            let s = corners[0][c].signum();
            if corners.iter().all(|d| d[c] * s > 0.0) {
                s
            } else {
                continue;
            }
        };
        let score = r[c].abs() / r.length().max(f32::MIN_POSITIVE);
        if best.is_none_or(|b| score > b.2) {
            best = Some((c, fwd, score));
        }
    }
    best.map(|(c, f, _)| (c, f)).ok_or(FactorError::InsideView)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;

    fn factor(cam: Camera, model: Mat3) -> Result<Factorization, FactorError> {
        let rays = cam.rays(64, 64).unwrap();
        Factorization::new(
            rays,
            &model,
            [32, 32, 32],
            Vec3::ZERO,
            Vec3::splat(1.0 / 32.0),
            cam.hither,
            cam.yon,
        )
    }

    fn camera(parallel: bool) -> Camera {
        let mut c = Camera::for_bbox(&crate::grid::BBox::UNIT);
        c.parallel = parallel;
        c
    }

    #[test]
    fn the_principal_axis_follows_the_view() {
        for parallel in [true, false] {
            let f = factor(camera(parallel), Mat3::IDENTITY).unwrap();
            // The default camera looks down −z.
            assert_eq!(f.axis, 2);
            assert_eq!(f.forward, -1.0);
            assert_eq!(f.slices.len(), 32);
            assert_eq!(f.slices[0].k, 31);
            let rot = Mat3::from_rotation_y(1.2);
            let f = factor(camera(parallel), rot).unwrap();
            assert_eq!(f.axis, 0, "parallel {parallel}");
        }
    }

    #[test]
    fn every_slice_lands_where_the_rays_cross_it() {
        for parallel in [true, false] {
            let rot = Mat3::from_rotation_y(0.4) * Mat3::from_rotation_x(0.3);
            let f = factor(camera(parallel), rot).unwrap();
            assert!(f.width > 0 && f.height > 0);
            for (fi, fj) in [(20.0, 30.0), (32.0, 32.0), (40.5, 25.25)] {
                let (o, d) = f.ray(fi, fj);
                let (u, v) = f.to_intermediate(o, d).unwrap();
                for s in &f.slices {
                    let z = s.k as f32 + 0.5;
                    let t = (z - o.z) / d.z;
                    let p = o + d * t;
                    let (us, vs) = (s.scale * p.x + s.ta, s.scale * p.y + s.tb);
                    assert!(
                        (us - u).abs() < 1e-2 && (vs - v).abs() < 1e-2,
                        "{us} {u} {vs} {v}"
                    );
                }
            }
        }
    }

    #[test]
    fn views_from_inside_need_forward_rays() {
        let mut cam = camera(false);
        cam.from = Vec3::new(0.5, 0.5, 0.4);
        cam.at = Vec3::new(0.5, 0.5, 0.0);
        cam.hither = 0.01;
        let f = factor(cam, Mat3::IDENTITY).unwrap();
        assert_eq!(f.axis, 2);
        // Only the slices in front of the eye (z < 0.4·32 = 12.8).
        assert!(f.slices.iter().all(|s| s.k <= 12));
        // Looking along a diagonal with a wide field, some rays go each way along every axis.
        cam.from = Vec3::splat(0.5);
        cam.at = Vec3::new(1.0, 0.5, 0.0);
        cam.fovea_deg = 100.0;
        assert_eq!(
            factor(cam, Mat3::IDENTITY).unwrap_err(),
            FactorError::InsideView
        );
    }
}
