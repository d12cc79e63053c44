//! The geometry shared by data volumes, transfer functions and sample volumes: a box in
//! world space and a regular voxel grid over it.

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// An axis-aligned box in world units: `[min.x, max.x] × [min.y, max.y] × [min.z, max.z]`.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BBox {
    /// The minimum corner.
    pub min: Vec3,
    /// The maximum corner.
    pub max: Vec3,
}

impl BBox {
    /// The unit cube `[-0.5, 0.5]³` every scripted load uses (semantics §3.4).
    pub const UNIT: BBox = BBox {
        min: Vec3::splat(-0.5),
        max: Vec3::splat(0.5),
    };

    /// A box from its two corners.
    pub fn new(min: Vec3, max: Vec3) -> Self {
        BBox { min, max }
    }
    /// Edge lengths along x, y and z.
    pub fn extent(&self) -> Vec3 {
        self.max - self.min
    }
    /// The centre point.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
    /// Whether `p` lies inside the box, faces included.
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

/// A regular grid of `dims` voxels over `bbox`. Voxel `(i, j, k)` is the box
/// `[min.x + i·dx, min.x + (i+1)·dx] × …` with `dx = extent.x / nx` (extent divided by the
/// voxel count, not by `n − 1`; a dimension of 1 has spacing 1.0 as in the original).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Voxel counts `(nx, ny, nz)`.
    pub dims: [usize; 3],
    /// The world-space box the voxels fill.
    pub bbox: BBox,
}

impl Grid {
    /// A grid of `dims` voxels over `bbox`.
    pub fn new(dims: [usize; 3], bbox: BBox) -> Self {
        Grid { dims, bbox }
    }
    /// Number of voxels.
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }
    /// Whether the grid has no voxels.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Voxel edge lengths `(dx, dy, dz)` in world units.
    pub fn spacing(&self) -> Vec3 {
        let e = self.bbox.extent();
        let s = |len: f32, n: usize| if n <= 1 { 1.0 } else { len / n as f32 };
        Vec3::new(
            s(e.x, self.dims[0]),
            s(e.y, self.dims[1]),
            s(e.z, self.dims[2]),
        )
    }
    /// Linear index of voxel `(i, j, k)`: `(i*ny + j)*nz + k`.
    #[inline]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        (i * self.dims[1] + j) * self.dims[2] + k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spacing_divides_by_count() {
        let g = Grid::new([48, 48, 48], BBox::UNIT);
        assert!((g.spacing().x - 1.0 / 48.0).abs() < 1e-7);
        let g1 = Grid::new([1, 4, 4], BBox::UNIT);
        assert_eq!(g1.spacing().x, 1.0);
        assert_eq!(g.index(1, 0, 0), 48 * 48);
    }
}
