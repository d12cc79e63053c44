//! [`RemoteRenderer`]: the local half of a renderer subtree on another rank (the
//! original's `netVRen`). It has every handler of the renderer interface, so a
//! [`RendererHandle`] of it is what its parent holds; each message goes to the subtree's
//! rank as a packet, and the subtree's answers come back to it and go on to the parent
//! exactly as a local child's would.

use super::wire::{BuildSpec, DownMsg, ImagePatch, Packet, UpMsg, WireTile};
use super::{transport, Incoming, Transport};
use crate::handle::RendererHandle;
use crate::messages::*;
use crate::raycaster::Outputs;
use actix::{Actor, AsyncContext, Context, Handler};

/// The proxy of a subtree on rank `rank` (see the module docs).
pub struct RemoteRenderer {
    t: &'static Transport,
    rank: i32,
    gen: u64,
    id: RendererId,
    out: Outputs,
}

/// Starts a proxy for a subtree built on `rank` as `spec` says, whose root is `id` and
/// answers to `out`, and asks that rank to build it. Returns the proxy's handle.
pub(crate) fn spawn(rank: i32, spec: BuildSpec, id: RendererId, out: Outputs) -> RendererHandle {
    let t = transport().expect("the MPI transport is started before remote renderers");
    if t.rank() == 0 {
        t.set_log_sink(out.logger.clone());
    }
    let gen = spec.gen;
    t.send(rank, &Packet::Build(spec));
    let addr = RemoteRenderer {
        t,
        rank,
        gen,
        id: id.clone(),
        out,
    }
    .start();
    RendererHandle::of(id, &addr)
}

impl RemoteRenderer {
    fn down(&self, msg: DownMsg) {
        self.t.send(self.rank, &Packet::Down { gen: self.gen, msg });
    }

    fn fail(&self, frame: u64, text: String) {
        self.out.failed.do_send(RenderFailed {
            frame,
            from: self.id.clone(),
            text,
            fatal: true,
        });
    }
}

impl Actor for RemoteRenderer {
    type Context = Context<Self>;

    fn started(&mut self, ctx: &mut Context<Self>) {
        self.t.route(self.rank, ctx.address().recipient());
    }
}

impl Handler<SetVolume> for RemoteRenderer {
    type Result = ();
    fn handle(&mut self, msg: SetVolume, _: &mut Context<Self>) {
        match self.t.remote_request(&msg.volume) {
            Some(request) => self.down(DownMsg::SetOpenedVolume {
                slot: msg.slot,
                ticket: request.ticket,
                request,
            }),
            None => self.down(DownMsg::SetVolume(msg)),
        }
    }
}

macro_rules! pass_down {
    ($msg:ty, $variant:ident) => {
        impl Handler<$msg> for RemoteRenderer {
            type Result = ();
            fn handle(&mut self, msg: $msg, _: &mut Context<Self>) {
                self.down(DownMsg::$variant(msg));
            }
        }
    };
}

pass_down!(ReadVolume, ReadVolume);
pass_down!(SetMaxGradient, SetMaxGradient);
pass_down!(FreeVolume, FreeVolume);
pass_down!(SetTransferFunction, SetTfun);
pass_down!(SetView, SetView);
pass_down!(SetSettings, SetSettings);
pass_down!(SetPrimitives, SetPrimitives);
pass_down!(Render, Render);
pass_down!(Abort, Abort);
pass_down!(Prepare, Prepare);
pass_down!(Straddle, Straddle);

impl Handler<Trace> for RemoteRenderer {
    type Result = ();
    fn handle(&mut self, msg: Trace, _: &mut Context<Self>) {
        self.down(DownMsg::Trace {
            frame: msg.frame,
            tile: msg.tile.as_ref().map(WireTile::of),
        });
    }
}

impl Handler<Incoming> for RemoteRenderer {
    type Result = ();
    fn handle(&mut self, msg: Incoming, _: &mut Context<Self>) {
        let Packet::Up { gen, msg } = msg.packet else {
            return;
        };
        if gen != self.gen {
            return; // an answer of an earlier tree
        }
        match msg {
            UpMsg::Traced {
                frame,
                from,
                tile,
                rect,
                aborted,
            } => match tile.as_ref().map(WireTile::to_tile).transpose() {
                Ok(tile) => self.out.traced.do_send(Traced {
                    frame,
                    from,
                    tile,
                    rect,
                    aborted,
                }),
                Err(e) => self.fail(frame, format!("rank {}: {e}", self.rank)),
            },
            UpMsg::Rendered {
                frame,
                from,
                image,
                rect,
                aborted,
            } => match ImagePatch::to_image(&image) {
                Ok(image) => self.out.rendered.do_send(Rendered {
                    frame,
                    from,
                    image,
                    rect,
                    aborted,
                }),
                Err(e) => self.fail(frame, format!("rank {}: {e}", self.rank)),
            },
            UpMsg::Failed(f) => self.out.failed.do_send(f),
            UpMsg::Prepared(p) => self.out.prepared.do_send(p),
        }
    }
}
