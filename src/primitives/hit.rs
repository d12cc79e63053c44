//! Where a ray meets the primitives: depths, the surface normals there, colours.
//!
//! Rays are in object space, `o + t·d` with `d` a unit vector, `t` in world units (the
//! model rotation keeps lengths, so `t` is the camera's distance along the ray).

use super::{Primitive, Primitives};
use glam::Vec3;

/// One place where a ray meets a primitive.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Hit {
    /// Depth: world units along the ray from its origin.
    pub t: f32,
    /// Unit surface normal (object space) turned towards the ray's origin; `None` for a
    /// line, which is not lit.
    pub normal: Option<Vec3>,
    /// The primitive's straight colour and alpha.
    pub rgba: [f32; 4],
}

/// The size of one pixel at a depth along a ray, for line widths: `at_eye + per_depth·z`
/// world units, `z = t·(d·look)` the hit's distance along the viewing direction `look`
/// (object space). Parallel projection: `at_eye = xmag`, `per_depth = 0`; perspective:
/// `at_eye = 0`, `per_depth = xmag/D` (`xmag` the pixel pitch on the plane through `at`,
/// `D` the distance to it).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PixelSize {
    /// World units at depth 0.
    pub at_eye: f32,
    /// Growth per world unit of depth.
    pub per_depth: f32,
    /// The viewing direction (unit, object space).
    pub look: Vec3,
}

/// Newell's normal of a polygon: twice its area along the normal of its plane (not
/// normalised; zero for a degenerate polygon).
pub(crate) fn newell_normal(v: &[Vec3]) -> Vec3 {
    let mut n = Vec3::ZERO;
    for (k, p) in v.iter().enumerate() {
        let q = v[(k + 1) % v.len()];
        n.x += (p.y - q.y) * (p.z + q.z);
        n.y += (p.z - q.z) * (p.x + q.x);
        n.z += (p.x - q.x) * (p.y + q.y);
    }
    n
}

/// A polygon ready for ray tests: unit normal, the plane's offset, the two axes it is
/// projected on for the inside test, and its vertices in them.
#[derive(Clone, Debug)]
struct Flat {
    normal: Vec3,
    offset: f32,
    axes: (usize, usize),
    points: Vec<[f32; 2]>,
}

impl Flat {
    fn new(vertices: &[Vec3]) -> Flat {
        let normal = newell_normal(vertices).normalize_or_zero();
        let a = normal.abs();
        // Drop the normal's largest axis.
        let axes = if a.x >= a.y && a.x >= a.z {
            (1, 2)
        } else if a.y >= a.z {
            (2, 0)
        } else {
            (0, 1)
        };
        Flat {
            normal,
            offset: normal.dot(vertices[0]),
            axes,
            points: vertices.iter().map(|p| [p[axes.0], p[axes.1]]).collect(),
        }
    }

    /// Whether `(x, y)` (projected) is inside, by the even-odd rule.
    fn inside(&self, x: f32, y: f32) -> bool {
        let mut inside = false;
        let n = self.points.len();
        for k in 0..n {
            let [x1, y1] = self.points[k];
            let [x2, y2] = self.points[(k + n - 1) % n];
            if (y1 > y) != (y2 > y) && x < x1 + (y - y1) * (x2 - x1) / (y2 - y1) {
                inside = !inside;
            }
        }
        inside
    }
}

/// A set of primitives prepared for ray tests (once per render).
#[derive(Clone, Debug, Default)]
pub struct Prepared {
    items: Vec<(Primitive, Option<Flat>)>,
}

impl Prepared {
    /// Prepares `set` (polygons get their planes).
    pub fn new(set: &Primitives) -> Prepared {
        Prepared {
            items: set
                .iter()
                .map(|(_, p)| {
                    let flat = match p {
                        Primitive::Polygon { vertices, .. } => Some(Flat::new(vertices)),
                        _ => None,
                    };
                    (p.clone(), flat)
                })
                .collect(),
        }
    }

    /// Whether there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Appends to `out` (cleared first) the hits of the ray `o + t·d` (object space, `d`
    /// unit) with depth in `[t_min, t_max)`, sorted by depth (ties in the set's order).
    pub fn hits(
        &self,
        o: Vec3,
        d: Vec3,
        t_min: f32,
        t_max: f32,
        px: &PixelSize,
        out: &mut Vec<Hit>,
    ) {
        out.clear();
        let mut push = |t: f32, normal: Option<Vec3>, rgba: [f32; 4]| {
            if t >= t_min && t < t_max {
                out.push(Hit { t, normal, rgba });
            }
        };
        let facing = |n: Vec3| if n.dot(d) > 0.0 { -n } else { n };
        for (p, flat) in &self.items {
            match p {
                Primitive::Sphere {
                    centre,
                    radius,
                    rgba,
                } => {
                    let oc = o - *centre;
                    let b = oc.dot(d);
                    let c = oc.dot(oc) - radius * radius;
                    let disc = b * b - c;
                    if disc < 0.0 {
                        continue;
                    }
                    let sq = disc.sqrt();
                    for t in [-b - sq, -b + sq] {
                        let n = ((o + d * t - *centre) / *radius).normalize_or_zero();
                        push(t, Some(facing(n)), *rgba);
                    }
                }
                Primitive::Polygon { rgba, .. } => {
                    let Some(f) = flat else { continue };
                    let den = f.normal.dot(d);
                    if den == 0.0 {
                        continue;
                    }
                    let t = (f.offset - f.normal.dot(o)) / den;
                    let q = o + d * t;
                    if f.inside(q[f.axes.0], q[f.axes.1]) {
                        push(t, Some(facing(f.normal)), *rgba);
                    }
                }
                Primitive::Line { width, rgba, a, b } => {
                    if let Some(t) = line_hit(o, d, *a, *b, *width, px) {
                        push(t, None, *rgba);
                    }
                }
            }
        }
        // Stable: equal depths keep the set's order.
        out.sort_by(|x, y| x.t.total_cmp(&y.t));
    }
}

/// The depth where the ray `o + t·d` passes closest to the segment `a b`, if it passes
/// within half of `width` pixels of it there ([`PixelSize`]).
fn line_hit(o: Vec3, d: Vec3, a: Vec3, b: Vec3, width: f32, px: &PixelSize) -> Option<f32> {
    let u = b - a;
    let w0 = o - a;
    let (bu, cu, dw, ew) = (d.dot(u), u.dot(u), d.dot(w0), u.dot(w0));
    let den = cu - bu * bu; // |d| = 1
                            // The ray's closest point to a point of the segment, for segment parameter s.
    let t_of = |s: f32| (a + u * s - o).dot(d);
    let s = if den > 1e-9 * cu {
        // The distance after minimising over t is convex in s: clamp its minimiser.
        ((ew - bu * dw) / den).clamp(0.0, 1.0)
    } else if t_of(0.0) <= t_of(1.0) {
        // Seen end-on: the nearer end.
        0.0
    } else {
        1.0
    };
    let t = t_of(s);
    let dist = (o + d * t - (a + u * s)).length();
    let pixel = px.at_eye + px.per_depth * (t * d.dot(px.look));
    (dist <= 0.5 * width * pixel).then_some(t)
}

/// All hits of one ray with `set`; see [`Prepared::hits`].
pub fn hits_of_ray(
    set: &Primitives,
    o: Vec3,
    d: Vec3,
    t_min: f32,
    t_max: f32,
    px: &PixelSize,
) -> Vec<Hit> {
    let mut out = Vec::new();
    Prepared::new(set).hits(o, d, t_min, t_max, px, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAR: PixelSize = PixelSize {
        at_eye: 0.01,
        per_depth: 0.0,
        look: Vec3::NEG_Z,
    };

    fn one(p: Primitive) -> Primitives {
        let mut s = Primitives::new();
        s.add(p).unwrap();
        s
    }

    #[test]
    fn a_sphere_is_met_at_both_surfaces_with_normals_facing_the_eye() {
        let s = one(Primitive::Sphere {
            centre: Vec3::ZERO,
            radius: 0.5,
            rgba: [1.0; 4],
        });
        let h = hits_of_ray(&s, Vec3::new(0.0, 0.0, 3.0), Vec3::NEG_Z, 0.0, 10.0, &PAR);
        assert_eq!(h.len(), 2);
        assert!((h[0].t - 2.5).abs() < 1e-6 && (h[1].t - 3.5).abs() < 1e-6);
        assert!((h[0].normal.unwrap() - Vec3::Z).length() < 1e-6);
        assert!((h[1].normal.unwrap() - Vec3::Z).length() < 1e-6);
        // Hither inside the sphere: only the far surface.
        let h = hits_of_ray(&s, Vec3::new(0.0, 0.0, 3.0), Vec3::NEG_Z, 3.0, 10.0, &PAR);
        assert_eq!(h.len(), 1);
        // A miss.
        let h = hits_of_ray(&s, Vec3::new(0.6, 0.0, 3.0), Vec3::NEG_Z, 0.0, 10.0, &PAR);
        assert!(h.is_empty());
    }

    #[test]
    fn a_concave_polygon_is_filled_by_the_even_odd_rule() {
        // An L shape in the plane z = 0.
        let l = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ];
        let s = one(Primitive::Polygon {
            rgba: [1.0; 4],
            vertices: l.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect(),
        });
        let at =
            |x: f32, y: f32| hits_of_ray(&s, Vec3::new(x, y, 1.0), Vec3::NEG_Z, 0.0, 9.0, &PAR);
        assert_eq!(at(0.5, 0.5).len(), 1);
        assert_eq!(at(1.5, 0.5).len(), 1);
        assert_eq!(at(0.5, 1.5).len(), 1);
        assert!(at(1.5, 1.5).is_empty());
        assert!(at(2.5, 0.5).is_empty());
        let h = at(0.5, 0.5)[0];
        assert!((h.t - 1.0).abs() < 1e-6);
        assert!((h.normal.unwrap() - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn a_line_is_as_wide_as_its_pixels_at_its_depth() {
        let s = one(Primitive::Line {
            width: 4.0,
            rgba: [1.0; 4],
            a: Vec3::new(-1.0, 0.0, 0.0),
            b: Vec3::new(1.0, 0.0, 0.0),
        });
        // Parallel: half width 2 pixels of 0.01 = 0.02.
        let at = |y: f32, px: &PixelSize| {
            hits_of_ray(&s, Vec3::new(0.3, y, 2.0), Vec3::NEG_Z, 0.0, 9.0, px)
        };
        assert_eq!(at(0.019, &PAR).len(), 1);
        assert!((at(0.019, &PAR)[0].t - 2.0).abs() < 1e-6);
        assert!(at(0.021, &PAR).is_empty());
        // Perspective: a pixel is 0.005 per unit of depth; at depth 2, 0.01 again.
        let persp = PixelSize {
            at_eye: 0.0,
            per_depth: 0.005,
            look: Vec3::NEG_Z,
        };
        assert_eq!(at(0.019, &persp).len(), 1);
        assert!(at(0.021, &persp).is_empty());
        // Past the segment's end.
        let h = hits_of_ray(&s, Vec3::new(1.05, 0.0, 2.0), Vec3::NEG_Z, 0.0, 9.0, &PAR);
        assert!(h.is_empty());
    }

    #[test]
    fn hits_are_sorted_by_depth() {
        let mut s = Primitives::new();
        for z in [0.0f32, 0.5, -0.5] {
            s.add(Primitive::Sphere {
                centre: Vec3::new(0.0, 0.0, z),
                radius: 0.1,
                rgba: [1.0; 4],
            })
            .unwrap();
        }
        let h = hits_of_ray(&s, Vec3::new(0.0, 0.0, 3.0), Vec3::NEG_Z, 0.0, 10.0, &PAR);
        assert_eq!(h.len(), 6);
        assert!(h.windows(2).all(|w| w[0].t <= w[1].t));
    }
}
