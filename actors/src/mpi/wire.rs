//! What travels between ranks: one [`Packet`] per MPI message, serialised with postcard.
//!
//! The renderer messages are carried as they are (the same serde types as in process),
//! except the two big ones, which travel in part:
//!
//! * the tiles of the pipeline ([`WireTile`]): a tile travels as its own rows only, and of
//!   those only the bounding rectangle of the rays that are not clear ([`Patch`]; a tile's
//!   rays that met nothing yet, like every ray going down to the first part, cost
//!   nothing). A tile is at most a few MB (see the compositor's tile size), far under
//!   MPI's 32-bit message count;
//! * images ([`ImagePatch`]): only the bounding rectangle of the non-transparent pixels.
//!
//! A data volume in a `SetVolume` is already the receiving subtree's own part (the parent
//! compositor cut it), so nothing more is trimmed there. A volume read remotely
//! (`load_remote_data`) travels as no voxel at all: a [`ReadVolume`] names the file and
//! each ray caster reads its own part there.
//!
//! A packet longer than the chunk limit travels in several MPI messages (see
//! [`super::chunk`]).

use crate::fault::{Fault, FaultKind};
use crate::messages::*;
use serde::{Deserialize, Serialize};
use std::time::Duration;
use vfleet::color::Rgba8;
use vfleet::grid::BBox;
use vfleet::image::Image;
use vfleet::render::{RayState, RayStates, ScreenRect};

/// Why a packet could not be read.
#[derive(Debug, thiserror::Error)]
pub enum WireError {
    /// The bytes are not a packet.
    #[error("cannot decode a packet: {0}")]
    Decode(#[from] postcard::Error),
    /// A patch does not fit the rays or image it patches.
    #[error("a patch of {0} does not fit its {1}×{2} base")]
    Misfit(String, usize, usize),
}

/// One message between two ranks.
#[derive(Debug, Serialize, Deserialize)]
pub enum Packet {
    /// Parent → child rank: build (replacing any earlier one) the subtree described.
    Build(BuildSpec),
    /// Parent → child rank: a renderer message for the subtree's root.
    Down {
        /// The tree generation it belongs to (later builds make earlier ones stale).
        gen: u64,
        /// The message.
        msg: DownMsg,
    },
    /// Child rank → parent: an answer of the subtree's root.
    Up {
        /// The generation of the subtree that answers.
        gen: u64,
        /// The answer.
        msg: UpMsg,
    },
    /// Any rank → rank 0: one formatted log line.
    Log {
        /// The rank that wrote it.
        rank: i32,
        /// The line, `[renderer] text`.
        line: String,
    },
    /// Rank 0 → the top renderer's rank: read this data file there (semantics §8.1).
    Open(OpenRequest),
    /// The top renderer's rank → rank 0: the answer to [`Packet::Open`].
    Opened {
        /// The request's ticket.
        ticket: u64,
        /// What was read, or why not.
        result: Result<RemoteMeta, String>,
    },
    /// A ray caster's rank → rank 0: what it read for a [`ReadVolume`], or why it could
    /// not.
    PartRead(PartRead),
    /// Rank 0 → every rank: how much have you sent so far?
    StatsRequest,
    /// The answer to [`Packet::StatsRequest`]: what this rank sent.
    Stats(super::Traffic),
    /// Rank 0 → every rank, every second: rank 0 is alive.
    Ping,
    /// Rank 0 → every rank: end the run.
    Quit,
    /// The answer to [`Packet::Quit`], sent just before the rank finalises MPI.
    QuitAck,
}

/// How to build a remote subtree: a piece of the `-n N` tree (semantics §7.3).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BuildSpec {
    /// The generation of the whole tree.
    pub gen: u64,
    /// Ray casters of the subtree.
    pub procs: usize,
    /// Depth of the subtree's root in the whole tree (picks the split axis).
    pub depth: usize,
    /// Ray casters numbered before this subtree.
    pub leaves_before: usize,
    /// Compositors numbered before this subtree.
    pub comps_before: usize,
    /// Ray casters of the whole tree (the `N` of `raycaster i/N`).
    pub total: usize,
    /// Threads per ray caster.
    pub threads: usize,
    /// Ranks the subtree may place its own remote children on.
    pub ranks: Vec<i32>,
    /// A fault for one ray caster (tests only).
    pub fault: Option<WireFault>,
}

/// [`Fault`] on the wire.
#[derive(Copy, Clone, Debug, Serialize, Deserialize)]
pub struct WireFault {
    /// Which ray caster (1-based).
    pub leaf: usize,
    /// Which frame.
    pub frame: u64,
    /// `None`: panic; `Some(ms)`: hang for at most `ms` milliseconds.
    pub hang_ms: Option<u64>,
}

impl From<Fault> for WireFault {
    fn from(f: Fault) -> Self {
        WireFault {
            leaf: f.leaf,
            frame: f.frame,
            hang_ms: match f.kind {
                FaultKind::Panic => None,
                FaultKind::Hang(d) => Some(d.as_millis() as u64),
            },
        }
    }
}

impl From<WireFault> for Fault {
    fn from(f: WireFault) -> Self {
        Fault {
            leaf: f.leaf,
            frame: f.frame,
            kind: match f.hang_ms {
                None => FaultKind::Panic,
                Some(ms) => FaultKind::Hang(Duration::from_millis(ms)),
            },
        }
    }
}

/// A renderer message going down to a remote subtree.
#[derive(Debug, Serialize, Deserialize)]
pub enum DownMsg {
    /// [`SetVolume`].
    SetVolume(SetVolume),
    /// The volume described by [`Packet::Open`] on the receiving rank, put at `slot`:
    /// the rank's subtree reads it there, each ray caster its own part.
    SetOpenedVolume {
        /// 0-based slot.
        slot: usize,
        /// The ticket of the [`Packet::Open`] that read it.
        ticket: u64,
        /// The request, to read the file's description again if it is no longer held.
        request: OpenRequest,
    },
    /// [`ReadVolume`].
    ReadVolume(ReadVolume),
    /// [`SetMaxGradient`].
    SetMaxGradient(SetMaxGradient),
    /// [`FreeVolume`].
    FreeVolume(FreeVolume),
    /// [`SetTransferFunction`].
    SetTfun(SetTransferFunction),
    /// [`SetView`].
    SetView(SetView),
    /// [`SetSettings`].
    SetSettings(SetSettings),
    /// [`SetPrimitives`].
    SetPrimitives(SetPrimitives),
    /// [`Render`].
    Render(Render),
    /// [`Trace`]: one tile, or the frame's end (`None`).
    Trace {
        /// Frame number.
        frame: u64,
        /// The tile's entering rays.
        tile: Option<WireTile>,
    },
    /// [`Abort`].
    Abort(Abort),
    /// [`Prepare`].
    Prepare(Prepare),
    /// [`Straddle`].
    Straddle(Straddle),
}

/// An answer coming up from a remote subtree.
#[derive(Debug, Serialize, Deserialize)]
pub enum UpMsg {
    /// [`Traced`]: one tile's leaving rays, or the end answer (`None`).
    Traced {
        /// Frame number.
        frame: u64,
        /// Who traced.
        from: RendererId,
        /// The tile.
        tile: Option<WireTile>,
        /// The pixels the subtree's parts met.
        rect: Option<ScreenRect>,
        /// Whether the frame was aborted.
        aborted: bool,
    },
    /// [`Rendered`], the image as the rectangle of its non-transparent pixels.
    Rendered {
        /// Frame number.
        frame: u64,
        /// Who rendered.
        from: RendererId,
        /// The image.
        image: ImagePatch,
        /// The touched rectangle.
        rect: Option<ScreenRect>,
        /// Whether the frame was aborted.
        aborted: bool,
    },
    /// [`RenderFailed`].
    Failed(RenderFailed),
    /// [`Prepared`].
    Prepared(Prepared),
}

/// A data file to read on the top renderer's rank (`load_remote_data`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OpenRequest {
    /// Names this request (and the volume it read).
    pub ticket: u64,
    /// The file's path on that rank.
    pub path: String,
    /// The world box the volume gets (semantics §3.4).
    pub bbox: BBox,
    /// The whole volume's `G_max` (per unit world length), once the ray casters that read
    /// it have told it; passed down when the file is read again (a rebuilt tree).
    pub max_gradient: Option<f32>,
}

/// What rank 0 learns of a volume read remotely: everything but the voxels.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RemoteMeta {
    /// The volume, with no voxels (`data` is empty; `max_gradient` is 0 until the ray
    /// casters have read their parts).
    pub shape: vfleet::volume::DataVolume,
    /// The file's description.
    pub info: vfleet::volume::VolumeInfo,
}

/// A [`Tile`] on the wire: its rows' rays as a [`Patch`] over clear rays.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WireTile {
    /// [`Tile::index`].
    pub index: usize,
    /// [`Tile::y0`] (image row, row 0 at the top).
    pub y0: usize,
    /// The tile's rays (`width` × rows) that are not clear.
    pub rays: Patch,
}

impl WireTile {
    /// `tile` for the wire.
    pub fn of(tile: &Tile) -> WireTile {
        WireTile {
            index: tile.index,
            y0: tile.y0,
            rays: Patch::diff(&tile.rays, None),
        }
    }

    /// The tile again.
    pub fn to_tile(&self) -> Result<Tile, WireError> {
        Ok(Tile {
            index: self.index,
            y0: self.y0,
            rays: self.rays.apply(None)?,
        })
    }
}

/// The rays of a view (or of a tile's rows) that differ from a base, as their bounding
/// rectangle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Patch {
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// The rectangle (`None`: nothing differs).
    pub rect: Option<ScreenRect>,
    /// The rays inside it, row-major.
    #[serde(with = "super::codec::rays")]
    pub states: Vec<RayState>,
}

/// Bit for bit the same ray (so that `-0.0` and NaNs are carried exactly), walk included:
/// a ray that gathered nothing in a part still moved on in its walk.
fn same(a: &RayState, b: &RayState) -> bool {
    a.terminated == b.terminated
        && a.rgba.map(f32::to_bits) == b.rgba.map(f32::to_bits)
        && a.walk.phase == b.walk.phase
        && a.walk.level == b.walk.level
        && a.walk.idx == b.walk.idx
        && a.walk.t.to_bits() == b.walk.t.to_bits()
        && a.corners == b.corners
}

/// The bounding rectangle of the pixels `differs(i)` is true for.
fn bounding(width: usize, height: usize, differs: impl Fn(usize) -> bool) -> Option<ScreenRect> {
    let mut r: Option<ScreenRect> = None;
    for y in 0..height {
        let row = y * width;
        let Some(first) = (0..width).find(|&x| differs(row + x)) else {
            continue;
        };
        let last = (first..width)
            .rev()
            .find(|&x| differs(row + x))
            .unwrap_or(first);
        let line = ScreenRect {
            x0: first,
            y0: y,
            x1: last + 1,
            y1: y + 1,
        };
        r = ScreenRect::union(r, Some(line));
    }
    r
}

fn cut<T: Copy>(all: &[T], width: usize, rect: Option<ScreenRect>) -> Vec<T> {
    let Some(r) = rect else { return Vec::new() };
    let mut out = Vec::with_capacity((r.x1 - r.x0) * (r.y1 - r.y0));
    for y in r.y0..r.y1 {
        out.extend_from_slice(&all[y * width + r.x0..y * width + r.x1]);
    }
    out
}

fn paste<T: Copy>(
    all: &mut [T],
    width: usize,
    height: usize,
    rect: Option<ScreenRect>,
    part: &[T],
) -> Result<(), WireError> {
    let Some(r) = rect else {
        return if part.is_empty() {
            Ok(())
        } else {
            Err(WireError::Misfit("nothing".into(), width, height))
        };
    };
    let w = r.x1.saturating_sub(r.x0);
    if r.x1 > width || r.y1 > height || w * r.y1.saturating_sub(r.y0) != part.len() {
        return Err(WireError::Misfit(format!("{r:?}"), width, height));
    }
    for (row, y) in (r.y0..r.y1).enumerate() {
        all[y * width + r.x0..y * width + r.x1].copy_from_slice(&part[row * w..(row + 1) * w]);
    }
    Ok(())
}

impl Patch {
    /// The rays of `now` that differ from `base` (same size), or from clear rays.
    pub fn diff(now: &RayStates, base: Option<&RayStates>) -> Patch {
        let rect = match base {
            Some(b) if b.width == now.width && b.height == now.height => {
                bounding(now.width, now.height, |i| {
                    !same(&now.states[i], &b.states[i])
                })
            }
            _ => bounding(now.width, now.height, |i| {
                !same(&now.states[i], &RayState::CLEAR)
            }),
        };
        Patch {
            width: now.width,
            height: now.height,
            rect,
            states: cut(&now.states, now.width, rect),
        }
    }

    /// All the rays, whatever the base.
    pub fn whole(now: &RayStates) -> Patch {
        let rect = (now.width > 0 && now.height > 0).then_some(ScreenRect {
            x0: 0,
            y0: 0,
            x1: now.width,
            y1: now.height,
        });
        Patch {
            width: now.width,
            height: now.height,
            rect,
            states: now.states.clone(),
        }
    }

    /// The rays: `base` (or clear rays) with the patch laid over it.
    pub fn apply(&self, base: Option<RayStates>) -> Result<RayStates, WireError> {
        let mut out = match base {
            Some(b) if b.width == self.width && b.height == self.height => b,
            _ => RayStates::new(self.width, self.height),
        };
        paste(
            &mut out.states,
            self.width,
            self.height,
            self.rect,
            &self.states,
        )?;
        Ok(out)
    }
}

/// An image as the bounding rectangle of its non-transparent pixels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImagePatch {
    /// Width.
    pub width: usize,
    /// Height.
    pub height: usize,
    /// The rectangle (`None`: all transparent).
    pub rect: Option<ScreenRect>,
    /// The pixels inside it, row-major.
    #[serde(with = "super::codec::pixels")]
    pub pixels: Vec<Rgba8>,
}

impl ImagePatch {
    /// The non-transparent part of `img`.
    pub fn of(img: &Image) -> ImagePatch {
        let clear = Rgba8([0; 4]);
        let rect = bounding(img.width, img.height, |i| img.pixels[i] != clear);
        ImagePatch {
            width: img.width,
            height: img.height,
            rect,
            pixels: cut(&img.pixels, img.width, rect),
        }
    }

    /// The whole image again.
    pub fn to_image(&self) -> Result<Image, WireError> {
        let mut img = Image::new(self.width, self.height);
        paste(
            &mut img.pixels,
            self.width,
            self.height,
            self.rect,
            &self.pixels,
        )?;
        Ok(img)
    }
}

/// Serialises a packet.
pub fn encode(p: &Packet) -> Vec<u8> {
    // Serialising into a Vec fails only on types serde cannot express; ours all can.
    postcard::to_stdvec(p).expect("every packet serialises")
}

/// Reads a packet.
pub fn decode(bytes: &[u8]) -> Result<Packet, WireError> {
    Ok(postcard::from_bytes(bytes)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn some_rays() -> RayStates {
        let mut s = RayStates::new(7, 5);
        for (i, y) in [(2usize, 1usize), (5, 3)] {
            s.states[y * 7 + i] = RayState {
                rgba: [0.1, 0.2, 0.3, 0.4 + i as f32 / 100.0],
                terminated: i == 5,
                walk: vfleet::render::WalkPoint::FRESH,
                corners: None,
            };
        }
        s
    }

    #[test]
    fn ray_patches_round_trip_exactly() {
        let s = some_rays();
        let down = Patch::diff(&s, None);
        assert_eq!(down.states.len(), 4 * 3);
        let got = down.apply(None).unwrap();
        assert_eq!(got, s);
        let mut later = s.clone();
        later.states[4 * 7 + 6].rgba[0] = 0.9;
        let up = Patch::diff(&later, Some(&s));
        assert_eq!(up.states.len(), 1);
        assert_eq!(up.apply(Some(s.clone())).unwrap(), later);
        let none = Patch::diff(&s, Some(&s));
        assert!(none.rect.is_none() && none.states.is_empty());
        assert_eq!(none.apply(Some(s.clone())).unwrap(), s);
        // A ray that only moved on in its walk differs too.
        let mut walked = s.clone();
        walked.states[0].walk = vfleet::render::WalkPoint {
            phase: vfleet::render::WalkPhase::Paused,
            level: 3,
            idx: [1, 2, 3],
            t: 0.5,
        };
        let p = Patch::diff(&walked, Some(&s));
        assert_eq!(p.states.len(), 1);
        assert_eq!(p.apply(Some(s.clone())).unwrap(), walked);
    }

    #[test]
    fn image_patches_round_trip_exactly() {
        let img = some_rays().to_image();
        let p = ImagePatch::of(&img);
        assert_eq!(p.to_image().unwrap(), img);
        let bytes = encode(&Packet::Up {
            gen: 3,
            msg: UpMsg::Rendered {
                frame: 1,
                from: RendererId::local(),
                image: p.clone(),
                rect: None,
                aborted: false,
            },
        });
        match decode(&bytes).unwrap() {
            Packet::Up {
                gen: 3,
                msg: UpMsg::Rendered { image, .. },
            } => assert_eq!(image, p),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn tiles_travel_as_their_rows_exactly() {
        let tile = Tile {
            index: 3,
            y0: 12,
            rays: some_rays(),
        };
        let w = WireTile::of(&tile);
        assert_eq!(w.rays.states.len(), 4 * 3);
        let bytes = encode(&Packet::Down {
            gen: 1,
            msg: DownMsg::Trace {
                frame: 2,
                tile: Some(w),
            },
        });
        match decode(&bytes).unwrap() {
            Packet::Down {
                msg: DownMsg::Trace { tile: Some(w), .. },
                ..
            } => assert_eq!(w.to_tile().unwrap(), tile),
            other => panic!("{other:?}"),
        }
        let clear = Tile {
            index: 0,
            y0: 0,
            rays: RayStates::new(512, 16),
        };
        assert!(WireTile::of(&clear).rays.states.is_empty());
        assert_eq!(WireTile::of(&clear).to_tile().unwrap(), clear);
    }

    #[test]
    fn a_misfit_patch_is_an_error() {
        let mut p = Patch::diff(&some_rays(), None);
        p.states.pop();
        assert!(p.apply(None).is_err());
    }
}
