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
use vfleet::render::{RayStates, RenderSettings, ScreenRect, View};
use vfleet::tfun::TransferFunction;
use vfleet::volume::DataVolume;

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
    /// Whether every ray of the tile has ended (been stopped by the Opacity Limit): the
    /// parts behind would change none of them.
    pub fn all_ended(&self) -> bool {
        self.rays.states.iter().all(|s| s.terminated)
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
