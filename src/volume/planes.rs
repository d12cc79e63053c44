//! Reading a volume as slabs of x-planes and converting it to bytes, shared by the HDF4
//! and HDF5 loaders (the original read x-plane by x-plane, semantics §3.2).
//!
//! Memory stays bounded: at most [`SLAB_BYTES`] of source values are held at once besides
//! the output bytes. When the file stores no range and the volume does not fit in one slab,
//! the data is read twice: once for the range, once for the conversion.

use super::convert::{convert_into, data_range, union_range, Sample, SourceType, ValueRange};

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
