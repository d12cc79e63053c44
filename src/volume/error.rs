//! Why a volume file could not be loaded or written. Every variant names the file.

use super::convert::SourceType;
use super::VolumeShapeError;
use std::path::PathBuf;

/// A failure to load (or write) a volume file. The `Display` text always starts with the
/// file's path, then the reason.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file does not exist.
    #[error("{}: no such file", path.display())]
    Missing {
        /// The file asked for.
        path: PathBuf,
    },
    /// A name ending in `/` or naming a directory (semantics §3.5).
    #[error("{name} not a valid datafile!")]
    NotADataFile {
        /// The name as given.
        name: String,
    },
    /// An operating-system error while opening or reading.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The content is neither HDF4 (nor netCDF) nor HDF5.
    #[error("{}: not an HDF file (neither HDF4 nor HDF5 signature)", path.display())]
    NotHdf {
        /// The file.
        path: PathBuf,
    },
    /// The file has a valid signature but its content ends early or is damaged.
    #[error("{}: truncated or corrupt file: {detail}", path.display())]
    Truncated {
        /// The file.
        path: PathBuf,
        /// What failed.
        detail: String,
    },
    /// The file holds no usable 3-D dataset (HDF4: the first non-coordinate dataset is
    /// not rank 3, or there is none; HDF5: no 3-D numeric dataset, or the named one is
    /// missing or not 3-D).
    #[error("{}: no 3-D dataset: {detail}", path.display())]
    NoVolume {
        /// The file.
        path: PathBuf,
        /// What was found instead.
        detail: String,
    },
    /// The dataset's number type is not one VFleet converts.
    #[error("{}: dataset {dataset:?}: unsupported number type {ty}", path.display())]
    UnsupportedType {
        /// The file.
        path: PathBuf,
        /// The dataset's name.
        dataset: String,
        /// The type, as the library names it.
        ty: String,
    },
    /// The HDF library refused an operation on a readable file.
    #[error("{}: unreadable: {op} failed{}", path.display(), fmt_detail(detail))]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// The library call or step that failed.
        op: String,
        /// The library's message, if any.
        detail: String,
    },
    /// Writing a volume file failed.
    #[error("{}: cannot write: {op} failed{}", path.display(), fmt_detail(detail))]
    WriteFailed {
        /// The file.
        path: PathBuf,
        /// The library call or step that failed.
        op: String,
        /// The library's message, if any.
        detail: String,
    },
    /// A raw file or input stream is shorter than the dimensions need.
    #[error("{}: short input: expected {want} {unit}, got {got}", path.display())]
    Short {
        /// The file (or `<stdin>`).
        path: PathBuf,
        /// How many were needed.
        want: u64,
        /// How many were there.
        got: u64,
        /// `bytes` or `values`.
        unit: &'static str,
    },
    /// The dimensions are unusable (a zero, or too large for the library).
    #[error("{}: {source}", path.display())]
    Shape {
        /// The file.
        path: PathBuf,
        /// The shape error.
        #[source]
        source: VolumeShapeError,
    },
    /// The output would exceed what the format can hold (HDF4 files use 32-bit offsets).
    #[error("{}: {bytes} bytes of data exceed the {format} limit of {limit} bytes{}", path.display(), if *format == "HDF4" { "; write HDF5 (.h5) instead" } else { "" })]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The format's name.
        format: &'static str,
        /// The data size asked for.
        bytes: u64,
        /// The most the format holds.
        limit: u64,
    },
    /// A brick asked of a partial read is empty or does not lie inside the file's volume.
    #[error("{}: voxels {brick_dims:?} at {origin:?} do not lie inside its volume of {dims:?}", path.display())]
    BrickOutside {
        /// The file.
        path: PathBuf,
        /// The brick's first voxel (full-volume indices, x first).
        origin: [usize; 3],
        /// The brick's voxel counts.
        brick_dims: [usize; 3],
        /// The file's volume dimensions `(nx, ny, nz)`.
        dims: [usize; 3],
    },
    /// A writer was asked for a type it cannot store.
    #[error("{}: cannot write number type {ty}", path.display())]
    CannotWrite {
        /// The file.
        path: PathBuf,
        /// The type.
        ty: SourceType,
    },
}

fn fmt_detail(d: &str) -> String {
    if d.is_empty() {
        String::new()
    } else {
        format!(": {d}")
    }
}

impl LoadError {
    /// The file the error is about (for `NotADataFile`, the name as given).
    pub fn path(&self) -> PathBuf {
        match self {
            LoadError::NotADataFile { name } => PathBuf::from(name),
            LoadError::Missing { path }
            | LoadError::Io { path, .. }
            | LoadError::NotHdf { path }
            | LoadError::Truncated { path, .. }
            | LoadError::NoVolume { path, .. }
            | LoadError::UnsupportedType { path, .. }
            | LoadError::Unreadable { path, .. }
            | LoadError::WriteFailed { path, .. }
            | LoadError::Short { path, .. }
            | LoadError::Shape { path, .. }
            | LoadError::TooLarge { path, .. }
            | LoadError::BrickOutside { path, .. }
            | LoadError::CannotWrite { path, .. } => path.clone(),
        }
    }

    /// The same error about another file (for `NotADataFile`, another name).
    pub fn with_path(mut self, new: PathBuf) -> Self {
        match &mut self {
            LoadError::NotADataFile { name } => *name = new.to_string_lossy().into_owned(),
            LoadError::Missing { path }
            | LoadError::Io { path, .. }
            | LoadError::NotHdf { path }
            | LoadError::Truncated { path, .. }
            | LoadError::NoVolume { path, .. }
            | LoadError::UnsupportedType { path, .. }
            | LoadError::Unreadable { path, .. }
            | LoadError::WriteFailed { path, .. }
            | LoadError::Short { path, .. }
            | LoadError::Shape { path, .. }
            | LoadError::TooLarge { path, .. }
            | LoadError::BrickOutside { path, .. }
            | LoadError::CannotWrite { path, .. } => *path = new,
        }
        self
    }

    /// An `Io` error, or `Missing` when the file does not exist.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        let path = path.into();
        if source.kind() == std::io::ErrorKind::NotFound {
            LoadError::Missing { path }
        } else {
            LoadError::Io { path, source }
        }
    }
}

/// The most voxels VFleet loads into one data volume: 2³³ (8 G voxels, 2048³). A file that
/// claims more — a corrupt header, or an unfilled dataset's dimensions — is refused before
/// anything is allocated.
pub const MAX_VOXELS: u64 = 1 << 33;

/// Checks that `dims` multiply to at most [`MAX_VOXELS`] (without overflow).
pub fn check_voxel_count(path: &std::path::Path, dims: [usize; 3]) -> Result<(), LoadError> {
    let n = dims
        .iter()
        .try_fold(1u64, |acc, &d| acc.checked_mul(d as u64))
        .unwrap_or(u64::MAX);
    if n > MAX_VOXELS {
        return Err(LoadError::TooLarge {
            path: path.to_path_buf(),
            format: "VFleet",
            bytes: n,
            limit: MAX_VOXELS,
        });
    }
    Ok(())
}

/// Checks that `brick` is non-empty and lies inside a volume of `dims` voxels.
pub fn check_brick(
    path: &std::path::Path,
    dims: [usize; 3],
    brick: &crate::partition::Brick,
) -> Result<(), LoadError> {
    let inside = (0..3).all(|a| {
        brick.dims[a] > 0
            && brick.origin[a]
                .checked_add(brick.dims[a])
                .is_some_and(|end| end <= dims[a])
    });
    if inside {
        Ok(())
    } else {
        Err(LoadError::BrickOutside {
            path: path.to_path_buf(),
            origin: brick.origin,
            brick_dims: brick.dims,
            dims,
        })
    }
}

#[cfg(test)]
mod voxel_count_tests {
    use super::*;

    #[test]
    fn huge_or_overflowing_dims_are_refused() {
        let p = std::path::Path::new("big.hdf");
        assert!(check_voxel_count(p, [1024, 1024, 1024]).is_ok());
        let e = check_voxel_count(p, [100_000, 100_000, 100_000]).unwrap_err();
        assert!(e.to_string().starts_with("big.hdf: "), "{e}");
        assert!(check_voxel_count(p, [usize::MAX, 2, 2]).is_err());
    }
}
