//! [`LocalRenderer`]: the synchronous face of the renderer tree for the Tcl thread.
//!
//! It runs an actix `System` on a thread of its own with a [`Logger`], a
//! [`ServiceManager`] that builds the renderer tree (one ray caster in local mode, or
//! `-n N` ray casters under compositors) and a small sink actor that forwards the root's
//! pushed results into crossbeam channels. State messages are fire-and-forget
//! (`do_send`); [`LocalRenderer::render`] sends `Render` and waits, with a bound, for the
//! pushed `Rendered` or `RenderFailed`.
//!
//! It keeps a copy of the state it sent (volumes, transfer function, view, settings), so
//! that after a renderer failed or did not answer in time the next render rebuilds the
//! tree and sends it all again.

use crate::fault::Fault;
use crate::handle::RendererHandle;
use crate::logger::Logger;
use crate::messages::*;
use crate::raycaster::Outputs;
use crate::service::{BuildTree, ServiceManager};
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
    /// Ray casters of the tree (`-n N`); 0 or 1: local mode, one ray caster.
    pub procs: usize,
    /// A fault planted in one ray caster: for tests of failure handling only.
    pub fault: Option<Fault>,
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

impl Handler<Prepared> for ReplySink {
    type Result = ();
    fn handle(&mut self, _: Prepared, _: &mut Context<Self>) {
        // The root never asks its parent to prepare: it runs the exchange itself.
    }
}

impl Handler<Traced> for ReplySink {
    type Result = ();
    fn handle(&mut self, _: Traced, _: &mut Context<Self>) {
        // The root answers `Render` with `Rendered`; rays are only passed inside the tree.
    }
}

/// What was sent to the tree, kept to rebuild it.
#[derive(Default)]
struct State {
    volumes: Vec<Arc<DataVolume>>,
    tfun: Option<TransferFunction>,
    view: Option<View>,
    settings: Option<RenderSettings>,
    primitives: Option<Arc<vfleet::primitives::Primitives>>,
}

/// The renderer tree and its logger, driven synchronously.
pub struct LocalRenderer {
    root: RendererHandle,
    logger: Addr<Logger>,
    service: Addr<ServiceManager>,
    outputs: Outputs,
    config: RendererConfig,
    state: State,
    /// The tree failed or did not answer: rebuild it before the next render.
    broken: bool,
    replies: Receiver<Reply>,
    system: System,
    thread: Option<std::thread::JoinHandle<()>>,
    frame: u64,
}

/// How long building a tree may take.
const BUILD_TIMEOUT: Duration = Duration::from_secs(30);

impl LocalRenderer {
    /// Starts the actor system and the renderer tree.
    pub fn start(config: RendererConfig) -> std::io::Result<Self> {
        let (reply_tx, replies) = unbounded();
        let (ready_tx, ready_rx) = bounded(1);
        let (quiet, tap) = (config.quiet, config.log_tap.clone());
        let thread = std::thread::Builder::new()
            .name("vfleet-actors".into())
            .spawn(move || {
                let sys = System::new();
                sys.block_on(async move {
                    let logger = Logger::new(quiet, tap).start();
                    let sink = ReplySink { tx: reply_tx }.start();
                    let outputs = Outputs {
                        rendered: sink.clone().recipient(),
                        traced: sink.clone().recipient(),
                        failed: sink.clone().recipient(),
                        prepared: sink.recipient(),
                        logger: logger.clone(),
                    };
                    let service = ServiceManager::new(logger.clone()).start();
                    let _ = ready_tx.send((service, outputs, logger, System::current()));
                });
                let _ = sys.run();
            })?;
        let (service, outputs, logger, system) = ready_rx
            .recv()
            .map_err(|_| std::io::Error::other("the actor system did not start"))?;
        let root = build_tree(&service, &config, &outputs)?;
        logger.do_send(Log {
            from: Some(root.id.clone()),
            level: LogLevel::Info,
            text: "Renderer ready".into(),
        });
        Ok(LocalRenderer {
            root,
            logger,
            service,
            outputs,
            config,
            state: State::default(),
            broken: false,
            replies,
            system,
            thread: Some(thread),
            frame: 0,
        })
    }

    /// Drops the renderers' log lines from now on (`true`), or passes them again
    /// (`false`): see [`crate::logger::Mute`].
    pub fn mute_log(&self, muted: bool) {
        self.logger.do_send(crate::logger::Mute(muted));
    }

    /// Returns once the logger has printed (or passed to its tap) every line sent to it
    /// before this call, or after `timeout`.
    pub fn flush_log(&self, timeout: Duration) {
        self.log_flusher()(timeout)
    }

    /// A function that does [`LocalRenderer::flush_log`] from any thread.
    pub fn log_flusher(&self) -> impl Fn(Duration) + Send + Sync + 'static {
        let logger = self.logger.clone();
        move |timeout| {
            let (tx, rx) = bounded(1);
            logger.do_send(crate::logger::Flush(tx));
            let _ = rx.recv_timeout(timeout);
        }
    }

    /// Sends a line to the logger (untagged: from the user interface).
    pub fn log(&self, text: impl Into<String>) {
        self.logger.do_send(Log {
            from: None,
            level: LogLevel::Info,
            text: text.into(),
        });
    }

    /// Sets the data volume at `slot` (0-based; at or past the end appends). Each ray
    /// caster of a tree receives only its part of it.
    pub fn set_volume(&mut self, slot: usize, volume: Arc<DataVolume>) {
        if slot < self.state.volumes.len() {
            self.state.volumes[slot] = volume.clone();
        } else {
            self.state.volumes.push(volume.clone());
        }
        self.root.set_volume.do_send(SetVolume {
            slot,
            volume,
            part: None,
        });
    }

    /// Sets `G_max` (per unit world length) of the data volume at `slot` in every ray
    /// caster: the whole volume's, after each read only its own part of it
    /// (`load_remote_data`).
    pub fn set_max_gradient(&mut self, slot: usize, max_gradient: f32) {
        self.root
            .set_max_gradient
            .do_send(SetMaxGradient { slot, max_gradient });
    }

    /// Frees the data volume at `slot`.
    pub fn free_volume(&mut self, slot: usize) {
        if slot < self.state.volumes.len() {
            self.state.volumes.remove(slot);
        }
        self.root.free_volume.do_send(FreeVolume { slot });
    }

    /// Sets the transfer function (every ray caster rebuilds its sample volume, in
    /// parallel, at the next render).
    pub fn set_transfer_function(&mut self, tfun: TransferFunction) {
        self.state.tfun = Some(tfun.clone());
        self.root.set_tfun.do_send(SetTransferFunction { tfun });
    }

    /// Sets the view (sent only when it changed: a new camera costs one `SetView`).
    pub fn set_view(&mut self, view: View) {
        if self.state.view == Some(view) {
            return;
        }
        self.state.view = Some(view);
        self.root.set_view.do_send(SetView { view });
    }

    /// Sets the settings (sent only when they changed).
    pub fn set_settings(&mut self, settings: RenderSettings) {
        if self.state.settings == Some(settings) {
            return;
        }
        self.state.settings = Some(settings);
        self.root.set_settings.do_send(SetSettings { settings });
    }

    /// Sets the geometric primitives (sent only when they changed).
    pub fn set_primitives(&mut self, primitives: Arc<vfleet::primitives::Primitives>) {
        if self.state.primitives.as_ref() == Some(&primitives) {
            return;
        }
        self.state.primitives = Some(primitives.clone());
        self.root
            .set_primitives
            .do_send(SetPrimitives { primitives });
    }

    /// The number the next frame will have.
    pub fn next_frame(&self) -> u64 {
        self.frame + 1
    }

    /// Asks every ray caster to stop `frame` (and any earlier one); the partial image still
    /// comes back.
    pub fn abort(&self, frame: u64) {
        self.root.abort.do_send(Abort { frame });
    }

    /// The number of ray casters of the tree (1 in local mode).
    pub fn ray_casters(&self) -> usize {
        self.config.procs.max(1)
    }

    /// Builds a fresh tree and sends it the whole state again.
    fn rebuild(&mut self) -> Result<(), RenderError> {
        self.root = build_tree(&self.service, &self.config, &self.outputs)
            .map_err(|_| RenderError::Gone)?;
        self.log(format!("Renderer tree rebuilt ({})", self.root.id));
        for (slot, v) in self.state.volumes.iter().enumerate() {
            self.root.set_volume.do_send(SetVolume {
                slot,
                volume: v.clone(),
                part: None,
            });
        }
        if let Some(t) = &self.state.tfun {
            self.root
                .set_tfun
                .do_send(SetTransferFunction { tfun: t.clone() });
        }
        if let Some(view) = self.state.view {
            self.root.set_view.do_send(SetView { view });
        }
        if let Some(s) = &self.state.settings {
            self.root.set_settings.do_send(SetSettings { settings: *s });
        }
        if let Some(p) = &self.state.primitives {
            self.root.set_primitives.do_send(SetPrimitives {
                primitives: p.clone(),
            });
        }
        self.broken = false;
        Ok(())
    }

    /// Renders a frame and waits at most `timeout` for it. While waiting, `poll` is called
    /// about every 50 ms; when it returns true the frame is aborted (once) and its partial
    /// image awaited. A failure or a timeout leaves the tree to be rebuilt at the next
    /// render.
    pub fn render(
        &mut self,
        timeout: Duration,
        mut poll: impl FnMut() -> bool,
    ) -> Result<Rendered, RenderError> {
        if self.broken {
            self.rebuild()?;
        }
        self.frame += 1;
        let frame = self.frame;
        self.root.render.do_send(Render { frame });
        let deadline = std::time::Instant::now() + timeout;
        let mut aborted = false;
        loop {
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            if left.is_zero() {
                self.abort(frame);
                self.broken = true;
                return Err(RenderError::Timeout(timeout));
            }
            match self
                .replies
                .recv_timeout(left.min(Duration::from_millis(50)))
            {
                Ok(Reply::Done(r)) if r.frame == frame => return Ok(r),
                Ok(Reply::Failed(f)) if f.frame == frame => {
                    self.broken = true;
                    return Err(RenderError::Failed {
                        from: f.from,
                        text: f.text,
                    });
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

/// Asks the service manager for a tree and waits (bounded) for its root.
fn build_tree(
    service: &Addr<ServiceManager>,
    config: &RendererConfig,
    outputs: &Outputs,
) -> std::io::Result<RendererHandle> {
    let (tx, rx) = bounded(1);
    service.do_send(BuildTree {
        procs: config.procs.max(1),
        threads: config.threads,
        outputs: outputs.clone(),
        fault: config.fault,
        reply: tx,
    });
    rx.recv_timeout(BUILD_TIMEOUT)
        .map_err(|_| std::io::Error::other("the service manager did not build the tree"))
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
