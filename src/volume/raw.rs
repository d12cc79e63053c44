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
use super::planes::read_converted;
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
    let want = spec.header + n * size as u64;
    if len < want {
        return Err(LoadError::Short {
            path: path.to_path_buf(),
            want,
            got: len,
            unit: "bytes",
        });
    }
    let plane = dims[1] * dims[2];
    let order = spec.order;
    let mut raw = Vec::new();
    // Reads planes i0..i0+k by position, so a two-pass conversion can start over.
    let mut slab = |i0: usize, k: usize, out: &mut dyn FnMut(&[u8])| -> Result<(), LoadError> {
        raw.resize(k * plane * size, 0);
        f.seek(SeekFrom::Start(spec.header + (i0 * plane * size) as u64))
            .map_err(|e| LoadError::io(path, e))?;
        f.read_exact(&mut raw).map_err(|e| LoadError::io(path, e))?;
        out(&raw);
        Ok(())
    };
    let (bytes, range) = match spec.ty {
        RawType::U8 => read_converted::<u8, LoadError>(dims, spec.range, |i0, k, b| {
            slab(i0, k, &mut |r| b.copy_from_slice(r))
        })?,
        RawType::U16 => read_converted::<u16, LoadError>(dims, spec.range, |i0, k, b| {
            slab(i0, k, &mut |r| {
                decode(
                    r,
                    b,
                    order,
                    [u16::from_ne_bytes, u16::from_le_bytes, u16::from_be_bytes],
                )
            })
        })?,
        RawType::F32 => read_converted::<f32, LoadError>(dims, spec.range, |i0, k, b| {
            slab(i0, k, &mut |r| {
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
