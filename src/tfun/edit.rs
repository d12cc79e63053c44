//! Editing a transfer-function tree node by node: what the original's transfer-function
//! editor did with its *Add*, *Delete* and *Set* buttons (semantics §10.2), as plain
//! operations on a [`TransferFunction`].
//!
//! A node is named by its [`NodePath`]: the 0-based child indices from the root. In a
//! Sum or SSum child `i` is the `i`-th weighted child; in a Mask child 0 is the **mask**
//! child and child 1 the **input** child. The empty path is the root.
//!
//! Every operation either succeeds completely or changes nothing and returns an
//! [`EditError`] that names the path and says why.
//!
//! The default node of each kind ([`TransferFunction::default_of`]), chosen so that a new
//! node shows something sensible before it is edited:
//!
//! | kind | default |
//! |---|---|
//! | Table | data volume 0; entry `v` = `(v, v, v, v)`: a grey ramp whose opacity rises with the value |
//! | GradTable | the same table (the opacity is then scaled by the relative gradient) |
//! | Sum, SSum | no children |
//! | Mask | mask and input weights 1, both children absent |
//! | Block | the middle half of the volume: fractions 0.25 to 0.75 on every axis, opaque white `(255, 255, 255, 255)`, colouring the inside |
//! | BoundBox | (no parameters) |
//! | VectorMagnitude, CurlMagnitude | components on data volumes 0, 1, 2; automatic range (`0 0`: see [`super::vector`]); the grey-ramp table of a Table |
//! | RgbDirect | colour from data volumes 0, 1, 2; no opacity volume; opacity table the identity (`alpha[b] = b`, indexed by the brightest channel) |

use super::{Block, Mask, RgbDirect, Table, TransferFunction, VectorTable, Weighted};
use crate::color::Rgba8;
use std::fmt;

/// The path of a node in a transfer-function tree: 0-based child indices from the root
/// (Sum/SSum: child `i`; Mask: 0 = mask child, 1 = input child). Displayed as a Tcl list
/// in braces: `{}` for the root, `{0 1}` for the second child of the first child.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct NodePath(pub Vec<usize>);

impl NodePath {
    /// The root's path (no indices).
    pub fn root() -> Self {
        NodePath(Vec::new())
    }

    /// This path extended by child index `i`.
    pub fn child(&self, i: usize) -> Self {
        let mut v = self.0.clone();
        v.push(i);
        NodePath(v)
    }

    /// The indices.
    pub fn as_slice(&self) -> &[usize] {
        &self.0
    }

    /// Whether this is the root's path.
    pub fn is_root(&self) -> bool {
        self.0.is_empty()
    }

    /// The parent's path and this node's index in it; `None` for the root.
    pub fn split_last(&self) -> Option<(NodePath, usize)> {
        let (&last, rest) = self.0.split_last()?;
        Some((NodePath(rest.to_vec()), last))
    }
}

impl From<&[usize]> for NodePath {
    fn from(p: &[usize]) -> Self {
        NodePath(p.to_vec())
    }
}

impl From<Vec<usize>> for NodePath {
    fn from(p: Vec<usize>) -> Self {
        NodePath(p)
    }
}

impl fmt::Display for NodePath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self.0.iter().map(|i| i.to_string()).collect();
        write!(f, "{{{}}}", parts.join(" "))
    }
}

/// The kinds of node a user can create.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// A colour table on one data volume.
    Table,
    /// A colour table whose opacity is scaled by the relative gradient.
    GradTable,
    /// Saturating sum of weighted children.
    Sum,
    /// "Smart sum" of weighted children.
    SSum,
    /// The input child's opacity scaled by the mask child's.
    Mask,
    /// A constant-colour block.
    Block,
    /// The coloured edges of the volume's box.
    BoundBox,
    /// A colour table on the magnitude of three component volumes (extension).
    VectorMagnitude,
    /// A colour table on the curl magnitude of three velocity-component volumes
    /// (extension).
    CurlMagnitude,
    /// Colour from three volumes, opacity from a table (extension).
    RgbDirect,
}

impl NodeKind {
    /// Every kind, in the order the editor's *Add* menu lists them.
    pub const ALL: [NodeKind; 10] = [
        NodeKind::Table,
        NodeKind::GradTable,
        NodeKind::Sum,
        NodeKind::SSum,
        NodeKind::Mask,
        NodeKind::Block,
        NodeKind::BoundBox,
        NodeKind::VectorMagnitude,
        NodeKind::CurlMagnitude,
        NodeKind::RgbDirect,
    ];

    /// The kind's name, as [`TransferFunction::kind_name`] spells it.
    pub fn name(self) -> &'static str {
        match self {
            NodeKind::Table => "Table",
            NodeKind::GradTable => "GradTable",
            NodeKind::Sum => "Sum",
            NodeKind::SSum => "SSum",
            NodeKind::Mask => "Mask",
            NodeKind::Block => "Block",
            NodeKind::BoundBox => "BoundBox",
            NodeKind::VectorMagnitude => "VectorMagnitude",
            NodeKind::CurlMagnitude => "CurlMagnitude",
            NodeKind::RgbDirect => "RgbDirect",
        }
    }

    /// The kind of an existing node.
    pub fn of(tf: &TransferFunction) -> NodeKind {
        match tf {
            TransferFunction::Table(_) => NodeKind::Table,
            TransferFunction::GradTable(_) => NodeKind::GradTable,
            TransferFunction::Sum(_) => NodeKind::Sum,
            TransferFunction::SSum(_) => NodeKind::SSum,
            TransferFunction::Mask(_) => NodeKind::Mask,
            TransferFunction::Block(_) => NodeKind::Block,
            TransferFunction::BoundBox => NodeKind::BoundBox,
            TransferFunction::VectorMagnitude(_) => NodeKind::VectorMagnitude,
            TransferFunction::CurlMagnitude(_) => NodeKind::CurlMagnitude,
            TransferFunction::RgbDirect(_) => NodeKind::RgbDirect,
        }
    }
}

impl fmt::Display for NodeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for NodeKind {
    type Err = EditError;

    /// A kind by name, case-insensitive (`table`, `SSUM`, `BoundBox`, …).
    fn from_str(s: &str) -> Result<Self, EditError> {
        NodeKind::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| EditError::BadKind(s.to_string()))
    }
}

/// A colour channel of a table.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Red.
    R,
    /// Green.
    G,
    /// Blue.
    B,
    /// Alpha (opacity).
    A,
}

impl Channel {
    /// The channel's position in an [`Rgba8`] (0 = red … 3 = alpha).
    pub fn index(self) -> usize {
        match self {
            Channel::R => 0,
            Channel::G => 1,
            Channel::B => 2,
            Channel::A => 3,
        }
    }
}

impl std::str::FromStr for Channel {
    type Err = EditError;

    /// `r`, `g`, `b` or `a` (either case).
    fn from_str(s: &str) -> Result<Self, EditError> {
        match s.to_ascii_lowercase().as_str() {
            "r" => Ok(Channel::R),
            "g" => Ok(Channel::G),
            "b" => Ok(Channel::B),
            "a" => Ok(Channel::A),
            _ => Err(EditError::BadChannel(s.to_string())),
        }
    }
}

/// Why an edit could not be made. The Display text names the path and the reason.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    /// The parent exists but has no such child: `no child 3 at {0}: a Sum with 2 children`.
    #[error("no child {index} at {parent}: {why}")]
    NoChild {
        /// The parent's path.
        parent: NodePath,
        /// The missing child's index.
        index: usize,
        /// What the parent holds instead.
        why: String,
    },
    /// A path goes through a leaf: `{0 1} is a Table, which has no children`.
    #[error("{at} is a {kind}, which has no children")]
    Leaf {
        /// The leaf's path.
        at: NodePath,
        /// The leaf's kind.
        kind: &'static str,
    },
    /// The node is not of a kind the operation applies to: `{0} is a Sum, not a Table or
    /// GradTable`.
    #[error("{at} is a {kind}, not {want}")]
    WrongKind {
        /// The node's path.
        at: NodePath,
        /// The node's kind.
        kind: &'static str,
        /// The kinds the operation needs.
        want: &'static str,
    },
    /// A child was added to a Mask whose two slots are both taken.
    #[error("the Mask at {at} has both its children (mask and input) already")]
    MaskFull {
        /// The Mask's path.
        at: NodePath,
    },
    /// A weight was set for a node that has none of its own (the root, a Mask's child).
    #[error("{at} has no weight of its own: {why}")]
    NoWeight {
        /// The node's path.
        at: NodePath,
        /// Why not, and where its weight is set instead if anywhere.
        why: String,
    },
    /// The root cannot be removed from a tree by [`TransferFunction::remove`] (use
    /// [`delete`] on the `Option` holding it).
    #[error("the root cannot be removed from its own tree")]
    RemoveRoot,
    /// There is no transfer function to edit.
    #[error("no transfer function")]
    Empty,
    /// Table entries past the end of the table.
    #[error("entries {first} to {last} do not fit the table (entries 0 to 255)")]
    EntryRange {
        /// The first entry asked for.
        first: usize,
        /// The last entry asked for.
        last: usize,
    },
    /// A number that must be finite is NaN or infinite.
    #[error("{what} must be a finite number, not {value}")]
    NotFinite {
        /// Which number.
        what: &'static str,
        /// The value given.
        value: f32,
    },
    /// An unknown kind name.
    #[error("bad kind \"{0}\": must be Table, GradTable, Sum, SSum, Mask, Block, BoundBox, VectorMagnitude, CurlMagnitude, or RgbDirect")]
    BadKind(String),
    /// An unknown channel name.
    #[error("bad channel \"{0}\": must be r, g, b, or a")]
    BadChannel(String),
}

fn children_phrase(kind: &str, n: usize) -> String {
    match n {
        0 => format!("a {kind} with no children"),
        1 => format!("a {kind} with 1 child"),
        n => format!("a {kind} with {n} children"),
    }
}

fn mask_slot_name(i: usize) -> &'static str {
    if i == 0 {
        "mask"
    } else {
        "input"
    }
}

/// Why child `index` of `node` (at `parent`) does not exist, or `None` if it does.
fn missing_child(node: &TransferFunction, parent: &NodePath, index: usize) -> Option<EditError> {
    let no_child = |why: String| EditError::NoChild {
        parent: parent.clone(),
        index,
        why,
    };
    match node {
        TransferFunction::Sum(c) | TransferFunction::SSum(c) => {
            (index >= c.len()).then(|| no_child(children_phrase(node.kind_name(), c.len())))
        }
        TransferFunction::Mask(m) => match index {
            0 | 1 => {
                let slot = if index == 0 { &m.mask } else { &m.input };
                slot.is_none().then(|| {
                    no_child(format!(
                        "the Mask's {} slot is empty",
                        mask_slot_name(index)
                    ))
                })
            }
            _ => Some(no_child(
                "a Mask has only children 0 (mask) and 1 (input)".to_string(),
            )),
        },
        leaf => Some(EditError::Leaf {
            at: parent.clone(),
            kind: leaf.kind_name(),
        }),
    }
}

fn finite(what: &'static str, value: f32) -> Result<f32, EditError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(EditError::NotFinite { what, value })
    }
}

impl Table {
    /// The default table on data volume `dvol`: entry `v` is `(v, v, v, v)`, a grey ramp
    /// whose opacity rises with the data value.
    pub fn grey_ramp(dvol: i32) -> Table {
        Table {
            dvol,
            entries: (0..=255u8).map(|v| Rgba8::new(v, v, v, v)).collect(),
        }
    }

    /// Sets channel `channel` of entries `first`, `first + 1`, … to `values`. Fails,
    /// changing nothing, when the entries do not all lie in 0..=255.
    pub fn set_entries(
        &mut self,
        channel: Channel,
        first: usize,
        values: &[u8],
    ) -> Result<(), EditError> {
        let last = first + values.len().max(1) - 1;
        if last >= self.entries.len() {
            return Err(EditError::EntryRange { first, last });
        }
        let c = channel.index();
        for (e, &v) in self.entries[first..].iter_mut().zip(values) {
            e.0[c] = v;
        }
        Ok(())
    }
}

/// Clamps a pair of fractions to [0, 1] and orders them so that `lo ≤ hi`, as the
/// original's Block editor did with the values typed into it (semantics §10.3).
fn order_pair(a: f32, b: f32) -> (f32, f32) {
    let (a, b) = (a.clamp(0.0, 1.0), b.clamp(0.0, 1.0));
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

impl Block {
    /// The default Block: the middle half of the volume (fractions 0.25 to 0.75 on every
    /// axis), opaque white, colouring the inside.
    pub fn middle_half() -> Block {
        Block {
            min: [0.25; 3],
            max: [0.75; 3],
            color: Rgba8::new(255, 255, 255, 255),
            inside: true,
        }
    }

    /// Sets the minimum fractions. Each must be finite; every axis is then clamped to
    /// [0, 1] and, where the new minimum exceeds the maximum, the two are swapped (the
    /// original's editor reordered pairs so that min ≤ max).
    pub fn set_min(&mut self, min: [f32; 3]) -> Result<(), EditError> {
        for v in min {
            finite("a Block fraction", v)?;
        }
        for ((lo, hi), m) in self.min.iter_mut().zip(self.max.iter_mut()).zip(min) {
            (*lo, *hi) = order_pair(m, *hi);
        }
        Ok(())
    }

    /// Sets the maximum fractions, with the checks and reordering of [`Block::set_min`].
    pub fn set_max(&mut self, max: [f32; 3]) -> Result<(), EditError> {
        for v in max {
            finite("a Block fraction", v)?;
        }
        for ((lo, hi), m) in self.min.iter_mut().zip(self.max.iter_mut()).zip(max) {
            (*lo, *hi) = order_pair(*lo, m);
        }
        Ok(())
    }
}

impl VectorTable {
    /// The default vector node: components on data volumes 0, 1, 2, automatic range,
    /// the grey-ramp table of [`Table::grey_ramp`].
    pub fn grey_ramp() -> VectorTable {
        VectorTable {
            dvols: [0, 1, 2],
            range: [0.0, 0.0],
            entries: Table::grey_ramp(0).entries,
        }
    }

    /// Sets the magnitude range `[lo, hi]` (both finite; `hi ≤ lo` makes it automatic).
    pub fn set_range(&mut self, lo: f32, hi: f32) -> Result<(), EditError> {
        self.range = [
            finite("a magnitude range end", lo)?,
            finite("a magnitude range end", hi)?,
        ];
        Ok(())
    }
}

impl Mask {
    /// The default Mask: both weights 1, both children absent.
    pub fn empty() -> Mask {
        Mask {
            mask_weight: 1.0,
            input_weight: 1.0,
            mask: None,
            input: None,
        }
    }

    /// Sets the mask weight (must be finite).
    pub fn set_mask_weight(&mut self, w: f32) -> Result<(), EditError> {
        self.mask_weight = finite("the mask weight", w)?;
        Ok(())
    }

    /// Sets the input weight (must be finite).
    pub fn set_input_weight(&mut self, w: f32) -> Result<(), EditError> {
        self.input_weight = finite("the input weight", w)?;
        Ok(())
    }
}

impl TransferFunction {
    /// The default node of `kind` (see the [module documentation](self) for the table).
    pub fn default_of(kind: NodeKind) -> TransferFunction {
        match kind {
            NodeKind::Table => TransferFunction::Table(Table::grey_ramp(0)),
            NodeKind::GradTable => TransferFunction::GradTable(Table::grey_ramp(0)),
            NodeKind::Sum => TransferFunction::Sum(Vec::new()),
            NodeKind::SSum => TransferFunction::SSum(Vec::new()),
            NodeKind::Mask => TransferFunction::Mask(Mask::empty()),
            NodeKind::Block => TransferFunction::Block(Block::middle_half()),
            NodeKind::BoundBox => TransferFunction::BoundBox,
            NodeKind::VectorMagnitude => {
                TransferFunction::VectorMagnitude(VectorTable::grey_ramp())
            }
            NodeKind::CurlMagnitude => TransferFunction::CurlMagnitude(VectorTable::grey_ramp()),
            NodeKind::RgbDirect => TransferFunction::RgbDirect(RgbDirect::new([0, 1, 2])),
        }
    }

    /// The node at `path`.
    pub fn node(&self, path: &[usize]) -> Result<&TransferFunction, EditError> {
        let mut node = self;
        for (depth, &i) in path.iter().enumerate() {
            let here = NodePath::from(&path[..depth]);
            if let Some(e) = missing_child(node, &here, i) {
                return Err(e);
            }
            node = match node {
                TransferFunction::Sum(c) | TransferFunction::SSum(c) => &c[i].tfun,
                TransferFunction::Mask(m) => {
                    let slot = if i == 0 { &m.mask } else { &m.input };
                    slot.as_deref().expect("checked by missing_child")
                }
                _ => unreachable!("checked by missing_child"),
            };
        }
        Ok(node)
    }

    /// The node at `path`, for changing it.
    pub fn node_mut(&mut self, path: &[usize]) -> Result<&mut TransferFunction, EditError> {
        let mut node = self;
        for (depth, &i) in path.iter().enumerate() {
            let here = NodePath::from(&path[..depth]);
            if let Some(e) = missing_child(node, &here, i) {
                return Err(e);
            }
            node = match node {
                TransferFunction::Sum(c) | TransferFunction::SSum(c) => &mut c[i].tfun,
                TransferFunction::Mask(m) => {
                    let slot = if i == 0 { &mut m.mask } else { &mut m.input };
                    slot.as_deref_mut().expect("checked by missing_child")
                }
                _ => unreachable!("checked by missing_child"),
            };
        }
        Ok(node)
    }

    /// The table of the Table or GradTable at `path`.
    pub fn table_mut(&mut self, path: &[usize]) -> Result<&mut Table, EditError> {
        match self.node_mut(path)? {
            TransferFunction::Table(t) | TransferFunction::GradTable(t) => Ok(t),
            other => Err(wrong_kind(path, other, "a Table or GradTable")),
        }
    }

    /// The VectorMagnitude or CurlMagnitude at `path`.
    pub fn vector_mut(&mut self, path: &[usize]) -> Result<&mut VectorTable, EditError> {
        match self.node_mut(path)? {
            TransferFunction::VectorMagnitude(v) | TransferFunction::CurlMagnitude(v) => Ok(v),
            other => Err(wrong_kind(
                path,
                other,
                "a VectorMagnitude or CurlMagnitude",
            )),
        }
    }

    /// The RgbDirect at `path`.
    pub fn rgb_mut(&mut self, path: &[usize]) -> Result<&mut RgbDirect, EditError> {
        match self.node_mut(path)? {
            TransferFunction::RgbDirect(r) => Ok(r),
            other => Err(wrong_kind(path, other, "an RgbDirect")),
        }
    }

    /// Sets channel `channel` of entries `first`, `first + 1`, … of the table of the node
    /// at `path`: a Table, GradTable, VectorMagnitude or CurlMagnitude (any channel), or
    /// the opacity table of an RgbDirect (channel `a` only: its colour is the data's).
    pub fn set_table_entries(
        &mut self,
        path: &[usize],
        channel: Channel,
        first: usize,
        values: &[u8],
    ) -> Result<(), EditError> {
        match self.node_mut(path)? {
            TransferFunction::Table(t) | TransferFunction::GradTable(t) => {
                t.set_entries(channel, first, values)
            }
            TransferFunction::VectorMagnitude(v) | TransferFunction::CurlMagnitude(v) => {
                let mut t = Table {
                    dvol: 0,
                    entries: std::mem::take(&mut v.entries),
                };
                let r = t.set_entries(channel, first, values);
                v.entries = t.entries;
                r
            }
            TransferFunction::RgbDirect(r) if channel == Channel::A => {
                let last = first + values.len().max(1) - 1;
                if last >= r.alpha.len() {
                    return Err(EditError::EntryRange { first, last });
                }
                r.alpha[first..first + values.len()].copy_from_slice(values);
                Ok(())
            }
            other => Err(wrong_kind(
                path,
                other,
                "a Table, GradTable, VectorMagnitude, CurlMagnitude or (channel a) RgbDirect",
            )),
        }
    }

    /// The Mask at `path`.
    pub fn mask_mut(&mut self, path: &[usize]) -> Result<&mut Mask, EditError> {
        match self.node_mut(path)? {
            TransferFunction::Mask(m) => Ok(m),
            other => Err(wrong_kind(path, other, "a Mask")),
        }
    }

    /// The Block at `path`.
    pub fn block_mut(&mut self, path: &[usize]) -> Result<&mut Block, EditError> {
        match self.node_mut(path)? {
            TransferFunction::Block(b) => Ok(b),
            other => Err(wrong_kind(path, other, "a Block")),
        }
    }

    /// Adds `child` to the node at `path` and returns the child's path: appended with
    /// weight 1 to a Sum or SSum; put in the first empty slot of a Mask (the mask slot
    /// first, then the input slot). Any other node cannot take children.
    pub fn add_child(
        &mut self,
        path: &[usize],
        child: TransferFunction,
    ) -> Result<NodePath, EditError> {
        let at = NodePath::from(path);
        match self.node_mut(path)? {
            TransferFunction::Sum(c) | TransferFunction::SSum(c) => {
                c.push(Weighted {
                    weight: 1.0,
                    tfun: child,
                });
                Ok(at.child(c.len() - 1))
            }
            TransferFunction::Mask(m) => {
                if m.mask.is_none() {
                    m.mask = Some(Box::new(child));
                    Ok(at.child(0))
                } else if m.input.is_none() {
                    m.input = Some(Box::new(child));
                    Ok(at.child(1))
                } else {
                    Err(EditError::MaskFull { at })
                }
            }
            leaf => Err(EditError::Leaf {
                at,
                kind: leaf.kind_name(),
            }),
        }
    }

    /// Removes the node at `path` (not the root) and returns it. A Sum/SSum child is taken
    /// out of the list, so later children move up one place; a Mask child leaves its slot
    /// empty.
    pub fn remove(&mut self, path: &[usize]) -> Result<TransferFunction, EditError> {
        let (&i, parent) = path.split_last().ok_or(EditError::RemoveRoot)?;
        self.node(path)?; // every step exists
        match self.node_mut(parent)? {
            TransferFunction::Sum(c) | TransferFunction::SSum(c) => Ok(c.remove(i).tfun),
            TransferFunction::Mask(m) => {
                let slot = if i == 0 { &mut m.mask } else { &mut m.input };
                Ok(*slot.take().expect("checked by node"))
            }
            _ => unreachable!("checked by node"),
        }
    }

    /// Sets the weight of the node at `path` within its Sum or SSum parent (must be
    /// finite). The root and a Mask's children have no weight of their own.
    pub fn set_weight(&mut self, path: &[usize], weight: f32) -> Result<(), EditError> {
        let at = NodePath::from(path);
        let Some((parent, i)) = at.split_last() else {
            return Err(EditError::NoWeight {
                at,
                why: "it is the root".into(),
            });
        };
        self.node(path)?;
        let weight = finite("a weight", weight)?;
        match self.node_mut(parent.as_slice())? {
            TransferFunction::Sum(c) | TransferFunction::SSum(c) => {
                c[i].weight = weight;
                Ok(())
            }
            TransferFunction::Mask(_) => Err(EditError::NoWeight {
                at,
                why: format!(
                    "it is the {} child of the Mask at {parent}, which has the {} parameter instead",
                    mask_slot_name(i),
                    if i == 0 { "mask_weight" } else { "input_weight" }
                ),
            }),
            _ => unreachable!("checked by node"),
        }
    }

    /// The weight of the node at `path` within its Sum or SSum parent, if it has one.
    pub fn weight_of(&self, path: &[usize]) -> Result<Option<f32>, EditError> {
        self.node(path)?;
        let Some((&i, parent)) = path.split_last() else {
            return Ok(None);
        };
        Ok(match self.node(parent)? {
            TransferFunction::Sum(c) | TransferFunction::SSum(c) => Some(c[i].weight),
            _ => None,
        })
    }
}

fn wrong_kind(path: &[usize], node: &TransferFunction, want: &'static str) -> EditError {
    EditError::WrongKind {
        at: NodePath::from(path),
        kind: node.kind_name(),
        want,
    }
}

/// Removes the node at `path` from the tree held in `root` and returns it: the empty
/// path takes the whole tree (leaving `None`), any other path is
/// [`TransferFunction::remove`].
pub fn delete(
    root: &mut Option<TransferFunction>,
    path: &[usize],
) -> Result<TransferFunction, EditError> {
    if path.is_empty() {
        return root.take().ok_or(EditError::Empty);
    }
    root.as_mut().ok_or(EditError::Empty)?.remove(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree() -> TransferFunction {
        // {}: Sum [ {0}: Sum [ {0 0}: BoundBox, {0 1}: Table ], {1}: Mask(Block, -) ]
        let mut mask = Mask::empty();
        mask.mask = Some(Box::new(TransferFunction::Block(Block::middle_half())));
        TransferFunction::sum_of([
            TransferFunction::sum_of([
                TransferFunction::BoundBox,
                TransferFunction::default_of(NodeKind::Table),
            ]),
            TransferFunction::Mask(mask),
        ])
    }

    #[test]
    fn paths_display_as_tcl_lists() {
        assert_eq!(NodePath::root().to_string(), "{}");
        assert_eq!(NodePath(vec![0, 1]).to_string(), "{0 1}");
        assert_eq!(NodePath(vec![2]).split_last(), Some((NodePath::root(), 2)));
        assert_eq!(NodePath::root().split_last(), None);
    }

    #[test]
    fn lookup_follows_sum_and_mask_children() {
        let t = tree();
        assert_eq!(t.node(&[]).unwrap(), &t);
        assert_eq!(t.node(&[0, 0]).unwrap(), &TransferFunction::BoundBox);
        assert_eq!(t.node(&[0, 1]).unwrap().kind_name(), "Table");
        assert_eq!(t.node(&[1, 0]).unwrap().kind_name(), "Block");
        let mut t2 = t.clone();
        assert_eq!(t2.node_mut(&[1, 0]).unwrap().kind_name(), "Block");
    }

    #[test]
    fn lookup_errors_name_the_path_and_the_reason() {
        let t = tree();
        let msg = |p: &[usize]| t.node(p).unwrap_err().to_string();
        assert_eq!(msg(&[0, 3]), "no child 3 at {0}: a Sum with 2 children");
        assert_eq!(msg(&[0, 1, 0]), "{0 1} is a Table, which has no children");
        assert_eq!(
            msg(&[1, 1]),
            "no child 1 at {1}: the Mask's input slot is empty"
        );
        assert_eq!(
            msg(&[1, 2]),
            "no child 2 at {1}: a Mask has only children 0 (mask) and 1 (input)"
        );
        assert_eq!(msg(&[5]), "no child 5 at {}: a Sum with 2 children");
        let empty = TransferFunction::default_of(NodeKind::SSum);
        assert_eq!(
            empty.node(&[0]).unwrap_err().to_string(),
            "no child 0 at {}: a SSum with no children"
        );
        let mut t = t;
        assert_eq!(
            t.node_mut(&[0, 0, 0]).unwrap_err().to_string(),
            "{0 0} is a BoundBox, which has no children"
        );
    }

    #[test]
    fn defaults_are_as_documented() {
        let TransferFunction::Table(t) = TransferFunction::default_of(NodeKind::Table) else {
            panic!()
        };
        assert_eq!(t.dvol, 0);
        assert_eq!(t.entries.len(), 256);
        assert_eq!(t.entries[0], Rgba8::CLEAR);
        assert_eq!(t.entries[200], Rgba8::new(200, 200, 200, 200));
        assert!(matches!(
            TransferFunction::default_of(NodeKind::GradTable),
            TransferFunction::GradTable(g) if g == t
        ));
        assert_eq!(
            TransferFunction::default_of(NodeKind::Sum),
            TransferFunction::Sum(vec![])
        );
        assert_eq!(
            TransferFunction::default_of(NodeKind::Block),
            TransferFunction::Block(Block {
                min: [0.25; 3],
                max: [0.75; 3],
                color: Rgba8::new(255, 255, 255, 255),
                inside: true
            })
        );
        assert_eq!(
            TransferFunction::default_of(NodeKind::Mask),
            TransferFunction::Mask(Mask {
                mask_weight: 1.0,
                input_weight: 1.0,
                mask: None,
                input: None
            })
        );
        for k in NodeKind::ALL {
            assert_eq!(NodeKind::of(&TransferFunction::default_of(k)), k);
            assert_eq!(TransferFunction::default_of(k).kind_name(), k.name());
        }
    }

    #[test]
    fn kinds_and_channels_parse_case_insensitively() {
        assert_eq!("table".parse::<NodeKind>().unwrap(), NodeKind::Table);
        assert_eq!("SSUM".parse::<NodeKind>().unwrap(), NodeKind::SSum);
        assert_eq!("boundbox".parse::<NodeKind>().unwrap(), NodeKind::BoundBox);
        assert_eq!(
            "Cone".parse::<NodeKind>().unwrap_err().to_string(),
            "bad kind \"Cone\": must be Table, GradTable, Sum, SSum, Mask, Block, BoundBox, VectorMagnitude, CurlMagnitude, or RgbDirect"
        );
        assert_eq!("A".parse::<Channel>().unwrap(), Channel::A);
        assert_eq!("g".parse::<Channel>().unwrap().index(), 1);
        assert_eq!(
            "x".parse::<Channel>().unwrap_err().to_string(),
            "bad channel \"x\": must be r, g, b, or a"
        );
    }

    #[test]
    fn add_appends_to_sums_and_fills_mask_slots_in_order() {
        let mut t = tree();
        let p = t.add_child(&[0], TransferFunction::BoundBox).unwrap();
        assert_eq!(p, NodePath(vec![0, 2]));
        assert_eq!(t.weight_of(&[0, 2]).unwrap(), Some(1.0));
        let p = t
            .add_child(&[1], TransferFunction::default_of(NodeKind::Table))
            .unwrap();
        assert_eq!(p, NodePath(vec![1, 1]));
        assert_eq!(
            t.add_child(&[1], TransferFunction::BoundBox)
                .unwrap_err()
                .to_string(),
            "the Mask at {1} has both its children (mask and input) already"
        );
        assert_eq!(
            t.add_child(&[0, 1], TransferFunction::BoundBox)
                .unwrap_err()
                .to_string(),
            "{0 1} is a Table, which has no children"
        );
        // An empty Mask fills the mask slot first.
        let mut m = TransferFunction::default_of(NodeKind::Mask);
        assert_eq!(
            m.add_child(&[], TransferFunction::BoundBox).unwrap(),
            NodePath(vec![0])
        );
        let TransferFunction::Mask(mm) = &m else {
            panic!()
        };
        assert!(mm.mask.is_some() && mm.input.is_none());
    }

    #[test]
    fn remove_and_delete() {
        let mut t = tree();
        let removed = t.remove(&[0, 0]).unwrap();
        assert_eq!(removed, TransferFunction::BoundBox);
        // The Table moved up.
        assert_eq!(t.node(&[0, 0]).unwrap().kind_name(), "Table");
        assert_eq!(t.remove(&[1, 0]).unwrap().kind_name(), "Block");
        assert_eq!(
            t.node(&[1, 0]).unwrap_err().to_string(),
            "no child 0 at {1}: the Mask's mask slot is empty"
        );
        assert_eq!(t.remove(&[]).unwrap_err(), EditError::RemoveRoot);
        let before = t.clone();
        assert!(t.remove(&[0, 4]).is_err());
        assert_eq!(t, before, "a failed remove changes nothing");
        let mut root = Some(t);
        assert_eq!(delete(&mut root, &[0]).unwrap().kind_name(), "Sum");
        assert_eq!(delete(&mut root, &[]).unwrap().kind_name(), "Sum");
        assert_eq!(root, None);
        assert_eq!(delete(&mut root, &[]).unwrap_err(), EditError::Empty);
        assert_eq!(delete(&mut root, &[0]).unwrap_err(), EditError::Empty);
    }

    #[test]
    fn weights_only_within_sums() {
        let mut t = tree();
        t.set_weight(&[0, 1], 0.5).unwrap();
        assert_eq!(t.weight_of(&[0, 1]).unwrap(), Some(0.5));
        assert_eq!(t.weight_of(&[]).unwrap(), None);
        assert_eq!(t.weight_of(&[1, 0]).unwrap(), None);
        assert_eq!(
            t.set_weight(&[], 2.0).unwrap_err().to_string(),
            "{} has no weight of its own: it is the root"
        );
        assert_eq!(
            t.set_weight(&[1, 0], 2.0).unwrap_err().to_string(),
            "{1 0} has no weight of its own: it is the mask child of the Mask at {1}, \
             which has the mask_weight parameter instead"
        );
        assert_eq!(
            t.set_weight(&[0, 1], f32::NAN).unwrap_err().to_string(),
            "a weight must be a finite number, not NaN"
        );
        assert_eq!(
            t.set_weight(&[0, 9], 1.0).unwrap_err().to_string(),
            "no child 9 at {0}: a Sum with 2 children"
        );
        assert_eq!(t.weight_of(&[0, 1]).unwrap(), Some(0.5));
    }

    #[test]
    fn table_entries_and_kind_checks() {
        let mut t = tree();
        let tab = t.table_mut(&[0, 1]).unwrap();
        tab.set_entries(Channel::A, 10, &[1, 2, 3]).unwrap();
        assert_eq!(tab.entries[10], Rgba8::new(10, 10, 10, 1));
        assert_eq!(tab.entries[12], Rgba8::new(12, 12, 12, 3));
        assert_eq!(tab.entries[13], Rgba8::new(13, 13, 13, 13));
        tab.set_entries(Channel::R, 255, &[7]).unwrap();
        assert_eq!(tab.entries[255].r(), 7);
        assert_eq!(
            tab.set_entries(Channel::G, 254, &[1, 2, 3])
                .unwrap_err()
                .to_string(),
            "entries 254 to 256 do not fit the table (entries 0 to 255)"
        );
        assert_eq!(tab.entries[254].g(), 254, "nothing changed");
        assert!(tab.set_entries(Channel::G, 256, &[]).is_err());
        assert_eq!(
            t.table_mut(&[0]).unwrap_err().to_string(),
            "{0} is a Sum, not a Table or GradTable"
        );
        assert_eq!(
            t.block_mut(&[0, 0]).unwrap_err().to_string(),
            "{0 0} is a BoundBox, not a Block"
        );
        assert_eq!(
            t.mask_mut(&[1, 0]).unwrap_err().to_string(),
            "{1 0} is a Block, not a Mask"
        );
        let m = t.mask_mut(&[1]).unwrap();
        m.set_mask_weight(0.5).unwrap();
        m.set_input_weight(2.0).unwrap();
        assert!(m.set_input_weight(f32::INFINITY).is_err());
        assert_eq!((m.mask_weight, m.input_weight), (0.5, 2.0));
    }

    #[test]
    fn block_fractions_clamped_and_ordered() {
        let mut b = Block::middle_half();
        b.set_min([0.1, 0.9, -1.0]).unwrap();
        assert_eq!(b.min, [0.1, 0.75, 0.0]);
        assert_eq!(b.max, [0.75, 0.9, 0.75]);
        b.set_max([2.0, 0.5, 0.0]).unwrap();
        assert_eq!(b.min, [0.1, 0.5, 0.0]);
        assert_eq!(b.max, [1.0, 0.75, 0.0]);
        let before = b.clone();
        assert_eq!(
            b.set_max([0.5, f32::NAN, 0.5]).unwrap_err().to_string(),
            "a Block fraction must be a finite number, not NaN"
        );
        assert_eq!(b, before);
    }
}
