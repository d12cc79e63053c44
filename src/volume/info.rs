//! What a loader learned about a file besides the bytes: source type, dimensions, range
//! and the informational strings (semantics §3.1).

use super::convert::{SourceType, ValueRange};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The container format a volume came from.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FileFormat {
    /// HDF4 Scientific Dataset (or netCDF classic, which the SD interface also reads).
    Hdf4,
    /// HDF5.
    Hdf5,
    /// Raw numbers without a header.
    Raw,
}

/// Metadata of a loaded volume.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VolumeInfo {
    /// The file read.
    pub path: PathBuf,
    /// Its container format.
    pub format: FileFormat,
    /// The dataset used: the SDS name (HDF4), the absolute object path (HDF5), empty for
    /// raw files.
    pub dataset: String,
    /// The number type stored in the file.
    pub source_type: SourceType,
    /// `(nx, ny, nz)`: file dimension 0 → x (slowest), 2 → z (fastest).
    pub dims: [usize; 3],
    /// The range stored in the file (`valid_range`, or `valid_min`/`valid_max`, which is
    /// how the DFSD max/min tag appears), if any, in source units.
    pub stored_range: Option<ValueRange>,
    /// The range the conversion used: the stored one, or else the data's own finite
    /// minimum and maximum (`(0, 0)` when no value is finite).
    pub range: ValueRange,
    /// The data label (`long_name`), if present and non-empty.
    pub label: Option<String>,
    /// The units string, if present and non-empty.
    pub units: Option<String>,
    /// The Fortran-style format string (e.g. `e16.7`), if present and non-empty.
    pub format_string: Option<String>,
    /// The coordinate-system string (e.g. `cartesian`), if present and non-empty.
    pub coordsys: Option<String>,
    /// How many other volumes (3-D numeric datasets) the file holds beside the one read
    /// when the dataset was not named: the original reads only the first and says
    /// nothing of the rest (semantics §3.6), so callers should tell the user.
    pub other_datasets: usize,
}

impl VolumeInfo {
    /// Whether the range was read from the file (rather than computed from the data).
    pub fn range_is_stored(&self) -> bool {
        self.stored_range.is_some()
    }
}

/// Turns an empty or missing string into `None`.
pub(crate) fn nonempty(s: Option<String>) -> Option<String> {
    s.map(|s| s.trim_end_matches('\0').to_string())
        .filter(|s| !s.is_empty())
}
