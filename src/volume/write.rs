//! Writing a volume file: HDF4 (DFSD) by default, HDF5 when the name ends in `.h5` or
//! `.hdf5`. Files appear atomically: the data goes to a temporary file in the same
//! directory, renamed into place only when complete, so a failed write leaves nothing.

use super::convert::{Sample, ValueRange};
use super::error::LoadError;
use std::path::{Path, PathBuf};

/// The informational strings stored with a dataset (empty = not given).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DataStrings {
    /// Data label (`long_name`).
    pub label: String,
    /// Units.
    pub units: String,
    /// Fortran-style print format, e.g. `e16.7`.
    pub format: String,
    /// Coordinate system, e.g. `cartesian`.
    pub coordsys: String,
}

/// Fills a buffer with x-planes `first .. first + count` (z fastest):
/// `fill(first, count, buffer)`.
pub type Filler<'a, T> = dyn FnMut(usize, usize, &mut [T]) -> Result<(), LoadError> + 'a;

/// A number type both writers can store.
pub trait WriteSample: Sample + ::hdf5::H5Type {}
impl WriteSample for u8 {}
impl WriteSample for i8 {}
impl WriteSample for u16 {}
impl WriteSample for i16 {}
impl WriteSample for u32 {}
impl WriteSample for i32 {}
impl WriteSample for f32 {}
impl WriteSample for f64 {}

/// Whether `path` names an HDF5 output (extension `h5` or `hdf5`, any case).
pub fn is_hdf5_name(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("h5") || e.eq_ignore_ascii_case("hdf5"))
}

/// Writes a volume of `dims` values of type `T` to `path`, atomically, filled by slabs of
/// x-planes (`fill(first_plane, plane_count, buffer)`, z fastest). HDF4 by default, HDF5
/// for `.h5`/`.hdf5` names. `range` is stored as max/min (HDF4) or `valid_min`/`valid_max`
/// (HDF5).
pub fn write_volume<T: WriteSample>(
    path: &Path,
    dims: [usize; 3],
    strings: &DataStrings,
    range: Option<ValueRange>,
    fill: &mut Filler<'_, T>,
) -> Result<(), LoadError> {
    let tmp = temp_name(path);
    let _ = std::fs::remove_file(&tmp);
    let r = if is_hdf5_name(path) {
        super::hdf5::write_dataset(&tmp, dims, strings, range, fill)
    } else {
        super::hdf4::write_sds(&tmp, dims, strings, range, fill)
    };
    match r {
        Ok(()) => std::fs::rename(&tmp, path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            LoadError::io(path, e)
        }),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(rename_path(e, &tmp, path))
        }
    }
}

/// Writes a whole in-memory array (`values.len()` must be `nx·ny·nz`).
pub fn write_array<T: WriteSample>(
    path: &Path,
    dims: [usize; 3],
    strings: &DataStrings,
    range: Option<ValueRange>,
    values: &[T],
) -> Result<(), LoadError> {
    let want = dims.iter().product::<usize>();
    if values.len() != want {
        return Err(LoadError::Short {
            path: path.to_path_buf(),
            want: want as u64,
            got: values.len() as u64,
            unit: "values",
        });
    }
    let plane = dims[1] * dims[2];
    write_volume(path, dims, strings, range, &mut |i0, n, buf| {
        buf.copy_from_slice(&values[i0 * plane..(i0 + n) * plane]);
        Ok(())
    })
}

/// `dir/.name.PID.tmp` beside `path`.
fn temp_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "volume".into());
    let tmp = format!(".{name}.{}.tmp", std::process::id());
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.join(tmp),
        _ => PathBuf::from(tmp),
    }
}

/// Makes an error about the temporary file name the real output instead.
fn rename_path(e: LoadError, tmp: &Path, path: &Path) -> LoadError {
    let fix = |p: PathBuf| if p == tmp { path.to_path_buf() } else { p };
    match e {
        LoadError::Unreadable {
            path: p,
            op,
            detail,
        } => LoadError::Unreadable {
            path: fix(p),
            op,
            detail,
        },
        LoadError::Io { path: p, source } => LoadError::Io {
            path: fix(p),
            source,
        },
        LoadError::Shape { path: p, source } => LoadError::Shape {
            path: fix(p),
            source,
        },
        LoadError::CannotWrite { path: p, ty } => LoadError::CannotWrite { path: fix(p), ty },
        LoadError::TooLarge {
            path: p,
            format,
            bytes,
            limit,
        } => LoadError::TooLarge {
            path: fix(p),
            format,
            bytes,
            limit,
        },
        other => other,
    }
}
