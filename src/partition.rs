//! Splitting a volume among renderers: the recursive binary split of semantics §7.3.
//!
//! A renderer granted `p > 1` processors splits its box of voxels in two along one axis
//! and hands `⌊p/2⌋` processors to the low half and `p − ⌊p/2⌋` to the high half; the
//! axis cycles y, z, x, y, … with the depth of the tree. The split falls on a voxel
//! boundary (the low half gets `⌊n/2⌋` voxels), so both halves keep the full volume's voxel
//! spacing (quirk C-26 fixed: the original halved the world box instead, which gave the two
//! halves of an odd dimension different spacings).
//!
//! Every box here is a [`Brick`]: a box of whole voxels in the *full* volume's index space.
//! A renderer owns one brick; the data it is sent also holds a ghost layer of
//! [`GHOST`] voxels around it (clipped to the full volume), so that gradients, smoothing,
//! leaf errors and trilinear corners at the split faces are computed exactly as for the
//! whole volume.

use crate::grid::{BBox, Grid};
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Width, in voxels, of the ghost layer sent with each brick's data.
///
/// Four voxels: one for the central differences of the opacity gradient at the brick's
/// faces, one more for the gradient smoothing pass (which reads the neighbours' gradients),
/// one more so that the lit colours of the ghost leaves used as trilinear corners are
/// themselves exact, and one more for the central differences of a curl-magnitude
/// transfer function ([`crate::tfun::TransferFunction::CurlMagnitude`]), whose colour at
/// a voxel reads the data one voxel beyond it: the colours three voxels out, which the
/// three layers above need, are then the whole volume's too. (The design asked for one
/// voxel; with one, lighting at split faces would differ from the whole volume's.)
pub const GHOST: usize = 4;

/// A box of whole voxels `[origin, origin + dims)` in a full volume's index space.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Brick {
    /// Full-volume index of the brick's first voxel, per axis.
    pub origin: [usize; 3],
    /// Voxels per axis.
    pub dims: [usize; 3],
}

/// The axis a renderer at `depth` of the tree splits along (0 = x, 1 = y, 2 = z): y at the
/// root, then z, then x, repeating (semantics §7.3).
pub fn split_axis(depth: usize) -> usize {
    (1 + depth) % 3
}

/// The processors of the two children of a renderer granted `procs > 1`:
/// `(⌊p/2⌋, p − ⌊p/2⌋)` for the low and the high half.
pub fn split_procs(procs: usize) -> (usize, usize) {
    (procs / 2, procs - procs / 2)
}

impl Brick {
    /// The whole volume of `dims` voxels.
    pub fn whole(dims: [usize; 3]) -> Self {
        Brick {
            origin: [0; 3],
            dims,
        }
    }

    /// One past the last voxel, per axis.
    pub fn end(&self) -> [usize; 3] {
        [0, 1, 2].map(|a| self.origin[a] + self.dims[a])
    }

    /// Number of voxels.
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// Whether the brick holds no voxel.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The two halves along `axis`: the low one gets `⌊n/2⌋` voxels, the high one the rest.
    pub fn split(&self, axis: usize) -> (Brick, Brick) {
        let half = self.dims[axis] / 2;
        let mut low = *self;
        let mut high = *self;
        low.dims[axis] = half;
        high.origin[axis] += half;
        high.dims[axis] -= half;
        (low, high)
    }

    /// The brick grown by `ghost` voxels on every side, clipped to a full volume of
    /// `full_dims` voxels.
    pub fn grow(&self, ghost: usize, full_dims: [usize; 3]) -> Brick {
        let lo = [0, 1, 2].map(|a| self.origin[a].saturating_sub(ghost));
        let hi = [0, 1, 2].map(|a| (self.origin[a] + self.dims[a] + ghost).min(full_dims[a]));
        Brick {
            origin: lo,
            dims: [0, 1, 2].map(|a| hi[a] - lo[a]),
        }
    }

    /// Whether `inner` lies inside this brick.
    pub fn contains(&self, inner: &Brick) -> bool {
        (0..3).all(|a| {
            inner.origin[a] >= self.origin[a]
                && inner.origin[a] + inner.dims[a] <= self.origin[a] + self.dims[a]
        })
    }

    /// The world box of this brick in the grid `full` (whose voxel spacing it keeps).
    pub fn bbox(&self, full: &Grid) -> BBox {
        let s = full.spacing();
        let at = |idx: [usize; 3]| {
            Vec3::new(
                full.bbox.min.x + idx[0] as f32 * s.x,
                full.bbox.min.y + idx[1] as f32 * s.y,
                full.bbox.min.z + idx[2] as f32 * s.z,
            )
        };
        // The far faces of the full volume are its own (no rounding on the outside).
        let mut max = at(self.end());
        for a in 0..3 {
            if self.end()[a] == full.dims[a] {
                max[a] = full.bbox.max[a];
            }
        }
        BBox::new(at(self.origin), max)
    }

    /// The grid of this brick's voxels within the grid `full`.
    pub fn grid(&self, full: &Grid) -> Grid {
        Grid::new(self.dims, self.bbox(full))
    }
}

/// The bricks of the leaves of a tree of `procs` renderers over `whole`, in tree order
/// (low half first), with the split axis starting at `split_axis(depth)`.
///
/// Errors when a brick would get no voxel along a split axis (more renderers than the
/// volume has voxels to share), naming the smallest workable count.
pub fn leaf_bricks(whole: Brick, procs: usize) -> Result<Vec<Brick>, PartitionError> {
    let mut out = Vec::with_capacity(procs.max(1));
    collect(whole, procs.max(1), 0, &mut out)?;
    Ok(out)
}

fn collect(
    brick: Brick,
    procs: usize,
    depth: usize,
    out: &mut Vec<Brick>,
) -> Result<(), PartitionError> {
    if procs <= 1 {
        out.push(brick);
        return Ok(());
    }
    let axis = split_axis(depth);
    if brick.dims[axis] < 2 {
        return Err(PartitionError::TooThin { procs, brick, axis });
    }
    let (lo, hi) = brick.split(axis);
    let (pl, ph) = split_procs(procs);
    collect(lo, pl, depth + 1, out)?;
    collect(hi, ph, depth + 1, out)
}

/// Why a volume cannot be split among the renderers asked for.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum PartitionError {
    /// A brick has fewer than two voxels along the axis it must be split on.
    #[error(
        "cannot split voxels {brick:?} among {procs} renderers: only {} voxel(s) along {} (use fewer renderers)",
        brick.dims[*axis],
        ["x", "y", "z"][*axis]
    )]
    TooThin {
        /// Renderers that would share the brick.
        procs: usize,
        /// The brick.
        brick: Brick,
        /// The split axis (0 = x).
        axis: usize,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_order_is_y_z_x() {
        assert_eq!(
            [0, 1, 2, 3].map(split_axis),
            [1, 2, 0, 1],
            "y at the root, then z, x, y"
        );
        assert_eq!(split_procs(5), (2, 3));
        assert_eq!(split_procs(8), (4, 4));
    }

    #[test]
    fn odd_dimensions_split_at_a_voxel_boundary() {
        let b = Brick::whole([5, 7, 9]);
        let (lo, hi) = b.split(1);
        assert_eq!(lo.dims, [5, 3, 9]);
        assert_eq!(hi.origin, [0, 3, 0]);
        assert_eq!(hi.dims, [5, 4, 9]);
        let full = Grid::new([5, 7, 9], BBox::UNIT);
        // Both halves keep the full spacing and meet exactly.
        assert_eq!(lo.bbox(&full).max.y, hi.bbox(&full).min.y);
        assert!(
            (lo.grid(&full).spacing() - full.spacing())
                .abs()
                .max_element()
                < 1e-6
        );
        assert_eq!(hi.bbox(&full).max, full.bbox.max);
    }

    #[test]
    fn leaves_tile_the_volume() {
        for procs in 1..=17 {
            let whole = Brick::whole([48, 48, 48]);
            let leaves = leaf_bricks(whole, procs).unwrap();
            assert_eq!(leaves.len(), procs);
            assert_eq!(leaves.iter().map(Brick::len).sum::<usize>(), whole.len());
            for (a, l) in leaves.iter().enumerate() {
                assert!(whole.contains(l));
                for m in &leaves[a + 1..] {
                    let overlap =
                        (0..3).all(|x| l.origin[x] < m.end()[x] && m.origin[x] < l.end()[x]);
                    assert!(!overlap, "{l:?} overlaps {m:?}");
                }
            }
        }
        // Three renderers: y halves, the high one split along z.
        let l = leaf_bricks(Brick::whole([48, 48, 48]), 3).unwrap();
        assert_eq!(
            l[0],
            Brick {
                origin: [0, 0, 0],
                dims: [48, 24, 48]
            }
        );
        assert_eq!(
            l[1],
            Brick {
                origin: [0, 24, 0],
                dims: [48, 24, 24]
            }
        );
        assert_eq!(
            l[2],
            Brick {
                origin: [0, 24, 24],
                dims: [48, 24, 24]
            }
        );
    }

    #[test]
    fn too_many_renderers_is_an_error() {
        let e = leaf_bricks(Brick::whole([4, 3, 4]), 16).unwrap_err();
        assert!(e.to_string().contains("use fewer renderers"), "{e}");
    }

    #[test]
    fn ghost_layers_clip_to_the_volume() {
        let b = Brick {
            origin: [0, 24, 10],
            dims: [48, 24, 5],
        };
        let g = b.grow(GHOST, [48, 48, 48]);
        assert_eq!(g.origin, [0, 20, 6]);
        assert_eq!(g.dims, [48, 28, 13]);
        assert!(g.contains(&b));
    }
}
