//! HDF5 volumes through the system libhdf5 (crate `hdf5-metno`).
//!
//! Reading takes the dataset named by the caller (`file.h5:/group/dataset`), or else the
//! first 3-D numeric dataset found walking the groups depth-first with members in name
//! order (datasets of other ranks or non-numeric types are skipped, unlike HDF4). The
//! range is the `valid_range` attribute, or `valid_min` and `valid_max`; else computed from
//! the data. Strings come from the attributes `long_name`, `units`, `format`, `coordsys`.
//! Dimension 0 → x (slowest), 2 → z (fastest). Conversion by [`super::convert`].
//!
//! HDF5 file locking is disabled for our opens: libhdf5 opens files without `O_CLOEXEC`,
//! so a child process spawned meanwhile inherits the descriptor and its `flock`, and a
//! later open of the same file in this process then fails with `EAGAIN`. Writers already
//! write to a private temporary file renamed into place when complete, so no reader
//! sees a partial file.

use super::convert::{Sample, SourceType, ValueRange};
use super::error::LoadError;
use super::info::{nonempty, FileFormat, VolumeInfo};
use super::planes::{read_wanted, Want};
use super::write::{DataStrings, Filler, WriteSample};
use hdf5::types::{FloatSize, IntSize, TypeDescriptor, VarLenAscii, VarLenUnicode};
use hdf5::{Dataset, Group};
use ndarray::{s, ArrayView3, Ix3};
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

/// The HDF5 signature.
pub const SIGNATURE: &[u8; 8] = b"\x89HDF\r\n\x1a\n";

/// The dataset name the writer uses.
pub const DATASET_NAME: &str = "data";

/// Whether the file carries the HDF5 signature at offset 0, 512, 1024, 2048, … (a user
/// block may precede the superblock).
pub fn has_signature(path: &Path) -> Result<bool, LoadError> {
    let mut f = std::fs::File::open(path).map_err(|e| LoadError::io(path, e))?;
    let len = f.metadata().map_err(|e| LoadError::io(path, e))?.len();
    let mut off = 0u64;
    while off + 8 <= len {
        let mut b = [0u8; 8];
        f.seek(SeekFrom::Start(off))
            .map_err(|e| LoadError::io(path, e))?;
        f.read_exact(&mut b).map_err(|e| LoadError::io(path, e))?;
        if &b == SIGNATURE {
            return Ok(true);
        }
        off = if off == 0 { 512 } else { off * 2 };
    }
    Ok(false)
}

fn source_type(d: &TypeDescriptor) -> Option<SourceType> {
    Some(match d {
        TypeDescriptor::Integer(IntSize::U1) => SourceType::I8,
        TypeDescriptor::Integer(IntSize::U2) => SourceType::I16,
        TypeDescriptor::Integer(IntSize::U4) => SourceType::I32,
        TypeDescriptor::Integer(IntSize::U8) => SourceType::I64,
        TypeDescriptor::Unsigned(IntSize::U1) => SourceType::U8,
        TypeDescriptor::Unsigned(IntSize::U2) => SourceType::U16,
        TypeDescriptor::Unsigned(IntSize::U4) => SourceType::U32,
        TypeDescriptor::Unsigned(IntSize::U8) => SourceType::U64,
        TypeDescriptor::Float(FloatSize::U4) => SourceType::F32,
        TypeDescriptor::Float(FloatSize::U8) => SourceType::F64,
        _ => return None,
    })
}

fn dataset_type(ds: &Dataset) -> Option<SourceType> {
    ds.dtype()
        .ok()?
        .to_descriptor()
        .ok()
        .as_ref()
        .and_then(source_type)
}

/// Depth-first, name-ordered search for the first 3-D numeric dataset.
/// The 3-D numeric datasets under `g`, in name order, depth first; stops once `out`
/// holds `cap` of them.
fn find_volumes(g: &Group, depth: usize, cap: usize, out: &mut Vec<Dataset>) {
    if depth > 32 || out.len() >= cap {
        return;
    }
    let Ok(mut names) = g.member_names() else {
        return;
    };
    names.sort();
    for n in names {
        if out.len() >= cap {
            return;
        }
        if let Ok(ds) = g.dataset(&n) {
            if ds.ndim() == 3 && dataset_type(&ds).is_some() {
                out.push(ds);
            }
        } else if let Ok(sub) = g.group(&n) {
            find_volumes(&sub, depth + 1, cap, out);
        }
    }
}

/// The most datasets counted when telling how many others a file holds.
const COUNT_CAP: usize = 10_000;

fn attr_f64(ds: &Dataset, name: &str) -> Option<Vec<f64>> {
    ds.attr(name).ok()?.read_raw::<f64>().ok()
}

fn attr_string(ds: &Dataset, name: &str) -> Option<String> {
    let a = ds.attr(name).ok()?;
    if let Ok(v) = a.read_raw::<VarLenUnicode>() {
        return v.first().map(|s| s.as_str().to_string());
    }
    if let Ok(v) = a.read_raw::<VarLenAscii>() {
        return v.first().map(|s| s.as_str().to_string());
    }
    if let Ok(v) = a.read_raw::<hdf5::types::FixedAscii<1024>>() {
        return v.first().map(|s| s.as_str().to_string());
    }
    if let Ok(v) = a.read_raw::<u8>() {
        return Some(String::from_utf8_lossy(&v).into_owned());
    }
    None
}

/// The stored range of a dataset: `valid_range`, else `valid_min` with `valid_max`.
fn stored_range(ds: &Dataset) -> Option<ValueRange> {
    if let Some(v) = attr_f64(ds, "valid_range") {
        if v.len() == 2 {
            return Some(ValueRange::new(v[0], v[1]));
        }
    }
    let lo = attr_f64(ds, "valid_min")?;
    let hi = attr_f64(ds, "valid_max")?;
    Some(ValueRange::new(*lo.first()?, *hi.first()?))
}

/// Reads the volume of an HDF5 file: the dataset at `dataset` (an object path such as
/// `/group/data`), or the first 3-D numeric one. Returns the bytes and the metadata.
pub fn read(path: &Path, dataset: Option<&str>) -> Result<(Vec<u8>, VolumeInfo), LoadError> {
    read_with(path, dataset, Want::Whole)
}

/// Reads what `want` asks of the volume [`read`] would read: all of it, or one brick (a
/// hyperslab selection, slab by slab of x-planes), or only the metadata and range.
pub(crate) fn read_with(
    path: &Path,
    dataset: Option<&str>,
    want: Want<'_>,
) -> Result<(Vec<u8>, VolumeInfo), LoadError> {
    if !has_signature(path)? {
        return Err(LoadError::NotHdf {
            path: path.to_path_buf(),
        });
    }
    let file = hdf5::File::with_options()
        .with_fapl(|p| p.file_locking(false))
        .open(path)
        .map_err(|e| LoadError::Truncated {
            path: path.to_path_buf(),
            detail: format!("libhdf5 cannot open it ({e})"),
        })?;
    let mut others = 0;
    let ds = match dataset {
        Some(name) => {
            let ds = file.dataset(name).map_err(|_| LoadError::NoVolume {
                path: path.to_path_buf(),
                detail: format!("no dataset at {name:?}"),
            })?;
            if ds.ndim() != 3 {
                return Err(LoadError::NoVolume {
                    path: path.to_path_buf(),
                    detail: format!(
                        "dataset {name:?} has rank {} (shape {:?})",
                        ds.ndim(),
                        ds.shape()
                    ),
                });
            }
            ds
        }
        None => {
            let mut found = Vec::new();
            find_volumes(&file, 0, COUNT_CAP, &mut found);
            others = found.len().saturating_sub(1);
            found
                .into_iter()
                .next()
                .ok_or_else(|| LoadError::NoVolume {
                    path: path.to_path_buf(),
                    detail: "the file holds no 3-D numeric dataset".into(),
                })?
        }
    };
    let name = ds.name();
    let ty = dataset_type(&ds).ok_or_else(|| LoadError::UnsupportedType {
        path: path.to_path_buf(),
        dataset: name.clone(),
        ty: ds
            .dtype()
            .and_then(|t| t.to_descriptor())
            .map(|d| d.to_string())
            .unwrap_or_else(|e| e.to_string()),
    })?;
    let sh = ds.shape();
    let dims = [sh[0], sh[1], sh[2]];
    if dims.contains(&0) {
        return Err(LoadError::Shape {
            path: path.to_path_buf(),
            source: super::VolumeShapeError::Empty(dims),
        });
    }
    super::error::check_voxel_count(path, dims)?;
    if let Want::Part { brick: Some(b), .. } = want {
        super::error::check_brick(path, dims, b)?;
    }
    let stored = stored_range(&ds);
    let (bytes, range) = match ty {
        SourceType::F32 => read_typed::<f32>(path, &ds, dims, stored, want)?,
        SourceType::F64 => read_typed::<f64>(path, &ds, dims, stored, want)?,
        SourceType::I8 => read_typed::<i8>(path, &ds, dims, stored, want)?,
        SourceType::U8 => read_typed::<u8>(path, &ds, dims, stored, want)?,
        SourceType::I16 => read_typed::<i16>(path, &ds, dims, stored, want)?,
        SourceType::U16 => read_typed::<u16>(path, &ds, dims, stored, want)?,
        SourceType::I32 => read_typed::<i32>(path, &ds, dims, stored, want)?,
        SourceType::U32 => read_typed::<u32>(path, &ds, dims, stored, want)?,
        SourceType::I64 => read_typed::<i64>(path, &ds, dims, stored, want)?,
        SourceType::U64 => read_typed::<u64>(path, &ds, dims, stored, want)?,
    };
    Ok((
        bytes,
        VolumeInfo {
            path: path.to_path_buf(),
            format: FileFormat::Hdf5,
            dataset: name,
            source_type: ty,
            dims,
            stored_range: stored,
            range,
            label: nonempty(attr_string(&ds, "long_name")),
            units: nonempty(attr_string(&ds, "units")),
            format_string: nonempty(attr_string(&ds, "format")),
            coordsys: nonempty(attr_string(&ds, "coordsys")),
            other_datasets: others,
        },
    ))
}

fn read_typed<T: Sample + hdf5::H5Type>(
    path: &Path,
    ds: &Dataset,
    dims: [usize; 3],
    stored: Option<ValueRange>,
    want: Want<'_>,
) -> Result<(Vec<u8>, ValueRange), LoadError> {
    read_wanted::<T, LoadError>(dims, stored, want, |o, e, buf| {
        let a = ds
            .read_slice::<T, _, Ix3>(s![o[0]..o[0] + e[0], o[1]..o[1] + e[1], o[2]..o[2] + e[2]])
            .map_err(|err| LoadError::Truncated {
                path: path.to_path_buf(),
                detail: if e[1..] == dims[1..] {
                    format!(
                        "reading x-planes {}..{} of {} failed ({err})",
                        o[0],
                        o[0] + e[0],
                        ds.name()
                    )
                } else {
                    format!(
                        "reading voxels {e:?} at {o:?} of {} failed ({err})",
                        ds.name()
                    )
                },
            })?;
        match a.as_slice() {
            Some(v) => buf.copy_from_slice(v),
            None => buf.iter_mut().zip(a.iter()).for_each(|(o, v)| *o = *v),
        }
        Ok(())
    })
}

/// Writes a new HDF5 file at `path` holding the dataset [`DATASET_NAME`] of `dims`
/// values, filled by slabs of x-planes, with `valid_min`/`valid_max` attributes (in the
/// data's type) if `range` is given and the non-empty strings as `long_name`, `units`,
/// `format`, `coordsys`.
pub fn write_dataset<T: WriteSample>(
    path: &Path,
    dims: [usize; 3],
    strings: &DataStrings,
    range: Option<ValueRange>,
    fill: &mut Filler<'_, T>,
) -> Result<(), LoadError> {
    if dims.contains(&0) {
        return Err(LoadError::Shape {
            path: path.to_path_buf(),
            source: super::VolumeShapeError::Empty(dims),
        });
    }
    let h5 = |op: &'static str| {
        move |e: hdf5::Error| LoadError::WriteFailed {
            path: path.to_path_buf(),
            op: op.into(),
            detail: e.to_string(),
        }
    };
    let file = hdf5::File::with_options()
        .with_fapl(|p| p.file_locking(false))
        .create(path)
        .map_err(h5("creating the file"))?;
    let ds = file
        .new_dataset::<T>()
        .shape(dims)
        .create(DATASET_NAME)
        .map_err(h5("creating the dataset"))?;
    if let Some(r) = range {
        for (n, v) in [("valid_min", r.min), ("valid_max", r.max)] {
            ds.new_attr::<T>()
                .create(n)
                .and_then(|a| a.write_scalar(&T::from_f64(v)))
                .map_err(h5("writing the range"))?;
        }
    }
    for (n, v) in [
        ("long_name", &strings.label),
        ("units", &strings.units),
        ("format", &strings.format),
        ("coordsys", &strings.coordsys),
    ] {
        if v.is_empty() {
            continue;
        }
        let s: VarLenUnicode = v.parse().map_err(|e| LoadError::WriteFailed {
            path: path.to_path_buf(),
            op: "writing a string attribute".into(),
            detail: format!("{e}"),
        })?;
        ds.new_attr::<VarLenUnicode>()
            .create(n)
            .and_then(|a| a.write_scalar(&s))
            .map_err(h5("writing a string attribute"))?;
    }
    let [nx, ny, nz] = dims;
    let plane = ny * nz;
    let per = (super::planes::SLAB_BYTES / (plane * std::mem::size_of::<T>()).max(1)).clamp(1, nx);
    let mut buf = vec![T::from_f64(0.0); per * plane];
    let mut i0 = 0;
    while i0 < nx {
        let n = per.min(nx - i0);
        let b = &mut buf[..n * plane];
        fill(i0, n, b)?;
        let view = ArrayView3::from_shape((n, ny, nz), &*b).expect("slab shape matches its buffer");
        ds.write_slice(view, s![i0..i0 + n, .., ..])
            .map_err(h5("writing the data"))?;
        i0 += n;
    }
    file.close().map_err(h5("closing the file"))?;
    Ok(())
}
