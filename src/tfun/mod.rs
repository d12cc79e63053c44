//! Transfer functions: the hierarchical map from data values to colour and opacity
//! (semantics §1 and §2).
//!
//! A [`TransferFunction`] is a tree. Leaves read data (Table, GradTable, and this
//! VFleet's extensions VectorMagnitude, CurlMagnitude and RgbDirect) or geometry
//! (BoundBox, Block); inner nodes combine children (Sum, SSum, Mask). Each node consumes a
//! contiguous slice of the bound data-volume list ([`TransferFunction::ndata`]): one
//! volume per Table or GradTable, three per vector kind (the x, y and z components), three
//! or four per RgbDirect.
//!
//! * `tfn` — the `.tfn` file reader (strict, with file/line/column errors) and the
//!   byte-exact writer.
//! * `eval` — evaluation over whole z-rows of voxels (what the sample volume uses) and per
//!   voxel (slice views).
//! * [`vector`] — the vector kinds: |v| and |∇×v| of three component volumes, coloured
//!   by a 256-entry table.
//! * [`rgb`] — RgbDirect: three volumes give the colour, a fourth or a table the opacity.
//! * [`edit`] — editing a tree node by node (paths, default nodes, add, delete, set), what
//!   the transfer-function editor and the Tcl `tfun` command do.

use crate::color::Rgba8;
use serde::{Deserialize, Serialize};

pub mod edit;
mod eval;
pub mod rgb;
pub mod tfn;
pub mod vector;
pub use eval::{bound_box_color, EvalRegion};
pub use rgb::RgbDirect;
pub use tfn::{
    parse_tfn, parse_tfn_checked, parse_tfn_dialect, parse_tfn_with_warnings, read_tfn,
    read_tfn_checked, read_tfn_dialect, read_tfn_with_warnings, save_tfn, write_tfn, TfnChecked,
    TfnDialect, TfnError, TfnWarning,
};
pub use vector::VectorTable;

/// The integer type codes of the `.tfn` format and the wire (semantics §0.3).
///
/// The original's seven loadable kinds keep their codes (1, 2, 3, 7, 8, 9, 10). The
/// extensions take 11, 12 and 13: the next numbers after the original's last, so they
/// can never be confused with the original's own enumeration, whose other positions (0
/// base, 4 Method, 5 Net, 6 Comp) name internal, unloadable kinds that a reader of the
/// original's files must go on rejecting.
pub mod code {
    /// BoundBox.
    pub const BOUND_BOX: i32 = 1;
    /// Sum.
    pub const SUM: i32 = 2;
    /// Table.
    pub const TABLE: i32 = 3;
    /// GradTable.
    pub const GRAD_TABLE: i32 = 7;
    /// SSum ("smart sum").
    pub const SSUM: i32 = 8;
    /// Mask.
    pub const MASK: i32 = 9;
    /// Block.
    pub const BLOCK: i32 = 10;
    /// VectorMagnitude (an extension: not in the original).
    pub const VECTOR_MAGNITUDE: i32 = 11;
    /// CurlMagnitude (an extension: not in the original).
    pub const CURL_MAGNITUDE: i32 = 12;
    /// RgbDirect (an extension: not in the original).
    pub const RGB_DIRECT: i32 = 13;
    /// The codes the original VFleet loads, in order.
    pub const ORIGINAL: [i32; 7] = [BOUND_BOX, SUM, TABLE, GRAD_TABLE, SSUM, MASK, BLOCK];
    /// The codes of this VFleet's extensions, in order.
    pub const EXTENDED: [i32; 3] = [VECTOR_MAGNITUDE, CURL_MAGNITUDE, RGB_DIRECT];

    /// The kind name of a loadable code (`Table` for 3, `CurlMagnitude` for 12), `None`
    /// for any other.
    pub fn kind_name(code: i32) -> Option<&'static str> {
        Some(match code {
            BOUND_BOX => "BoundBox",
            SUM => "Sum",
            TABLE => "Table",
            GRAD_TABLE => "GradTable",
            SSUM => "SSum",
            MASK => "Mask",
            BLOCK => "Block",
            VECTOR_MAGNITUDE => "VectorMagnitude",
            CURL_MAGNITUDE => "CurlMagnitude",
            RGB_DIRECT => "RgbDirect",
            _ => return None,
        })
    }
}

/// A 256-entry colour table indexed by a data byte, bound to one data volume.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Table {
    /// 0-based position in the session's data-volume list, as written in the file. An
    /// out-of-range value means "the first volume" when bound; it is kept and written back
    /// unchanged.
    pub dvol: i32,
    /// Straight (not premultiplied) colours, one per byte value.
    pub entries: Vec<Rgba8>,
}

impl Table {
    /// A table of 256 transparent-black entries bound to volume `dvol`.
    pub fn new(dvol: i32) -> Self {
        Table {
            dvol,
            entries: vec![Rgba8::CLEAR; 256],
        }
    }
}

/// A weighted child of a Sum or SSum.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Weighted {
    /// The weight (a 32-bit float, as in the original).
    pub weight: f32,
    /// The child function.
    pub tfun: TransferFunction,
}

/// A Mask: the input child's opacity scaled by the mask child's opacity (semantics §2.6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mask {
    /// Multiplies the mask child's alpha.
    pub mask_weight: f32,
    /// Multiplies the mask factor (not the input colour).
    pub input_weight: f32,
    /// The mask child (consumes the first volumes); absent children make the Mask output
    /// transparent black (quirk C-15 fixed).
    pub mask: Option<Box<TransferFunction>>,
    /// The input child.
    pub input: Option<Box<TransferFunction>>,
}

/// A Block: a constant colour inside (or outside) a box given as fractions of the full
/// volume's extent along each axis (0 = min face, 1 = max face) (semantics §2.7).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Block {
    /// Minimum fractions `(fx, fy, fz)`.
    pub min: [f32; 3],
    /// Maximum fractions.
    pub max: [f32; 3],
    /// The colour given to covered voxels.
    pub color: Rgba8,
    /// True: colour the inside of the block; false: the outside.
    pub inside: bool,
}

/// One node of a transfer-function tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum TransferFunction {
    /// Type 1: the coloured edges of the volume's bounding box.
    BoundBox,
    /// Type 2: saturating sum of weighted children.
    Sum(Vec<Weighted>),
    /// Type 3: colour table lookup.
    Table(Table),
    /// Type 7: colour table whose alpha is scaled by the relative gradient magnitude.
    GradTable(Table),
    /// Type 8: "smart sum", an opacity-weighted average with probabilistic union of
    /// opacities.
    SSum(Vec<Weighted>),
    /// Type 9: opacity of the input scaled by the mask.
    Mask(Mask),
    /// Type 10: a constant-colour block.
    Block(Block),
    /// Type 11 (extension): a table indexed by the byte of the vector magnitude `|v|` of
    /// three component volumes.
    VectorMagnitude(VectorTable),
    /// Type 12 (extension): a table indexed by the byte of the curl magnitude `|∇×v|` of
    /// three velocity-component volumes.
    CurlMagnitude(VectorTable),
    /// Type 13 (extension): colour straight from three volumes, opacity from a table.
    RgbDirect(RgbDirect),
}

impl TransferFunction {
    /// A Sum of `nodes`, each with weight 1 (the usual way to add a BoundBox to a table:
    /// `sum_of([TransferFunction::Table(t), TransferFunction::BoundBox])`).
    pub fn sum_of(nodes: impl IntoIterator<Item = TransferFunction>) -> TransferFunction {
        TransferFunction::Sum(
            nodes
                .into_iter()
                .map(|tfun| Weighted { weight: 1.0, tfun })
                .collect(),
        )
    }

    /// The type code written in `.tfn` files.
    pub fn type_code(&self) -> i32 {
        match self {
            TransferFunction::BoundBox => code::BOUND_BOX,
            TransferFunction::Sum(_) => code::SUM,
            TransferFunction::Table(_) => code::TABLE,
            TransferFunction::GradTable(_) => code::GRAD_TABLE,
            TransferFunction::SSum(_) => code::SSUM,
            TransferFunction::Mask(_) => code::MASK,
            TransferFunction::Block(_) => code::BLOCK,
            TransferFunction::VectorMagnitude(_) => code::VECTOR_MAGNITUDE,
            TransferFunction::CurlMagnitude(_) => code::CURL_MAGNITUDE,
            TransferFunction::RgbDirect(_) => code::RGB_DIRECT,
        }
    }

    /// The name of the node's kind: `Table`, `GradTable`, `Sum`, `SSum`, `Mask`, `Block`,
    /// `BoundBox`, `VectorMagnitude`, `CurlMagnitude` or `RgbDirect`.
    pub fn kind_name(&self) -> &'static str {
        code::kind_name(self.type_code()).unwrap_or("?")
    }

    /// The number of data volumes this subtree consumes: 1 per Table/GradTable, 3 per
    /// VectorMagnitude/CurlMagnitude, 3 or 4 per RgbDirect (4 with an opacity volume), 0
    /// for BoundBox/Block, the sum over children otherwise.
    pub fn ndata(&self) -> usize {
        match self {
            TransferFunction::BoundBox | TransferFunction::Block(_) => 0,
            TransferFunction::Table(_) | TransferFunction::GradTable(_) => 1,
            TransferFunction::VectorMagnitude(_) | TransferFunction::CurlMagnitude(_) => 3,
            TransferFunction::RgbDirect(r) => r.ndata(),
            TransferFunction::Sum(c) | TransferFunction::SSum(c) => {
                c.iter().map(|w| w.tfun.ndata()).sum()
            }
            TransferFunction::Mask(m) => {
                m.mask.as_ref().map_or(0, |t| t.ndata()) + m.input.as_ref().map_or(0, |t| t.ndata())
            }
        }
    }

    /// The data-volume list this tree reads, as positions in the session's list of
    /// `nvolumes` loaded volumes: depth first (Sum children in order; Mask: mask subtree
    /// first), one entry per Table/GradTable, the x, y, z component volumes of a vector
    /// kind, the red, green, blue (and opacity) volumes of an RgbDirect; out-of-range
    /// `dvol` → 0 (semantics §2.1).
    pub fn bind(&self, nvolumes: usize) -> Vec<usize> {
        let mut out = Vec::new();
        self.bind_into(nvolumes, &mut out);
        out
    }

    fn bind_into(&self, n: usize, out: &mut Vec<usize>) {
        let bound = |d: i32| {
            if d >= 0 && (d as usize) < n {
                d as usize
            } else {
                0
            }
        };
        match self {
            TransferFunction::Table(t) | TransferFunction::GradTable(t) => out.push(bound(t.dvol)),
            TransferFunction::VectorMagnitude(v) | TransferFunction::CurlMagnitude(v) => {
                out.extend(v.dvols.map(bound))
            }
            TransferFunction::RgbDirect(r) => {
                out.extend(r.dvols.map(bound));
                out.extend(r.alpha_dvol.map(bound));
            }
            TransferFunction::Sum(c) | TransferFunction::SSum(c) => {
                c.iter().for_each(|w| w.tfun.bind_into(n, out))
            }
            TransferFunction::Mask(m) => {
                if let Some(t) = &m.mask {
                    t.bind_into(n, out)
                }
                if let Some(t) = &m.input {
                    t.bind_into(n, out)
                }
            }
            TransferFunction::BoundBox | TransferFunction::Block(_) => {}
        }
    }

    /// After the data-volume list changed to `nvolumes` entries, resets every data-volume
    /// index beyond the end to 0 (semantics §3.6).
    pub fn reset_stale_indices(&mut self, nvolumes: usize) {
        let reset = |d: &mut i32| {
            if *d >= 0 && *d as usize >= nvolumes {
                *d = 0;
            }
        };
        match self {
            TransferFunction::Table(t) | TransferFunction::GradTable(t) => reset(&mut t.dvol),
            TransferFunction::VectorMagnitude(v) | TransferFunction::CurlMagnitude(v) => {
                v.dvols.iter_mut().for_each(reset)
            }
            TransferFunction::RgbDirect(r) => {
                r.dvols.iter_mut().for_each(reset);
                r.alpha_dvol.iter_mut().for_each(reset);
            }
            TransferFunction::Sum(c) | TransferFunction::SSum(c) => c
                .iter_mut()
                .for_each(|w| w.tfun.reset_stale_indices(nvolumes)),
            TransferFunction::Mask(m) => {
                for t in [&mut m.mask, &mut m.input].into_iter().flatten() {
                    t.reset_stale_indices(nvolumes)
                }
            }
            TransferFunction::BoundBox | TransferFunction::Block(_) => {}
        }
    }

    /// Whether this subtree holds a vector kind whose magnitude range is automatic
    /// ([`VectorTable::is_auto`]); see [`TransferFunction::resolve_ranges`].
    pub fn has_auto_range(&self) -> bool {
        match self {
            TransferFunction::VectorMagnitude(v) | TransferFunction::CurlMagnitude(v) => {
                v.is_auto()
            }
            TransferFunction::Sum(c) | TransferFunction::SSum(c) => {
                c.iter().any(|w| w.tfun.has_auto_range())
            }
            TransferFunction::Mask(m) => [&m.mask, &m.input]
                .into_iter()
                .flatten()
                .any(|t| t.has_auto_range()),
            _ => false,
        }
    }

    /// Replaces every automatic magnitude range of a vector kind in this subtree by
    /// `[0, the largest magnitude]` over the whole volumes `vols` (the bound list, as for
    /// [`TransferFunction::eval_row`]; see [`vector`] for why). Call it with the whole
    /// volumes before the function is handed to renderers that hold parts, so that every
    /// part colours with the same bytes. Volumes with fewer voxels than the first, or too
    /// few volumes, leave the ranges as they are.
    pub fn resolve_ranges(&mut self, vols: &[&crate::volume::DataVolume]) {
        if vols.len() < self.ndata() {
            return;
        }
        match self {
            TransferFunction::VectorMagnitude(v) => v.resolve(vols, vector::Quantity::Magnitude),
            TransferFunction::CurlMagnitude(v) => v.resolve(vols, vector::Quantity::Curl),
            TransferFunction::Sum(c) | TransferFunction::SSum(c) => {
                let mut off = 0;
                for w in c {
                    let n = w.tfun.ndata();
                    w.tfun.resolve_ranges(&vols[off..off + n]);
                    off += n;
                }
            }
            TransferFunction::Mask(m) => {
                let mut off = 0;
                for t in [&mut m.mask, &mut m.input].into_iter().flatten() {
                    let n = t.ndata();
                    t.resolve_ranges(&vols[off..off + n]);
                    off += n;
                }
            }
            _ => {}
        }
    }
}
