//! Reading a volume as slabs of x-planes and converting it to bytes, shared by the HDF4
//! and HDF5 loaders (the original read x-plane by x-plane, semantics §3.2).
//!
//! Memory stays bounded: at most [`SLAB_BYTES`] of source values are held at once besides
//! the output bytes. When the file stores no range and the volume does not fit in one slab,
//! the data is read twice: once for the range, once for the conversion.

use super::convert::{convert_into, data_range, union_range, Sample, SourceType, ValueRange};
use crate::partition::Brick;

/// The most bytes of source values read at once.
pub const SLAB_BYTES: usize = 64 << 20;

/// Reads `dims` values by slabs with `read(first_plane, plane_count, buffer)` (buffer of
/// `plane_count·ny·nz` values, z fastest) and converts them by the §3.2 rule.
///
/// Returns the bytes and the range used: `stored` if it is finite, else the data's.
pub(crate) fn read_converted<T: Sample, E>(
    dims: [usize; 3],
    stored: Option<ValueRange>,
    read: impl FnMut(usize, usize, &mut [T]) -> Result<(), E>,
) -> Result<(Vec<u8>, ValueRange), E> {
    read_converted_slab(SLAB_BYTES, dims, stored, read)
}

fn read_converted_slab<T: Sample, E>(
    slab_bytes: usize,
    dims: [usize; 3],
    stored: Option<ValueRange>,
    mut read: impl FnMut(usize, usize, &mut [T]) -> Result<(), E>,
) -> Result<(Vec<u8>, ValueRange), E> {
    let [nx, ny, nz] = dims;
    let plane = ny * nz;
    let per = (slab_bytes / (plane * std::mem::size_of::<T>()).max(1)).clamp(1, nx.max(1));
    let mut out = vec![0u8; nx * plane];
    let mut buf = vec![T::from_f64(0.0); per * plane];
    let stored = stored.filter(ValueRange::is_finite);
    let range_free = matches!(T::TYPE, SourceType::U8 | SourceType::U16);
    let zero = ValueRange::new(0.0, 0.0);

    if let Some(r) = stored {
        each_slab(nx, per, |i0, n| {
            let b = &mut buf[..n * plane];
            read(i0, n, b)?;
            convert_into(b, r, &mut out[i0 * plane..(i0 + n) * plane]);
            Ok(())
        })?;
        return Ok((out, r));
    }
    if per >= nx || range_free {
        // One pass: either everything fits, or the conversion ignores the range.
        let mut range = None;
        let mut single = None;
        each_slab(nx, per, |i0, n| {
            let b = &mut buf[..n * plane];
            read(i0, n, b)?;
            range = union_range(range, data_range(b));
            if range_free {
                convert_into(b, zero, &mut out[i0 * plane..(i0 + n) * plane]);
            } else {
                single = Some(n);
            }
            Ok(())
        })?;
        let r = range.unwrap_or(zero);
        if let Some(n) = single {
            convert_into(&buf[..n * plane], r, &mut out[..n * plane]);
        }
        return Ok((out, r));
    }
    // Two passes.
    let mut range = None;
    each_slab(nx, per, |i0, n| {
        let b = &mut buf[..n * plane];
        read(i0, n, b)?;
        range = union_range(range, data_range(b));
        Ok(())
    })?;
    let r = range.unwrap_or(zero);
    each_slab(nx, per, |i0, n| {
        let b = &mut buf[..n * plane];
        read(i0, n, b)?;
        convert_into(b, r, &mut out[i0 * plane..(i0 + n) * plane]);
        Ok(())
    })?;
    Ok((out, r))
}

/// What a loader reads of a dataset.
#[derive(Copy, Clone, Debug)]
pub(crate) enum Want<'a> {
    /// Every voxel.
    Whole,
    /// Only the voxels of `brick` (`None`: no voxel, only the range), converted with
    /// `range` when given (the whole file's conversion range, e.g. from an earlier
    /// header read), else with the stored range, else with the whole data's range (found
    /// by a scan of the file, slab by slab).
    Part {
        /// The voxels to read (already checked to lie inside the volume).
        brick: Option<&'a Brick>,
        /// The range to convert with, if known.
        range: Option<ValueRange>,
    },
}

/// Reads what `want` asks of a dataset of `dims` values with
/// `read(origin, edge, buffer)`, which fills `buffer` with the box of `edge` values at
/// `origin` (x slowest, z fastest), and converts it by the §3.2 rule.
///
/// Returns the bytes (the whole volume's, the brick's, or none) and the range the
/// conversion uses. A brick's bytes are exactly the whole volume's bytes at its voxels:
/// the conversion is per value and the range is the whole file's.
pub(crate) fn read_wanted<T: Sample, E>(
    dims: [usize; 3],
    stored: Option<ValueRange>,
    want: Want<'_>,
    mut read: impl FnMut([usize; 3], [usize; 3], &mut [T]) -> Result<(), E>,
) -> Result<(Vec<u8>, ValueRange), E> {
    let [_, ny, nz] = dims;
    let (brick, known) = match want {
        Want::Whole => {
            return read_converted(dims, stored, |i0, n, b| read([i0, 0, 0], [n, ny, nz], b))
        }
        Want::Part { brick, range } => (brick, range),
    };
    let range = match known.or(stored.filter(ValueRange::is_finite)) {
        Some(r) => r,
        None => scan_range::<T, E>(dims, &mut read)?,
    };
    let Some(b) = brick else {
        return Ok((Vec::new(), range));
    };
    let [bx, by, bz] = b.dims;
    let plane = by * bz;
    let per = (SLAB_BYTES / (plane * std::mem::size_of::<T>()).max(1)).clamp(1, bx.max(1));
    let mut out = vec![0u8; b.len()];
    let mut buf = vec![T::from_f64(0.0); per * plane];
    let zero = ValueRange::new(0.0, 0.0);
    let used = if matches!(T::TYPE, SourceType::U8 | SourceType::U16) {
        zero // the conversion ignores the range (as the whole read does)
    } else {
        range
    };
    each_slab(bx, per, |i0, n| {
        let s = &mut buf[..n * plane];
        read([b.origin[0] + i0, b.origin[1], b.origin[2]], [n, by, bz], s)?;
        convert_into(s, used, &mut out[i0 * plane..(i0 + n) * plane]);
        Ok(())
    })?;
    Ok((out, range))
}

/// The finite range of all `dims` values, read slab by slab (`(0, 0)` when none is
/// finite).
fn scan_range<T: Sample, E>(
    dims: [usize; 3],
    read: &mut impl FnMut([usize; 3], [usize; 3], &mut [T]) -> Result<(), E>,
) -> Result<ValueRange, E> {
    let [nx, ny, nz] = dims;
    let plane = ny * nz;
    let per = (SLAB_BYTES / (plane * std::mem::size_of::<T>()).max(1)).clamp(1, nx.max(1));
    let mut buf = vec![T::from_f64(0.0); per * plane];
    let mut range = None;
    each_slab(nx, per, |i0, n| {
        let s = &mut buf[..n * plane];
        read([i0, 0, 0], [n, ny, nz], s)?;
        range = union_range(range, data_range(s));
        Ok(())
    })?;
    Ok(range.unwrap_or(ValueRange::new(0.0, 0.0)))
}

fn each_slab<E>(
    nx: usize,
    per: usize,
    mut f: impl FnMut(usize, usize) -> Result<(), E>,
) -> Result<(), E> {
    let mut i0 = 0;
    while i0 < nx {
        let n = per.min(nx - i0);
        f(i0, n)?;
        i0 += n;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn source(dims: [usize; 3]) -> Vec<f32> {
        (0..dims.iter().product::<usize>())
            .map(|i| (i % 1000) as f32 * 0.5 - 3.0)
            .collect()
    }

    #[test]
    fn slab_reading_equals_whole_conversion() {
        let dims = [5, 3, 4];
        let src = source(dims);
        let plane = 12;
        let rd = |i0: usize, n: usize, b: &mut [f32]| -> Result<(), ()> {
            b.copy_from_slice(&src[i0 * plane..(i0 + n) * plane]);
            Ok(())
        };
        let (bytes, r) = read_converted(dims, None, rd).unwrap();
        let want = data_range(&src).unwrap();
        assert_eq!(r, want);
        assert_eq!(bytes, crate::volume::convert::convert(&src, want));
        let stored = ValueRange::new(0.0, 10.0);
        let (bytes, r) = read_converted(dims, Some(stored), rd).unwrap();
        assert_eq!(r, stored);
        assert_eq!(bytes, crate::volume::convert::convert(&src, stored));
        // Two passes with one plane per slab give the same bytes.
        let (b2, r2) = read_converted_slab(plane * 4, dims, None, rd).unwrap();
        assert_eq!(r2, want);
        assert_eq!(b2, crate::volume::convert::convert(&src, want));
        let u: Vec<u16> = (0..60u16).map(|v| v * 1000).collect();
        let (b3, r3) = read_converted_slab(
            plane * 2,
            dims,
            None,
            |i0, n, b: &mut [u16]| -> Result<(), ()> {
                b.copy_from_slice(&u[i0 * plane..(i0 + n) * plane]);
                Ok(())
            },
        )
        .unwrap();
        assert_eq!(r3, ValueRange::new(0.0, 59000.0));
        assert_eq!(b3, u.iter().map(|v| (v >> 8) as u8).collect::<Vec<_>>());
    }
}
