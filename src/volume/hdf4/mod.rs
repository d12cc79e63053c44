//! HDF4 Scientific Datasets, read through the reference C library's SD interface
//! (semantics §3.1) and written through its DFSD interface (§3.7).
//!
//! Reading takes the **first non-coordinate dataset** in index order; it must have rank 3
//! (a first dataset of another rank is an error, it is not skipped). HDF dimension 0 → x
//! (slowest), 2 → z (fastest), no transposition. The range is the stored one
//! (`SDgetrange`: `valid_range`, or `valid_max`/`valid_min` as the DFSD max/min tag
//! appears), else computed from the data; conversion by [`super::convert`].
//!
//! All library calls are serialised by [`ffi::HDF4_LOCK`].

pub mod ffi;
mod write;

pub use write::{write_sds, HDF4_DATA_LIMIT};

use super::convert::{Sample, SourceType, ValueRange};
use super::error::LoadError;
use super::info::{nonempty, FileFormat, VolumeInfo};
use super::planes::{read_wanted, Want};
use ffi::Int32;
use std::ffi::CString;
use std::os::raw::{c_char, c_void};
use std::path::Path;

/// Whether `head` starts with the HDF4 signature `0E 03 13 01` or the netCDF classic
/// signature `CDF\x01` / `CDF\x02` (which the SD interface also reads).
pub fn is_hdf4_signature(head: &[u8]) -> bool {
    head.starts_with(&[0x0e, 0x03, 0x13, 0x01])
        || head.starts_with(b"CDF\x01")
        || head.starts_with(b"CDF\x02")
}

/// The HDF4 number type `nt` (flags ignored) as a [`SourceType`], if VFleet reads it.
pub fn source_type(nt: Int32) -> Option<SourceType> {
    Some(match nt & !(ffi::DFNT_NATIVE | ffi::DFNT_LITEND) {
        ffi::DFNT_FLOAT32 => SourceType::F32,
        ffi::DFNT_FLOAT64 => SourceType::F64,
        ffi::DFNT_INT8 => SourceType::I8,
        ffi::DFNT_UINT8 => SourceType::U8,
        ffi::DFNT_INT16 => SourceType::I16,
        ffi::DFNT_UINT16 => SourceType::U16,
        ffi::DFNT_INT32 => SourceType::I32,
        ffi::DFNT_UINT32 => SourceType::U32,
        _ => return None,
    })
}

/// The HDF4 number-type code of a [`SourceType`] (none for the 64-bit integers).
pub fn dfnt(ty: SourceType) -> Option<Int32> {
    Some(match ty {
        SourceType::F32 => ffi::DFNT_FLOAT32,
        SourceType::F64 => ffi::DFNT_FLOAT64,
        SourceType::I8 => ffi::DFNT_INT8,
        SourceType::U8 => ffi::DFNT_UINT8,
        SourceType::I16 => ffi::DFNT_INT16,
        SourceType::U16 => ffi::DFNT_UINT16,
        SourceType::I32 => ffi::DFNT_INT32,
        SourceType::U32 => ffi::DFNT_UINT32,
        SourceType::I64 | SourceType::U64 => return None,
    })
}

struct FileGuard(Int32);
impl Drop for FileGuard {
    fn drop(&mut self) {
        // SAFETY: a valid file id from SDstart, closed once; lock held by the caller.
        unsafe { ffi::SDend(self.0) };
    }
}
struct SdsGuard(Int32);
impl Drop for SdsGuard {
    fn drop(&mut self) {
        // SAFETY: a valid SDS id from SDselect, released once; lock held by the caller.
        unsafe { ffi::SDendaccess(self.0) };
    }
}

pub(crate) fn c_path(path: &Path) -> Result<CString, LoadError> {
    use std::os::unix::ffi::OsStrExt;
    CString::new(path.as_os_str().as_bytes()).map_err(|_| {
        LoadError::io(
            path,
            std::io::Error::new(std::io::ErrorKind::InvalidInput, "path contains a NUL byte"),
        )
    })
}

fn cbuf_to_string(b: &[u8]) -> String {
    let end = b.iter().position(|&c| c == 0).unwrap_or(b.len());
    String::from_utf8_lossy(&b[..end]).into_owned()
}

/// Reads the volume of an HDF4 file: the first non-coordinate dataset, or the one called
/// `dataset`. Returns the bytes (x slowest, z fastest) and the file's metadata.
pub fn read(path: &Path, dataset: Option<&str>) -> Result<(Vec<u8>, VolumeInfo), LoadError> {
    read_with(path, dataset, Want::Whole)
}

/// Reads what `want` asks of the volume [`read`] would read: all of it, or one brick
/// (`SDreaddata` with the brick's start and edge, slab by slab of x-planes), or only the
/// metadata and range.
pub(crate) fn read_with(
    path: &Path,
    dataset: Option<&str>,
    want: Want<'_>,
) -> Result<(Vec<u8>, VolumeInfo), LoadError> {
    let mut head = [0u8; 4];
    {
        use std::io::Read;
        let mut f = std::fs::File::open(path).map_err(|e| LoadError::io(path, e))?;
        let n = f.read(&mut head).map_err(|e| LoadError::io(path, e))?;
        if n < 4 || !is_hdf4_signature(&head) {
            return Err(LoadError::NotHdf {
                path: path.to_path_buf(),
            });
        }
    }
    let cpath = c_path(path)?;
    let unreadable = |op: &str| LoadError::Unreadable {
        path: path.to_path_buf(),
        op: op.to_string(),
        detail: ffi::last_error(),
    };

    let _lock = ffi::lock();
    // SAFETY: all pointers passed below point to live, large-enough local buffers; ids
    // come from the library and are released by the guards; the lock is held throughout.
    unsafe {
        let fid = ffi::SDstart(cpath.as_ptr(), ffi::DFACC_READ);
        if fid == ffi::FAIL {
            return Err(LoadError::Truncated {
                path: path.to_path_buf(),
                detail: format!("the HDF4 library cannot open it ({})", ffi::last_error()),
            });
        }
        let _file = FileGuard(fid);
        let (mut ndatasets, mut nattrs) = (0, 0);
        if ffi::SDfileinfo(fid, &mut ndatasets, &mut nattrs) == ffi::FAIL {
            return Err(unreadable("SDfileinfo"));
        }

        // Find the dataset.
        let mut chosen = None;
        let mut others = 0;
        if let Some(name) = dataset {
            let cname = CString::new(name).map_err(|_| LoadError::NoVolume {
                path: path.to_path_buf(),
                detail: format!("no dataset named {name:?}"),
            })?;
            let idx = ffi::SDnametoindex(fid, cname.as_ptr());
            if idx == ffi::FAIL {
                return Err(LoadError::NoVolume {
                    path: path.to_path_buf(),
                    detail: format!("no dataset named {name:?}"),
                });
            }
            let sds = ffi::SDselect(fid, idx);
            if sds == ffi::FAIL {
                return Err(unreadable("SDselect"));
            }
            chosen = Some(SdsGuard(sds));
        } else {
            for idx in 0..ndatasets {
                let sds = ffi::SDselect(fid, idx);
                if sds == ffi::FAIL {
                    return Err(unreadable("SDselect"));
                }
                let g = SdsGuard(sds);
                if ffi::SDiscoordvar(sds) != 0 {
                    continue;
                }
                // The first is read; the others are only counted, to be reported.
                if chosen.is_none() {
                    chosen = Some(g);
                } else if is_volume(sds) {
                    others += 1;
                }
            }
        }
        let Some(sds) = chosen else {
            return Err(LoadError::NoVolume {
                path: path.to_path_buf(),
                detail: format!(
                    "the file holds no scientific dataset ({ndatasets} coordinate variables only)"
                ),
            });
        };
        let sds_id = sds.0;

        let mut name = [0u8; ffi::MAX_NC_NAME + 1];
        let mut rank: Int32 = 0;
        let mut dimsizes = [0 as Int32; ffi::MAX_VAR_DIMS];
        let (mut nt, mut nattr) = (0, 0);
        if ffi::SDgetinfo(
            sds_id,
            name.as_mut_ptr() as *mut c_char,
            &mut rank,
            dimsizes.as_mut_ptr(),
            &mut nt,
            &mut nattr,
        ) == ffi::FAIL
        {
            return Err(unreadable("SDgetinfo"));
        }
        let name = cbuf_to_string(&name);
        if rank != 3 {
            let r = (rank.max(0) as usize).min(ffi::MAX_VAR_DIMS);
            return Err(LoadError::NoVolume {
                path: path.to_path_buf(),
                detail: format!("the first dataset {name:?} has rank {rank} (dimensions {:?}); rank 3 is required", &dimsizes[..r]),
            });
        }
        let Some(ty) = source_type(nt) else {
            return Err(LoadError::UnsupportedType {
                path: path.to_path_buf(),
                dataset: name,
                ty: format!("HDF number type {nt}"),
            });
        };
        let dims = [dimsizes[0], dimsizes[1], dimsizes[2]];
        if dims.iter().any(|&d| d <= 0) {
            return Err(LoadError::Shape {
                path: path.to_path_buf(),
                source: super::VolumeShapeError::Empty(dims.map(|d| d.max(0) as usize)),
            });
        }
        let udims = dims.map(|d| d as usize);
        super::error::check_voxel_count(path, udims)?;
        if let Want::Part { brick: Some(b), .. } = want {
            super::error::check_brick(path, udims, b)?;
        }

        // Stored range (in the dataset's own number type).
        let mut pmax = [0u8; 8];
        let mut pmin = [0u8; 8];
        let stored = if ffi::SDgetrange(
            sds_id,
            pmax.as_mut_ptr() as *mut c_void,
            pmin.as_mut_ptr() as *mut c_void,
        ) == ffi::FAIL
        {
            None
        } else {
            Some(ValueRange::new(
                native_value(ty, &pmin),
                native_value(ty, &pmax),
            ))
        };

        // Informational strings.
        const LEN: usize = 1024;
        let mut l = vec![0u8; LEN + 1];
        let mut u = vec![0u8; LEN + 1];
        let mut f = vec![0u8; LEN + 1];
        let mut c = vec![0u8; LEN + 1];
        let strs = if ffi::SDgetdatastrs(
            sds_id,
            l.as_mut_ptr() as *mut c_char,
            u.as_mut_ptr() as *mut c_char,
            f.as_mut_ptr() as *mut c_char,
            c.as_mut_ptr() as *mut c_char,
            LEN as i32,
        ) == ffi::FAIL
        {
            [None, None, None, None]
        } else {
            [l, u, f, c].map(|b| nonempty(Some(cbuf_to_string(&b))))
        };

        let read_err = |what: String| LoadError::Truncated {
            path: path.to_path_buf(),
            detail: format!(
                "reading dataset {name:?} failed at {what} ({})",
                ffi::last_error()
            ),
        };
        let (bytes, range) = match ty {
            SourceType::F32 => read_typed::<f32>(sds_id, dims, stored, want, &read_err)?,
            SourceType::F64 => read_typed::<f64>(sds_id, dims, stored, want, &read_err)?,
            SourceType::I8 => read_typed::<i8>(sds_id, dims, stored, want, &read_err)?,
            SourceType::U8 => read_typed::<u8>(sds_id, dims, stored, want, &read_err)?,
            SourceType::I16 => read_typed::<i16>(sds_id, dims, stored, want, &read_err)?,
            SourceType::U16 => read_typed::<u16>(sds_id, dims, stored, want, &read_err)?,
            SourceType::I32 => read_typed::<i32>(sds_id, dims, stored, want, &read_err)?,
            SourceType::U32 => read_typed::<u32>(sds_id, dims, stored, want, &read_err)?,
            SourceType::I64 | SourceType::U64 => {
                unreachable!("HDF4 has no 64-bit integer SDS types here")
            }
        };
        let [label, units, format_string, coordsys] = strs;
        Ok((
            bytes,
            VolumeInfo {
                path: path.to_path_buf(),
                format: FileFormat::Hdf4,
                dataset: name.clone(),
                source_type: ty,
                dims: udims,
                stored_range: stored,
                range,
                label,
                units,
                format_string,
                coordsys,
                other_datasets: others,
            },
        ))
    }
}

/// One value of type `ty` from its native-endian bytes, as `f64`.
/// Whether the selected SDS `sds` is one VFleet could read as a volume: rank 3, a
/// number type it reads.
///
/// # Safety
/// `sds` must be a valid SDS access id.
unsafe fn is_volume(sds: Int32) -> bool {
    let mut name = [0u8; ffi::MAX_NC_NAME + 1];
    let mut rank: Int32 = 0;
    let mut dimsizes = [0 as Int32; ffi::MAX_VAR_DIMS];
    let (mut nt, mut nattr) = (0, 0);
    ffi::SDgetinfo(
        sds,
        name.as_mut_ptr() as *mut c_char,
        &mut rank,
        dimsizes.as_mut_ptr(),
        &mut nt,
        &mut nattr,
    ) != ffi::FAIL
        && rank == 3
        && source_type(nt).is_some()
}

fn native_value(ty: SourceType, b: &[u8; 8]) -> f64 {
    let a2 = [b[0], b[1]];
    let a4 = [b[0], b[1], b[2], b[3]];
    match ty {
        SourceType::F32 => f32::from_ne_bytes(a4) as f64,
        SourceType::F64 => f64::from_ne_bytes(*b),
        SourceType::I8 => b[0] as i8 as f64,
        SourceType::U8 => b[0] as f64,
        SourceType::I16 => i16::from_ne_bytes(a2) as f64,
        SourceType::U16 => u16::from_ne_bytes(a2) as f64,
        SourceType::I32 => i32::from_ne_bytes(a4) as f64,
        SourceType::U32 => u32::from_ne_bytes(a4) as f64,
        SourceType::I64 => i64::from_ne_bytes(*b) as f64,
        SourceType::U64 => u64::from_ne_bytes(*b) as f64,
    }
}

/// Reads boxes of values with `SDreaddata` (start and edge per axis) as `want` asks and
/// converts them. Lock held by the caller.
unsafe fn read_typed<T: Sample>(
    sds: Int32,
    dims: [Int32; 3],
    stored: Option<ValueRange>,
    want: Want<'_>,
    err: &dyn Fn(String) -> LoadError,
) -> Result<(Vec<u8>, ValueRange), LoadError> {
    let udims = dims.map(|d| d as usize);
    read_wanted::<T, LoadError>(udims, stored, want, |origin, size, buf| {
        // Every index fits: the box lies inside dimensions that came as Int32.
        let mut start = origin.map(|v| v as Int32);
        let mut edge = size.map(|v| v as Int32);
        // SAFETY: `buf` holds exactly n·ny·nz values of the dataset's type.
        let rc = unsafe {
            ffi::SDreaddata(
                sds,
                start.as_mut_ptr(),
                std::ptr::null_mut(),
                edge.as_mut_ptr(),
                buf.as_mut_ptr() as *mut c_void,
            )
        };
        if rc == ffi::FAIL {
            Err(err(if size[1..] == udims[1..] {
                format!("x-planes {}..{}", origin[0], origin[0] + size[0])
            } else {
                format!("voxels {size:?} at {origin:?}")
            }))
        } else {
            Ok(())
        }
    })
}
