//! [`RendererHandle`]: the address of a renderer, whatever it is (a ray caster or a
//! compositor), for every message of the renderer interface. This is the in-process half
//! of the original's baseNet addressing: a handle to a renderer in another process (the
//! MPI transport) has the same face.

use crate::messages::*;
use actix::{Actor, Addr, Handler, Recipient};

/// Where to send each message of the renderer interface to one renderer.
#[derive(Clone)]
pub struct RendererHandle {
    /// The renderer's id.
    pub id: RendererId,
    /// `SetVolume`.
    pub set_volume: Recipient<SetVolume>,
    /// `ReadVolume`.
    pub read_volume: Recipient<ReadVolume>,
    /// `SetMaxGradient`.
    pub set_max_gradient: Recipient<SetMaxGradient>,
    /// `FreeVolume`.
    pub free_volume: Recipient<FreeVolume>,
    /// `SetTransferFunction`.
    pub set_tfun: Recipient<SetTransferFunction>,
    /// `SetView`.
    pub set_view: Recipient<SetView>,
    /// `SetSettings`.
    pub set_settings: Recipient<SetSettings>,
    /// `SetPrimitives`.
    pub set_primitives: Recipient<SetPrimitives>,
    /// `Render` (answered with `Rendered` to the renderer's outputs).
    pub render: Recipient<Render>,
    /// `Trace` (answered with `Traced`).
    pub trace: Recipient<Trace>,
    /// `Abort`.
    pub abort: Recipient<Abort>,
    /// `Prepare` (answered with `Prepared`).
    pub prepare: Recipient<Prepare>,
    /// `Straddle`.
    pub straddle: Recipient<Straddle>,
}

impl RendererHandle {
    /// The handle of an actor that implements the whole renderer interface.
    pub fn of<A>(id: RendererId, addr: &Addr<A>) -> Self
    where
        A: Actor<Context = actix::Context<A>>
            + Handler<SetVolume>
            + Handler<ReadVolume>
            + Handler<SetMaxGradient>
            + Handler<FreeVolume>
            + Handler<SetTransferFunction>
            + Handler<SetView>
            + Handler<SetSettings>
            + Handler<SetPrimitives>
            + Handler<Render>
            + Handler<Trace>
            + Handler<Abort>
            + Handler<Prepare>
            + Handler<Straddle>,
    {
        RendererHandle {
            id,
            set_volume: addr.clone().recipient(),
            read_volume: addr.clone().recipient(),
            set_max_gradient: addr.clone().recipient(),
            free_volume: addr.clone().recipient(),
            set_tfun: addr.clone().recipient(),
            set_view: addr.clone().recipient(),
            set_settings: addr.clone().recipient(),
            set_primitives: addr.clone().recipient(),
            render: addr.clone().recipient(),
            trace: addr.clone().recipient(),
            abort: addr.clone().recipient(),
            prepare: addr.clone().recipient(),
            straddle: addr.clone().recipient(),
        }
    }
}
