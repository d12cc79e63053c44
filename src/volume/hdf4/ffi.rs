//! Hand-written declarations of the HDF4 C entry points we call (from `mfhdf.h` and
//! `hproto.h` of HDF 4.2; `int32` = `i32`, `intn` = `i32` on LP64 and ILP32 alike).
//!
//! The library keeps global state and is not thread-safe: every call must be made while
//! holding [`HDF4_LOCK`].

#![allow(non_snake_case, missing_docs)]

use std::os::raw::{c_char, c_int, c_void};
use std::sync::{Mutex, MutexGuard};

/// HDF's `int32`.
pub type Int32 = i32;
/// HDF's `intn`.
pub type Intn = i32;

/// `FAIL`.
pub const FAIL: i32 = -1;
/// `DFACC_READ`.
pub const DFACC_READ: Int32 = 1;
/// `H4_MAX_VAR_DIMS`.
pub const MAX_VAR_DIMS: usize = 32;
/// `H4_MAX_NC_NAME`.
pub const MAX_NC_NAME: usize = 256;

/// `DFNT_*` number-type codes (hntdefs.h).
pub const DFNT_UCHAR8: Int32 = 3;
pub const DFNT_CHAR8: Int32 = 4;
pub const DFNT_FLOAT32: Int32 = 5;
pub const DFNT_FLOAT64: Int32 = 6;
pub const DFNT_INT8: Int32 = 20;
pub const DFNT_UINT8: Int32 = 21;
pub const DFNT_INT16: Int32 = 22;
pub const DFNT_UINT16: Int32 = 23;
pub const DFNT_INT32: Int32 = 24;
pub const DFNT_UINT32: Int32 = 25;
/// Flags that may be or-ed into a type code (native / little-endian storage).
pub const DFNT_NATIVE: Int32 = 0x1000;
pub const DFNT_LITEND: Int32 = 0x4000;

extern "C" {
    // SD interface (libmfhdf).
    pub fn SDstart(name: *const c_char, accs: Int32) -> Int32;
    pub fn SDend(fid: Int32) -> Intn;
    pub fn SDfileinfo(fid: Int32, datasets: *mut Int32, attrs: *mut Int32) -> Intn;
    pub fn SDselect(fid: Int32, idx: Int32) -> Int32;
    pub fn SDnametoindex(fid: Int32, name: *const c_char) -> Int32;
    pub fn SDgetinfo(
        sdsid: Int32,
        name: *mut c_char,
        rank: *mut Int32,
        dimsizes: *mut Int32,
        nt: *mut Int32,
        nattr: *mut Int32,
    ) -> Intn;
    pub fn SDiscoordvar(id: Int32) -> Intn;
    pub fn SDgetrange(sdsid: Int32, pmax: *mut c_void, pmin: *mut c_void) -> Intn;
    pub fn SDgetdatastrs(
        sdsid: Int32,
        l: *mut c_char,
        u: *mut c_char,
        f: *mut c_char,
        c: *mut c_char,
        len: Intn,
    ) -> Intn;
    pub fn SDreaddata(
        sdsid: Int32,
        start: *mut Int32,
        stride: *mut Int32,
        end: *mut Int32,
        data: *mut c_void,
    ) -> Intn;
    pub fn SDendaccess(id: Int32) -> Intn;

    // DFSD interface (libdf).
    pub fn DFSDclear() -> c_int;
    pub fn DFSDsetNT(numbertype: Int32) -> c_int;
    pub fn DFSDsetdims(rank: Intn, dimsizes: *mut Int32) -> c_int;
    pub fn DFSDsetdatastrs(
        label: *const c_char,
        unit: *const c_char,
        format: *const c_char,
        coordsys: *const c_char,
    ) -> c_int;
    pub fn DFSDsetrange(maxi: *mut c_void, mini: *mut c_void) -> c_int;
    pub fn DFSDstartslice(filename: *const c_char) -> c_int;
    pub fn DFSDputslice(winend: *mut Int32, data: *mut c_void, dims: *mut Int32) -> c_int;
    pub fn DFSDendslice() -> c_int;

    // Error stack (libdf).
    pub fn HEvalue(level: Int32) -> c_int;
    pub fn HEstring(error_code: c_int) -> *const c_char;
}

/// Serialises all use of the HDF4 library in this process.
pub static HDF4_LOCK: Mutex<()> = Mutex::new(());

/// Takes [`HDF4_LOCK`], ignoring poisoning (a panic elsewhere leaves no HDF4 state we
/// rely on).
pub fn lock() -> MutexGuard<'static, ()> {
    HDF4_LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

/// The message of the most recent HDF4 error, or an empty string. Call with the lock held.
pub fn last_error() -> String {
    // SAFETY: plain C calls; HEstring returns a pointer to a static string table entry.
    unsafe {
        let code = HEvalue(1);
        if code == 0 {
            return String::new();
        }
        let s = HEstring(code);
        if s.is_null() {
            return format!("HDF error {code}");
        }
        std::ffi::CStr::from_ptr(s).to_string_lossy().into_owned()
    }
}
