//! The Compositor actor: a renderer granted `p > 1` processors (semantics §7.3). It splits
//! its brick of the volume in two along the axis of its depth (y, z, x, …), owns two child
//! renderers (⌊p/2⌋ and p − ⌊p/2⌋ processors), forwards every state message to both —
//! each child gets only its own part of a data volume, with the ghost layer — and puts the
//! children's pictures together.
//!
//! # How the pictures are put together (a departure from §7.5)
//!
//! The original had each leaf render its part on its own and composited the two images of
//! every compositor with "over", nearer half first. That cannot give the unsplit picture:
//! a ray's Opacity-Limit stop and its accuracy test depend on the opacity gathered in front
//! of it, which a leaf rendering alone does not know (measured on vortices.hdf: about 2 %
//! of the pixels differ, by up to 26 levels). So here the rays are passed front to back:
//! every ray ([`vfleet::render::RayState`]) goes through the child the rays meet first,
//! then through the other, and each leaf continues the unsplit ray exactly
//! ([`vfleet::render::RayCaster::render_continue_rows`]), so the picture is the local
//! mode's, bit for bit: each ray's state carries where its walk paused
//! ([`vfleet::render::WalkPoint`]) and the next leaf takes the walk up there, and before
//! the first frame after a change of data or transfer function the root compositor has
//! every leaf report the cells at its faces and sends back the coarse cells that straddle
//! the split faces ([`Prepare`], [`Prepared`], [`Straddle`]; `vfleet::sample::Straddling`).
//!
//! # Pipelined tiles
//!
//! The rays do not travel as one image but as [`Tile`]s, bands of image rows
//! ([`PIPELINE_ROWS`] of them in a tree across ranks, an [`IN_PROCESS_TILES`]th of the
//! view in one process), so that the parts of a frame work at the same time: while the
//! back part continues tile t − 1, the front part continues tile t. The root cuts the
//! view into tiles, sends
//! them all to its first child at once, those both halves can change first, each group in
//! an order spread over the image (see `root_order` and `tile_order`), then the frame's
//! end ([`Trace`] without a tile): the first part
//! queues them for its engine and works through them at its pace, the parts behind
//! get each as soon as the part in front is done with it. Each compositor keeps, per
//! tile, how many of its two children the tile has been through: a tile back from the
//! first child goes on to the second, one back from the second goes up (at the root:
//! into the image). A tile whose rows lie outside every row a child's leaves can change
//! this frame (the screen window of the child's brick with the ghost layer, see
//! `Compositor::child_rows`) passes that child by, as if it had come back unchanged:
//! at −n 8 on the 256³ demo volume at 512², the view turning, that spares the leaves half
//! their tile visits (464 → 228 a frame, with 8-row tiles), each a message there and back, a wake-up and a
//! tracer's set-up. A tile whose rays have all
//! ended (stopped by the Opacity Limit, or out of the volume) goes no further back: it is returned up
//! at once and counted as stopped early. A child's end answer ([`Traced`] without a tile)
//! comes after all its tiles; the first child's sends the end on to the second, the
//! second's completes the compositor's frame (`Compositing done`, and a `pipeline:` line
//! with the tiles that passed and those stopped early). A leaf traces its tiles in arrival
//! order in its engine; the ray casters of one process share one pool (see the
//! service module), across ranks (the MPI transport) each has its own.
//!
//! The frame's time then approaches the busiest part's tracing time plus one tile's,
//! instead of the parts' sum. With the first-come fast-lighting cache, whose bins depend
//! on the order of the whole image, a frame is one tile (the parts take turns, as before
//! tiles, and the picture stays the one the whole-view pass gives).
//!
//! Nobody polls: every step is a pushed message. A child's failure is passed up at once
//! naming that child, and the frame is given up (its later tiles are dropped).

use crate::handle::RendererHandle;
use crate::messages::*;
use crate::raycaster::{cpu_times, seconds_text, Outputs};
use actix::{Actor, AsyncContext, Context, Handler};
use std::sync::Arc;
use std::time::Instant;
use vfleet::composite::low_half_first;
use vfleet::partition::{Brick, GHOST};
use vfleet::render::{FastLightCache, RayState, RayStates, RenderSettings, ScreenRect, View};

mod assembly;
mod exchange;
mod order;
use assembly::{Assembly, WriteRows};
use exchange::Exchange;
use order::root_order;

/// Image rows per tile of the pipeline of a tree across ranks (see the module docs),
/// chosen by measurement (`bench/mpi_bench.sh`, `-n 2` over `-np 3`, 256³ demo volume at
/// 512², `-T 1`, on this 2-core VM while other builds loaded it; `VFLEET_TILE_ROWS`
/// overrides the choice, for such measurements): frame times 227 / 163 / 192 / 298 / 227 ms for tiles of 4 / 8 /
/// 16 / 32 / 64 rows in one series, the parts' CPU while tracing about the same (≈ 100 ms)
/// throughout. Small tiles pay per tile a message each way (260 messages a frame at 4
/// rows), a hop through the communication threads and a `Tracer` set-up; large ones
/// leave the part behind idle longer while the front one does the first tile, and the
/// front one idle while the part behind finishes the last (at 64 rows, 8 tiles, each is
/// an eighth of the frame). 8 rows (64 tiles at 512²) was the fastest; the machine's noise
/// (±30 %) makes 8 and 16 hard to tell apart, 4 and ≥ 32 were clearly slower.
pub const PIPELINE_ROWS: usize = 8;

/// Tiles a view is cut into when the whole tree runs in one process (no part on another
/// rank; [`PIPELINE_ROWS`] rows a tile at the least, `VFLEET_TILE_ROWS` overriding both):
/// its ray casters then share one pool of threads, and every thread traces whatever tile
/// any part has queued, so the pipeline needs only a few tiles to keep the parts busy,
/// while every tile visit costs a message each way through the actor thread (which takes
/// a core from the tracers on a machine whose cores all trace), a tracer's set-up and the
/// move of the tile's ray states between cores. Measured with `tree_bench` (256³ demo
/// volume at 512², `-n 8`, two threads, the view turning; each tile size a tree of its
/// own, all of them and local mode taking turns frame by frame in one run, on this noisy
/// 2-core VM): over local mode, wall +10.7 / +20.5 / +6.7 / +24.6 % with 8-row tiles
/// against +4.6 / +15.8 / −1.3 / +28.5 % with 64-row tiles (8 tiles), CPU +18.8 / +19.6 /
/// +14.9 / +22.1 % against +13.8 / +14.5 / +6.6 / +20.2 %, in four runs; 16 and 32 rows lay
/// between. Measured again once every row of a visit was a task of its own and the root
/// wrote returned tiles in steps (`VFLEET_TILE_ROWS`, interleaved runs of 16 frames, `-n 8`
/// over local mode): 32-row tiles +14.5 to +20.4 % against +4.7 to +15.6 % for 64 rows in
/// one series of four pairs; in two more, 128 rows +3.9 to +19.5 %, 256 +4.9 to +13.7 %, 512
/// (one tile) +9.6 to +12.9 %, 64 +7.4 to +21.1 %: nothing above 32 rows could be told
/// apart, and 8 tiles stay. Small views keep [`PIPELINE_ROWS`]-row tiles (a 64-row view:
/// 8 of them).
pub const IN_PROCESS_TILES: usize = 8;

/// The most bytes of ray states one tile may carry, so that it travels well under MPI's
/// 32-bit message count (2³¹ − 1) whatever the view's width.
const MAX_TILE_BYTES: usize = 1 << 28;

/// Who asked for the frame in flight.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Asker {
    /// The user interface (`Render`): answer with an image.
    Root,
    /// The parent compositor (`Trace`): answer with the rays.
    Parent,
}

struct Frame {
    frame: u64,
    asker: Asker,
    /// The children in the order the rays meet them.
    order: [usize; 2],
    /// Per tile (by index): how many of the two children it has been through (2: done).
    progress: Vec<u8>,
    /// Tiles received (from the parent, or cut at the root).
    tiles: usize,
    /// Tiles returned up before the second child, all their rays ended.
    stopped: usize,
    /// Per child (low half, high half): the image rows its leaves can change this frame
    /// ([`vfleet::render::screen_rows`] of its brick with the ghost layer), `None` for
    /// every row. A tile outside them passes that child by (see [`Compositor::passes_by`]).
    rows: [Option<(usize, usize)>; 2],
    /// Tile visits of a child saved that way.
    passed_by: usize,
    /// Which children (by position in `order`) answered the frame's end.
    ended: [bool; 2],
    /// The root's image being assembled from the returned tiles (each written as pixels
    /// when it comes back, a few rows a step: [`Assembly`]).
    image: Option<vfleet::image::Image>,
    /// The returned tiles whose pixels are still to be written.
    assembly: Assembly,
    rect: Option<ScreenRect>,
    aborted: bool,
    wall: Instant,
    cpu: (f64, f64),
}

/// A renderer with two children (see the module docs).
pub struct Compositor {
    id: RendererId,
    axis: usize,
    /// Low half, high half.
    children: [RendererHandle; 2],
    out: Outputs,
    /// Where this compositor's part lies (set with the first volume).
    part: Option<Part>,
    /// Why the volume could not be shared out, reported at the next frame.
    volume_error: Option<String>,
    view: Option<View>,
    /// The settings last set (the first-come lighting cache asks for one tile).
    settings: Option<RenderSettings>,
    /// Whether primitives are set (every leaf then sees every ray).
    primitives: bool,
    current: Option<Frame>,
    /// The last frame given up after a failure: its late messages are dropped.
    failed_upto: u64,
    /// Data or transfer function changed since the last straddling-cell exchange: the
    /// root runs one before the next frame (see [`Exchange`]).
    dirty: bool,
    /// The exchange in progress, if any.
    exchange: Option<Exchange>,
    /// At the root: the states of tiles come back, cleared, for the next frame's tiles
    /// (a tile's states are a few hundred kB: allocated afresh every frame, their pages
    /// were faulted in and zeroed again each time). At most one frame's tiles: those a
    /// frame does not take are dropped when it starts.
    spare: Vec<RayStates>,
    /// Whether part of this compositor's subtree runs on another rank: the tiles it cuts
    /// as the root are then [`PIPELINE_ROWS`] rows high, else the view is cut into
    /// [`IN_PROCESS_TILES`] tiles.
    spans_ranks: bool,
    /// This actor's own address (set when it starts), for the steps of its assembly.
    me: Option<actix::Addr<Compositor>>,
}

impl Compositor {
    /// A compositor named `id` splitting along `axis` (0 = x, 1 = y, 2 = z) between
    /// `children` (low half first), answering to `out`; `spans_ranks` says whether part of
    /// its subtree runs on another rank (it chooses the tile size, see
    /// [`IN_PROCESS_TILES`]).
    pub fn new(
        id: RendererId,
        axis: usize,
        children: [RendererHandle; 2],
        out: Outputs,
        spans_ranks: bool,
    ) -> Self {
        Compositor {
            id,
            axis,
            children,
            out,
            part: None,
            volume_error: None,
            view: None,
            settings: None,
            primitives: false,
            current: None,
            failed_upto: 0,
            dirty: true,
            exchange: None,
            spare: Vec::new(),
            spans_ranks,
            me: None,
        }
    }

    fn log(&self, text: impl Into<String>) {
        self.out.logger.do_send(Log {
            from: Some(self.id.clone()),
            level: LogLevel::Info,
            text: text.into(),
        });
    }

    fn fail(&mut self, frame: u64, from: RendererId, text: String, fatal: bool) {
        self.current = None;
        self.failed_upto = self.failed_upto.max(frame);
        self.out.failed.do_send(RenderFailed {
            frame,
            from,
            text,
            fatal,
        });
    }

    /// Sends each child its part of `volume` (this compositor's part, `part`).
    fn share_volume(&mut self, slot: usize, volume: Arc<vfleet::volume::DataVolume>, part: Part) {
        let (lo, hi) = part.owned.split(self.axis);
        for (child, owned) in self.children.iter().zip([lo, hi]) {
            if owned.is_empty() {
                self.volume_error = Some(format!(
                    "the volume is too thin to split among the renderers of {}",
                    self.id
                ));
                return;
            }
            let data = owned.grow(GHOST, part.full.dims);
            let local = Brick {
                origin: [0, 1, 2].map(|a| data.origin[a] - part.data.origin[a]),
                dims: data.dims,
            };
            match volume.crop(&local) {
                Ok(v) => child.set_volume.do_send(SetVolume {
                    slot,
                    volume: Arc::new(v),
                    part: Some(Part {
                        data,
                        owned,
                        full: part.full,
                    }),
                }),
                Err(e) => {
                    self.volume_error = Some(format!("cannot share out the volume: {e}"));
                    return;
                }
            }
        }
    }

    /// Starts frame `frame` for `asker` (the root assembles into `image`); false when it
    /// cannot be rendered (the failure is reported).
    fn start(&mut self, frame: u64, asker: Asker, image: Option<vfleet::image::Image>) -> bool {
        if let Some(e) = self.volume_error.clone() {
            self.fail(frame, self.id.clone(), e, false);
            return false;
        }
        let (Some(part), Some(view)) = (self.part, self.view) else {
            let what = if self.part.is_none() {
                "no data volume loaded"
            } else {
                "no view set"
            };
            self.fail(frame, self.id.clone(), what.into(), false);
            return false;
        };
        let (lo, _) = part.owned.split(self.axis);
        let plane = lo.bbox(&part.full).max[self.axis];
        let order = if low_half_first(&view, self.axis, plane) {
            [0, 1]
        } else {
            [1, 0]
        };
        self.log(format!(
            "rendering by children at: {} {}",
            view.width, view.height
        ));
        let rows = self.child_rows(&part, &view);
        self.current = Some(Frame {
            frame,
            asker,
            order,
            progress: Vec::new(),
            tiles: 0,
            stopped: 0,
            rows,
            passed_by: 0,
            ended: [false; 2],
            image,
            assembly: Assembly::default(),
            rect: None,
            aborted: false,
            wall: Instant::now(),
            cpu: cpu_times(),
        });
        true
    }

    /// Per child, the image rows of `view` its leaves can change ([`Frame::rows`]).
    ///
    /// A leaf of the ray caster continues only the rays of its screen window, that of its
    /// sample volume's box (its brick with the ghost layer); a child's leaves' boxes lie
    /// inside the child's brick with the ghost layer, whose window holds theirs. Two rows
    /// more on each side cover the rounding of the boxes' corners, which the leaves
    /// compute through their own grids. With primitives every leaf sees every ray, and
    /// the shear-warp renderer composites its picture into every row: no bound then.
    fn child_rows(&self, part: &Part, view: &View) -> [Option<(usize, usize)>; 2] {
        let ray_caster = self
            .settings
            .is_none_or(|s| s.renderer != vfleet::render::Renderer::ShearWarp);
        if self.primitives || !ray_caster {
            return [None, None];
        }
        let (lo, hi) = part.owned.split(self.axis);
        [lo, hi].map(|b| {
            let data = b.grow(GHOST, part.full.dims);
            vfleet::render::screen_rows(view, &data.bbox(&part.full), 2)
        })
    }

    /// Whether `child` (low half 0, high half 1) would change no ray of `tile` (its rows
    /// lie outside the child's [`Frame::rows`]): the tile then passes it by, as if it had
    /// been sent there and back unchanged, and its leaves are spared the message, the
    /// wake-up and the set-up.
    fn passes_by(f: &Frame, child: usize, tile: &Tile) -> bool {
        let (y0, y1) = (tile.y0, tile.y0 + tile.rays.height);
        f.rows[child].is_some_and(|(r0, r1)| y1 <= r0 || y0 >= r1)
    }

    /// Whether a frame's message belongs to the frame in flight, starting it (for the
    /// parent) when it is the first of a new frame.
    fn in_flight(&mut self, frame: u64) -> bool {
        if self.current.as_ref().is_some_and(|f| f.frame == frame) {
            return true;
        }
        frame > self.failed_upto && self.start(frame, Asker::Parent, None)
    }

    /// A tile entering this compositor: sent to the child the rays meet first.
    fn enter(&mut self, frame: u64, tile: Tile) {
        let f = self.current.as_mut().expect("frame in flight");
        if f.progress.len() <= tile.index {
            f.progress.resize(tile.index + 1, 2);
        }
        f.progress[tile.index] = 0;
        f.tiles += 1;
        let first = f.order[0];
        if !Self::passes_by(f, first, &tile) {
            self.children[first].trace.do_send(Trace {
                frame,
                tile: Some(tile),
            });
            return;
        }
        f.passed_by += 1;
        f.progress[tile.index] = 1;
        self.on_to_second(frame, tile, None, false);
    }

    /// A tile through the first child (or past it): on to the second child, or past it
    /// too and up.
    fn on_to_second(&mut self, frame: u64, tile: Tile, rect: Option<ScreenRect>, aborted: bool) {
        let f = self.current.as_mut().expect("frame in flight");
        let second = f.order[1];
        if !Self::passes_by(f, second, &tile) {
            self.children[second].trace.do_send(Trace {
                frame,
                tile: Some(tile),
            });
            return;
        }
        f.passed_by += 1;
        f.progress[tile.index] = 2;
        self.leave(tile, rect, aborted);
    }

    /// The parent's end of the frame: passed to the first child, behind its tiles.
    fn end_of_tiles(&mut self, frame: u64) {
        let first = self.current.as_ref().expect("frame in flight").order[0];
        self.children[first]
            .trace
            .do_send(Trace { frame, tile: None });
    }

    /// A tile done here (through both children, or stopped early): up to the parent, or
    /// into the root's image.
    fn leave(&mut self, tile: Tile, rect: Option<ScreenRect>, aborted: bool) {
        let f = self.current.as_mut().expect("frame in flight");
        match f.asker {
            Asker::Root => {
                // Its pixels are written a few rows a step; its states are then kept,
                // clear again, for the next frame's tiles.
                if f.assembly.push(tile.rays, tile.y0) {
                    let frame = f.frame;
                    self.write_step_later(frame);
                }
            }
            Asker::Parent => self.out.traced.do_send(Traced {
                frame: f.frame,
                from: self.id.clone(),
                tile: Some(tile),
                rect,
                aborted,
            }),
        }
    }

    /// Queues the next step of the root's assembly of `frame` ([`WriteRows`]) behind the
    /// messages already waiting.
    fn write_step_later(&self, frame: u64) {
        if let Some(me) = &self.me {
            me.do_send(WriteRows { frame });
        }
    }

    /// Both children answered the frame's end: every tile is done (at the root, the frame
    /// completes once its image is written too: [`WriteRows`]).
    fn finish(&mut self) {
        if let Some(f) = self.current.as_mut().filter(|f| !f.assembly.is_empty()) {
            f.assembly.ended = true;
            return;
        }
        let f = self.current.take().expect("frame in flight");
        let cpu = cpu_times();
        self.log(format!(
            "Compositing done; {}u {}s {:5.3}WC",
            seconds_text(cpu.0 - f.cpu.0),
            seconds_text(cpu.1 - f.cpu.1),
            f.wall.elapsed().as_secs_f64()
        ));
        self.log(format!(
            "pipeline: {} tiles, {} stopped early, {} child visits passed by",
            f.tiles, f.stopped, f.passed_by
        ));
        match f.asker {
            Asker::Root => {
                let image = f.image.expect("the root assembles an image");
                self.out.rendered.do_send(Rendered {
                    frame: f.frame,
                    from: self.id.clone(),
                    image,
                    rect: f.rect,
                    aborted: f.aborted,
                });
            }
            Asker::Parent => self.out.traced.do_send(Traced {
                frame: f.frame,
                from: self.id.clone(),
                tile: None,
                rect: f.rect,
                aborted: f.aborted,
            }),
        }
    }

    /// Rows per tile for a `width` × `height`-pixel view: [`PIPELINE_ROWS`] for a tree
    /// across ranks, a [`IN_PROCESS_TILES`]th of the view (at least [`PIPELINE_ROWS`])
    /// for a tree in one process (either overridden by `VFLEET_TILE_ROWS`), the whole view
    /// with the first-come lighting cache, and never more than [`MAX_TILE_BYTES`] of
    /// states.
    fn tile_rows(&self, width: usize, height: usize) -> usize {
        let first_come = self.settings.is_some_and(|s| {
            s.options.use_light
                && s.options.fast_light
                && s.fast_light_cache == FastLightCache::FirstCome
        });
        let wanted = if first_come {
            height
        } else {
            std::env::var("VFLEET_TILE_ROWS")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(if self.spans_ranks {
                    PIPELINE_ROWS
                } else {
                    height.div_ceil(IN_PROCESS_TILES).max(PIPELINE_ROWS)
                })
        };
        let most = MAX_TILE_BYTES / (width.max(1) * std::mem::size_of::<RayState>().max(1));
        wanted.min(most).max(1)
    }
}

impl Actor for Compositor {
    type Context = Context<Self>;

    fn started(&mut self, ctx: &mut Context<Self>) {
        self.me = Some(ctx.address());
    }
}

impl Handler<WriteRows> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: WriteRows, _: &mut Context<Self>) {
        let Some(f) = self.current.as_mut().filter(|f| f.frame == msg.frame) else {
            return; // a frame given up: its tiles are dropped
        };
        let (done, more) = f.assembly.step(f.image.as_mut());
        let ended = f.assembly.ended;
        if let Some(rays) = done {
            self.spare.push(rays);
        }
        if more {
            self.write_step_later(msg.frame);
        } else if ended {
            self.finish();
        }
    }
}

impl Handler<SetVolume> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: SetVolume, _: &mut Context<Self>) {
        let part = msg.part.unwrap_or_else(|| {
            let whole = Brick::whole(msg.volume.dims());
            Part {
                data: whole,
                owned: whole,
                full: msg.volume.grid,
            }
        });
        self.part = Some(part);
        self.volume_error = None;
        self.dirty = true;
        self.share_volume(msg.slot, msg.volume, part);
    }
}

impl Handler<ReadVolume> for Compositor {
    type Result = ();
    /// As [`SetVolume`], but nothing is cut here: each child is told its own part (its
    /// half of this part, with the ghost layer) and the grid [`vfleet::volume::DataVolume::crop`]
    /// would give it, and reads the voxels itself.
    fn handle(&mut self, msg: ReadVolume, _: &mut Context<Self>) {
        let part = msg.part;
        self.part = Some(part);
        self.volume_error = None;
        self.dirty = true;
        let (lo, hi) = part.owned.split(self.axis);
        for (child, owned) in self.children.iter().zip([lo, hi]) {
            if owned.is_empty() {
                let text = format!(
                    "the volume is too thin to split among the renderers of {}",
                    self.id
                );
                crate::part_read::report(PartRead {
                    ticket: msg.ticket,
                    from: self.id.clone(),
                    result: Err(text.clone()),
                });
                self.volume_error = Some(text);
                return;
            }
            let data = owned.grow(GHOST, part.full.dims);
            let local = Brick {
                origin: [0, 1, 2].map(|a| data.origin[a] - part.data.origin[a]),
                dims: data.dims,
            };
            child.read_volume.do_send(ReadVolume {
                part: Part {
                    data,
                    owned,
                    full: part.full,
                },
                grid: local.grid(&msg.grid),
                ..msg.clone()
            });
        }
    }
}

macro_rules! fan_out {
    ($msg:ty, $field:ident $(, |$s:ident, $m:ident| $keep:expr)?) => {
        impl Handler<$msg> for Compositor {
            type Result = ();
            fn handle(&mut self, msg: $msg, _: &mut Context<Self>) {
                $( { let $s = &mut *self; let $m = &msg; $keep; } )?
                for c in &self.children {
                    c.$field.do_send(msg.clone());
                }
            }
        }
    };
}

fan_out!(FreeVolume, free_volume, |s, _m| s.dirty = true);
fan_out!(SetMaxGradient, set_max_gradient, |s, _m| s.dirty = true);
fan_out!(SetTransferFunction, set_tfun, |s, _m| s.dirty = true);
fan_out!(SetView, set_view, |s, m| s.view = Some(m.view));
fan_out!(SetSettings, set_settings, |s, m| s.settings =
    Some(m.settings));
fan_out!(SetPrimitives, set_primitives, |s, m| s.primitives =
    !m.primitives.is_empty());
fan_out!(Abort, abort);

impl Handler<Render> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Render, _: &mut Context<Self>) {
        if self.view.is_none() {
            return self.fail(msg.frame, self.id.clone(), "no view set".into(), false);
        }
        if self.dirty && self.part.is_some() && self.volume_error.is_none() {
            return self.begin_exchange(msg.frame, true);
        }
        self.start_root(msg.frame);
    }
}

impl Compositor {
    /// Starts frame `frame` asked for by the user interface.
    fn start_root(&mut self, frame: u64) {
        let Some(view) = self.view else {
            return self.fail(frame, self.id.clone(), "no view set".into(), false);
        };
        let (w, h) = (view.width, view.height);
        // Rays that meet nothing stay clear: a pixel of a tile never written is the
        // clear state's pixel, transparent black, as the image starts.
        let image = vfleet::image::Image::new(w, h);
        if !self.start(frame, Asker::Root, Some(image)) {
            return;
        }
        let rows = self.tile_rows(w, h);
        let child_rows = self.current.as_ref().expect("frame in flight").rows;
        let order = root_order(h, rows, child_rows);
        for index in order {
            let y0 = index * rows;
            let n = rows.min(h - y0);
            let rays = match self
                .spare
                .iter()
                .rposition(|r| r.width == w && r.height == n)
            {
                Some(k) => self.spare.swap_remove(k),
                None => RayStates::new(w, n),
            };
            let tile = Tile { index, y0, rays };
            self.enter(frame, tile);
        }
        self.spare.clear();
        self.end_of_tiles(frame);
    }
}

impl Handler<Trace> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Trace, _: &mut Context<Self>) {
        if !self.in_flight(msg.frame) {
            return;
        }
        match msg.tile {
            Some(tile) => self.enter(msg.frame, tile),
            None => self.end_of_tiles(msg.frame),
        }
    }
}

impl Handler<Traced> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Traced, _: &mut Context<Self>) {
        let Some(f) = self.current.as_mut() else {
            return; // a frame given up after a failure
        };
        if f.frame != msg.frame {
            return;
        }
        let Some(pos) = (0..2).find(|&p| self.children[f.order[p]].id == msg.from) else {
            return;
        };
        f.rect = ScreenRect::union(f.rect, msg.rect);
        f.aborted |= msg.aborted;
        let Some(tile) = msg.tile else {
            f.ended[pos] = true;
            if pos == 0 {
                let second = f.order[1];
                self.children[second].trace.do_send(Trace {
                    frame: msg.frame,
                    tile: None,
                });
            } else if f.ended[0] {
                self.finish();
            }
            return;
        };
        if f.progress.get(tile.index) != Some(&(pos as u8)) {
            return; // not a tile this child was given
        }
        if pos == 0 && !tile.all_ended() {
            f.progress[tile.index] = 1;
            return self.on_to_second(msg.frame, tile, msg.rect, msg.aborted);
        }
        if pos == 0 {
            f.stopped += 1;
        }
        f.progress[tile.index] = 2;
        self.leave(tile, msg.rect, msg.aborted);
    }
}

impl Handler<RenderFailed> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: RenderFailed, _: &mut Context<Self>) {
        if self.exchange.as_ref().is_some_and(|x| x.frame == msg.frame) {
            self.exchange = None;
            return self.fail(msg.frame, msg.from, msg.text, msg.fatal);
        }
        if self.current.as_ref().is_some_and(|f| f.frame == msg.frame) {
            self.fail(msg.frame, msg.from, msg.text, msg.fatal);
        }
    }
}

impl Handler<Rendered> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Rendered, _: &mut Context<Self>) {
        // Children are only ever asked to trace; an image from one is a protocol error.
        self.log(format!("ignored an image from {}", msg.from));
    }
}
