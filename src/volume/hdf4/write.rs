//! Writing one HDF4 Scientific Dataset through the old DFSD interface, as the original
//! converters did (semantics §3.7): dimensions in C order, label/units/format/coordsys
//! strings and the max/min range tag.

use super::ffi::{self, Int32};
use crate::volume::convert::{Sample, ValueRange};
use crate::volume::error::LoadError;
use crate::volume::write::{DataStrings, Filler};
use std::ffi::CString;
use std::os::raw::c_void;
use std::path::Path;

/// The most data bytes one HDF4 file can hold: offsets are signed 32-bit, less a margin
/// for the descriptor blocks and tags.
pub const HDF4_DATA_LIMIT: u64 = (i32::MAX as u64) - (1 << 20);

/// Writes a new HDF4 file at `path` (replacing it) holding one dataset of `dims` values of
/// type `T`, filled by slabs of x-planes: `fill(first_plane, plane_count, buffer)`.
///
/// `range`, if given, is stored as the DFSD max/min tag (read back through the SD
/// interface as `valid_max`/`valid_min`), converted to `T`. The caller should write to a
/// temporary name and rename (see [`crate::volume::write::write_volume`]).
pub fn write_sds<T: Sample>(
    path: &Path,
    dims: [usize; 3],
    strings: &DataStrings,
    range: Option<ValueRange>,
    fill: &mut Filler<'_, T>,
) -> Result<(), LoadError> {
    let nt = super::dfnt(T::TYPE).ok_or(LoadError::CannotWrite {
        path: path.to_path_buf(),
        ty: T::TYPE,
    })?;
    if dims.contains(&0) || dims.iter().any(|&d| d > i32::MAX as usize) {
        return Err(LoadError::Shape {
            path: path.to_path_buf(),
            source: crate::volume::VolumeShapeError::Empty(dims),
        });
    }
    let bytes = dims.iter().product::<usize>() as u64 * std::mem::size_of::<T>() as u64;
    if bytes > HDF4_DATA_LIMIT {
        return Err(LoadError::TooLarge {
            path: path.to_path_buf(),
            format: "HDF4",
            bytes,
            limit: HDF4_DATA_LIMIT,
        });
    }
    let cpath = super::c_path(path)?;
    let cstr = |s: &str| {
        CString::new(s).map_err(|_| LoadError::Unreadable {
            path: path.to_path_buf(),
            op: "DFSDsetdatastrs".into(),
            detail: "string contains a NUL byte".into(),
        })
    };
    let (l, u, f, c) = (
        cstr(&strings.label)?,
        cstr(&strings.units)?,
        cstr(&strings.format)?,
        cstr(&strings.coordsys)?,
    );
    let [nx, ny, nz] = dims;
    let plane = ny * nz;
    let per = (crate::volume::planes::SLAB_BYTES / (plane * std::mem::size_of::<T>()).max(1))
        .clamp(1, nx);
    let mut buf = vec![T::from_f64(0.0); per * plane];

    let fail = |op: &str| LoadError::Unreadable {
        path: path.to_path_buf(),
        op: op.into(),
        detail: ffi::last_error(),
    };
    let _lock = ffi::lock();
    // SAFETY: the DFSD calls get pointers to live local buffers of the documented sizes;
    // the lock serialises the library's global DFSD state.
    unsafe {
        ffi::DFSDclear();
        let result = (|| {
            if ffi::DFSDsetNT(nt) == ffi::FAIL {
                return Err(fail("DFSDsetNT"));
            }
            let mut d: [Int32; 3] = [nx as Int32, ny as Int32, nz as Int32];
            if ffi::DFSDsetdims(3, d.as_mut_ptr()) == ffi::FAIL {
                return Err(fail("DFSDsetdims"));
            }
            if ffi::DFSDsetdatastrs(l.as_ptr(), u.as_ptr(), f.as_ptr(), c.as_ptr()) == ffi::FAIL {
                return Err(fail("DFSDsetdatastrs"));
            }
            if let Some(r) = range {
                let mut max = T::from_f64(r.max);
                let mut min = T::from_f64(r.min);
                if ffi::DFSDsetrange(
                    &mut max as *mut T as *mut c_void,
                    &mut min as *mut T as *mut c_void,
                ) == ffi::FAIL
                {
                    return Err(fail("DFSDsetrange"));
                }
            }
            if ffi::DFSDstartslice(cpath.as_ptr()) == ffi::FAIL {
                return Err(fail("DFSDstartslice"));
            }
            let mut i0 = 0;
            while i0 < nx {
                let n = per.min(nx - i0);
                let b = &mut buf[..n * plane];
                if let Err(e) = fill(i0, n, b) {
                    ffi::DFSDendslice();
                    return Err(e);
                }
                let mut win: [Int32; 3] = [n as Int32, ny as Int32, nz as Int32];
                let mut bd = win;
                if ffi::DFSDputslice(
                    win.as_mut_ptr(),
                    b.as_mut_ptr() as *mut c_void,
                    bd.as_mut_ptr(),
                ) == ffi::FAIL
                {
                    let e = fail("DFSDputslice");
                    ffi::DFSDendslice();
                    return Err(e);
                }
                i0 += n;
            }
            if ffi::DFSDendslice() == ffi::FAIL {
                return Err(fail("DFSDendslice"));
            }
            Ok(())
        })();
        ffi::DFSDclear();
        result
    }
}
