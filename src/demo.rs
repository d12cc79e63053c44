//! Deterministic synthetic demo data (vortex tubes and rings), so that examples and tests
//! need no third-party files.
//!
//! The field is a vorticity-magnitude-like scalar: the sum over a few analytic vortex
//! structures of a Gaussian core profile `Γ·exp(−r²/a²)`, where `r` is the distance to the
//! structure's centre line (a wavy straight tube, or a circle for a ring). It is smooth,
//! nonnegative and peaks near 1 on the cores, so it is stored as float32 with the fixed
//! `valid_range` [`VALID_RANGE`] = 0 … 1 (overlaps above 1 clamp to 255) and every load
//! gives the same bytes.
//!
//! Coordinates: the generator works in normalised coordinates `p ∈ [−1, 1]³`, voxel
//! `(i, j, k)` at its centre `p = (2(i + ½)/nx − 1, …)`, so every size samples the same
//! field. Storage is x slowest, z fastest. Frame `t` of a time series advances the
//! structures deterministically: rings travel along their normals and tilt, tube waves
//! travel along their axes.
//!
//! [`velocity`] is a vector field for the vector transfer functions: three component
//! volumes of a Burgers vortex whose curl is known in closed form.

pub mod synth256;
pub mod velocity;

use crate::grid::BBox;
use crate::volume::convert::{f32_to_byte, ValueRange};
use crate::volume::error::LoadError;
use crate::volume::write::{write_volume, DataStrings};
use crate::volume::DataVolume;
use glam::Vec3;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The stored range of demo files: values map to bytes by `trunc(255·clamp(v, 0, 1))`.
pub const VALID_RANGE: ValueRange = ValueRange { min: 0.0, max: 1.0 };

/// The largest edge the generator accepts.
pub const MAX_SIZE: usize = 1024;

/// Which structures the field holds.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Default)]
pub enum Kind {
    /// Three wavy vortex tubes along different axes.
    Tubes,
    /// Three vortex rings of different sizes and orientations.
    Rings,
    /// Two tubes and two rings.
    #[default]
    Mixed,
}

impl std::str::FromStr for Kind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "tubes" => Ok(Kind::Tubes),
            "rings" => Ok(Kind::Rings),
            "mixed" => Ok(Kind::Mixed),
            _ => Err(format!("unknown kind {s:?} (tubes, rings or mixed)")),
        }
    }
}

/// What to generate.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct DemoSpec {
    /// Voxel counts `(nx, ny, nz)`, each 1 … [`MAX_SIZE`].
    pub dims: [usize; 3],
    /// The structures.
    pub kind: Kind,
    /// Frame number of a time series (0 = the initial state).
    pub frame: usize,
}

impl DemoSpec {
    /// A cube of `n³` voxels, frame 0.
    pub fn cube(n: usize, kind: Kind) -> Self {
        DemoSpec {
            dims: [n; 3],
            kind,
            frame: 0,
        }
    }
}

/// One analytic vortex structure, in normalised coordinates.
#[derive(Copy, Clone, Debug)]
enum Structure {
    /// A tube along unit `dir` through `centre`, its axis displaced along unit `wobble`
    /// by `amp·sin(wave·s + phase)` at arc length `s`.
    Tube {
        centre: Vec3,
        dir: Vec3,
        wobble: Vec3,
        amp: f32,
        wave: f32,
        phase: f32,
        core: f32,
        strength: f32,
    },
    /// A ring of `radius` around unit `normal` through `centre`.
    Ring {
        centre: Vec3,
        normal: Vec3,
        radius: f32,
        core: f32,
        strength: f32,
    },
}

impl Structure {
    #[inline]
    fn value(&self, p: Vec3) -> f32 {
        let (r2, core, strength) = match *self {
            Structure::Tube {
                centre,
                dir,
                wobble,
                amp,
                wave,
                phase,
                core,
                strength,
            } => {
                let q = p - centre;
                let s = q.dot(dir);
                let axis = wobble * (amp * (wave * s + phase).sin());
                let perp = q - dir * s - axis;
                (perp.length_squared(), core, strength)
            }
            Structure::Ring {
                centre,
                normal,
                radius,
                core,
                strength,
            } => {
                let q = p - centre;
                let h = q.dot(normal);
                let rho = (q - normal * h).length();
                ((rho - radius) * (rho - radius) + h * h, core, strength)
            }
        };
        let x = r2 / (core * core);
        // Beyond 9 core radii² the contribution (< 1.3e-4) is below byte resolution.
        if x > 9.0 {
            0.0
        } else {
            strength * (-x).exp()
        }
    }
}

/// Rotates `v` about unit `axis` by `angle` radians.
fn rotate(v: Vec3, axis: Vec3, angle: f32) -> Vec3 {
    glam::Quat::from_axis_angle(axis, angle) * v
}

fn structures(kind: Kind, frame: usize) -> Vec<Structure> {
    let t = frame as f32;
    let tube = |centre: Vec3, dir: Vec3, wobble: Vec3, phase0: f32, core: f32, strength: f32| {
        Structure::Tube {
            centre,
            dir: dir.normalize(),
            wobble: wobble.normalize(),
            amp: 0.12,
            wave: 4.0,
            phase: phase0 + 0.35 * t,
            core,
            strength,
        }
    };
    let ring =
        |centre: Vec3, normal: Vec3, tilt_axis: Vec3, radius: f32, core: f32, strength: f32| {
            let normal = rotate(
                normal.normalize(),
                tilt_axis.normalize(),
                t * std::f32::consts::PI / 24.0,
            );
            Structure::Ring {
                centre: centre + normal * (0.04 * t),
                normal,
                radius,
                core,
                strength,
            }
        };
    match kind {
        Kind::Tubes => vec![
            tube(Vec3::new(0.0, -0.35, 0.2), Vec3::X, Vec3::Y, 0.0, 0.13, 1.0),
            tube(Vec3::new(0.3, 0.0, -0.3), Vec3::Y, Vec3::Z, 1.0, 0.10, 0.8),
            tube(
                Vec3::new(-0.2, 0.3, 0.0),
                Vec3::new(1.0, 0.0, 1.0),
                Vec3::new(-1.0, 0.0, 1.0),
                2.0,
                0.08,
                0.6,
            ),
        ],
        Kind::Rings => vec![
            ring(Vec3::new(0.0, -0.3, 0.0), Vec3::Y, Vec3::X, 0.45, 0.10, 1.0),
            ring(
                Vec3::new(0.35, 0.35, 0.2),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::Z,
                0.25,
                0.07,
                0.75,
            ),
            ring(
                Vec3::new(-0.4, 0.3, -0.35),
                Vec3::Z,
                Vec3::Y,
                0.2,
                0.06,
                0.6,
            ),
        ],
        Kind::Mixed => vec![
            tube(Vec3::new(0.0, -0.5, -0.4), Vec3::X, Vec3::Z, 0.5, 0.10, 0.9),
            tube(Vec3::new(0.5, 0.0, 0.5), Vec3::Y, Vec3::X, 1.5, 0.08, 0.7),
            ring(
                Vec3::new(0.0, 0.1, 0.0),
                Vec3::new(0.0, 1.0, 0.3),
                Vec3::X,
                0.4,
                0.09,
                1.0,
            ),
            ring(
                Vec3::new(-0.45, 0.45, 0.3),
                Vec3::X,
                Vec3::Y,
                0.22,
                0.06,
                0.65,
            ),
        ],
    }
}

/// Checks the spec's dimensions.
fn check(spec: &DemoSpec) -> Result<(), String> {
    check_dims(spec.dims)
}

/// Dimensions of 1 … [`MAX_SIZE`] voxels each, or the error saying so.
fn check_dims(dims: [usize; 3]) -> Result<(), String> {
    if dims.iter().any(|&d| d == 0 || d > MAX_SIZE) {
        return Err(format!(
            "demo dimensions {dims:?} must each be 1 … {MAX_SIZE}"
        ));
    }
    Ok(())
}

/// A table transfer function on data volume 0 for the demo data, as the benches and tests
/// use it: bytes below `clear_below` transparent black, byte `v` from there on the straight
/// colour `(v, 255 − v, blue)` (green to red) with alpha `v / alpha_div`.
///
/// Panics when `alpha_div` is 0.
pub fn ramp_table(clear_below: u8, blue: u8, alpha_div: u8) -> crate::tfun::Table {
    let mut t = crate::tfun::Table::new(0);
    for (v, e) in t.entries.iter_mut().enumerate() {
        let x = v as u8;
        *e = if x < clear_below {
            crate::color::Rgba8::CLEAR
        } else {
            crate::color::Rgba8::new(x, 255 - x, blue, x / alpha_div)
        };
    }
    t
}

/// Fills `buf` (length `n·ny·nz`) with the field on x-planes `i0 .. i0 + n`, in parallel
/// over planes. Deterministic: each voxel is computed alone.
///
/// # Panics
/// If `buf` has the wrong length (a programming error).
pub fn fill_planes(spec: &DemoSpec, i0: usize, n: usize, buf: &mut [f32]) {
    let [_, ny, nz] = spec.dims;
    let plane = ny * nz;
    assert_eq!(buf.len(), n * plane, "fill_planes: buffer length");
    buf.par_chunks_mut(plane)
        .enumerate()
        .for_each(|(di, out)| fill_plane_serial(spec, i0 + di, out));
}

/// The whole float32 field (`nx·ny·nz` values, x slowest). Needs 4 bytes per voxel; for
/// big volumes prefer [`volume`] (1 byte per voxel) or [`write()`] (bounded memory).
pub fn field(spec: &DemoSpec) -> Result<Vec<f32>, String> {
    check(spec)?;
    let [nx, ny, nz] = spec.dims;
    let mut v = vec![0f32; nx * ny * nz];
    fill_planes(spec, 0, nx, &mut v);
    Ok(v)
}

/// The field as a [`DataVolume`] over `bbox`, with exactly the bytes loading a file from
/// [`write()`] gives (float rule with [`VALID_RANGE`]). Generated straight to bytes, one
/// x-plane of floats per thread at a time.
pub fn volume(spec: &DemoSpec, bbox: BBox) -> Result<DataVolume, String> {
    check(spec)?;
    let [_, ny, nz] = spec.dims;
    let plane = ny * nz;
    let total: usize = spec.dims.iter().product();
    let mut bytes = vec![0u8; total];
    let (lo, hi) = (VALID_RANGE.min as f32, VALID_RANGE.max as f32);
    bytes.par_chunks_mut(plane).enumerate().for_each_init(
        || vec![0f32; plane],
        |tmp, (i, out)| {
            fill_plane_serial(spec, i, tmp);
            for (o, &v) in out.iter_mut().zip(tmp.iter()) {
                *o = f32_to_byte(v, lo, hi);
            }
        },
    );
    DataVolume::from_bytes(name(spec), spec.dims, bbox, bytes).map_err(|e| e.to_string())
}

fn fill_plane_serial(spec: &DemoSpec, i: usize, out: &mut [f32]) {
    let [nx, ny, nz] = spec.dims;
    let st = structures(spec.kind, spec.frame);
    let c = |i: usize, n: usize| 2.0 * (i as f32 + 0.5) / n as f32 - 1.0;
    let x = c(i, nx);
    for j in 0..ny {
        let y = c(j, ny);
        for k in 0..nz {
            out[j * nz + k] = st.iter().map(|s| s.value(Vec3::new(x, y, c(k, nz)))).sum();
        }
    }
}

fn name(spec: &DemoSpec) -> String {
    let kind = match spec.kind {
        Kind::Tubes => "tubes",
        Kind::Rings => "rings",
        Kind::Mixed => "mixed",
    };
    format!(
        "demo-{kind}-{}x{}x{}-{}",
        spec.dims[0], spec.dims[1], spec.dims[2], spec.frame
    )
}

/// The strings stored with demo files.
pub fn strings() -> DataStrings {
    DataStrings {
        label: "vorticity magnitude".into(),
        units: "1/s".into(),
        format: "e16.7".into(),
        coordsys: "cartesian".into(),
    }
}

/// Writes the field as float32 to `path` (HDF4 via DFSD; HDF5 for `.h5`/`.hdf5`) with the
/// range [`VALID_RANGE`], in slabs of x-planes (bounded memory), atomically.
pub fn write(spec: &DemoSpec, path: &Path) -> Result<(), LoadError> {
    check(spec).map_err(|detail| LoadError::WriteFailed {
        path: path.to_path_buf(),
        op: "generating demo data".into(),
        detail,
    })?;
    write_volume::<f32>(
        path,
        spec.dims,
        &strings(),
        Some(VALID_RANGE),
        &mut |i0, n, buf| {
            fill_planes(spec, i0, n, buf);
            Ok(())
        },
    )
}

/// The file name of frame `frame` of a series written to `out`: `out` itself for a single
/// frame, else the stem with `_NNN` (at least three digits) before the extension.
pub fn frame_path(out: &Path, frame: usize, frames: usize) -> PathBuf {
    if frames <= 1 {
        return out.to_path_buf();
    }
    let digits = (frames - 1).to_string().len().max(3);
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match out.extension() {
        Some(e) => format!("{stem}_{frame:0digits$}.{}", e.to_string_lossy()),
        None => format!("{stem}_{frame:0digits$}"),
    };
    out.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_is_nonnegative_and_peaks_near_one() {
        for kind in [Kind::Tubes, Kind::Rings, Kind::Mixed] {
            let f = field(&DemoSpec::cube(24, kind)).unwrap();
            let max = f.iter().cloned().fold(0.0f32, f32::max);
            assert!(f.iter().all(|&v| v >= 0.0 && v.is_finite()));
            assert!(max > 0.5 && max < 2.0, "{kind:?}: max {max}");
            let nonzero = f.iter().filter(|&&v| v > 0.01).count();
            assert!(
                nonzero > f.len() / 50 && nonzero < f.len() / 2,
                "{kind:?}: {nonzero}"
            );
        }
    }

    #[test]
    fn volume_bytes_follow_the_float_rule() {
        let spec = DemoSpec {
            dims: [9, 7, 5],
            kind: Kind::Mixed,
            frame: 2,
        };
        let f = field(&spec).unwrap();
        let v = volume(&spec, BBox::UNIT).unwrap();
        let want: Vec<u8> = f.iter().map(|&x| f32_to_byte(x, 0.0, 1.0)).collect();
        assert_eq!(v.data, want);
    }

    #[test]
    fn frames_differ_and_paths_are_numbered() {
        let a = field(&DemoSpec {
            dims: [16; 3],
            kind: Kind::Rings,
            frame: 0,
        })
        .unwrap();
        let b = field(&DemoSpec {
            dims: [16; 3],
            kind: Kind::Rings,
            frame: 1,
        })
        .unwrap();
        assert_ne!(a, b);
        assert_eq!(
            frame_path(Path::new("d/v.hdf"), 3, 10),
            PathBuf::from("d/v_003.hdf")
        );
        assert_eq!(frame_path(Path::new("v.h5"), 0, 1), PathBuf::from("v.h5"));
        assert!(field(&DemoSpec::cube(0, Kind::Tubes)).is_err());
        assert!(field(&DemoSpec::cube(MAX_SIZE + 1, Kind::Tubes)).is_err());
    }
}
