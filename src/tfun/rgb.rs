//! RgbDirect (an extension of the original's seven kinds, after the guide's "… and to
//! more efficiently handle RGB datasets"): three data volumes give a voxel's colour
//! directly, their bytes being its red, green and blue; the opacity comes from a
//! 256-entry table.
//!
//! The opacity table is indexed by
//!
//! * the byte of a fourth data volume, when the node has one ([`RgbDirect::alpha_dvol`]:
//!   an opacity input such as a density); or else
//! * the brightest of the voxel's three colour bytes, `max(r, g, b)`, so that black (the
//!   usual background of an RGB dataset) can be made transparent with entry 0 alone.
//!
//! An RGB dataset's colours are thus shown exactly, with one lookup per voxel instead of a
//! Sum of three tables (which could not express a colour's channels jointly anyway).

use crate::color::Rgba8;
use serde::{Deserialize, Serialize};

/// An RgbDirect node.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RgbDirect {
    /// 0-based positions in the session's data-volume list of the red, green and blue
    /// volumes (out-of-range values mean "the first volume" when bound, as for a Table).
    pub dvols: [i32; 3],
    /// The opacity volume's position, if the opacity has an input of its own (then the
    /// node reads four volumes, this one last).
    pub alpha_dvol: Option<i32>,
    /// Opacity per index byte (see the [module documentation](self)), 256 entries.
    pub alpha: Vec<u8>,
}

impl RgbDirect {
    /// A node on colour volumes `dvols` without an opacity volume, whose opacity table is
    /// the identity (`alpha[b] = b`: brighter voxels are more opaque).
    pub fn new(dvols: [i32; 3]) -> Self {
        RgbDirect {
            dvols,
            alpha_dvol: None,
            alpha: (0..=255).collect(),
        }
    }

    /// The number of data volumes the node reads: 3, or 4 with an opacity volume.
    pub fn ndata(&self) -> usize {
        3 + self.alpha_dvol.is_some() as usize
    }

    /// The colour of a voxel whose colour volumes hold `r`, `g`, `b` and whose opacity
    /// volume holds `a` (ignored without one).
    #[inline]
    pub fn color(&self, r: u8, g: u8, b: u8, a: u8) -> Rgba8 {
        let index = if self.alpha_dvol.is_some() {
            a
        } else {
            r.max(g).max(b)
        };
        Rgba8::new(r, g, b, self.alpha[index as usize])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opacity_from_the_brightest_channel_or_the_fourth_volume() {
        let mut n = RgbDirect::new([0, 1, 2]);
        n.alpha[0] = 0;
        n.alpha[200] = 9;
        assert_eq!(n.color(10, 200, 3, 77), Rgba8::new(10, 200, 3, 9));
        assert_eq!(n.color(0, 0, 0, 255), Rgba8::CLEAR);
        assert_eq!(n.ndata(), 3);
        n.alpha_dvol = Some(3);
        assert_eq!(n.ndata(), 4);
        assert_eq!(n.color(10, 200, 3, 77), Rgba8::new(10, 200, 3, 77));
    }
}
