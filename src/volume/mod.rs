//! Data volumes: 3-D grids of bytes, one byte per voxel, and their loaders.
//!
//! A [`DataVolume`] is what the renderer consumes: every source type is converted to bytes
//! by the rule of semantics §3.2 when it is read. Loaders live beside it: `hdf4` (the SD
//! interface of the reference HDF4 library), `hdf5` (libhdf5 through `hdf5-metno`) and
//! `raw`.

use crate::grid::{BBox, Grid};
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// A volume of bytes on a grid, x slowest and z fastest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DataVolume {
    /// The label shown to the user: the file's basename for loaded files.
    pub name: String,
    /// Voxel counts and world box.
    pub grid: Grid,
    /// One byte per voxel, index `(i*ny + j)*nz + k`.
    pub data: Vec<u8>,
    /// `G_max`: the largest gradient magnitude of `byte/255` over the volume, per unit
    /// world length (semantics §2.3). GradTable divides by it.
    pub max_gradient: f32,
}

/// Why a [`DataVolume`] could not be built from bytes in memory.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum VolumeShapeError {
    /// The byte count does not equal `nx·ny·nz`.
    #[error("data holds {got} bytes but dimensions {dims:?} need {want}")]
    WrongLength {
        /// The dimensions asked for.
        dims: [usize; 3],
        /// `nx·ny·nz`.
        want: usize,
        /// What was supplied.
        got: usize,
    },
    /// A dimension is zero.
    #[error("dimensions {0:?} contain a zero")]
    Empty([usize; 3]),
}

impl DataVolume {
    /// Builds a volume from bytes already in storage order and computes `G_max`.
    pub fn from_bytes(
        name: impl Into<String>,
        dims: [usize; 3],
        bbox: BBox,
        data: Vec<u8>,
    ) -> Result<Self, VolumeShapeError> {
        if dims.contains(&0) {
            return Err(VolumeShapeError::Empty(dims));
        }
        let want = dims[0] * dims[1] * dims[2];
        if data.len() != want {
            return Err(VolumeShapeError::WrongLength { dims, want, got: data.len() });
        }
        let mut v = DataVolume { name: name.into(), grid: Grid::new(dims, bbox), data, max_gradient: 0.0 };
        v.max_gradient = v.compute_max_gradient();
        Ok(v)
    }

    /// Voxel counts `(nx, ny, nz)`.
    #[inline]
    pub fn dims(&self) -> [usize; 3] {
        self.grid.dims
    }

    /// The byte at voxel `(i, j, k)`.
    #[inline]
    pub fn get(&self, i: usize, j: usize, k: usize) -> u8 {
        self.data[self.grid.index(i, j, k)]
    }

    /// One z-row `(i, j, 0..nz)` of bytes.
    #[inline]
    pub fn row(&self, i: usize, j: usize) -> &[u8] {
        let start = self.grid.index(i, j, 0);
        &self.data[start..start + self.grid.dims[2]]
    }

    /// Gradient of `fval = byte/255` at voxel `(i, j, k)`, per unit world length, by the
    /// original's finite differences (semantics §2.3): central differences inside,
    /// second-order one-sided differences on the faces. A dimension below 3 gives a zero
    /// component on that axis (the original read out of bounds there).
    pub fn gradient(&self, i: usize, j: usize, k: usize) -> Vec3 {
        let d = self.grid.spacing();
        let [nx, ny, nz] = self.grid.dims;
        let f = |a: usize, b: usize, c: usize| self.get(a, b, c) as f32 / 255.0;
        let axis = |n: usize, p: usize, h: f32, at: &dyn Fn(usize) -> f32| -> f32 {
            if n < 3 {
                0.0
            } else if p == 0 {
                // −1.5·f0 + 2·f1 − 0.5·f2, written as differences so that constant data
                // gives exactly 0 (in f32 the direct form leaves rounding noise, which
                // G_max then normalises into spurious GradTable opacity on the faces).
                (2.0 * (at(1) - at(0)) - 0.5 * (at(2) - at(0))) / h
            } else if p == n - 1 {
                (2.0 * (at(n - 2) - at(n - 1)) - 0.5 * (at(n - 3) - at(n - 1))) / -h
            } else {
                (at(p + 1) - at(p - 1)) / (2.0 * h)
            }
        };
        Vec3::new(
            axis(nx, i, d.x, &|a| f(a, j, k)),
            axis(ny, j, d.y, &|b| f(i, b, k)),
            axis(nz, k, d.z, &|c| f(i, j, c)),
        )
    }

    /// `G_max` over the whole volume (computed once at load).
    pub fn compute_max_gradient(&self) -> f32 {
        use rayon::prelude::*;
        let [nx, ny, nz] = self.grid.dims;
        (0..nx)
            .into_par_iter()
            .map(|i| {
                let mut m = 0.0f32;
                for j in 0..ny {
                    for k in 0..nz {
                        m = m.max(self.gradient(i, j, k).length());
                    }
                }
                m
            })
            .reduce(|| 0.0, f32::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_gradient_is_constant() {
        let dims = [4, 4, 4];
        let mut data = vec![0u8; 64];
        for i in 0..4 {
            for j in 0..4 {
                for k in 0..4 {
                    data[(i * 4 + j) * 4 + k] = (i * 51) as u8;
                }
            }
        }
        let v = DataVolume::from_bytes("ramp", dims, BBox::UNIT, data).unwrap();
        // f rises by 0.2 per voxel of width 0.25 → 0.8 per unit length.
        for i in 0..4 {
            let g = v.gradient(i, 1, 2);
            assert!((g.x - 0.8).abs() < 1e-5, "{g}");
            assert_eq!(g.y, 0.0);
        }
        assert!((v.max_gradient - 0.8).abs() < 1e-5);
    }

    #[test]
    fn wrong_length_is_an_error() {
        assert!(DataVolume::from_bytes("x", [2, 2, 2], BBox::UNIT, vec![0; 7]).is_err());
        assert!(DataVolume::from_bytes("x", [0, 2, 2], BBox::UNIT, vec![]).is_err());
    }
}
