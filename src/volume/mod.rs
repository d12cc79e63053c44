//! Data volumes: 3-D grids of bytes, one byte per voxel, and their loaders.
//!
//! A [`DataVolume`] is what the renderer consumes: every source type is converted to bytes
//! by the rule of semantics §3.2 when it is read. Loaders live beside it: `hdf4` (the SD
//! interface of the reference HDF4 library), `hdf5` (libhdf5 through `hdf5-metno`) and
//! `raw`.
//!
//! The entry point is [`load`]: it detects the format by content (HDF4 magic
//! `0E 03 13 01`, or netCDF classic; HDF5 signature `\x89HDF\r\n\x1a\n`), accepts a
//! `file.h5:/group/dataset` suffix naming the dataset, and returns the volume with its
//! [`VolumeInfo`].

mod brick;
pub mod cli;
pub mod convert;
pub mod error;
pub mod hdf4;
pub mod hdf5;
pub mod info;
mod planes;
pub mod raw;
pub mod write;

pub use brick::{max_gradient_over, read_brick, read_info};
pub use convert::{SourceType, ValueRange};
pub use error::LoadError;
pub use info::{FileFormat, VolumeInfo};

use crate::grid::{BBox, Grid};
use crate::partition::Brick;
use glam::Vec3;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Splits `file.h5:/group/dataset` into the file and the dataset path. The whole string is
/// the file when it exists as given, or when it holds no `:/` whose prefix exists.
pub fn split_dataset(spec: &Path) -> (PathBuf, Option<String>) {
    if spec.exists() {
        return (spec.to_path_buf(), None);
    }
    let s = spec.to_string_lossy();
    let mut from = s.len();
    while let Some(pos) = s[..from].rfind(":/") {
        let file = Path::new(&s[..pos]);
        if file.is_file() {
            return (file.to_path_buf(), Some(s[pos + 1..].to_string()));
        }
        from = pos;
    }
    (spec.to_path_buf(), None)
}

/// Reads a volume file's bytes (x slowest, z fastest, one byte per voxel by the §3.2 rule)
/// and metadata, detecting HDF4 / HDF5 by content. `spec` may carry a `:/dataset` suffix.
/// Does not compute `G_max` (see [`load`]).
pub fn read_bytes(spec: &Path) -> Result<(Vec<u8>, VolumeInfo), LoadError> {
    read_spec(spec, planes::Want::Whole)
}

/// [`read_bytes`], reading what `want` asks of the volume.
fn read_spec(spec: &Path, want: planes::Want<'_>) -> Result<(Vec<u8>, VolumeInfo), LoadError> {
    let text = spec.to_string_lossy();
    if text.ends_with('/') || text.is_empty() {
        return Err(LoadError::NotADataFile {
            name: text.into_owned(),
        });
    }
    let (path, dataset) = split_dataset(spec);
    let meta = std::fs::metadata(&path).map_err(|e| LoadError::io(&path, e))?;
    if meta.is_dir() {
        return Err(LoadError::NotADataFile {
            name: path.to_string_lossy().into_owned(),
        });
    }
    let mut head = [0u8; 8];
    {
        use std::io::Read;
        let mut f = std::fs::File::open(&path).map_err(|e| LoadError::io(&path, e))?;
        let mut got = 0;
        while got < head.len() {
            match f.read(&mut head[got..]) {
                Ok(0) => break,
                Ok(n) => got += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(LoadError::io(&path, e)),
            }
        }
    }
    if hdf4::is_hdf4_signature(&head) {
        hdf4::read_with(
            &path,
            dataset.as_deref().map(|d| d.trim_start_matches('/')),
            want,
        )
    } else if hdf5::has_signature(&path)? {
        hdf5::read_with(&path, dataset.as_deref(), want)
    } else {
        Err(LoadError::NotHdf { path })
    }
}

/// Loads a volume file into a [`DataVolume`] over the box [`BBox::UNIT`] (what every
/// scripted load uses first, semantics §3.4). The volume's name is the file's basename.
pub fn load(spec: &Path) -> Result<(DataVolume, VolumeInfo), LoadError> {
    load_with_bbox(spec, BBox::UNIT)
}

/// Loads a volume file into a [`DataVolume`] over `bbox` (world units).
pub fn load_with_bbox(spec: &Path, bbox: BBox) -> Result<(DataVolume, VolumeInfo), LoadError> {
    let (bytes, info) = read_bytes(spec)?;
    let vol = volume_from(&info, bytes, bbox)?;
    Ok((vol, info))
}

/// Loads a raw file (see [`raw`]) into a [`DataVolume`] over `bbox`.
pub fn load_raw(
    path: &Path,
    spec: &raw::RawSpec,
    bbox: BBox,
) -> Result<(DataVolume, VolumeInfo), LoadError> {
    let (bytes, info) = raw::read(path, spec)?;
    let vol = volume_from(&info, bytes, bbox)?;
    Ok((vol, info))
}

fn volume_from(info: &VolumeInfo, bytes: Vec<u8>, bbox: BBox) -> Result<DataVolume, LoadError> {
    let name = info
        .path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    DataVolume::from_bytes(name, info.dims, bbox, bytes)
        .map(|v| v.with_range(byte_range(info)))
        .map_err(|source| LoadError::Shape {
            path: info.path.clone(),
            source,
        })
}

/// The decoding of a volume's bytes to source values ([`DataVolume::value_of`]), taken
/// apart so that a loop over many bytes computes it once: `value(b) = min(lo + (b + half)·w, hi)`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ByteDecode {
    lo: f32,
    w: f32,
    half: f32,
    hi: f32,
}

impl ByteDecode {
    /// The decoding of `vol`'s bytes.
    pub fn of(vol: &DataVolume) -> Self {
        match vol.range {
            Some(r) => {
                let r = r.ordered();
                let (lo, hi) = (r.min as f32, r.max as f32);
                ByteDecode {
                    lo,
                    w: (hi - lo) / 255.0,
                    half: 0.5,
                    hi,
                }
            }
            None => ByteDecode {
                lo: 0.0,
                w: 1.0,
                half: 0.0,
                hi: 255.0,
            },
        }
    }

    /// The value byte `b` stands for.
    #[inline]
    pub fn value(&self, b: u8) -> f32 {
        (self.lo + (b as f32 + self.half) * self.w).min(self.hi)
    }

    /// The largest absolute value any byte stands for.
    pub fn max_abs(&self) -> f32 {
        self.value(0).abs().max(self.value(255).abs())
    }

    /// The width of the range the bytes span (`value(255) − value(0)`, at least the
    /// width of one bin).
    pub fn span(&self) -> f32 {
        (self.hi - self.lo).max(self.w)
    }
}

/// Gradient of `fval = byte/255` at voxel `(i, j, k)` of `grid` (indices and spacing of
/// that grid), reading bytes with `get(i, j, k)` in the same indices; the finite
/// differences of [`DataVolume::gradient`] (which is this over the volume's own bytes).
pub(crate) fn gradient_in(
    grid: &Grid,
    i: usize,
    j: usize,
    k: usize,
    get: impl Fn(usize, usize, usize) -> u8,
) -> Vec3 {
    let d = grid.spacing();
    let [nx, ny, nz] = grid.dims;
    let f = |a: usize, b: usize, c: usize| get(a, b, c) as f32 / 255.0;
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
    /// What the bytes stand for in the source file's units ([`byte_range`]): byte `b`
    /// covers the values `[min + b·w, min + (b + 1)·w)`, `w = (max − min)/255` (byte 255:
    /// `max`). `None` (volumes made from bytes in memory, uint8 files): each byte is its
    /// own value `0 … 255`. The vector transfer functions recover signed physical
    /// components from it ([`DataVolume::value_of`]).
    #[serde(default)]
    pub range: Option<ValueRange>,
}

/// The range the bytes of a file described by `info` stand for (see
/// [`DataVolume::range`]): the conversion range (ordered) for float and rescaled integer
/// types; `0 … 65280` for uint16 (the byte is the high byte, so byte `b` covers
/// `256·b … 256·b + 255`); `None` for uint8 (copied bytes).
pub fn byte_range(info: &VolumeInfo) -> Option<ValueRange> {
    match info.source_type {
        SourceType::U8 => None,
        SourceType::U16 => Some(ValueRange::new(0.0, 65280.0)),
        _ => Some(info.range.ordered()),
    }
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
    /// A part asked for does not lie inside the volume.
    #[error("voxels {part:?} at {origin:?} do not lie inside a volume of {dims:?}")]
    Outside {
        /// The volume's dimensions.
        dims: [usize; 3],
        /// The part's first voxel.
        origin: [usize; 3],
        /// The part's dimensions.
        part: [usize; 3],
    },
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
            return Err(VolumeShapeError::WrongLength {
                dims,
                want,
                got: data.len(),
            });
        }
        let mut v = DataVolume {
            name: name.into(),
            grid: Grid::new(dims, bbox),
            data,
            max_gradient: 0.0,
            range: None,
        };
        v.max_gradient = v.compute_max_gradient();
        Ok(v)
    }

    /// This volume with [`DataVolume::range`] set to `range` (what a loader does with
    /// [`byte_range`] of the file).
    pub fn with_range(mut self, range: Option<ValueRange>) -> Self {
        self.range = range;
        self
    }

    /// The value, in source units, that byte `b` stands for: the middle of its bin,
    /// `min + (b + ½)·w` capped at `max` (so a symmetric range's middle byte gives 0 to
    /// within `w/2`), or `b` itself when the volume has no range. The error against the
    /// file's value is at most `w/2` (`w` for byte 255).
    #[inline]
    pub fn value_of(&self, b: u8) -> f32 {
        ByteDecode::of(self).value(b)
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
        gradient_in(&self.grid, i, j, k, |a, b, c| self.get(a, b, c))
    }

    /// The voxels of `part` (a brick in this volume's own index space) as a volume of
    /// their own, on the sub-box of this volume's world box they fill (same voxel
    /// spacing; see [`Brick::bbox`]). `G_max` is kept from this volume, so that a
    /// GradTable scales a piece of a split volume exactly as it scales the whole.
    ///
    /// Errors when `part` is empty or does not lie inside this volume.
    pub fn crop(&self, part: &Brick) -> Result<DataVolume, VolumeShapeError> {
        if part.dims.contains(&0) {
            return Err(VolumeShapeError::Empty(part.dims));
        }
        if !Brick::whole(self.dims()).contains(part) {
            return Err(VolumeShapeError::Outside {
                dims: self.dims(),
                origin: part.origin,
                part: part.dims,
            });
        }
        let [px, py, pz] = part.dims;
        let [ox, oy, oz] = part.origin;
        let mut data = Vec::with_capacity(part.len());
        for i in ox..ox + px {
            for j in oy..oy + py {
                data.extend_from_slice(&self.row(i, j)[oz..oz + pz]);
            }
        }
        Ok(DataVolume {
            name: self.name.clone(),
            grid: part.grid(&self.grid),
            data,
            max_gradient: self.max_gradient,
            range: self.range,
        })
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
    fn crop_keeps_spacing_and_g_max() {
        let dims = [5, 6, 7];
        let data: Vec<u8> = (0..210).map(|x| (x * 7 % 251) as u8).collect();
        let v = DataVolume::from_bytes("v", dims, BBox::UNIT, data).unwrap();
        let part = Brick {
            origin: [1, 2, 3],
            dims: [3, 4, 4],
        };
        let c = v.crop(&part).unwrap();
        assert_eq!(c.dims(), [3, 4, 4]);
        assert_eq!(c.get(0, 0, 0), v.get(1, 2, 3));
        assert_eq!(c.get(2, 3, 3), v.get(3, 5, 6));
        assert_eq!(c.max_gradient, v.max_gradient);
        assert!((c.grid.spacing() - v.grid.spacing()).abs().max_element() < 1e-6);
        assert_eq!(c.grid.bbox.max.z, v.grid.bbox.max.z);
        let outside = Brick {
            origin: [3, 0, 0],
            dims: [3, 1, 1],
        };
        assert!(v.crop(&outside).is_err());
    }

    #[test]
    fn wrong_length_is_an_error() {
        assert!(DataVolume::from_bytes("x", [2, 2, 2], BBox::UNIT, vec![0; 7]).is_err());
        assert!(DataVolume::from_bytes("x", [0, 2, 2], BBox::UNIT, vec![]).is_err());
    }
}
