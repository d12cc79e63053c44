//! Raw volumes: headerless arrays of uint8, uint16 or float32 in C order (x slowest, z
//! fastest), with dimensions and byte order given by the caller.
//!
//! Range: the caller's, if given; otherwise computed from the data (finite values only).
//! As with HDF files the range matters only for float32 (uint8 is copied, uint16 takes its
//! high byte, semantics §3.2); for the others it is still computed and reported.
//! The file must hold at least `header + nx·ny·nz·size` bytes; bytes beyond are ignored.

use super::convert::{SourceType, ValueRange};
use super::error::LoadError;
use super::info::{FileFormat, VolumeInfo};
use super::planes::{read_wanted, Want};
use crate::partition::Brick;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

/// The number types a raw file may hold.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum RawType {
    /// Unsigned bytes.
    U8,
    /// Unsigned 16-bit integers.
    U16,
    /// IEEE float32.
    F32,
}

/// Byte order of multi-byte values.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum ByteOrder {
    /// This machine's order.
    #[default]
    Native,
    /// Little-endian.
    Little,
    /// Big-endian.
    Big,
}

/// How to read a raw file.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RawSpec {
    /// `(nx, ny, nz)`.
    pub dims: [usize; 3],
    /// The number type.
    pub ty: RawType,
    /// Byte order of uint16 / float32 values.
    pub order: ByteOrder,
    /// Bytes to skip at the start of the file.
    pub header: u64,
    /// The range to convert with (float32); `None` = computed from the data.
    pub range: Option<ValueRange>,
}

impl RawSpec {
    /// A spec with native byte order, no header and a computed range.
    pub fn new(dims: [usize; 3], ty: RawType) -> Self {
        RawSpec {
            dims,
            ty,
            order: ByteOrder::Native,
            header: 0,
            range: None,
        }
    }
}

fn decode<const N: usize, T>(
    bytes: &[u8],
    out: &mut [T],
    order: ByteOrder,
    f: [fn([u8; N]) -> T; 3],
) {
    let g = match order {
        ByteOrder::Native => f[0],
        ByteOrder::Little => f[1],
        ByteOrder::Big => f[2],
    };
    for (o, c) in out.iter_mut().zip(bytes.chunks_exact(N)) {
        *o = g(c.try_into().expect("chunks_exact gives N bytes"));
    }
}

/// Reads a raw volume. Returns the bytes and the metadata (format [`FileFormat::Raw`]).
pub fn read(path: &Path, spec: &RawSpec) -> Result<(Vec<u8>, VolumeInfo), LoadError> {
    read_with(path, spec, Want::Whole)
}

/// Reads the voxels of `brick` (full-volume indices, x slowest) of a raw volume, seeking
/// to each z-row of it, and converts them exactly as [`read`] converts the whole file: with
/// `range` when given (the whole file's conversion range, e.g. [`VolumeInfo::range`] of an
/// earlier read), else the spec's, else the whole data's (found by a scan of the file,
/// slab by slab). Returns the brick's bytes, x slowest, and the metadata.
///
/// Errors (naming the file) when the brick is empty or not inside `spec.dims`, or the file
/// is shorter than the dimensions need.
pub fn read_brick(
    path: &Path,
    spec: &RawSpec,
    brick: &Brick,
    range: Option<ValueRange>,
) -> Result<(Vec<u8>, VolumeInfo), LoadError> {
    super::error::check_brick(path, spec.dims, brick)?;
    read_with(
        path,
        spec,
        Want::Part {
            brick: Some(brick),
            range,
        },
    )
}

fn read_with(
    path: &Path,
    spec: &RawSpec,
    want: Want<'_>,
) -> Result<(Vec<u8>, VolumeInfo), LoadError> {
    let dims = spec.dims;
    if dims.contains(&0) {
        return Err(LoadError::Shape {
            path: path.to_path_buf(),
            source: super::VolumeShapeError::Empty(dims),
        });
    }
    super::error::check_voxel_count(path, dims)?;
    let (ty, size) = match spec.ty {
        RawType::U8 => (SourceType::U8, 1),
        RawType::U16 => (SourceType::U16, 2),
        RawType::F32 => (SourceType::F32, 4),
    };
    let n = dims.iter().product::<usize>() as u64;
    let mut f = std::fs::File::open(path).map_err(|e| LoadError::io(path, e))?;
    let len = f.metadata().map_err(|e| LoadError::io(path, e))?.len();
    let want_len = spec.header + n * size as u64;
    if len < want_len {
        return Err(LoadError::Short {
            path: path.to_path_buf(),
            want: want_len,
            got: len,
            unit: "bytes",
        });
    }
    let [_, ny, nz] = dims;
    let order = spec.order;
    let mut raw = Vec::new();
    // Reads the box of `e` values at `o` by position (whole planes in one go, else z-row
    // by z-row), so a two-pass conversion can start over.
    let mut boxed =
        |o: [usize; 3], e: [usize; 3], out: &mut dyn FnMut(&[u8])| -> Result<(), LoadError> {
            raw.resize(e[0] * e[1] * e[2] * size, 0);
            let at = |i: usize, j: usize| spec.header + (((i * ny + j) * nz + o[2]) * size) as u64;
            if e[1] == ny && e[2] == nz {
                f.seek(SeekFrom::Start(at(o[0], 0)))
                    .map_err(|err| LoadError::io(path, err))?;
                f.read_exact(&mut raw)
                    .map_err(|err| LoadError::io(path, err))?;
            } else {
                let row = e[2] * size;
                for (r, (i, j)) in (o[0]..o[0] + e[0])
                    .flat_map(|i| (o[1]..o[1] + e[1]).map(move |j| (i, j)))
                    .enumerate()
                {
                    f.seek(SeekFrom::Start(at(i, j)))
                        .map_err(|err| LoadError::io(path, err))?;
                    f.read_exact(&mut raw[r * row..(r + 1) * row])
                        .map_err(|err| LoadError::io(path, err))?;
                }
            }
            out(&raw);
            Ok(())
        };
    let stored = spec.range;
    let (bytes, range) = match spec.ty {
        RawType::U8 => read_wanted::<u8, LoadError>(dims, stored, want, |o, e, b| {
            boxed(o, e, &mut |r| b.copy_from_slice(r))
        })?,
        RawType::U16 => read_wanted::<u16, LoadError>(dims, stored, want, |o, e, b| {
            boxed(o, e, &mut |r| {
                decode(
                    r,
                    b,
                    order,
                    [u16::from_ne_bytes, u16::from_le_bytes, u16::from_be_bytes],
                )
            })
        })?,
        RawType::F32 => read_wanted::<f32, LoadError>(dims, stored, want, |o, e, b| {
            boxed(o, e, &mut |r| {
                decode(
                    r,
                    b,
                    order,
                    [f32::from_ne_bytes, f32::from_le_bytes, f32::from_be_bytes],
                )
            })
        })?,
    };
    Ok((bytes, info(path, ty, spec, range)))
}

fn info(path: &Path, ty: SourceType, spec: &RawSpec, range: ValueRange) -> VolumeInfo {
    VolumeInfo {
        path: path.to_path_buf(),
        format: FileFormat::Raw,
        dataset: String::new(),
        source_type: ty,
        dims: spec.dims,
        stored_range: spec.range,
        range,
        label: None,
        units: None,
        format_string: None,
        coordsys: None,
        other_datasets: 0,
    }
}
