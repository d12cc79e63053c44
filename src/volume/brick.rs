//! Partial reads: one [`Brick`] of a volume file without reading the rest of its voxels,
//! so that each renderer of a split tree can read its own part (semantics §7.3, §8.1).
//!
//! Indices are the full volume's voxel indices `(i, j, k)` ↔ `(x, y, z)`, x slowest and z
//! fastest, as [`DataVolume`](super::DataVolume) stores them. HDF5 bricks are read as
//! hyperslab selections, HDF4 bricks with `SDreaddata` start/edge, raw bricks (see
//! [`super::raw::read_brick`]) by seeking to each z-row; every read goes slab by slab of
//! the brick's x-planes, so memory beyond the brick's own bytes stays bounded.
//!
//! A brick's bytes are bit for bit the whole file's bytes at its voxels (what
//! [`DataVolume::crop`](super::DataVolume::crop) of a whole [`super::load`] gives): the
//! conversion to bytes (semantics §3.2) is per value, with the whole file's range. That
//! range is the stored one; a file that stores none needs one pass over all its values to
//! find it, which [`read_info`] makes (slab by slab) and whose result a caller hands to
//! [`read_brick`] so that the bricks need not make it again.

use super::error::LoadError;
use super::planes::Want;
use super::{gradient_in, read_spec, ValueRange, VolumeInfo, VolumeShapeError};
use crate::grid::Grid;
use crate::partition::Brick;
use std::path::Path;

/// The description of a volume file — dimensions, number type, dataset, strings and the
/// range its values convert with — without keeping any voxel. `spec` may carry a
/// `:/dataset` suffix (see [`super::read_bytes`]).
///
/// Reads only the header when the file stores a finite range; otherwise it scans the
/// values once, slab by slab of x-planes, for their range ([`VolumeInfo::range`]).
pub fn read_info(spec: &Path) -> Result<VolumeInfo, LoadError> {
    let (_, info) = read_spec(
        spec,
        Want::Part {
            brick: None,
            range: None,
        },
    )?;
    Ok(info)
}

/// The bytes of the voxels of `brick` (full-volume indices) of a volume file, x slowest
/// and z fastest (`brick.dims` per axis), and the file's description; `spec` may carry a
/// `:/dataset` suffix.
///
/// `range` is the range the whole file converts with ([`VolumeInfo::range`] of an earlier
/// [`read_info`] or whole read). Without it the stored range is used, or, when the file
/// stores none, the values are scanned once for it; either way the bytes equal the whole
/// read's bytes at those voxels.
///
/// Errors, naming the file, when the brick is empty or does not lie inside the file's
/// volume ([`LoadError::BrickOutside`]), or the file cannot be read (a truncated file:
/// [`LoadError::Truncated`]).
pub fn read_brick(
    spec: &Path,
    brick: &Brick,
    range: Option<ValueRange>,
) -> Result<(Vec<u8>, VolumeInfo), LoadError> {
    read_spec(
        spec,
        Want::Part {
            brick: Some(brick),
            range,
        },
    )
}

/// `G_max` (semantics §2.3) over the voxels `owned` of the full volume on `full`, computed
/// from `data`: the bytes of the brick `held` (x slowest), which must contain `owned` grown
/// by 2 voxels on every side (clipped to the full volume) — the ghost layer of a split
/// tree's part does. The gradients are those of the whole volume at those voxels (the full
/// grid's spacing and faces), so the largest of this over the bricks of a partition is
/// exactly the whole volume's `G_max`.
///
/// Errors when `owned` is empty, `held` lacks the voxels needed or `data` is not
/// `held.len()` bytes long.
pub fn max_gradient_over(
    full: &Grid,
    held: &Brick,
    data: &[u8],
    owned: &Brick,
) -> Result<f32, VolumeShapeError> {
    if data.len() != held.len() {
        return Err(VolumeShapeError::WrongLength {
            dims: held.dims,
            want: held.len(),
            got: data.len(),
        });
    }
    if owned.is_empty() || !held.contains(&owned.grow(2, full.dims)) {
        return Err(VolumeShapeError::Outside {
            dims: held.dims,
            origin: owned.origin,
            part: owned.dims,
        });
    }
    let [_, hy, hz] = held.dims;
    let o = held.origin;
    let get = |i: usize, j: usize, k: usize| data[((i - o[0]) * hy + (j - o[1])) * hz + (k - o[2])];
    use rayon::prelude::*;
    let end = owned.end();
    Ok((owned.origin[0]..end[0])
        .into_par_iter()
        .map(|i| {
            let mut m = 0.0f32;
            for j in owned.origin[1]..end[1] {
                for k in owned.origin[2]..end[2] {
                    m = m.max(gradient_in(full, i, j, k, get).length());
                }
            }
            m
        })
        .reduce(|| 0.0, f32::max))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::BBox;
    use crate::partition::{leaf_bricks, GHOST};
    use crate::volume::DataVolume;

    #[test]
    fn part_gradients_reduce_to_the_whole_g_max() {
        let dims = [9, 7, 11];
        let data: Vec<u8> = (0..dims.iter().product::<usize>())
            .map(|x| ((x * 37) % 253) as u8)
            .collect();
        let v = DataVolume::from_bytes("v", dims, BBox::UNIT, data).unwrap();
        for procs in [1, 2, 3, 5, 8] {
            let mut m = 0.0f32;
            for owned in leaf_bricks(Brick::whole(dims), procs).unwrap() {
                let held = owned.grow(GHOST, dims);
                let part = v.crop(&held).unwrap();
                m = m.max(max_gradient_over(&v.grid, &held, &part.data, &owned).unwrap());
            }
            assert_eq!(m.to_bits(), v.max_gradient.to_bits(), "{procs} parts");
        }
        let owned = Brick {
            origin: [3, 3, 3],
            dims: [2, 2, 2],
        };
        let thin = owned.grow(1, dims);
        let part = v.crop(&thin).unwrap();
        assert!(max_gradient_over(&v.grid, &thin, &part.data, &owned).is_err());
        assert!(max_gradient_over(&v.grid, &thin, &part.data[1..], &owned).is_err());
    }
}
