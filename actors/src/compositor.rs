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
//! of the pixels differ, by up to 26 levels). So here the children are run front to back:
//! the compositor hands the rays of the view ([`vfleet::render::RayStates`]) to the child
//! the rays meet first, then what comes back to the other child, and pushes the result up
//! (as an image at the root). Each leaf continues the unsplit ray exactly, so the picture
//! is the local mode's, bit for bit: each ray's state carries where its walk paused
//! ([`vfleet::render::WalkPoint`]), the next leaf takes the walk up there, and before the
//! first frame after a change of data or transfer function the root compositor has every
//! leaf report the cells at its faces and sends back the coarse cells that straddle the
//! split faces ([`Prepare`], [`Prepared`], [`Straddle`]; `vfleet::sample::Straddling`).
//! Leaves of one frame then trace one after the other, each on all the
//! threads of the tree's shared pool (see the service module); across machines (the MPI
//! transport) the same protocol holds, and more ranks buy memory rather than frame time
//! until several frames are kept in flight.
//!
//! Nobody polls: every step is a pushed message. A child's failure is passed up at once
//! naming that child, and the frame is given up.

use crate::handle::RendererHandle;
use crate::messages::*;
use crate::raycaster::{cpu_times, seconds_text, Outputs};
use actix::{Actor, Context, Handler};
use std::sync::Arc;
use std::time::Instant;
use vfleet::composite::low_half_first;
use vfleet::partition::{Brick, GHOST};
use vfleet::render::{RayStates, ScreenRect, View};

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
    /// How many children have answered.
    done: usize,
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
    current: Option<Frame>,
    /// The root's ray states of the last frame, kept for the next (a fresh 5 MB buffer
    /// per frame costs its page faults every time).
    spare: Option<RayStates>,
    /// Data or transfer function changed since the last straddling-cell exchange: the
    /// root runs one before the next frame (see [`Exchange`]).
    dirty: bool,
    /// The exchange in progress, if any.
    exchange: Option<Exchange>,
}

/// A straddling-cell exchange in progress (`vfleet::sample::Straddling`): every leaf makes
/// its sample volume current and sends its border up ([`Prepare`] / [`Prepared`]); the
/// root computes every straddling cell from all borders and sends them down
/// ([`Straddle`]), then starts the frame that waited. Without it a split tree's picture is
/// close to, not equal to, local mode's.
struct Exchange {
    frame: u64,
    /// Whether this compositor is the root (it computes the cells and then renders).
    root: bool,
    /// The borders from each child (low half, high half), once answered.
    borders: [Option<Vec<vfleet::sample::Border>>; 2],
}

impl Compositor {
    /// A compositor named `id` splitting along `axis` (0 = x, 1 = y, 2 = z) between
    /// `children` (low half first), answering to `out`.
    pub fn new(id: RendererId, axis: usize, children: [RendererHandle; 2], out: Outputs) -> Self {
        Compositor {
            id,
            axis,
            children,
            out,
            part: None,
            volume_error: None,
            view: None,
            current: None,
            spare: None,
            dirty: true,
            exchange: None,
        }
    }

    /// Starts an exchange for `frame` ([`Exchange`]): asks both children to prepare.
    fn begin_exchange(&mut self, frame: u64, root: bool) {
        self.exchange = Some(Exchange {
            frame,
            root,
            borders: [None, None],
        });
        for c in &self.children {
            c.prepare.do_send(Prepare { frame });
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

    fn start(&mut self, frame: u64, states: RayStates, asker: Asker) {
        if let Some(e) = self.volume_error.clone() {
            return self.fail(frame, self.id.clone(), e, false);
        }
        let (Some(part), Some(view)) = (self.part, self.view) else {
            let what = if self.part.is_none() {
                "no data volume loaded"
            } else {
                "no view set"
            };
            return self.fail(frame, self.id.clone(), what.into(), false);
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
        self.current = Some(Frame {
            frame,
            asker,
            order,
            done: 0,
            rect: None,
            aborted: false,
            wall: Instant::now(),
            cpu: cpu_times(),
        });
        self.children[order[0]]
            .trace
            .do_send(Trace { frame, states });
    }
}

impl Actor for Compositor {
    type Context = Context<Self>;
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
fan_out!(SetSettings, set_settings);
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
        let states = match self.spare.take() {
            Some(mut s) if (s.width, s.height) == (view.width, view.height) => {
                s.clear();
                s
            }
            _ => RayStates::new(view.width, view.height),
        };
        self.start(frame, states, Asker::Root);
    }
}

impl Handler<Prepare> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Prepare, _: &mut Context<Self>) {
        self.begin_exchange(msg.frame, false);
    }
}

impl Handler<Prepared> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Prepared, _: &mut Context<Self>) {
        let Some(x) = self.exchange.as_mut() else {
            return;
        };
        let Some(i) = self.children.iter().position(|c| c.id == msg.from) else {
            return;
        };
        if x.frame != msg.frame {
            return;
        }
        x.borders[i] = Some(msg.borders);
        if x.borders.iter().any(Option::is_none) {
            return;
        }
        let x = self.exchange.take().expect("an exchange");
        let borders: Vec<vfleet::sample::Border> =
            x.borders.into_iter().flatten().flatten().collect();
        if !x.root {
            self.out.prepared.do_send(Prepared {
                frame: x.frame,
                from: self.id.clone(),
                borders,
            });
            return;
        }
        match vfleet::sample::Straddling::resolve(&borders) {
            Ok(cells) => {
                let cells = Arc::new(cells);
                for c in &self.children {
                    c.straddle.do_send(Straddle {
                        frame: x.frame,
                        cells: cells.clone(),
                    });
                }
                self.dirty = false;
            }
            // The frame still renders, as the pieces know their cells (close, not exact).
            Err(e) => self.log(format!("straddling cells not shared: {e}")),
        }
        self.start_root(x.frame);
    }
}

impl Handler<Straddle> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Straddle, _: &mut Context<Self>) {
        for c in &self.children {
            c.straddle.do_send(msg.clone());
        }
    }
}

impl Handler<Trace> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Trace, _: &mut Context<Self>) {
        self.start(msg.frame, msg.states, Asker::Parent);
    }
}

impl Handler<Traced> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Traced, _: &mut Context<Self>) {
        let Some(f) = self.current.as_mut() else {
            return; // a frame given up after a failure
        };
        if f.frame != msg.frame || msg.from != self.children[f.order[f.done]].id {
            return;
        }
        f.rect = ScreenRect::union(f.rect, msg.rect);
        f.aborted |= msg.aborted;
        f.done += 1;
        if f.done == 1 {
            let next = f.order[1];
            self.children[next].trace.do_send(Trace {
                frame: msg.frame,
                states: msg.states,
            });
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
        match f.asker {
            Asker::Root => {
                self.out.rendered.do_send(Rendered {
                    frame: f.frame,
                    from: self.id.clone(),
                    image: msg.states.to_image(),
                    rect: f.rect,
                    aborted: f.aborted,
                });
                self.spare = Some(msg.states);
            }
            Asker::Parent => self.out.traced.do_send(Traced {
                frame: f.frame,
                from: self.id.clone(),
                states: msg.states,
                rect: f.rect,
                aborted: f.aborted,
            }),
        }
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
