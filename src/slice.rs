//! Slice images: the transfer function's colour on one axis-aligned plane of voxels
//! (semantics §9.4, the original's *Slices* views).
//!
//! A slice is computed straight from the data volumes with the per-voxel evaluation
//! ([`TransferFunction::eval_voxel`]): no sample volume, no oct-pyramid, no lighting and
//! no opacity integration. Planes are 0-based voxel indices along the slice's axis.
//!
//! Image layout, for a volume of `nx × ny × nz` voxels (pixel `(u, v)` is column `u` of
//! row `v`, row 0 at the top):
//!
//! | axis | width × height | pixel `(u, v)` shows voxel |
//! |---|---|---|
//! | X | `ny × nz` | `(plane, u, v)` |
//! | Y | `nz × nx` | `(v, plane, u)` |
//! | Z | `nx × ny` | `(u, v, plane)` |
//!
//! Pixels, in the [`Image`]'s premultiplied convention:
//!
//! * [`SliceMode::Raw`] — the transfer function's colour with its opacity ignored, as the
//!   original's view showed it: `(r, g, b, 255)`, an opaque image;
//! * [`SliceMode::AlphaScaled`] — the view's *Alpha scaled* picture,
//!   [`aweight`]`(c) = (r·a>>8, g·a>>8, b·a>>8, a)`, kept with its opacity as alpha. Since
//!   `x·a>>8 ≤ a`, it is a valid premultiplied image; over black (PPM, JPEG, PostScript) it
//!   is exactly the view's picture.

use crate::color::{aweight, Rgba8};
use crate::image::Image;
use crate::tfun::{EvalRegion, TransferFunction};
use crate::volume::DataVolume;

/// The axis a slice is perpendicular to (the plane holds that coordinate constant).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum SliceAxis {
    /// Constant x (voxel index `i`).
    X,
    /// Constant y (voxel index `j`).
    Y,
    /// Constant z (voxel index `k`).
    Z,
}

impl SliceAxis {
    /// Every axis, in order.
    pub const ALL: [SliceAxis; 3] = [SliceAxis::X, SliceAxis::Y, SliceAxis::Z];

    /// The axis's position in `(x, y, z)`: 0, 1 or 2.
    pub fn index(self) -> usize {
        match self {
            SliceAxis::X => 0,
            SliceAxis::Y => 1,
            SliceAxis::Z => 2,
        }
    }

    /// The axis's name: `x`, `y` or `z`.
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self.index()]
    }

    /// The axis named `name` (`x`, `y` or `z`, exact).
    pub fn from_name(name: &str) -> Option<SliceAxis> {
        SliceAxis::ALL.into_iter().find(|a| a.name() == name)
    }

    /// `(width, height)` in pixels of this axis's slices through a volume of `dims`
    /// voxels (see the module table).
    pub fn image_size(self, dims: [usize; 3]) -> (usize, usize) {
        let [nx, ny, nz] = dims;
        match self {
            SliceAxis::X => (ny, nz),
            SliceAxis::Y => (nz, nx),
            SliceAxis::Z => (nx, ny),
        }
    }

    /// The voxel `(i, j, k)` shown at pixel `(u, v)` (column, row from the top) of slice
    /// `plane` (see the module table).
    pub fn voxel(self, plane: usize, u: usize, v: usize) -> [usize; 3] {
        match self {
            SliceAxis::X => [plane, u, v],
            SliceAxis::Y => [v, plane, u],
            SliceAxis::Z => [u, v, plane],
        }
    }
}

impl std::fmt::Display for SliceAxis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What a slice pixel shows (see the module doc).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Default)]
pub enum SliceMode {
    /// The transfer function's colour, opacity ignored: an opaque image.
    #[default]
    Raw,
    /// The colour weighted by its opacity ([`aweight`]), opacity kept as alpha.
    AlphaScaled,
}

/// Why a slice could not be computed.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum SliceError {
    /// No data volume is loaded.
    #[error("no data volume loaded")]
    NoData,
    /// The plane index is not inside the volume.
    #[error("no {axis} plane {plane}: the volume has {count} (0-based 0 to {last})", last = .count.saturating_sub(1))]
    PlaneOutOfRange {
        /// The slice axis.
        axis: SliceAxis,
        /// The requested 0-based plane.
        plane: usize,
        /// Voxels along that axis.
        count: usize,
    },
    /// A volume the transfer function reads does not have the first volume's dimensions.
    #[error("data volume {position} has {got:?} voxels, the first volume {want:?}")]
    Incommensurate {
        /// 1-based position of the volume in the list.
        position: usize,
        /// Its dimensions.
        got: [usize; 3],
        /// The first volume's dimensions.
        want: [usize; 3],
    },
}

/// The slice image of plane `plane` (0-based) perpendicular to `axis`.
///
/// `volumes` is the whole data-volume list, in the session's order; the transfer function
/// is bound to it as for rendering ([`TransferFunction::bind`], semantics §2.1), and
/// Block/BoundBox are placed on the first volume's voxel grid. Every bound volume must
/// have the first volume's dimensions.
pub fn slice_image(
    tf: &TransferFunction,
    volumes: &[&DataVolume],
    axis: SliceAxis,
    plane: usize,
    mode: SliceMode,
) -> Result<Image, SliceError> {
    let first = volumes.first().ok_or(SliceError::NoData)?;
    let dims = first.dims();
    let count = dims[axis.index()];
    if plane >= count {
        return Err(SliceError::PlaneOutOfRange { axis, plane, count });
    }
    let positions = tf.bind(volumes.len());
    let mut bound = Vec::with_capacity(positions.len());
    for p in positions {
        let v = volumes[p];
        if v.dims() != dims {
            return Err(SliceError::Incommensurate {
                position: p + 1,
                got: v.dims(),
                want: dims,
            });
        }
        bound.push(v);
    }
    // The whole volumes are at hand: automatic magnitude ranges become theirs, as the
    // session does for rendering (crate::tfun::vector).
    let resolved;
    let tf = if tf.has_auto_range() {
        let mut r = tf.clone();
        r.resolve_ranges(&bound);
        resolved = r;
        &resolved
    } else {
        tf
    };
    let region = EvalRegion::whole(dims);
    let (width, height) = axis.image_size(dims);
    let mut img = Image::new(width, height);
    for v in 0..height {
        for u in 0..width {
            let [i, j, k] = axis.voxel(plane, u, v);
            let c = tf.eval_voxel(&region, &bound, i, j, k);
            img.set(u, v, pixel(c, mode));
        }
    }
    Ok(img)
}

/// The stored pixel for transfer-function colour `c` (straight) in `mode`.
fn pixel(c: Rgba8, mode: SliceMode) -> Rgba8 {
    match mode {
        SliceMode::Raw => Rgba8::new(c.r(), c.g(), c.b(), 255),
        SliceMode::AlphaScaled => aweight(c),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::BBox;
    use crate::tfun::Table;

    /// A 2 × 3 × 4 volume whose byte is `100i + 10j + k`.
    fn vol() -> DataVolume {
        let dims = [2, 3, 4];
        let mut data = Vec::new();
        for i in 0..2 {
            for j in 0..3 {
                for k in 0..4 {
                    data.push((100 * i + 10 * j + k) as u8);
                }
            }
        }
        DataVolume::from_bytes("v", dims, BBox::UNIT, data).unwrap()
    }

    /// A table mapping byte `b` to `(b, 255 − b, 7, 128)`.
    fn table() -> TransferFunction {
        let mut t = Table::new(0);
        for (b, e) in t.entries.iter_mut().enumerate() {
            *e = Rgba8::new(b as u8, 255 - b as u8, 7, 128);
        }
        TransferFunction::Table(t)
    }

    fn byte_at(img: &Image, u: usize, v: usize) -> u8 {
        img.get(u, v).r()
    }

    #[test]
    fn layout_follows_the_slice_views() {
        let v = vol();
        let tf = table();
        let x = slice_image(&tf, &[&v], SliceAxis::X, 1, SliceMode::Raw).unwrap();
        assert_eq!((x.width, x.height), (3, 4));
        assert_eq!(byte_at(&x, 2, 3), 123); // voxel (1, 2, 3)
        let y = slice_image(&tf, &[&v], SliceAxis::Y, 2, SliceMode::Raw).unwrap();
        assert_eq!((y.width, y.height), (4, 2));
        assert_eq!(byte_at(&y, 3, 1), 123); // voxel (v=1, 2, u=3)
        assert_eq!(byte_at(&y, 1, 0), 21);
        let z = slice_image(&tf, &[&v], SliceAxis::Z, 0, SliceMode::Raw).unwrap();
        assert_eq!((z.width, z.height), (2, 3));
        assert_eq!(byte_at(&z, 1, 2), 120); // voxel (1, 2, 0)
        for a in SliceAxis::ALL {
            assert_eq!(SliceAxis::from_name(a.name()), Some(a));
        }
        assert_eq!(SliceAxis::from_name("X"), None);
    }

    #[test]
    fn raw_is_opaque_and_alpha_scaled_weights_the_colour() {
        let v = vol();
        let tf = table();
        let raw = slice_image(&tf, &[&v], SliceAxis::Z, 3, SliceMode::Raw).unwrap();
        assert_eq!(raw.get(1, 1), Rgba8::new(113, 142, 7, 255));
        let sc = slice_image(&tf, &[&v], SliceAxis::Z, 3, SliceMode::AlphaScaled).unwrap();
        // 113·128 >> 8 = 56, 142·128 >> 8 = 71, 7·128 >> 8 = 3.
        assert_eq!(sc.get(1, 1), Rgba8::new(56, 71, 3, 128));
    }

    /// An `n³` volume with every byte `value`.
    fn cube(n: usize, value: u8) -> DataVolume {
        DataVolume::from_bytes("c", [n; 3], BBox::UNIT, vec![value; n * n * n]).unwrap()
    }

    #[test]
    fn bound_volumes_and_data_free_functions() {
        let a = cube(4, 10);
        let b = cube(4, 200);
        // A Sum of a Table on volume 2 (dvol 1, 0-based) and a BoundBox.
        let mut t = Table::new(1);
        for (i, e) in t.entries.iter_mut().enumerate() {
            *e = Rgba8::new(i as u8, 0, 0, 10);
        }
        let tf = TransferFunction::sum_of([TransferFunction::Table(t), TransferFunction::BoundBox]);
        let img = slice_image(&tf, &[&a, &b], SliceAxis::X, 2, SliceMode::Raw).unwrap();
        // Voxel (2, 2, 2) is on no box edge: the table's value of volume 2.
        assert_eq!(img.get(2, 2), Rgba8::new(200, 0, 0, 255));
        // Voxel (2, 0, 0) is on the red x edge, added with saturation.
        assert_eq!(img.get(0, 0), Rgba8::new(255, 0, 0, 255));
        // A BoundBox alone reads no data, yet takes the first volume's grid.
        let bb = slice_image(
            &TransferFunction::BoundBox,
            &[&a],
            SliceAxis::Z,
            2,
            SliceMode::AlphaScaled,
        )
        .unwrap();
        assert_eq!((bb.width, bb.height), (4, 4));
        // Voxel (0, 0, 2): the blue z edge, 255·255 >> 8 = 254.
        assert_eq!(bb.get(0, 0), Rgba8::new(0, 0, 254, 255));
        assert_eq!(bb.get(2, 2), Rgba8::CLEAR);
    }

    #[test]
    fn errors() {
        let v = vol();
        let tf = table();
        assert_eq!(
            slice_image(&tf, &[], SliceAxis::X, 0, SliceMode::Raw),
            Err(SliceError::NoData)
        );
        let e = slice_image(&tf, &[&v], SliceAxis::Y, 3, SliceMode::Raw).unwrap_err();
        assert_eq!(
            e,
            SliceError::PlaneOutOfRange {
                axis: SliceAxis::Y,
                plane: 3,
                count: 3
            }
        );
        assert_eq!(
            e.to_string(),
            "no y plane 3: the volume has 3 (0-based 0 to 2)"
        );
        let other = cube(2, 0);
        let e = slice_image(
            &TransferFunction::Table(Table::new(1)),
            &[&v, &other],
            SliceAxis::X,
            0,
            SliceMode::Raw,
        )
        .unwrap_err();
        assert!(
            matches!(e, SliceError::Incommensurate { position: 2, .. }),
            "{e}"
        );
    }
}
