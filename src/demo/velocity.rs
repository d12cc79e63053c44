//! A deterministic analytic velocity field for the vector transfer functions: a Burgers
//! vortex (a Gaussian-cored swirl kept steady by an axisymmetric strain) about a tilted
//! axis, whose curl is known in closed form, written as three float32 component volumes.
//!
//! Coordinates are world coordinates of the box VFleet gives a loaded volume by default,
//! [`BBox::UNIT`] = `[−½, ½]³`: voxel `(i, j, k)` of an `nx × ny × nz` volume sits at its
//! centre `x = (−½ + (i + ½)/nx, −½ + (j + ½)/ny, −½ + (k + ½)/nz)`, so a curl computed on a
//! loaded volume ([`crate::tfun::vector::curl_at`], per unit world length) compares with
//! [`vorticity`] directly.
//!
//! With `e` the unit axis direction through the point `c`, `q = x − c`, `s = q·e` (the
//! distance along the axis), `ρ = q − s·e` (the perpendicular offset, `r = |ρ|`):
//!
//! ```text
//! v(x) = Γ/(2π r²)·(1 − exp(−r²/a²))·(e × ρ)   swirl (Lamb–Oseen profile)
//!      − (α/2)·ρ + α·s·e                       strain: inflow towards the axis, outflow along it
//! ∇×v  = Γ/(π a²)·exp(−r²/a²)·e                (the strain is irrotational)
//! ```
//!
//! with circulation `Γ` = [`GAMMA`], core radius `a` = [`CORE`] and strain rate `α` =
//! [`STRAIN`]. Every component stays inside [`VELOCITY_RANGE`] = `−1 … 1` over the box
//! (the largest is below 0.9), which is stored as each file's `valid_range`, so the bytes
//! are `trunc(255·(v + 1)/2)` and a loaded volume recovers components to within `1/255`.

use super::check_dims;
use crate::grid::BBox;
use crate::volume::convert::{f32_to_byte, ValueRange};
use crate::volume::error::LoadError;
use crate::volume::write::{write_volume, DataStrings};
use crate::volume::DataVolume;
use glam::Vec3;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The stored range of every component file.
pub const VELOCITY_RANGE: ValueRange = ValueRange {
    min: -1.0,
    max: 1.0,
};

/// Circulation `Γ` (world length² per unit time).
pub const GAMMA: f32 = 0.7;
/// Core radius `a` (world length).
pub const CORE: f32 = 0.12;
/// Strain rate `α` (per unit time).
pub const STRAIN: f32 = 0.2;

/// The vortex axis's direction (unit): tilted against every grid axis, so that all three
/// curl components are non-zero.
pub fn axis() -> Vec3 {
    Vec3::new(0.3, 0.2, 1.0).normalize()
}

/// A point of the vortex axis.
pub const AXIS_POINT: Vec3 = Vec3::new(0.05, -0.04, 0.0);

/// The largest curl magnitude, on the axis: `Γ/(π a²)`.
pub fn max_vorticity() -> f32 {
    GAMMA / (std::f32::consts::PI * CORE * CORE)
}

/// The axis direction, the axial distance `s` and the perpendicular offset `ρ` of `x`.
fn frame(x: Vec3) -> (Vec3, f32, Vec3) {
    let e = axis();
    let q = x - AXIS_POINT;
    let s = q.dot(e);
    (e, s, q - e * s)
}

/// The velocity at world point `x` (see the module documentation).
pub fn velocity(x: Vec3) -> Vec3 {
    let (e, s, rho) = frame(x);
    let r2 = rho.length_squared();
    // (1 − exp(−r²/a²))/r² → 1/a² on the axis.
    let profile = if r2 > 1e-12 {
        -(-r2 / (CORE * CORE)).exp_m1() / r2
    } else {
        1.0 / (CORE * CORE)
    };
    e.cross(rho) * (GAMMA / (2.0 * std::f32::consts::PI) * profile) - rho * (STRAIN / 2.0)
        + e * (STRAIN * s)
}

/// The curl of [`velocity`] at world point `x`, per unit world length.
pub fn vorticity(x: Vec3) -> Vec3 {
    let (e, _, rho) = frame(x);
    e * (max_vorticity() * (-rho.length_squared() / (CORE * CORE)).exp())
}

/// The world position of the centre of voxel `(i, j, k)` of a volume of `dims` voxels on
/// [`BBox::UNIT`].
pub fn voxel_centre(dims: [usize; 3], i: usize, j: usize, k: usize) -> Vec3 {
    let c = |i: usize, n: usize| -0.5 + (i as f32 + 0.5) / n as f32;
    Vec3::new(c(i, dims[0]), c(j, dims[1]), c(k, dims[2]))
}

/// Fills `out` (z fastest) with component `c` (0 = x, 1 = y, 2 = z) on x-plane `i`.
fn fill_plane(dims: [usize; 3], c: usize, i: usize, out: &mut [f32]) {
    let [_, ny, nz] = dims;
    for j in 0..ny {
        for k in 0..nz {
            out[j * nz + k] = velocity(voxel_centre(dims, i, j, k))[c];
        }
    }
}

/// The three component volumes `vx, vy, vz` on [`BBox::UNIT`], with the bytes loading the
/// files of [`write_velocity`] gives and their range ([`DataVolume::range`]).
pub fn velocity_volumes(dims: [usize; 3]) -> Result<[DataVolume; 3], String> {
    check_dims(dims)?;
    let plane = dims[1] * dims[2];
    let (lo, hi) = (VELOCITY_RANGE.min as f32, VELOCITY_RANGE.max as f32);
    let one = |c: usize| -> Result<DataVolume, String> {
        let mut bytes = vec![0u8; dims.iter().product()];
        bytes.par_chunks_mut(plane).enumerate().for_each_init(
            || vec![0f32; plane],
            |tmp, (i, out)| {
                fill_plane(dims, c, i, tmp);
                for (o, &v) in out.iter_mut().zip(tmp.iter()) {
                    *o = f32_to_byte(v, lo, hi);
                }
            },
        );
        DataVolume::from_bytes(component_name(c), dims, BBox::UNIT, bytes)
            .map(|v| v.with_range(Some(VELOCITY_RANGE)))
            .map_err(|e| e.to_string())
    };
    Ok([one(0)?, one(1)?, one(2)?])
}

fn component_name(c: usize) -> String {
    format!("v{}", ["x", "y", "z"][c])
}

/// The component files for output name `out`: `NAME_vx.EXT`, `NAME_vy.EXT`, `NAME_vz.EXT`
/// beside it (`vel.h5` → `vel_vx.h5`, …).
pub fn component_paths(out: &Path) -> [PathBuf; 3] {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = out
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    [0, 1, 2].map(|c| out.with_file_name(format!("{stem}_{}{ext}", component_name(c))))
}

/// Writes the three components as float32 files ([`component_paths`] of `out`: HDF4, or
/// HDF5 for `.h5`/`.hdf5`) with `valid_range` [`VELOCITY_RANGE`], in slabs of x-planes,
/// each atomically. Returns the paths written.
pub fn write_velocity(dims: [usize; 3], out: &Path) -> Result<[PathBuf; 3], LoadError> {
    let paths = component_paths(out);
    check_dims(dims).map_err(|detail| LoadError::WriteFailed {
        path: out.to_path_buf(),
        op: "generating velocity data".into(),
        detail,
    })?;
    let plane = dims[1] * dims[2];
    for (c, path) in paths.iter().enumerate() {
        let strings = DataStrings {
            label: format!("velocity {}", ["x", "y", "z"][c]),
            units: "1/s".into(),
            format: "e16.7".into(),
            coordsys: "cartesian".into(),
        };
        write_volume::<f32>(
            path,
            dims,
            &strings,
            Some(VELOCITY_RANGE),
            &mut |i0, _n, buf| {
                buf.par_chunks_mut(plane)
                    .enumerate()
                    .for_each(|(di, out)| fill_plane(dims, c, i0 + di, out));
                Ok(())
            },
        )?;
    }
    Ok(paths)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curl_formula_is_the_curl_of_the_velocity() {
        // Central differences of the analytic velocity in f64-free f32, step 1e-3.
        let h = 1e-3;
        for x in [
            Vec3::new(0.1, 0.0, 0.2),
            Vec3::new(-0.3, 0.25, -0.1),
            Vec3::new(0.05, -0.04, 0.0),
            Vec3::new(0.4, 0.4, 0.4),
        ] {
            let d = |a: usize, c: usize| {
                let mut dx = Vec3::ZERO;
                dx[a] = h;
                (velocity(x + dx)[c] - velocity(x - dx)[c]) / (2.0 * h)
            };
            let curl = Vec3::new(d(1, 2) - d(2, 1), d(2, 0) - d(0, 2), d(0, 1) - d(1, 0));
            let w = vorticity(x);
            assert!((curl - w).length() < 0.02, "{x}: {curl} vs {w}");
        }
    }

    #[test]
    fn components_stay_inside_the_stored_range() {
        let dims = [24, 24, 24];
        let mut m = 0.0f32;
        for i in 0..24 {
            for j in 0..24 {
                for k in 0..24 {
                    m = m.max(velocity(voxel_centre(dims, i, j, k)).abs().max_element());
                }
            }
        }
        assert!(m < 0.9, "{m}");
        let vols = velocity_volumes(dims).unwrap();
        assert_eq!(vols[0].range, Some(VELOCITY_RANGE));
        assert_eq!(
            component_paths(Path::new("d/vel.h5"))[1],
            PathBuf::from("d/vel_vy.h5")
        );
    }
}
