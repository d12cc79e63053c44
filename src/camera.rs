//! The camera (from, at, up, fovea, hither, yon, projection), the model orientation and the
//! rays they imply (semantics §6).
//!
//! All camera quantities are in **world space**. The model rotation `M` ([`Orientation`])
//! maps object space to world space (`world = M · p`); the camera never moves with the
//! model, the ray caster maps rays into object space with `Mᵀ` instead.
//!
//! Pixels are addressed as in the original: ray `(i, j)` with `i = 0..W` left → right and
//! `j = 0..H` **bottom → top**; its result is stored in image row `H − 1 − j` (image row 0
//! is the top).

use glam::{Mat3, Vec3};

/// Why a [`Camera`] cannot produce rays.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum CameraError {
    /// `from` equals `at`: there is no viewing direction (the original aborted here).
    #[error("camera from and at are the same point {0:?}")]
    FromEqualsAt(Vec3),
    /// A position, vector or distance is NaN or infinite.
    #[error("camera field {0} is not finite")]
    NotFinite(&'static str),
    /// The fovea is not strictly between 0 and 180 degrees.
    #[error("camera fovea {0} degrees is outside (0, 180)")]
    BadFovea(f32),
    /// The fields are finite but the view made of them is not: the from–at distance, the
    /// pixel pitch or a ray overflows `f32` (a camera placed near `f32::MAX`).
    #[error("camera view is not finite: {0} overflows")]
    ViewOverflow(&'static str),
}

/// The viewer, in world space.
///
/// `hither` and `yon` are **positive distances along the ray** (from the eye in perspective,
/// from the image plane through the eye in parallel projection); the original stored them
/// negated, this type does not.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Camera {
    /// Eye position (world units).
    pub from: Vec3,
    /// Look-at point (world units); `|at − from|` is the viewing distance `D`.
    pub at: Vec3,
    /// Up vector: any vector not parallel to the viewing direction; neither normalised nor
    /// orthogonalised when stored.
    pub up: Vec3,
    /// Full field of view in degrees across the **smaller** image dimension.
    pub fovea_deg: f32,
    /// Near clipping distance along the ray (world units, ≥ 0).
    pub hither: f32,
    /// Far clipping distance along the ray (world units); checked per cell (quirk C-34).
    pub yon: f32,
    /// Parallel (orthographic) projection instead of perspective.
    pub parallel: bool,
}

impl Default for Camera {
    /// The start-up camera (before any data is loaded, semantics §6.3): from (0,0,10), at
    /// the origin, up +y, 15°, hither 5, yon 15, perspective.
    fn default() -> Self {
        Camera {
            from: Vec3::new(0.0, 0.0, 10.0),
            at: Vec3::ZERO,
            up: Vec3::Y,
            fovea_deg: 15.0,
            hither: 5.0,
            yon: 15.0,
            parallel: false,
        }
    }
}

/// The orthonormal screen basis of a camera (world space).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Basis {
    /// Unit viewing direction `L = (at − from)/D`.
    pub look: Vec3,
    /// Viewing distance `D = |at − from|` (world units).
    pub distance: f32,
    /// Screen right `e_x = normalize(L × U)`.
    pub right: Vec3,
    /// Screen up `e_y = normalize(e_x × L)`.
    pub up: Vec3,
}

impl Camera {
    /// The camera set when the first data volume is loaded (semantics §6.3): with `E` the
    /// largest box extent and `d = 5E`, from `(0, 0, d)`, at the box centre, up +y, 15°,
    /// hither `0.01·d`, yon `1.5·d`, perspective.
    pub fn for_bbox(bbox: &crate::grid::BBox) -> Self {
        let e = bbox.extent().max_element();
        let d = 5.0 * e;
        Camera {
            from: Vec3::new(0.0, 0.0, d),
            at: bbox.center(),
            up: Vec3::Y,
            fovea_deg: 15.0,
            hither: 0.01 * d,
            yon: 1.5 * d,
            parallel: false,
        }
    }

    /// Checks that the camera can produce rays: all fields finite, `from ≠ at`, fovea in
    /// (0°, 180°).
    pub fn validate(&self) -> Result<(), CameraError> {
        for (name, v) in [("from", self.from), ("at", self.at), ("up", self.up)] {
            if !v.is_finite() {
                return Err(CameraError::NotFinite(name));
            }
        }
        for (name, v) in [
            ("fovea", self.fovea_deg),
            ("hither", self.hither),
            ("yon", self.yon),
        ] {
            if !v.is_finite() {
                return Err(CameraError::NotFinite(name));
            }
        }
        if self.from == self.at || (self.at - self.from).length() == 0.0 {
            return Err(CameraError::FromEqualsAt(self.from));
        }
        if !(self.fovea_deg > 0.0 && self.fovea_deg < 180.0) {
            return Err(CameraError::BadFovea(self.fovea_deg));
        }
        Ok(())
    }

    /// The screen basis (semantics §6.2): `e_x = normalize(L × U)`; if `L × U = 0` the up
    /// vector is replaced by +z, and if still parallel by +y; `e_y = normalize(e_x × L)`.
    pub fn basis(&self) -> Result<Basis, CameraError> {
        self.validate()?;
        let d = self.at - self.from;
        let distance = d.length();
        if !distance.is_finite() {
            return Err(CameraError::ViewOverflow("the from-at distance"));
        }
        let look = d / distance;
        let mut ex = look.cross(self.up);
        if ex.length_squared() == 0.0 {
            ex = look.cross(Vec3::Z);
        }
        if ex.length_squared() == 0.0 {
            ex = look.cross(Vec3::Y);
        }
        let right = ex.normalize();
        let up = right.cross(look).normalize();
        Ok(Basis {
            look,
            distance,
            right,
            up,
        })
    }

    /// The per-pixel ray generator for a `width × height` image (semantics §6.2 and the
    /// reference conventions).
    pub fn rays(&self, width: usize, height: usize) -> Result<PixelRays, CameraError> {
        PixelRays::new(self, width, height)
    }

    /// The camera as the original's Camera Controls dialog leaves it after a scripted
    /// change (semantics §6.5, quirk C-38 kept): from, at, up, hither and yon rounded to 3
    /// decimals (as printed by `%.3f` and read back); the fovea truncated to an integer and
    /// clamped to 1..=90 (the original's Motif slider rejected out-of-range values and kept
    /// its previous value; a pure function has no previous value, so we clamp; a
    /// non-finite fovea becomes the default 15); then yon clamped to ≥ 0 and hither to
    /// `[0, yon]`.
    pub fn quantised(&self) -> Camera {
        fn q(x: f32) -> f32 {
            if !x.is_finite() {
                return x;
            }
            format!("{x:.3}").parse::<f32>().unwrap_or(x)
        }
        let qv = |v: Vec3| Vec3::new(q(v.x), q(v.y), q(v.z));
        let fovea = if self.fovea_deg.is_finite() {
            self.fovea_deg.trunc().clamp(1.0, 90.0)
        } else {
            15.0
        };
        let yon = q(self.yon).max(0.0);
        let hither = q(self.hither).clamp(0.0, yon);
        Camera {
            from: qv(self.from),
            at: qv(self.at),
            up: qv(self.up),
            fovea_deg: fovea,
            hither,
            yon,
            parallel: self.parallel,
        }
    }
}

/// The rays of every pixel of a `width × height` image, in **world space**, computed exactly
/// as the original did (all in `f32`):
///
/// * `xmag = 2·D·tan(hfov/2)/W`, `ymag = 2·D·tan(vfov/2)/H`, where for `W ≥ H`
///   `vfov = φ`, `hfov = φ·W/H` and otherwise `hfov = φ`, `vfov = φ·H/W` (the longer axis
///   scaled linearly in angle: quirk C-31 kept);
/// * `screenx = e_x·xmag`, `screeny = e_y·ymag`,
///   `firstray = L·D − (screenx·W + screeny·H)/2 + (screenx + screeny)/2`;
/// * perspective: origin `from`, direction `normalize(firstray + screenx·i + screeny·j)`;
/// * parallel: origin `from − (screenx·W + screeny·H)/2 + (screenx + screeny)/2 +
///   screenx·i + screeny·j`, direction `L`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PixelRays {
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
    /// The camera basis.
    pub basis: Basis,
    /// `screenx`: world-space step between pixel columns on the plane through `at`.
    pub screen_x: Vec3,
    /// `screeny`: world-space step between pixel rows (upwards) on the plane through `at`.
    pub screen_y: Vec3,
    /// `firstray`: the (unnormalised) direction to the centre of pixel (0, 0), bottom left.
    pub first_ray: Vec3,
    /// Eye position (world units).
    pub from: Vec3,
    /// Parallel projection: the origin of pixel (0, 0),
    /// `from − (screenx·W + screeny·H)/2 + (screenx + screeny)/2` (world units).
    pub parallel_origin: Vec3,
    /// Parallel projection.
    pub parallel: bool,
    /// Ray spacing at the eye (world units): 0 in perspective, `(xmag + ymag)/2` in
    /// parallel projection (for 3D mipmapping).
    pub initial_separation: f32,
    /// Growth of the ray spacing per unit length (radians): `φ_rad / min(W, H)` in
    /// perspective, 0 in parallel projection (for 3D mipmapping).
    pub divergence: f32,
    /// Hither distance (world units along the ray).
    pub hither: f32,
    /// Yon distance (world units along the ray).
    pub yon: f32,
}

impl PixelRays {
    /// Prepares the rays of `camera` for a `width × height` image.
    pub fn new(camera: &Camera, width: usize, height: usize) -> Result<Self, CameraError> {
        let basis = camera.basis()?;
        let w = width.max(1) as f32;
        let h = height.max(1) as f32;
        let phi = camera.fovea_deg * std::f32::consts::PI / 180.0;
        let (hfov, vfov, divergence) = if width >= height {
            (phi * w / h, phi, phi / h)
        } else {
            (phi, phi * h / w, phi / w)
        };
        let d = basis.distance;
        let xmag = 2.0 * d * (hfov / 2.0).tan() / w;
        let ymag = 2.0 * d * (vfov / 2.0).tan() / h;
        let screen_x = basis.right * xmag;
        let screen_y = basis.up * ymag;
        let corner = (screen_x * w + screen_y * h) / 2.0;
        let half = (screen_x + screen_y) / 2.0;
        let first_ray = basis.look * d - corner + half;
        let parallel_origin = camera.from - corner + half;
        if !(xmag.is_finite() && ymag.is_finite()) {
            return Err(CameraError::ViewOverflow("the pixel pitch"));
        }
        // The rays of the first and the last pixel span the others (a ray that still
        // overflowed would end its walk at once: the walker refuses non-finite rays).
        let span = screen_x * (w - 1.0) + screen_y * (h - 1.0);
        if !(first_ray.is_finite()
            && (first_ray + span).is_finite()
            && parallel_origin.is_finite()
            && (parallel_origin + span).is_finite())
        {
            return Err(CameraError::ViewOverflow("a pixel's ray"));
        }
        let (initial_separation, divergence) = if camera.parallel {
            ((xmag + ymag) / 2.0, 0.0)
        } else {
            (0.0, divergence)
        };
        Ok(PixelRays {
            width,
            height,
            basis,
            screen_x,
            screen_y,
            first_ray,
            from: camera.from,
            parallel_origin,
            parallel: camera.parallel,
            initial_separation,
            divergence,
            hither: camera.hither,
            yon: camera.yon,
        })
    }

    /// Pixel pitch `(xmag, ymag)` on the plane through `at` (world units).
    pub fn pitch(&self) -> (f32, f32) {
        (self.screen_x.length(), self.screen_y.length())
    }

    /// The world-space ray `(origin, unit direction)` of pixel column `i` (left → right)
    /// and row-from-bottom `j` (bottom → top). Its result belongs in image row `H − 1 − j`.
    #[inline]
    pub fn ray(&self, i: usize, j: usize) -> (Vec3, Vec3) {
        let (fi, fj) = (i as f32, j as f32);
        if self.parallel {
            let o = self.parallel_origin + self.screen_x * fi + self.screen_y * fj;
            (o, self.basis.look)
        } else {
            (
                self.from,
                (self.first_ray + self.screen_x * fi + self.screen_y * fj).normalize(),
            )
        }
    }
}

/// The model rotation `M` (object → world: `world = M · p`), about the world origin (the
/// volume centre). Initially the identity.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Orientation {
    /// The rotation matrix (column-major glam storage; mathematically `world = M · p`).
    pub matrix: Mat3,
}

impl Default for Orientation {
    fn default() -> Self {
        Orientation {
            matrix: Mat3::IDENTITY,
        }
    }
}

/// Why a matrix cannot be a model orientation ([`Orientation::from_rows`]).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum OrientationError {
    /// An entry is NaN or infinite.
    #[error("orientation entry M{row}{col} is not finite")]
    NotFinite {
        /// Row, 0-based.
        row: usize,
        /// Column, 0-based.
        col: usize,
    },
    /// `M·Mᵀ` differs from the identity by more than [`Orientation::TOLERANCE`].
    #[error("the orientation matrix is not orthonormal: M·Mᵀ differs from the identity by {0} (tolerance {tol})", tol = Orientation::TOLERANCE)]
    NotOrthonormal(f64),
    /// The matrix is orthonormal but a reflection (determinant −1), not a rotation.
    #[error("the orientation matrix is a reflection (determinant {0}), not a rotation")]
    Reflection(f64),
}

impl Orientation {
    /// The largest difference of any entry of `M·Mᵀ` from the identity that
    /// [`Orientation::from_rows`] accepts (computed in `f64`). Loose enough for matrices
    /// typed with three decimals (`0.707`) and for the drift of many accumulated rotations,
    /// tight enough to refuse a scaled or sheared matrix.
    pub const TOLERANCE: f64 = 1e-3;

    /// The orientation with row-major entries `rows` (`rows[r][c]` = `M_rc`, object →
    /// world), stored exactly as given (not re-orthonormalised), so that
    /// [`Orientation::rows`] gives back the same bits. Fails for a non-finite entry, a
    /// matrix that is not orthonormal within [`Orientation::TOLERANCE`], or a reflection.
    pub fn from_rows(rows: [[f32; 3]; 3]) -> Result<Orientation, OrientationError> {
        for (r, row) in rows.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                if !v.is_finite() {
                    return Err(OrientationError::NotFinite { row: r, col: c });
                }
            }
        }
        let m = rows.map(|row| row.map(f64::from));
        let mut worst = 0.0f64;
        for i in 0..3 {
            for j in 0..3 {
                let dot: f64 = (0..3).map(|k| m[i][k] * m[j][k]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                worst = worst.max((dot - want).abs());
            }
        }
        if worst > Self::TOLERANCE {
            return Err(OrientationError::NotOrthonormal(worst));
        }
        let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        if det < 0.0 {
            return Err(OrientationError::Reflection(det));
        }
        Ok(Orientation {
            matrix: Mat3::from_cols(
                Vec3::new(rows[0][0], rows[1][0], rows[2][0]),
                Vec3::new(rows[0][1], rows[1][1], rows[2][1]),
                Vec3::new(rows[0][2], rows[1][2], rows[2][2]),
            ),
        })
    }

    /// The matrix's entries, row-major (`rows()[r][c]` = `M_rc`).
    pub fn rows(&self) -> [[f32; 3]; 3] {
        let t = self.matrix.transpose();
        [
            t.x_axis.to_array(),
            t.y_axis.to_array(),
            t.z_axis.to_array(),
        ]
    }

    /// The right-handed rotation by `angle_deg` degrees about `axis` (world space, any
    /// length): the standard Rodrigues matrix. A zero (or non-finite) axis is replaced by
    /// +z; the second value says whether that happened (the original printed a warning).
    pub fn rotation(angle_deg: f32, axis: Vec3) -> (Mat3, bool) {
        let len = axis.length();
        let (k, replaced) = if len > 0.0 && len.is_finite() {
            (axis / len, false)
        } else {
            (Vec3::Z, true)
        };
        let theta = angle_deg.to_radians();
        let (s, c) = theta.sin_cos();
        let t = 1.0 - c;
        // Row-major entries of R = c·I + s·[k]× + t·k·kᵀ.
        let r = [
            [
                c + t * k.x * k.x,
                t * k.x * k.y - s * k.z,
                t * k.x * k.z + s * k.y,
            ],
            [
                t * k.x * k.y + s * k.z,
                c + t * k.y * k.y,
                t * k.y * k.z - s * k.x,
            ],
            [
                t * k.x * k.z - s * k.y,
                t * k.y * k.z + s * k.x,
                c + t * k.z * k.z,
            ],
        ];
        let m = Mat3::from_cols(
            Vec3::new(r[0][0], r[1][0], r[2][0]),
            Vec3::new(r[0][1], r[1][1], r[2][1]),
            Vec3::new(r[0][2], r[1][2], r[2][2]),
        );
        (m, replaced)
    }

    /// Tcl `rotate angle ax ay az`: `M ← R(axis, angle) · M` (cumulative, about a world
    /// axis). Returns whether a zero axis was replaced by +z.
    pub fn rotate(&mut self, angle_deg: f32, axis: Vec3) -> bool {
        let (r, replaced) = Self::rotation(angle_deg, axis);
        self.matrix = r * self.matrix;
        replaced
    }

    /// Tcl `orient angle ax ay az`: `M ← R(axis, angle)` (absolute). Returns whether a zero
    /// axis was replaced by +z.
    pub fn orient(&mut self, angle_deg: f32, axis: Vec3) -> bool {
        let (r, replaced) = Self::rotation(angle_deg, axis);
        self.matrix = r;
        replaced
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::BBox;

    #[test]
    fn default_300_pitch_divergence_and_directions() {
        let cam = Camera::for_bbox(&BBox::UNIT);
        assert_eq!(cam.from, Vec3::new(0.0, 0.0, 5.0));
        assert!((cam.hither - 0.05).abs() < 1e-7 && (cam.yon - 7.5).abs() < 1e-6);
        let r = cam.rays(300, 300).unwrap();
        let (px, py) = r.pitch();
        assert!((px - 0.0043884).abs() < 5e-7, "{px}");
        assert!((py - 0.0043884).abs() < 5e-7, "{py}");
        assert!((r.divergence - 8.7266e-4).abs() < 1e-7, "{}", r.divergence);
        assert_eq!(r.initial_separation, 0.0);
        let b = r.basis;
        assert!((b.right - Vec3::X).length() < 1e-7 && (b.up - Vec3::Y).length() < 1e-7);
        // The central rays straddle −z symmetrically.
        let (o, d0) = r.ray(149, 149);
        let (_, d1) = r.ray(150, 150);
        assert_eq!(o, cam.from);
        assert!((d0.x + d1.x).abs() < 1e-7 && (d0.y + d1.y).abs() < 1e-7);
        assert!((d0.x - (-0.5 * px / 5.0)).abs() < 1e-6);
        // The bottom-left ray points left and down, at half the field of view minus half a pixel.
        let (_, dl) = r.ray(0, 0);
        let expect = (7.5f32.to_radians().tan() * 5.0 - 0.5 * px) / 5.0;
        assert!((dl.x / -dl.z + expect).abs() < 1e-5 && (dl.y / -dl.z + expect).abs() < 1e-5);
        assert!((dl.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn wide_and_tall_images_scale_the_long_axis_in_angle() {
        let cam = Camera::for_bbox(&BBox::UNIT);
        let wide = cam.rays(640, 480).unwrap();
        let (px, py) = wide.pitch();
        assert!(px > py * 1.004 && px < py * 1.005, "{px} {py}");
        assert!((wide.divergence - 15f32.to_radians() / 480.0).abs() < 1e-8);
        let tall = cam.rays(480, 640).unwrap();
        let (tx, ty) = tall.pitch();
        assert!((tx - py).abs() < 1e-8 && (ty - px).abs() < 1e-8);
        assert!((tall.divergence - 15f32.to_radians() / 480.0).abs() < 1e-8);
    }

    #[test]
    fn parallel_rays_share_the_direction_and_span_the_view() {
        let mut cam = Camera::for_bbox(&BBox::UNIT);
        cam.parallel = true;
        let r = cam.rays(300, 300).unwrap();
        let (o0, d0) = r.ray(0, 0);
        let (o1, d1) = r.ray(299, 299);
        assert_eq!(d0, -Vec3::Z);
        assert_eq!(d1, -Vec3::Z);
        assert!((o0.z - 5.0).abs() < 1e-6);
        let half = 5.0 * 7.5f32.to_radians().tan();
        assert!((o1.x - o0.x - 2.0 * half * 299.0 / 300.0).abs() < 1e-4);
        assert!((r.initial_separation - 0.0043884).abs() < 5e-7);
        assert_eq!(r.divergence, 0.0);
    }

    #[test]
    fn validation_rejects_degenerate_cameras() {
        let mut c = Camera::default();
        c.at = c.from;
        assert!(matches!(c.validate(), Err(CameraError::FromEqualsAt(_))));
        assert!(c.rays(10, 10).is_err());
        let c = Camera {
            fovea_deg: 0.0,
            ..Camera::default()
        };
        assert!(matches!(c.validate(), Err(CameraError::BadFovea(_))));
        let c = Camera {
            up: Vec3::new(f32::NAN, 0.0, 0.0),
            ..Camera::default()
        };
        assert!(matches!(c.validate(), Err(CameraError::NotFinite("up"))));
        // Up parallel to the view falls back to +z, then +y.
        let c = Camera {
            up: Vec3::new(0.0, 0.0, 3.0),
            ..Camera::default()
        };
        let b = c.basis().unwrap();
        assert!((b.right.length() - 1.0).abs() < 1e-6 && b.right.dot(b.look).abs() < 1e-6);
    }

    #[test]
    fn rodrigues_rotate_moves_z_towards_x() {
        let mut o = Orientation::default();
        assert!(!o.rotate(3.0, Vec3::new(0.0, 1.0, 0.0)));
        let p = o.matrix * Vec3::Z;
        assert!(p.x > 0.05 && (p.x - 3f32.to_radians().sin()).abs() < 1e-6 && p.y.abs() < 1e-7);
        // Cumulative: M ← R·M.
        o.rotate(87.0, Vec3::Y);
        assert!((o.matrix * Vec3::Z - Vec3::X).length() < 1e-6);
        // Absolute orient; zero axis means +z.
        assert!(o.orient(90.0, Vec3::ZERO));
        assert!((o.matrix * Vec3::X - Vec3::Y).length() < 1e-6);
        let (r, _) = Orientation::rotation(40.0, Vec3::new(1.0, 2.0, 3.0));
        assert!((r * r.transpose() - Mat3::IDENTITY).abs_diff_eq(Mat3::ZERO, 1e-6));
    }

    #[test]
    fn orientation_rows_round_trip_and_are_checked() {
        let mut o = Orientation::default();
        o.rotate(30.0, Vec3::new(1.0, 2.0, 3.0));
        o.rotate(-75.0, Vec3::X);
        let rows = o.rows();
        assert_eq!(rows[0][1], o.matrix.y_axis.x, "row 0, column 1");
        let back = Orientation::from_rows(rows).unwrap();
        assert_eq!(back.matrix.to_cols_array(), o.matrix.to_cols_array());
        assert_eq!(
            Orientation::from_rows([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
                .unwrap()
                .matrix
                * Vec3::X,
            Vec3::Y
        );
        let typed = [[0.707, 0.0, 0.707], [0.0, 1.0, 0.0], [-0.707, 0.0, 0.707]];
        assert!(Orientation::from_rows(typed).is_ok());
        let scaled = [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(matches!(
            Orientation::from_rows(scaled),
            Err(OrientationError::NotOrthonormal(d)) if d == 3.0
        ));
        let mirror = [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(matches!(
            Orientation::from_rows(mirror),
            Err(OrientationError::Reflection(_))
        ));
        let mut nan = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        nan[2][1] = f32::NAN;
        assert_eq!(
            Orientation::from_rows(nan).unwrap_err().to_string(),
            "orientation entry M21 is not finite"
        );
    }

    #[test]
    fn quantised_rounds_truncates_and_clamps() {
        let c = Camera {
            from: Vec3::new(0.12345, -1.00049, 2.0),
            at: Vec3::new(0.0006, 0.0, 0.0),
            up: Vec3::Y,
            fovea_deg: 15.9,
            hither: 8.0,
            yon: 7.4567,
            parallel: true,
        }
        .quantised();
        assert_eq!(c.from, Vec3::new(0.123, -1.0, 2.0));
        assert_eq!(c.at.x, 0.001);
        assert_eq!(c.fovea_deg, 15.0);
        assert_eq!(c.yon, 7.457);
        assert_eq!(c.hither, 7.457);
        assert!(c.parallel);
        let d = Camera {
            fovea_deg: 120.0,
            yon: -2.0,
            hither: -1.0,
            ..Camera::default()
        }
        .quantised();
        assert_eq!((d.fovea_deg, d.yon, d.hither), (90.0, 0.0, 0.0));
        let e = Camera {
            fovea_deg: 0.3,
            ..Camera::default()
        }
        .quantised();
        assert_eq!(e.fovea_deg, 1.0);
        let f = Camera {
            fovea_deg: f32::NAN,
            ..Camera::default()
        }
        .quantised();
        assert_eq!(f.fovea_deg, 15.0);
    }
}
