//! The RayCaster actor: the leaf renderer.
//!
//! It owns its data volumes, transfer function, sample volume, view and settings, and
//! renders in an engine of its own that runs on the ray caster's thread pool, one message
//! after another (`EngineQueue`). The actor's mailbox only forwards state messages to
//! the engine, in order, so that an [`Abort`] is handled at once even while a frame is
//! being traced: it raises a flag the ray caster checks between tiles.

mod queue;

use crate::logger::Logger;
use crate::messages::*;
use actix::{Actor, Addr, Context, Handler, Recipient};
use queue::EngineQueue;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use vfleet::render::{RenderSettings, View};
use vfleet::sample::SampleVolume;
use vfleet::tfun::{EvalRegion, TransferFunction};
use vfleet::volume::DataVolume;

/// Work for the engine, in mailbox order.
enum Job {
    Volume(SetVolume),
    Read(ReadVolume),
    MaxGradient(SetMaxGradient),
    Free(FreeVolume),
    Tfun(TransferFunction),
    View(View),
    Settings(RenderSettings),
    Primitives(Arc<vfleet::primitives::Primitives>),
    Render(u64),
    Trace(Trace),
    Prepare(u64),
    Straddle(Arc<vfleet::sample::Straddling>),
}

/// Abort bookkeeping shared by the actor and its engine.
#[derive(Default)]
struct AbortState {
    /// Raised to stop the frame being traced.
    flag: AtomicBool,
    /// The frame being traced (0: none yet).
    current: AtomicU64,
    /// The highest frame an `Abort` named.
    abort_upto: AtomicU64,
}

/// The leaf renderer actor.
pub struct RayCaster {
    engine: Arc<EngineQueue>,
    abort: Arc<AbortState>,
}

/// Where a RayCaster sends its results and log lines.
#[derive(Clone)]
pub struct Outputs {
    /// Receives finished frames.
    pub rendered: Recipient<Rendered>,
    /// Where [`Traced`] answers go (the parent compositor of a split tree).
    pub traced: Recipient<Traced>,
    /// Receives failures.
    pub failed: Recipient<RenderFailed>,
    /// Where [`Prepared`] answers go (the parent compositor of a split tree).
    pub prepared: Recipient<Prepared>,
    /// The logger.
    pub logger: Addr<Logger>,
}

impl RayCaster {
    /// A ray caster named `id` that renders with a pool of `threads` threads of its own
    /// (0: all cores) and pushes its results to `outputs`.
    pub fn new(
        id: RendererId,
        threads: usize,
        outputs: Outputs,
        fault: Option<crate::fault::Fault>,
    ) -> Self {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(move |i| format!("raytile-{i}"))
            .build()
            .ok()
            .map(Arc::new);
        Self::with_pool(id, pool, outputs, fault)
    }

    /// A ray caster whose tracing and sample-volume builds run on `pool` (shared, for
    /// instance, by every ray caster of a tree in one process, which trace their tiles at
    /// the same time), or on the global rayon pool when `None`. Its engine — state and
    /// message order — is run there too, one job after another (`EngineQueue`).
    pub fn with_pool(
        id: RendererId,
        pool: Option<Arc<rayon::ThreadPool>>,
        outputs: Outputs,
        fault: Option<crate::fault::Fault>,
    ) -> Self {
        let abort = Arc::new(AbortState::default());
        let engine = Engine::new(id, outputs, abort.clone(), fault);
        let engine = EngineQueue::new(engine, pool);
        RayCaster { engine, abort }
    }

    fn send(&self, job: Job) {
        self.engine.push(job);
    }
}

impl Actor for RayCaster {
    type Context = Context<Self>;
}

macro_rules! forward {
    ($msg:ty, |$m:ident| $job:expr) => {
        impl Handler<$msg> for RayCaster {
            type Result = ();
            fn handle(&mut self, $m: $msg, _: &mut Context<Self>) {
                self.send($job);
            }
        }
    };
}

forward!(SetVolume, |m| Job::Volume(m));
forward!(ReadVolume, |m| Job::Read(m));
forward!(SetMaxGradient, |m| Job::MaxGradient(m));
forward!(FreeVolume, |m| Job::Free(m));
forward!(SetTransferFunction, |m| Job::Tfun(m.tfun));
forward!(SetView, |m| Job::View(m.view));
forward!(SetSettings, |m| Job::Settings(m.settings));
forward!(SetPrimitives, |m| Job::Primitives(m.primitives));
forward!(Render, |m| Job::Render(m.frame));
forward!(Trace, |m| Job::Trace(m));
forward!(Prepare, |m| Job::Prepare(m.frame));
forward!(Straddle, |m| Job::Straddle(m.cells));

impl Handler<Abort> for RayCaster {
    type Result = ();
    fn handle(&mut self, msg: Abort, _: &mut Context<Self>) {
        self.abort.abort_upto.fetch_max(msg.frame, Ordering::SeqCst);
        if self.abort.current.load(Ordering::SeqCst) <= msg.frame {
            self.abort.flag.store(true, Ordering::SeqCst);
        }
    }
}

/// The state a ray caster owns, run one job at a time by its [`EngineQueue`].
struct Engine {
    id: RendererId,
    out: Outputs,
    abort: Arc<AbortState>,
    volumes: Vec<Arc<DataVolume>>,
    /// Where the first volume lies in the full volume (all volumes of a tree share it).
    part: Option<Part>,
    fault: Option<crate::fault::Fault>,
    tfun: Option<TransferFunction>,
    sample: Option<SampleVolume>,
    sample_stale: bool,
    view: Option<View>,
    settings: RenderSettings,
    caster: vfleet::render::RayCaster,
    /// The shear-warp renderer (`set_control renderer shearwarp`) and its encodings.
    shearwarp: vfleet::render::ShearWarp,
    /// In a split tree with the shear-warp renderer: this part's picture of the frame
    /// being traced, composited into each tile that passes.
    piece_image: Option<(u64, vfleet::image::Image)>,
    /// The frame whose tiles are being traced (a split tree's pass), if any.
    pass: Option<Pass>,
}

/// A leaf's share of one frame of a split tree: the tiles it traced so far.
struct Pass {
    frame: u64,
    /// The frame failed here (already reported): its remaining tiles are dropped.
    failed: bool,
    /// Tiles traced.
    tiles: usize,
    /// Wall time spent tracing them (the engine's busy time in this frame).
    busy: Duration,
    /// User and system CPU seconds of the process while tracing them.
    cpu: (f64, f64),
    rect: Option<vfleet::render::ScreenRect>,
    aborted: bool,
}

impl Engine {
    fn new(
        id: RendererId,
        out: Outputs,
        abort: Arc<AbortState>,
        fault: Option<crate::fault::Fault>,
    ) -> Self {
        Engine {
            id,
            out,
            abort,
            volumes: Vec::new(),
            part: None,
            fault,
            tfun: None,
            sample: None,
            sample_stale: true,
            view: None,
            settings: RenderSettings::default(),
            caster: vfleet::render::RayCaster::new(),
            shearwarp: vfleet::render::ShearWarp::new(),
            piece_image: None,
            pass: None,
        }
    }

    fn log(&self, text: impl Into<String>) {
        self.out.logger.do_send(Log {
            from: Some(self.id.clone()),
            level: LogLevel::Info,
            text: text.into(),
        });
    }

    fn handle(&mut self, job: Job) {
        match job {
            Job::Volume(SetVolume { slot, volume, part }) => {
                self.part = part;
                if slot < self.volumes.len() {
                    self.volumes[slot] = volume;
                } else {
                    self.volumes.push(volume);
                }
                self.sample_stale = true;
            }
            Job::Read(m) => match crate::part_read::read(&m, &self.id) {
                Ok((volume, answer)) => {
                    self.log(format!(
                        "volume {} read: {} of the full volume's {} voxels",
                        m.slot + 1,
                        volume.data.len(),
                        m.part.full.dims.iter().product::<usize>()
                    ));
                    self.handle(Job::Volume(SetVolume {
                        slot: m.slot,
                        volume: Arc::new(volume),
                        part: Some(m.part),
                    }));
                    crate::part_read::report(answer);
                }
                Err(text) => {
                    if text.ends_with("does not exist or is not readable") {
                        self.log(crate::part_read::UNREADABLE_LINE);
                    }
                    self.log(format!("cannot read volume {}: {text}", m.slot + 1));
                    crate::part_read::report(PartRead {
                        ticket: m.ticket,
                        from: self.id.clone(),
                        result: Err(text),
                    });
                }
            },
            Job::MaxGradient(SetMaxGradient { slot, max_gradient }) => {
                if let Some(v) = self.volumes.get_mut(slot) {
                    if v.max_gradient.to_bits() != max_gradient.to_bits() {
                        Arc::make_mut(v).max_gradient = max_gradient;
                        self.sample_stale = true;
                    }
                }
            }
            Job::Free(FreeVolume { slot }) => {
                if slot < self.volumes.len() {
                    self.volumes.remove(slot);
                }
                self.sample_stale = true;
                if self.volumes.is_empty() {
                    self.sample = None;
                }
            }
            Job::Tfun(tf) => {
                self.tfun = Some(tf);
                self.sample_stale = true;
            }
            Job::View(v) => self.view = Some(v),
            Job::Settings(s) => self.settings = s,
            Job::Primitives(p) => self.caster.set_primitives(p),
            Job::Render(frame) => match self.guarded(|e| e.render(frame)) {
                Ok(r) => self.out.rendered.do_send(r),
                Err((text, fatal)) => self.fail(frame, text, fatal),
            },
            Job::Prepare(frame) => match self.guarded(|e| {
                if e.volumes.is_empty() {
                    return Err("no data volume loaded".to_string());
                }
                e.prepare()
            }) {
                Ok(()) => {
                    let borders = self.sample.iter().map(|s| s.border()).collect();
                    self.out.prepared.do_send(Prepared {
                        frame,
                        from: self.id.clone(),
                        borders,
                    });
                }
                Err((text, fatal)) => self.fail(frame, text, fatal),
            },
            Job::Straddle(cells) => {
                if let Some(sv) = self.sample.as_mut() {
                    sv.install_straddling(&cells);
                }
            }
            Job::Trace(t) => self.trace_step(t),
        }
    }

    /// Reports a failure of `frame` up (an injected hang stays silent).
    fn fail(&self, frame: u64, text: String, fatal: bool) {
        if text.ends_with(crate::fault::HANG_MARK) {
            // An injected hang: the frame is dropped without any answer.
            return;
        }
        self.log(format!("render failed: {text}"));
        self.out.failed.do_send(RenderFailed {
            frame,
            from: self.id.clone(),
            text,
            fatal,
        })
    }

    /// With nothing else queued, builds the sample volume as soon as volumes and transfer
    /// function are there, so that every ray caster of a tree builds its own at once, in
    /// parallel, instead of when its turn to trace comes. Failures are left for the next
    /// render to report.
    fn prepare_ahead(&mut self) {
        if self.sample_stale && self.tfun.is_some() && !self.volumes.is_empty() {
            let _ = self.guarded(|e| e.prepare());
        }
    }

    fn prepare(&mut self) -> Result<(), String> {
        if !self.sample_stale && self.sample.is_some() {
            return Ok(());
        }
        // The shear-warp encodings are of the sample volume about to change.
        self.shearwarp.forget();
        self.piece_image = None;
        let tf = self.tfun.as_ref().ok_or("no transfer function loaded")?;
        let first = self.volumes.first().ok_or("no data volume loaded")?;
        // The bound list of semantics §2.1; a function that reads no data (BoundBox,
        // Block) still takes its grid from the first volume.
        let mut bound: Vec<&DataVolume> = tf
            .bind(self.volumes.len())
            .into_iter()
            .map(|i| &*self.volumes[i])
            .collect();
        if bound.is_empty() {
            bound.push(first);
        }
        let region = EvalRegion::whole(first.dims());
        self.log("Precalculations begin");
        if let Some(part) = self.part {
            // A part of a split volume: built from its ghosted data, cut to its brick.
            let sv = SampleVolume::build_piece(tf, &bound, part.data, part.owned, part.full)
                .map_err(|e| e.to_string())?;
            self.sample = Some(sv);
            self.sample_stale = false;
            self.log("Precalculations complete");
            return Ok(());
        }
        match self.sample.as_mut() {
            Some(sv) => sv
                .regenerate(tf, &bound, &region)
                .map_err(|e| e.to_string())?,
            None => {
                self.sample =
                    Some(SampleVolume::build(tf, &bound, &region).map_err(|e| e.to_string())?)
            }
        }
        self.sample_stale = false;
        self.log("Precalculations complete");
        Ok(())
    }

    /// [`Engine::render`], with a panic of the engine turned into a failure report (the
    /// sample volume is dropped, so the next render rebuilds it) instead of a dead thread
    /// and a caller waiting for an answer that never comes.
    /// Runs `f`, turning a panic into a fatal error (the sample volume is dropped, as it
    /// may be half-built). Errors are `(text, fatal)`.
    fn guarded<T>(
        &mut self,
        f: impl FnOnce(&mut Self) -> Result<T, String>,
    ) -> Result<T, (String, bool)> {
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(self))) {
            Ok(r) => r.map_err(|e| (e, false)),
            Err(p) => {
                self.sample = None;
                self.sample_stale = true;
                Err((
                    format!("the ray caster crashed: {}", panic_text(p.as_ref())),
                    true,
                ))
            }
        }
    }

    /// A panic out of a job outside [`Engine::guarded`] (caught by the queue's drain):
    /// the sample volume is dropped as after a crash in a render, and the frame in
    /// progress, if any, fails naming this ray caster.
    fn crashed(&mut self, p: Box<dyn std::any::Any + Send>) {
        self.sample = None;
        self.sample_stale = true;
        let text = format!("the ray caster crashed: {}", panic_text(p.as_ref()));
        match self.abort.current.load(Ordering::SeqCst) {
            0 => self.log(text),
            frame => self.fail(frame, text, true),
        }
    }

    /// Arms the abort flag for `frame` and makes the sample volume current.
    fn begin(&mut self, frame: u64) -> Result<View, String> {
        self.abort.flag.store(false, Ordering::SeqCst);
        self.abort.current.store(frame, Ordering::SeqCst);
        if self.abort.abort_upto.load(Ordering::SeqCst) >= frame {
            self.abort.flag.store(true, Ordering::SeqCst);
        }
        if self.volumes.is_empty() {
            return Err("no data volume loaded".into());
        }
        self.prepare()?;
        let view = self.view.ok_or("no view set")?;
        self.log(format!(
            "render started: {:4} {:4}",
            view.width, view.height
        ));
        if let Some(f) = &self.fault {
            f.strike(frame, &self.id, &self.abort.flag);
        }
        Ok(view)
    }

    /// Runs `f` on the prepared sample volume and view, logging its CPU time as the
    /// original's `render complete: …u …s` line, or as `render aborted: …u …s` when
    /// `aborted` says the render was cut short (its picture is partial).
    fn timed<T>(
        &mut self,
        frame: u64,
        aborted: impl FnOnce(&T) -> bool,
        f: impl FnOnce(
            &mut vfleet::render::RayCaster,
            &mut vfleet::render::ShearWarp,
            &SampleVolume,
            &View,
            &RenderSettings,
            &AtomicBool,
        ) -> Result<T, String>,
    ) -> Result<T, String> {
        let view = self.begin(frame)?;
        let sv = self.sample.as_ref().ok_or("no sample volume")?;
        let t0 = cpu_times();
        let out = f(
            &mut self.caster,
            &mut self.shearwarp,
            sv,
            &view,
            &self.settings,
            &self.abort.flag,
        )?;
        let t1 = cpu_times();
        let how = if aborted(&out) { "aborted" } else { "complete" };
        self.log(format!(
            "render {how}: {}u   {}s",
            seconds_text(t1.0 - t0.0),
            seconds_text(t1.1 - t0.1)
        ));
        Ok(out)
    }

    /// One step of a split tree's frame: the first message of a frame starts it (the
    /// abort flag, the sample volume, the `render started` line, a planted fault); each
    /// tile is traced at once, in arrival order, and sent on; the end logs the frame's
    /// `render complete` (or `render aborted`) line with the CPU time spent tracing, a
    /// `pipeline:` line with the tiles traced and the busy (tracing) wall time, and is
    /// answered. After a failure the frame's remaining messages are dropped.
    fn trace_step(&mut self, msg: Trace) {
        let Trace { frame, tile } = msg;
        if self.pass.as_ref().map(|p| p.frame) != Some(frame) {
            let failed = match self.guarded(|e| e.begin(frame).map(|_| ())) {
                Ok(()) => false,
                Err((text, fatal)) => {
                    self.fail(frame, text, fatal);
                    true
                }
            };
            self.pass = Some(Pass {
                frame,
                failed,
                tiles: 0,
                busy: Duration::ZERO,
                cpu: (0.0, 0.0),
                rect: None,
                aborted: false,
            });
        }
        if self.pass.as_ref().is_some_and(|p| p.failed) {
            if tile.is_none() {
                self.pass = None;
            }
            return;
        }
        let Some(mut tile) = tile else {
            let p = self.pass.take().expect("a pass in progress");
            let how = if p.aborted { "aborted" } else { "complete" };
            self.log(format!(
                "render {how}: {}u   {}s",
                seconds_text(p.cpu.0),
                seconds_text(p.cpu.1)
            ));
            self.log(format!(
                "pipeline: {} tiles traced, busy {:5.3}WC",
                p.tiles,
                p.busy.as_secs_f64()
            ));
            self.out.traced.do_send(Traced {
                frame,
                from: self.id.clone(),
                tile: None,
                rect: p.rect,
                aborted: p.aborted,
            });
            return;
        };
        let (wall, c0) = (Instant::now(), cpu_times());
        match self.guarded(|e| e.trace_rows(&mut tile)) {
            Ok(out) => {
                let c1 = cpu_times();
                let p = self.pass.as_mut().expect("a pass in progress");
                p.tiles += 1;
                p.busy += wall.elapsed();
                p.cpu = (p.cpu.0 + c1.0 - c0.0, p.cpu.1 + c1.1 - c0.1);
                p.rect = vfleet::render::ScreenRect::union(p.rect, out.rect);
                p.aborted |= out.aborted;
                self.out.traced.do_send(Traced {
                    frame,
                    from: self.id.clone(),
                    tile: Some(tile),
                    rect: out.rect,
                    aborted: out.aborted,
                });
            }
            Err((text, fatal)) => {
                if let Some(p) = self.pass.as_mut() {
                    p.failed = true;
                }
                self.fail(frame, text, fatal);
            }
        }
    }

    /// Continues the rays of `tile` through this leaf's part.
    fn trace_rows(&mut self, tile: &mut Tile) -> Result<vfleet::render::PassOutput, String> {
        let view = self.view.ok_or("no view set")?;
        let sv = self.sample.as_ref().ok_or("no sample volume")?;
        if tile.rays.width != view.width {
            return Err(format!(
                "a tile {} pixels wide does not fit the view's {}",
                tile.rays.width, view.width
            ));
        }
        if self.settings.renderer == vfleet::render::Renderer::ShearWarp {
            return self.composite_piece(&view, tile);
        }
        self.caster
            .render_continue_rows(
                sv,
                &view,
                &self.settings,
                &self.abort.flag,
                tile.y0,
                &mut tile.rays.states,
            )
            .map_err(|e| e.to_string())
    }

    /// The shear-warp renderer in a split tree. This path is **sort-last**, not the ray
    /// caster's exact continued rays: this part renders its own brick to a full-view image
    /// (once per frame), and each tile that passes, holding what the parts in front of it
    /// left, gets it composited behind: `C ← C + (1 − A)·piece` per ray, front to back, as
    /// [`vfleet::composite::over`] composites images. The picture is close to the unsplit
    /// one's, not equal: each brick is resampled on its own, so the seams between bricks
    /// are filtered differently, and the Opacity Limit ends a pixel within a brick only.
    fn composite_piece(
        &mut self,
        view: &View,
        tile: &mut Tile,
    ) -> Result<vfleet::render::PassOutput, String> {
        let frame = self.pass.as_ref().map_or(0, |p| p.frame);
        let mut stats = vfleet::render::RenderStats::default();
        let mut aborted = false;
        if self.piece_image.as_ref().map(|(f, _)| *f) != Some(frame) {
            let sv = self.sample.as_ref().ok_or("no sample volume")?;
            let out = self
                .shearwarp
                .render(sv, view, &self.settings, &self.abort.flag)
                .map_err(|e| e.to_string())?;
            stats = out.stats;
            aborted = out.aborted;
            self.piece_image = Some((frame, out.image));
        }
        let image = &self.piece_image.as_ref().expect("rendered above").1;
        let w = view.width;
        let mut rect: Option<vfleet::render::ScreenRect> = None;
        for (n, st) in tile.rays.states.iter_mut().enumerate() {
            let (x, y) = (n % w, tile.y0 + n / w);
            if y >= image.height {
                break;
            }
            let p = image.get(x, y);
            if p.a() == 0 && p == vfleet::color::Rgba8::CLEAR {
                continue;
            }
            let f = p.to_f32();
            let t = 1.0 - st.rgba[3];
            for (acc, v) in st.rgba.iter_mut().zip(f) {
                *acc = (*acc + t * v).clamp(0.0, 1.0);
            }
            let px = vfleet::render::ScreenRect {
                x0: x,
                y0: y,
                x1: x + 1,
                y1: y + 1,
            };
            rect = vfleet::render::ScreenRect::union(rect, Some(px));
        }
        Ok(vfleet::render::PassOutput {
            rect,
            stats,
            aborted,
        })
    }

    fn render(&mut self, frame: u64) -> Result<Rendered, String> {
        let out = self.timed(
            frame,
            |o: &vfleet::render::RenderOutput| o.aborted,
            |rc, sw, sv, view, settings, abort| match settings.renderer {
                vfleet::render::Renderer::RayCast => rc
                    .render(sv, view, settings, abort)
                    .map_err(|e| e.to_string()),
                vfleet::render::Renderer::ShearWarp => sw
                    .render(sv, view, settings, abort)
                    .map_err(|e| e.to_string()),
            },
        )?;
        Ok(Rendered {
            frame,
            from: self.id.clone(),
            rect: out.rect,
            image: out.image,
            aborted: out.aborted,
        })
    }
}

/// The message a panic carried, or "unknown cause".
fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown cause".into())
}

/// User and system CPU seconds of this process so far.
pub(crate) fn cpu_times() -> (f64, f64) {
    // SAFETY: getrusage writes into the struct we pass and nothing else.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    let rc = unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut ru) };
    if rc != 0 {
        return (0.0, 0.0);
    }
    let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
    (t(ru.ru_utime), t(ru.ru_stime))
}

/// Seconds as the original printed them: `%d.%06d`.
pub fn seconds_text(s: f64) -> String {
    let s = s.max(0.0);
    let whole = s.trunc() as u64;
    let micros = ((s - whole as f64) * 1e6).round().min(999_999.0) as u64;
    format!("{whole}.{micros:06}")
}
