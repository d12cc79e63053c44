//! The messages between renderers, mirroring the original's renderer interface.
//!
//! Every message is a plain serde type, so that the same value can travel through an actix
//! mailbox or, serialised, to another process. Data volumes travel behind an `Arc` in
//! process (serde serialises the contents).

use actix::Message;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::sync::Arc;
use vfleet::grid::Grid;
use vfleet::image::Image;
use vfleet::partition::Brick;
use vfleet::primitives::Primitives;
use vfleet::render::{RayStates, RenderSettings, ScreenRect, View};
use vfleet::sample::{Border, Straddling};
use vfleet::tfun::TransferFunction;
use vfleet::volume::{DataVolume, ValueRange};

/// Who sent a message: the renderer's kind and its position in the renderer tree
/// (`index` of `count` leaves, 1-based), printed as `raycaster 3/8`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct RendererId {
    /// `raycaster`, `compositor`, ...
    pub kind: String,
    /// 1-based position among the renderers of this kind.
    pub index: usize,
    /// How many renderers of this kind the tree has.
    pub count: usize,
}

impl RendererId {
    /// The single ray caster of local mode: `raycaster 1/1`.
    pub fn local() -> Self {
        RendererId {
            kind: "raycaster".into(),
            index: 1,
            count: 1,
        }
    }
}

impl fmt::Display for RendererId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}/{}", self.kind, self.index, self.count)
    }
}

/// Put a data volume at position `slot` (0-based) of the renderer's list, replacing the one
/// there; a slot at or past the end appends.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct SetVolume {
    /// 0-based position in the data-volume list.
    pub slot: usize,
    /// The renderer's own part of the volume: the whole volume, or for a renderer of a
    /// split tree its brick with the ghost layer around it (see [`Part`]).
    pub volume: Arc<DataVolume>,
    /// Where `volume` lies in the full volume; `None` when it is the whole volume.
    pub part: Option<Part>,
}

/// Where a renderer's part of a split volume lies (all in the full volume's voxel indices).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// The voxels the data holds: the owned brick grown by the ghost layer, clipped to the
    /// full volume.
    pub data: Brick,
    /// The voxels this renderer (or subtree) renders.
    pub owned: Brick,
    /// The full volume's grid (dimensions and box).
    pub full: Grid,
}

/// A data file on the renderers' machines, for each renderer of a tree to read its own
/// part of (`load_remote_data`, semantics §8.1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VolumeSource {
    /// The file (an optional `:/dataset` suffix names an HDF5 dataset), as the renderers'
    /// processes open it.
    pub path: String,
    /// The volume's name (the file's basename).
    pub name: String,
    /// The range the whole file's values convert to bytes with (semantics §3.2), from the
    /// header read, so that every part converts exactly as the whole would.
    pub range: ValueRange,
    /// The whole volume's `G_max` (per unit world length) when already known (the file
    /// read again); else each ray caster starts with its own part's until a
    /// [`SetMaxGradient`] comes.
    pub max_gradient: Option<f32>,
}

/// Read this renderer's part of a data file and put it at `slot` (0-based) of the list,
/// as a [`SetVolume`] with that part would: a compositor forwards it to each child with the
/// child's part, a ray caster reads the voxels `part.data` (its brick and the ghost layer)
/// from the file itself. Each ray caster answers with a [`PartRead`] (see
/// `crate::part_read`).
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct ReadVolume {
    /// 0-based position in the data-volume list.
    pub slot: usize,
    /// Names the load (the answers carry it).
    pub ticket: u64,
    /// The file.
    pub source: VolumeSource,
    /// Where this renderer's part lies in the full volume.
    pub part: Part,
    /// The grid of the voxels `part.data`, exactly as [`DataVolume::crop`] gives it along
    /// the tree (the full grid at the root; each compositor crops its own).
    pub grid: Grid,
}

/// What a ray caster read for a [`ReadVolume`], or why it could not.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartRead {
    /// The load's ticket.
    pub ticket: u64,
    /// The ray caster.
    pub from: RendererId,
    /// The voxels it read and holds, or the error text (which names the file).
    pub result: Result<PartFacts, String>,
}

/// What one ray caster holds of a volume read in part.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartFacts {
    /// The voxels read (its brick and the ghost layer), in full-volume indices.
    pub held: Brick,
    /// Bytes of voxel data read and held (one per voxel).
    pub bytes: u64,
    /// `G_max` over the voxels it owns (per unit world length): the largest over every ray
    /// caster is the whole volume's.
    pub max_gradient: f32,
}

/// Set `G_max` of the volume at `slot` (the whole volume's, per unit world length) in
/// every ray caster: after a [`ReadVolume`], each knew only its own part's.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct SetMaxGradient {
    /// 0-based position in the data-volume list.
    pub slot: usize,
    /// The whole volume's `G_max`.
    pub max_gradient: f32,
}

/// A band of whole image rows of a frame's view, on its way through the parts of a split
/// tree front to back (see the compositor module): the rays of rows `y0 .. y0 +
/// rays.height` (row 0 at the top), as the parts they have been through left them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tile {
    /// The tile's number in its frame (0-based; tiles are numbered from the top).
    pub index: usize,
    /// The tile's first image row (row 0 at the top of the view).
    pub y0: usize,
    /// The rays of its rows: `rays.width` is the view's width in pixels, `rays.height`
    /// the number of rows.
    pub rays: RayStates,
}

impl Tile {
    /// Whether every ray of the tile has ended (stopped by the Opacity Limit, or its walk
    /// over: it left the volume or passed yon): the parts behind would change none of
    /// them.
    pub fn all_ended(&self) -> bool {
        self.rays
            .states
            .iter()
            .all(|s| s.terminated || s.walk.phase == vfleet::render::WalkPhase::Ended)
    }
}

/// Continue the rays of one tile of a view through this renderer's part of the volume,
/// front to back, starting from what the parts in front of it left; `tile: None` says
/// that no more tiles of `frame` will come to this renderer. A split tree's renderers get
/// the tiles of a frame one by one, in order, then the end (see the compositor module).
/// Each tile is answered with a [`Traced`] carrying it, the end with a [`Traced`] without
/// one once every tile has been answered.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct Trace {
    /// Frame number.
    pub frame: u64,
    /// The tile's rays as they enter this part; `None`: the frame's end.
    pub tile: Option<Tile>,
}

/// The answer to [`Trace`]: a tile's rays as they leave this renderer's part, or (`tile:
/// None`) the answer to the frame's end, sent after every tile of the frame.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct Traced {
    /// Frame number.
    pub frame: u64,
    /// Who traced.
    pub from: RendererId,
    /// The tile's rays as they leave; `None`: this renderer is done with the frame.
    pub tile: Option<Tile>,
    /// The pixels (whole-view coordinates) whose rays met this part (and the parts before
    /// it in this subtree): of this tile, or of the whole frame with the end answer.
    pub rect: Option<ScreenRect>,
    /// Whether an [`Abort`] stopped the tracing (the rays hold what was finished).
    pub aborted: bool,
}

/// Make the sample volume current and report its border (the straddling-cell exchange
/// of a split tree, `vfleet::sample::Straddling`): sent down the tree by the root
/// compositor before the first frame after a change of data or transfer function.
/// Answered with [`Prepared`] (or [`RenderFailed`] for `frame`).
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct Prepare {
    /// The frame waiting for the exchange.
    pub frame: u64,
}

/// The answer to [`Prepare`]: the borders of every leaf of the answering subtree.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct Prepared {
    /// The frame waiting for the exchange.
    pub frame: u64,
    /// Who answers.
    pub from: RendererId,
    /// One border per leaf of the subtree.
    pub borders: Vec<Border>,
}

/// The straddling cells of the whole tree, computed by the root compositor from every
/// leaf's border; each leaf installs the ones its piece needs.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct Straddle {
    /// The frame waiting for the exchange.
    pub frame: u64,
    /// Every straddling cell.
    pub cells: Arc<Straddling>,
}

/// Remove the data volume at `slot` (0-based).
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct FreeVolume {
    /// 0-based position in the data-volume list.
    pub slot: usize,
}

/// Register a transfer function (the whole tree); the next render rebuilds the sample
/// volume.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct SetTransferFunction {
    /// The function.
    pub tfun: TransferFunction,
}

/// Set camera, model rotation and image size for the following renders.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct SetView {
    /// The view.
    pub view: View,
}

/// Set the rendering options, quality and opacity scale.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct SetSettings {
    /// The settings.
    pub settings: RenderSettings,
}

/// Set the geometric primitives drawn with the volume (object space) for the following
/// renders: every ray caster of the tree gets the whole set and draws the hits that fall
/// in its part (see `vfleet::primitives`).
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct SetPrimitives {
    /// The primitives (behind an `Arc` in process; serde serialises the contents).
    pub primitives: Arc<Primitives>,
}

/// Render frame `frame` with the current state; the answer is pushed back as
/// [`Rendered`] or [`RenderFailed`].
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct Render {
    /// Frame number, increasing.
    pub frame: u64,
}

/// Stop rendering frame `frame` (and any earlier one) as soon as possible; the partial
/// image is still delivered.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct Abort {
    /// The frame to abort.
    pub frame: u64,
}

/// A finished (or aborted) frame, pushed from child to parent.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct Rendered {
    /// The frame this image answers.
    pub frame: u64,
    /// Who rendered it.
    pub from: RendererId,
    /// The full-view image (premultiplied RGBA).
    pub image: Image,
    /// The rectangle the renderer touched, if any.
    pub rect: Option<ScreenRect>,
    /// Whether the render was aborted (the image is then partial).
    pub aborted: bool,
}

/// A render that could not be done, pushed from child to parent.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct RenderFailed {
    /// The frame it answers.
    pub frame: u64,
    /// Who failed.
    pub from: RendererId,
    /// What went wrong, for the user.
    pub text: String,
    /// Whether the renderer is unusable from now on.
    pub fatal: bool,
}

/// Severity of a log line.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum LogLevel {
    /// Progress and timing lines.
    Info,
    /// Something went wrong.
    Error,
}

/// One log line, from anyone to the Logger.
#[derive(Clone, Debug, Serialize, Deserialize, Message)]
#[rtype(result = "()")]
pub struct Log {
    /// Who wrote it (`None`: the user interface).
    pub from: Option<RendererId>,
    /// Severity.
    pub level: LogLevel,
    /// The text, e.g. `render complete: 0.012000u   0.000000s`.
    pub text: String,
}
