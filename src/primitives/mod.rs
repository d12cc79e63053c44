//! Geometric primitives drawn with the volume: spheres, polygons and line segments, each
//! with an RGBA colour, placed in the data volume's **object space** (the model frame of
//! its box: `−0.5 … 0.5` on each axis for a volume loaded with default dimensions), so
//! they turn with the volume.
//!
//! Naming: the user's command is `geometry` (the word), but in the original
//! "geometry" already means the volume object's placement (semantics §5,
//! `VREN_SET_GEOMETRY`), so in code the concept is a *primitive* ([`Primitive`]) and a set
//! of them ([`Primitives`]).
//!
//! How the ray caster draws them ([`crate::render::RayCaster::set_primitives`]):
//!
//! * Every ray meets each primitive at the depths [`hit`] finds: a sphere at its near and
//!   far surface (both are drawn, so a translucent sphere shows its back), a polygon once,
//!   a line once where the ray passes closest to it. Depths are world units along the
//!   ray, the parameter `hither` and `yon` are measured in; only hits in `[hither, yon)`
//!   count.
//! * The volume is composited one cell at a time along the ray. A hit in front of a cell
//!   is composited before it; a hit inside a cell the ray integrates splits the cell at
//!   its depth: the cell's stretch in front of the hit, the hit, the stretch behind (each
//!   stretch integrated as a cell of that length). The one exception is a cell that
//!   3D mipmapping blends with trilinear interpolation: the hits inside it come after
//!   it. Hits beyond the last cell come after the walk; several hits at one depth go in
//!   the set's order.
//! * Compositing is the volume's front-to-back "over": with straight colour `c` and alpha
//!   `a`, `C += (1 − A)·a·c`, `A += a − A·a`. A hit with `a ≥ 1` is opaque: `A` becomes 1
//!   and the ray stops there (its state ends, counted as terminated). A ray that has
//!   reached the Opacity Limit takes no further hits (it would stop before its next
//!   cell; whether that check comes before or after a hit must not depend on where a
//!   split volume's pieces meet).
//! * Surfaces (spheres, polygons) are lit like the volume when lighting is on, with the
//!   exact light factors ([`crate::render::light::Light`]) of a full-strength gradient
//!   along the surface normal turned towards the eye (fast lighting's cache is not
//!   used); specular highlights brighten the colour, not the alpha. Lines are unlit.
//! * A line `WIDTH` pixels wide covers the rays that pass within half its width of the
//!   segment, that half width measured at the depth of closest approach: in perspective
//!   `WIDTH/2 · xmag · z/D` world units (`xmag` the pixel pitch on the plane through
//!   `at`, `D` the distance to `at`, `z` the hit's distance along the viewing
//!   direction), in parallel projection `WIDTH/2 · xmag`.
//! * In a split renderer (`-n N`) each part composites the hits that fall between the
//!   cells it walks, so the parts continued front to back give the unsplit picture bit
//!   for bit.

use glam::Vec3;
use serde::{Deserialize, Serialize};

pub mod hit;
mod script;

pub use hit::{hits_of_ray, Hit};
pub use script::script;

/// A primitive's identity in its set: 1, 2, 3, … in order of creation, never reused.
pub type PrimitiveId = u64;

/// One geometric primitive (object space; colours straight, each channel in `[0, 1]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Primitive {
    /// A sphere.
    Sphere {
        /// Centre (object space).
        centre: Vec3,
        /// Radius (object-space units, > 0).
        radius: f32,
        /// Straight red, green, blue and alpha.
        rgba: [f32; 4],
    },
    /// A planar polygon of three or more vertices (any winding; concave allowed, filled
    /// by the even-odd rule), drawn from both sides.
    Polygon {
        /// Straight red, green, blue and alpha.
        rgba: [f32; 4],
        /// The vertices in order (object space).
        vertices: Vec<Vec3>,
    },
    /// A line segment of a constant width on screen.
    Line {
        /// Width in pixels (> 0).
        width: f32,
        /// Straight red, green, blue and alpha.
        rgba: [f32; 4],
        /// First end (object space).
        a: Vec3,
        /// Second end (object space).
        b: Vec3,
    },
}

/// Why a primitive cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PrimitiveError {
    /// A coordinate, radius, width or colour is NaN or infinite.
    #[error("{0} must be a finite number")]
    NotFinite(&'static str),
    /// A colour channel is outside `[0, 1]`.
    #[error("colour component {0} is outside 0..1")]
    Colour(f32),
    /// The radius is not positive.
    #[error("radius {0} must be greater than 0")]
    Radius(f32),
    /// The line width is not positive.
    #[error("width {0} must be greater than 0 pixels")]
    Width(f32),
    /// A polygon has fewer than three vertices.
    #[error("a polygon needs at least 3 vertices, got {0}")]
    TooFewVertices(usize),
    /// A polygon's vertices enclose no area (collinear or coincident).
    #[error("the polygon's vertices enclose no area")]
    Degenerate,
    /// A polygon's vertices do not lie in one plane.
    #[error("the polygon's vertices do not lie in one plane (vertex {0} is {1} off it)")]
    NotPlanar(usize, f32),
    /// The two ends of a line coincide.
    #[error("the line's two ends coincide")]
    ZeroLength,
}

impl Primitive {
    /// Checks the primitive: finite numbers, colours in `[0, 1]`, a positive radius or
    /// width, a polygon of at least three vertices in one plane enclosing some area, a
    /// line of some length.
    pub fn validate(&self) -> Result<(), PrimitiveError> {
        let rgba = self.rgba();
        for c in rgba {
            if !c.is_finite() {
                return Err(PrimitiveError::NotFinite("a colour component"));
            }
            if !(0.0..=1.0).contains(&c) {
                return Err(PrimitiveError::Colour(c));
            }
        }
        let finite = |v: &Vec3| {
            v.is_finite()
                .then_some(())
                .ok_or(PrimitiveError::NotFinite("a coordinate"))
        };
        match self {
            Primitive::Sphere { centre, radius, .. } => {
                finite(centre)?;
                if !radius.is_finite() {
                    return Err(PrimitiveError::NotFinite("the radius"));
                }
                if *radius <= 0.0 {
                    return Err(PrimitiveError::Radius(*radius));
                }
            }
            Primitive::Polygon { vertices, .. } => {
                vertices.iter().try_for_each(finite)?;
                if vertices.len() < 3 {
                    return Err(PrimitiveError::TooFewVertices(vertices.len()));
                }
                let n = hit::newell_normal(vertices);
                let len = n.length();
                let size = vertices
                    .iter()
                    .map(|v| (*v - vertices[0]).length())
                    .fold(0.0f32, f32::max);
                if size == 0.0 || len.is_nan() || len <= 1e-12 * size * size {
                    return Err(PrimitiveError::Degenerate);
                }
                let n = n / len;
                for (k, v) in vertices.iter().enumerate() {
                    let off = (*v - vertices[0]).dot(n).abs();
                    if off > 1e-4 * size {
                        return Err(PrimitiveError::NotPlanar(k + 1, off));
                    }
                }
            }
            Primitive::Line { width, a, b, .. } => {
                finite(a)?;
                finite(b)?;
                if !width.is_finite() {
                    return Err(PrimitiveError::NotFinite("the width"));
                }
                if *width <= 0.0 {
                    return Err(PrimitiveError::Width(*width));
                }
                if a == b {
                    return Err(PrimitiveError::ZeroLength);
                }
            }
        }
        Ok(())
    }

    /// Its straight colour and alpha.
    pub fn rgba(&self) -> [f32; 4] {
        match self {
            Primitive::Sphere { rgba, .. }
            | Primitive::Polygon { rgba, .. }
            | Primitive::Line { rgba, .. } => *rgba,
        }
    }

    /// Its kind as the `geometry` command names it: `sphere`, `polygon` or `line`.
    pub fn kind(&self) -> &'static str {
        match self {
            Primitive::Sphere { .. } => "sphere",
            Primitive::Polygon { .. } => "polygon",
            Primitive::Line { .. } => "line",
        }
    }

    /// Its arguments in the order the `geometry` subcommand of its kind takes them
    /// (numbers written so that they read back as the same 32-bit floats).
    pub fn args(&self) -> Vec<f32> {
        let v = |p: &Vec3| [p.x, p.y, p.z];
        match self {
            Primitive::Sphere {
                centre,
                radius,
                rgba,
            } => [v(centre).as_slice(), &[*radius], rgba].concat(),
            Primitive::Polygon { rgba, vertices } => {
                let mut out = rgba.to_vec();
                for p in vertices {
                    out.extend(v(p));
                }
                out
            }
            Primitive::Line { width, rgba, a, b } => {
                [[*width].as_slice(), rgba, &v(a), &v(b)].concat()
            }
        }
    }
}

/// A set of primitives with their ids, in order of creation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Primitives {
    items: Vec<(PrimitiveId, Primitive)>,
    next: PrimitiveId,
}

impl Primitives {
    /// An empty set.
    pub fn new() -> Self {
        Primitives::default()
    }

    /// Whether the set holds no primitive.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// How many primitives the set holds.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Adds a checked primitive; its new id.
    pub fn add(&mut self, p: Primitive) -> Result<PrimitiveId, PrimitiveError> {
        p.validate()?;
        self.next += 1;
        self.items.push((self.next, p));
        Ok(self.next)
    }

    /// Removes primitive `id`; whether it was there.
    pub fn remove(&mut self, id: PrimitiveId) -> bool {
        let before = self.items.len();
        self.items.retain(|(i, _)| *i != id);
        self.items.len() != before
    }

    /// Removes every primitive (ids are not reused afterwards).
    pub fn clear(&mut self) {
        self.items.clear();
    }

    /// The primitive with id `id`.
    pub fn get(&self, id: PrimitiveId) -> Option<&Primitive> {
        self.items.iter().find(|(i, _)| *i == id).map(|(_, p)| p)
    }

    /// The primitives with their ids, in order of creation.
    pub fn iter(&self) -> impl Iterator<Item = (PrimitiveId, &Primitive)> {
        self.items.iter().map(|(i, p)| (*i, p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere() -> Primitive {
        Primitive::Sphere {
            centre: Vec3::ZERO,
            radius: 0.25,
            rgba: [1.0, 0.0, 0.0, 1.0],
        }
    }

    #[test]
    fn ids_count_up_and_are_not_reused() {
        let mut s = Primitives::new();
        assert_eq!(s.add(sphere()), Ok(1));
        assert_eq!(s.add(sphere()), Ok(2));
        assert!(s.remove(1));
        assert!(!s.remove(1));
        s.clear();
        assert!(s.is_empty());
        assert_eq!(s.add(sphere()), Ok(3));
        assert_eq!(s.iter().map(|(i, _)| i).collect::<Vec<_>>(), [3]);
    }

    #[test]
    fn bad_primitives_are_refused() {
        let mut s = Primitives::new();
        let bad = [
            (
                Primitive::Sphere {
                    centre: Vec3::ZERO,
                    radius: 0.0,
                    rgba: [1.0; 4],
                },
                PrimitiveError::Radius(0.0),
            ),
            (
                Primitive::Sphere {
                    centre: Vec3::ZERO,
                    radius: 1.0,
                    rgba: [1.0, 1.5, 0.0, 1.0],
                },
                PrimitiveError::Colour(1.5),
            ),
            (
                Primitive::Polygon {
                    rgba: [1.0; 4],
                    vertices: vec![Vec3::ZERO, Vec3::X],
                },
                PrimitiveError::TooFewVertices(2),
            ),
            (
                Primitive::Polygon {
                    rgba: [1.0; 4],
                    vertices: vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0],
                },
                PrimitiveError::Degenerate,
            ),
            (
                Primitive::Line {
                    width: 2.0,
                    rgba: [1.0; 4],
                    a: Vec3::X,
                    b: Vec3::X,
                },
                PrimitiveError::ZeroLength,
            ),
            (
                Primitive::Line {
                    width: -1.0,
                    rgba: [1.0; 4],
                    a: Vec3::X,
                    b: Vec3::Y,
                },
                PrimitiveError::Width(-1.0),
            ),
        ];
        for (p, e) in bad {
            assert_eq!(s.add(p), Err(e));
        }
        let skew = Primitive::Polygon {
            rgba: [1.0; 4],
            vertices: vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.5),
            ],
        };
        assert!(matches!(s.add(skew), Err(PrimitiveError::NotPlanar(_, _))));
        assert!(s.is_empty());
    }

    #[test]
    fn args_follow_the_command_order() {
        let l = Primitive::Line {
            width: 3.0,
            rgba: [0.1, 0.2, 0.3, 0.4],
            a: Vec3::new(1.0, 2.0, 3.0),
            b: Vec3::new(4.0, 5.0, 6.0),
        };
        assert_eq!(
            l.args(),
            [3.0, 0.1, 0.2, 0.3, 0.4, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        );
        assert_eq!(sphere().args(), [0.0, 0.0, 0.0, 0.25, 1.0, 0.0, 0.0, 1.0]);
    }
}
