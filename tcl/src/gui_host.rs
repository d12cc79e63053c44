//! The GUI's side of the interpreter's thread: it serves the [`Request`]s of the web
//! server (and of the REPL under `--gui -i`) one at a time, on the thread that owns the
//! interpreter, and after every command — from a page, the REPL or a script — publishes
//! the session's state to the [`Hub`] for every open page.
//!
//! So the GUI is one more Tcl client: a page's action is a Tcl command evaluated here
//! exactly as a script line would be, and what the page shows is what this module reads
//! back from the [`Session`].

use crate::session::Session;
use crossbeam_channel::{bounded, Receiver, RecvTimeoutError, Sender};
use molt::types::{ContextID, Exception, Value};
use molt::Interp;
use serde_json::{json, Value as Json};
use std::sync::Arc;
use std::time::Duration;
use vfleet::camera::Camera;
use vfleet::tfun::{Table, TransferFunction};
use vfleet_gui::{Command, Hub, Reply, Request, Scene, Source};

/// Serves the GUI from the interpreter's thread and publishes what it shows.
pub struct GuiHost {
    hub: Arc<Hub>,
    ctx: ContextID,
    publisher: Arc<Publisher>,
}

/// Publishes a session's state to the hub: shared by the host (after each command) and
/// the session's render observer (after each render, also inside a long command such as
/// a `source`d animation script, so the pages follow it frame by frame).
struct Publisher {
    hub: Arc<Hub>,
    root: String,
    published_image: std::sync::atomic::AtomicU64,
}

impl Publisher {
    fn publish(&self, s: &Session) {
        use std::sync::atomic::Ordering;
        if s.image_serial() != self.published_image.load(Ordering::SeqCst) {
            if let Some(png) = s.last_image().and_then(|img| img.to_png_bytes().ok()) {
                self.hub.publish_image(png);
            }
            self.published_image
                .store(s.image_serial(), Ordering::SeqCst);
        }
        let state = state_json(s, &self.root);
        let scene = Scene {
            volumes: s.volumes().to_vec(),
            tfun: s.tfun().cloned(),
        };
        if self.hub.publish_state(state) {
            self.hub.publish_scene(scene);
        }
    }
}

/// A 32-bit float as JSON, written with the fewest digits that read back as the same
/// float (`0.05`, not the `0.0499999970…` of its 64-bit widening), so that a script given
/// the number gets the same bits.
pub fn num(x: f32) -> Json {
    format!("{x}")
        .parse::<f64>()
        .ok()
        .and_then(serde_json::Number::from_f64)
        .map_or(Json::Null, Json::Number)
}

fn nums(v: &[f32]) -> Json {
    Json::Array(v.iter().copied().map(num).collect())
}

/// A camera as the State shows it.
pub fn camera_json(c: &Camera) -> Json {
    json!({
        "from": nums(&c.from.to_array()),
        "at": nums(&c.at.to_array()),
        "up": nums(&c.up.to_array()),
        "fovea": num(c.fovea_deg),
        "hither": num(c.hither),
        "yon": num(c.yon),
        "parallel": c.parallel,
    })
}

fn table_json(kind: &str, t: &Table) -> Json {
    let channel = |i: usize| t.entries.iter().map(|e| e.0[i]).collect::<Vec<u8>>();
    json!({
        "kind": kind,
        "volume": t.dvol + 1,
        "r": channel(0), "g": channel(1), "b": channel(2), "a": channel(3),
    })
}

/// A transfer-function node as the State shows it (`docs/gui.md`).
pub fn tfun_json(tf: &TransferFunction) -> Json {
    let children = |list: &[vfleet::tfun::Weighted]| -> Vec<Json> {
        list.iter()
            .map(|w| json!({ "weight": num(w.weight), "tfun": tfun_json(&w.tfun) }))
            .collect()
    };
    match tf {
        TransferFunction::BoundBox => json!({ "kind": "BoundBox" }),
        TransferFunction::Table(t) => table_json("Table", t),
        TransferFunction::GradTable(t) => table_json("GradTable", t),
        TransferFunction::Sum(c) => json!({ "kind": "Sum", "children": children(c) }),
        TransferFunction::SSum(c) => json!({ "kind": "SSum", "children": children(c) }),
        TransferFunction::Mask(m) => json!({
            "kind": "Mask",
            "mask_weight": num(m.mask_weight),
            "input_weight": num(m.input_weight),
            "mask": m.mask.as_deref().map(tfun_json),
            "input": m.input.as_deref().map(tfun_json),
        }),
        TransferFunction::Block(b) => json!({
            "kind": "Block",
            "min": nums(&b.min),
            "max": nums(&b.max),
            "color": b.color.0,
            "inside": b.inside,
        }),
        TransferFunction::VectorMagnitude(v) | TransferFunction::CurlMagnitude(v) => {
            let channel = |i: usize| v.entries.iter().map(|e| e.0[i]).collect::<Vec<u8>>();
            json!({
                "kind": tf.kind_name(),
                "volumes": v.dvols.map(|d| d + 1),
                "range": nums(&v.range),
                "auto_range": v.is_auto(),
                "r": channel(0), "g": channel(1), "b": channel(2), "a": channel(3),
            })
        }
        TransferFunction::RgbDirect(r) => json!({
            "kind": "RgbDirect",
            "volumes": r.dvols.map(|d| d + 1),
            "alpha_volume": r.alpha_dvol.map(|d| d + 1),
            "a": r.alpha,
        }),
    }
}

/// The session's state as the pages see it (`docs/gui.md`, "State").
pub fn state_json(s: &Session, root: &str) -> Json {
    let volumes: Vec<Json> = s
        .volumes()
        .iter()
        .zip(s.infos())
        .enumerate()
        .map(|(i, (v, info))| {
            let abs = std::path::absolute(&info.path).unwrap_or_else(|_| info.path.clone());
            json!({
                "index": i + 1,
                "name": v.name,
                "path": abs.to_string_lossy(),
                "dims": v.dims(),
                "remote": v.data.is_empty(),
                "type": info.source_type.to_string(),
                "range": [info.range.min, info.range.max],
                "box": [nums(&v.grid.bbox.min.to_array()), nums(&v.grid.bbox.max.to_array())],
            })
        })
        .collect();
    let o = &s.settings.options;
    let q = s.settings.quality;
    let slider = |b: u8| (b as f64 / 255.0 * 100.0).round() / 100.0;
    let image = s.last_image().map(|img| {
        let (time, aborted) = s.last_render().unwrap_or_default();
        json!({
            "serial": s.image_serial(),
            "width": img.width,
            "height": img.height,
            "render_ms": (time.as_secs_f64() * 1e5).round() / 100.0,
            "aborted": aborted,
        })
    });
    let rows = s.orientation.rows();
    json!({
        "mode": {
            "renderers": s.procs(),
            "distributed": s.procs() > 0,
            "remote": s.remote_available(),
        },
        "root": root,
        "volumes": volumes,
        "tfun": s.tfun().map(tfun_json),
        "camera": camera_json(&s.camera),
        "camera_list": s.camera_list.iter().map(camera_json).collect::<Vec<_>>(),
        "orientation": nums(&rows.iter().flatten().copied().collect::<Vec<f32>>()),
        "controls": {
            "use_light": o.use_light,
            "fast_light": o.fast_light,
            "trilin": o.trilinear,
            "specular": o.specular,
            "mipmap": o.mipmap,
            "opacity": num(s.settings.opacity_scale),
        },
        "quality": {
            "opacity_limit": slider(q.opacity_limit),
            "color_comp_error": slider(q.color_comp_error),
            "opacity_minimum": q.opacity_min,
        },
        "image_type": s.image_type.map(|t| t.name()),
        "size": [s.size.0, s.size.1],
        "image": image,
    })
}

/// What evaluating one command gave: ok, and the result or error message.
fn outcome(result: Result<Value, Exception>) -> (bool, String) {
    match result {
        Ok(v) => (true, v.as_str().to_string()),
        Err(e) if e.is_error() => (false, e.value().as_str().to_string()),
        // `return`, `break`, `continue` at top level: their value, as tclsh shows it.
        Err(e) => (true, e.value().as_str().to_string()),
    }
}

impl GuiHost {
    /// A host publishing to `hub` for the session behind `ctx`; `root` is shown to the
    /// pages (the file browser's top).
    /// Also makes the session tell the pages of every render as it happens.
    pub fn new(hub: Arc<Hub>, interp: &mut Interp, ctx: ContextID, root: &std::path::Path) -> Self {
        let publisher = Arc::new(Publisher {
            hub: hub.clone(),
            root: root.to_string_lossy().into_owned(),
            published_image: Default::default(),
        });
        let p = publisher.clone();
        interp
            .context::<Session>(ctx)
            .set_render_observer(Box::new(move |s| p.publish(s)));
        GuiHost {
            hub,
            ctx,
            publisher,
        }
    }

    /// Publishes the session's state, and the last image and the scene when they changed.
    pub fn publish(&mut self, interp: &mut Interp) {
        self.publisher.publish(interp.context::<Session>(self.ctx));
    }

    /// Runs one command for a client: evaluates it, tells the pages (busy, the command
    /// echo, the new state) unless `quiet`, and gives the answer.
    pub fn run(
        &mut self,
        interp: &mut Interp,
        command: &Command,
        source: Source,
        quiet: bool,
    ) -> Reply {
        let text = match command {
            Command::Script(t) => t.clone(),
            Command::Words(w) => {
                let list: Vec<Value> = w.iter().map(|s| Value::from(s.as_str())).collect();
                Value::from(list).as_str().to_string()
            }
            Command::CommandNames => {
                let names = crate::repl::completion_names(&interp.command_names());
                return Reply {
                    ok: true,
                    names,
                    ..Default::default()
                };
            }
            Command::IsComplete(t) => {
                return Reply {
                    ok: crate::script::is_complete(interp, t),
                    ..Default::default()
                }
            }
            Command::Quit => return Reply::default(),
        };
        // A Ctrl-C or Abort pressed before this command must not abort it.
        crate::interrupt::take();
        if !quiet {
            self.hub.busy(Some((source, text.trim_end())));
        }
        // A command that panics (a bug) must not take the session with it: the pages get
        // an error, and the session goes on.
        let script = tcl86::prepare_script(&text);
        let result =
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| interp.eval(&script)));
        tcl86::io::flush_all();
        let (ok, out) = match result {
            Ok(r) => outcome(r),
            Err(panic) => {
                let what = panic
                    .downcast_ref::<String>()
                    .map(String::as_str)
                    .or_else(|| panic.downcast_ref::<&str>().copied())
                    .unwrap_or("unknown");
                (
                    false,
                    format!("internal error in \"{}\": {what}", text.trim_end()),
                )
            }
        };
        let png = if quiet {
            interp
                .context::<Session>(self.ctx)
                .take_preview()
                .and_then(|img| img.to_png_bytes().ok())
        } else {
            None
        };
        if !quiet {
            self.hub.command(source, text.trim_end(), ok, &out);
            self.publish(interp);
            self.hub.busy(None);
        }
        Reply {
            ok,
            text: out,
            command: text.trim_end().to_string(),
            png,
            names: Vec::new(),
        }
    }

    /// What a script command does to the pages: called before (`None`) and after
    /// (`Some(outcome)`) each top-level command of a script run with
    /// [`crate::script::run_observed`].
    pub fn script_step(
        &mut self,
        interp: &mut Interp,
        command: &str,
        result: Option<&Result<Value, Exception>>,
    ) {
        match result {
            None => self.hub.busy(Some((Source::Script, command.trim_end()))),
            Some(r) => {
                let (ok, out) = outcome(r.clone());
                self.hub
                    .command(Source::Script, command.trim_end(), ok, &out);
                self.publish(interp);
                self.hub.busy(None);
            }
        }
    }

    /// Serves requests until the REPL quits, every sender is gone, or — with
    /// `quit_on_signal` — Ctrl-C is pressed while no command runs. A Ctrl-C during a
    /// command aborts that command instead, as at the prompt.
    pub fn serve(
        &mut self,
        interp: &mut Interp,
        requests: &Receiver<Request>,
        quit_on_signal: bool,
    ) {
        crate::interrupt::take_signal();
        loop {
            match requests.recv_timeout(Duration::from_millis(100)) {
                Ok(req) => {
                    if req.command == Command::Quit {
                        let _ = req.reply.send(Reply::default());
                        return;
                    }
                    let reply = self.run(interp, &req.command, req.source, req.quiet);
                    let _ = req.reply.send(reply);
                    // A Ctrl-C that stopped this command is spent.
                    crate::interrupt::take_signal();
                }
                Err(RecvTimeoutError::Timeout) => {
                    if quit_on_signal && crate::interrupt::take_signal() {
                        return;
                    }
                }
                Err(RecvTimeoutError::Disconnected) => return,
            }
        }
    }
}

/// The REPL's view of an interpreter on another thread (`--gui -i`): each line is sent
/// to the interpreter's thread as a [`Request`] and its outcome printed as tclsh prints
/// it.
pub struct RemoteInterp {
    requests: Sender<Request>,
}

impl RemoteInterp {
    /// A REPL client sending to `requests`.
    pub fn new(requests: Sender<Request>) -> Self {
        RemoteInterp { requests }
    }

    fn ask(&self, command: Command) -> Option<Reply> {
        let (tx, rx) = bounded(1);
        self.requests
            .send(Request {
                command,
                source: Source::Repl,
                quiet: false,
                reply: tx,
            })
            .ok()?;
        rx.recv().ok()
    }

    /// Tells the interpreter's thread that the REPL was left: the program ends.
    pub fn quit(&self) {
        let _ = self.ask(Command::Quit);
    }
}

impl crate::repl::Evaluator for RemoteInterp {
    fn eval_and_show(&mut self, cmd: &str) {
        match self.ask(Command::Script(cmd.to_string())) {
            Some(r) if r.ok && !r.text.is_empty() => println!("{}", r.text),
            Some(r) if !r.ok => eprintln!("{}", r.text),
            Some(_) => {}
            None => eprintln!("vfleet: the Tcl session has ended"),
        }
    }

    fn command_names(&mut self) -> Vec<String> {
        self.ask(Command::CommandNames)
            .map(|r| r.names)
            .unwrap_or_default()
    }

    fn is_complete(&mut self, text: &str) -> bool {
        self.ask(Command::IsComplete(text.to_string()))
            .is_none_or(|r| r.ok)
    }
}
