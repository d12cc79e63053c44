//! [`LocalRenderer`]: the synchronous face of the renderer tree for the Tcl thread.
//!
//! It runs an actix `System` on a thread of its own with a [`Logger`], the root renderer
//! and a small sink actor that forwards the root's pushed results into crossbeam channels.
//! State messages are fire-and-forget (`do_send`); [`LocalRenderer::render`] sends
//! `Render` and waits, with a bound, for the pushed `Rendered` or `RenderFailed`.

use crate::logger::Logger;
use crate::messages::*;
use crate::raycaster::{Outputs, RayCaster};
use actix::{Actor, Addr, Context, Handler, System};
use crossbeam_channel::{bounded, unbounded, Receiver, RecvTimeoutError, Sender};
use std::sync::Arc;
use std::time::Duration;
use vfleet::render::{RenderSettings, View};
use vfleet::tfun::TransferFunction;
use vfleet::volume::DataVolume;

/// How the renderer tree is built.
#[derive(Clone, Debug, Default)]
pub struct RendererConfig {
    /// Threads per ray caster (0: all cores).
    pub threads: usize,
    /// Silence the logger's stderr output.
    pub quiet: bool,
    /// Copy every log line to this channel as well.
    pub log_tap: Option<Sender<String>>,
}

/// Why a render produced no image.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum RenderError {
    /// A renderer reported a failure.
    #[error("{from}: {text}")]
    Failed {
        /// Who failed.
        from: RendererId,
        /// What it said.
        text: String,
    },
    /// No answer came within the bound.
    #[error("no answer from the renderer within {0:?}")]
    Timeout(Duration),
    /// The renderer tree is gone.
    #[error("the renderer has shut down")]
    Gone,
}

enum Reply {
    Done(Rendered),
    Failed(RenderFailed),
}

/// Forwards pushed results into a channel.
struct ReplySink {
    tx: Sender<Reply>,
}

impl Actor for ReplySink {
    type Context = Context<Self>;
}

impl Handler<Rendered> for ReplySink {
    type Result = ();
    fn handle(&mut self, msg: Rendered, _: &mut Context<Self>) {
        let _ = self.tx.send(Reply::Done(msg));
    }
}

impl Handler<RenderFailed> for ReplySink {
    type Result = ();
    fn handle(&mut self, msg: RenderFailed, _: &mut Context<Self>) {
        let _ = self.tx.send(Reply::Failed(msg));
    }
}

/// The root renderer (local mode: one RayCaster actor) and its logger, driven
/// synchronously.
pub struct LocalRenderer {
    root: Addr<RayCaster>,
    logger: Addr<Logger>,
    replies: Receiver<Reply>,
    system: System,
    thread: Option<std::thread::JoinHandle<()>>,
    frame: u64,
}

impl LocalRenderer {
    /// Starts the actor system and the renderer tree.
    pub fn start(config: RendererConfig) -> std::io::Result<Self> {
        let (reply_tx, replies) = unbounded();
        let (ready_tx, ready_rx) = bounded(1);
        let thread = std::thread::Builder::new()
            .name("vfleet-actors".into())
            .spawn(move || {
                let sys = System::new();
                sys.block_on(async move {
                    let logger = Logger::new(config.quiet, config.log_tap).start();
                    let sink = ReplySink { tx: reply_tx }.start();
                    let outputs = Outputs {
                        rendered: sink.clone().recipient(),
                        failed: sink.recipient(),
                        logger: logger.clone(),
                    };
                    let root = RayCaster::new(RendererId::local(), config.threads, outputs).start();
                    let _ = ready_tx.send((root, logger, System::current()));
                });
                let _ = sys.run();
            })?;
        let (root, logger, system) = ready_rx
            .recv()
            .map_err(|_| std::io::Error::other("the actor system did not start"))?;
        logger.do_send(Log {
            from: Some(RendererId::local()),
            level: LogLevel::Info,
            text: "Renderer ready".into(),
        });
        Ok(LocalRenderer {
            root,
            logger,
            replies,
            system,
            thread: Some(thread),
            frame: 0,
        })
    }

    /// Sends a log line from the user interface.
    pub fn log(&self, text: impl Into<String>) {
        self.logger.do_send(Log {
            from: None,
            level: LogLevel::Info,
            text: text.into(),
        });
    }

    /// Puts `volume` at `slot` (0-based; at or past the end appends).
    pub fn set_volume(&self, slot: usize, volume: Arc<DataVolume>) {
        self.root.do_send(SetVolume { slot, volume });
    }

    /// Removes the volume at `slot`.
    pub fn free_volume(&self, slot: usize) {
        self.root.do_send(FreeVolume { slot });
    }

    /// Registers a transfer function.
    pub fn set_transfer_function(&self, tfun: TransferFunction) {
        self.root.do_send(SetTransferFunction { tfun });
    }

    /// Sets the view for following renders.
    pub fn set_view(&self, view: View) {
        self.root.do_send(SetView { view });
    }

    /// Sets options, quality and opacity scale.
    pub fn set_settings(&self, settings: RenderSettings) {
        self.root.do_send(SetSettings { settings });
    }

    /// The number the next frame will get.
    pub fn next_frame(&self) -> u64 {
        self.frame + 1
    }

    /// Asks the root to abort `frame`.
    pub fn abort(&self, frame: u64) {
        self.root.do_send(Abort { frame });
    }

    /// Renders a frame and waits up to `timeout` for it. `poll` is called every 50 ms
    /// while waiting; returning true aborts the frame (its partial image still comes back).
    pub fn render(
        &mut self,
        timeout: Duration,
        mut poll: impl FnMut() -> bool,
    ) -> Result<Rendered, RenderError> {
        self.frame += 1;
        let frame = self.frame;
        self.root.do_send(Render { frame });
        let deadline = std::time::Instant::now() + timeout;
        let mut aborted = false;
        loop {
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            if left.is_zero() {
                return Err(RenderError::Timeout(timeout));
            }
            match self
                .replies
                .recv_timeout(left.min(Duration::from_millis(50)))
            {
                Ok(Reply::Done(r)) if r.frame == frame => return Ok(r),
                Ok(Reply::Failed(f)) if f.frame == frame => {
                    return Err(RenderError::Failed {
                        from: f.from,
                        text: f.text,
                    })
                }
                Ok(_) => {} // a late answer to an earlier frame
                Err(RecvTimeoutError::Timeout) => {
                    if !aborted && poll() {
                        aborted = true;
                        self.abort(frame);
                    }
                }
                Err(RecvTimeoutError::Disconnected) => return Err(RenderError::Gone),
            }
        }
    }
}

impl LocalRenderer {
    /// Stops the actor system and waits for its thread.
    pub fn shutdown(&mut self) {
        self.system.stop();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for LocalRenderer {
    fn drop(&mut self) {
        self.shutdown();
    }
}
