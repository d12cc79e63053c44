//! The server of a rank ≥ 1 (the original's `vrenserver`): hosts the renderer subtree its
//! parent's [`super::proxy::RemoteRenderer`] asked for, as ordinary in-process actors,
//! passes the parent's messages to the subtree's root and the root's answers back up.
//! Its log lines go to rank 0. It ends when rank 0 says `Quit`, or ends the job when rank 0
//! has not been heard from for [`super::liveness_timeout`].

use super::wire::{
    BuildSpec, DownMsg, ImagePatch, OpenRequest, Packet, RemoteMeta, UpMsg, WireTile,
};
use super::{liveness_timeout, Incoming, Transport};
use crate::handle::RendererHandle;
use crate::logger::Logger;
use crate::messages::*;
use crate::raycaster::Outputs;
use actix::{Actor, Addr, Context, Handler, System};
use crossbeam_channel::{bounded, unbounded, RecvTimeoutError};
use std::path::Path;
use std::time::{Duration, Instant};
use vfleet::grid::Grid;
use vfleet::partition::Brick;
use vfleet::volume::{DataVolume, VolumeInfo};

/// How many file descriptions read for `load_remote_data` a rank keeps (older ones are
/// read again from their file if the tree needs them, e.g. after a rebuild).
const KEEP_OPENED: usize = 16;

/// Serves until `Quit`; returns the process's exit status.
pub(crate) fn serve(t: &'static Transport, _quiet: bool) -> i32 {
    let rank = t.rank();
    let (log_tx, log_rx) = unbounded::<String>();
    let (flushed_tx, flushed_rx) = bounded::<()>(1);
    let _ = std::thread::Builder::new()
        .name("vfleet-mpi-log".into())
        .spawn(move || {
            for line in log_rx {
                t.send(0, &Packet::Log { rank, line });
            }
            let _ = flushed_tx.send(());
        });
    let (ready_tx, ready_rx) = bounded(1);
    let started = std::thread::Builder::new()
        .name("vfleet-actors".into())
        .spawn(move || {
            let sys = System::new();
            sys.block_on(async move {
                let logger = Logger::new(true, Some(log_tx)).start();
                let host = Host {
                    t,
                    logger,
                    gen: 0,
                    root: None,
                    opened: Vec::new(),
                }
                .start();
                let _ = ready_tx.send((host, System::current()));
            });
            let _ = sys.run();
        });
    let Ok((host, system)) = started
        .map_err(|e| e.to_string())
        .and_then(|_| ready_rx.recv().map_err(|e| e.to_string()))
    else {
        eprintln!("[rank {rank}] vfleet: cannot start the actor system");
        return 1;
    };
    // Renderer packets go from here on straight from the communication thread to the
    // host; those received before are handed over first, in order.
    let early = t.set_host(host.clone().recipient());
    let patience = liveness_timeout();
    let mut heard = Instant::now();
    let mut quit = false;
    for (from, packet) in early {
        match packet {
            Packet::Quit => quit = true,
            _ if from == 0 => heard = Instant::now(),
            _ => {}
        }
    }
    while !quit {
        match t.inbox.recv_timeout(Duration::from_millis(200)) {
            Ok((_, Packet::Quit)) => quit = true,
            Ok((from, packet)) => {
                if from == 0 {
                    heard = Instant::now();
                }
                if !matches!(packet, Packet::Ping) {
                    host.do_send(Incoming { from, packet });
                }
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => quit = true,
        }
        if !quit && heard.elapsed() > patience {
            eprintln!(
                "[rank {rank}] vfleet: no word from rank 0 for {patience:?}; ending the MPI job"
            );
            t.abort(1);
        }
    }
    // Ray casters busy with a frame are not waited for: the process ends after MPI does.
    // The log lines written so far go out before the acknowledgement (the logger's
    // channel closes when the actor system is gone).
    system.stop();
    drop(host);
    let _ = flushed_rx.recv_timeout(Duration::from_secs(1));
    t.send(0, &Packet::QuitAck);
    0
}

/// The actor that owns this rank's subtree.
struct Host {
    t: &'static Transport,
    logger: Addr<Logger>,
    gen: u64,
    root: Option<RendererHandle>,
    /// Descriptions of the files of `load_remote_data` read here, newest last (no
    /// voxels: the ray casters read their own parts).
    opened: Vec<(u64, VolumeInfo)>,
}

impl Actor for Host {
    type Context = Context<Self>;
}

impl Host {
    /// A line of the server itself, sent straight to rank 0 (so it arrives before any
    /// answer sent after it).
    fn log(&self, line: String) {
        self.t.send(
            0,
            &Packet::Log {
                rank: self.t.rank(),
                line,
            },
        );
    }

    fn build(&mut self, from: i32, spec: BuildSpec) {
        self.gen = spec.gen;
        let sink = UpSink {
            t: self.t,
            parent: from,
            gen: spec.gen,
        }
        .start();
        let outputs = Outputs {
            rendered: sink.clone().recipient(),
            traced: sink.clone().recipient(),
            failed: sink.clone().recipient(),
            prepared: sink.recipient(),
            logger: self.logger.clone(),
        };
        let root = crate::service::build_subtree(&spec, self.logger.clone(), outputs);
        self.log(format!(
            "serving {} ({} ray caster(s)) for rank {from}",
            root.id, spec.procs
        ));
        self.root = Some(root);
    }

    /// The description of the file of a `load_remote_data` request (its header; the
    /// values only when it stores no range), read here.
    fn describe(&mut self, req: &OpenRequest) -> Result<VolumeInfo, String> {
        if let Some((_, info)) = self.opened.iter().find(|(t, _)| *t == req.ticket) {
            return Ok(info.clone());
        }
        let path = Path::new(&req.path);
        let (file, _) = vfleet::volume::split_dataset(path);
        if std::fs::File::open(&file).is_err() {
            self.log(crate::part_read::UNREADABLE_LINE.into());
            return Err(format!("{} does not exist or is not readable", req.path));
        }
        let info = vfleet::volume::read_info(path).map_err(|e| e.to_string())?;
        self.opened.retain(|(t, _)| *t != req.ticket);
        self.opened.push((req.ticket, info.clone()));
        if self.opened.len() > KEEP_OPENED {
            self.opened.remove(0);
        }
        Ok(info)
    }

    fn open(&mut self, from: i32, req: OpenRequest) {
        let result = self.describe(&req).map(|info| {
            let shape = DataVolume {
                name: volume_name(&info),
                grid: Grid::new(info.dims, req.bbox),
                data: Vec::new(),
                max_gradient: 0.0,
                range: vfleet::volume::byte_range(&info),
            };
            self.log(format!(
                "read the description of {} here; each ray caster reads its own part",
                req.path
            ));
            RemoteMeta { shape, info }
        });
        self.t.send(
            from,
            &Packet::Opened {
                ticket: req.ticket,
                result,
            },
        );
    }

    /// Has the subtree read the volume of `request` (described here), each ray caster
    /// its own part; a failure is answered to rank 0 as the ray casters' would be.
    fn read_opened(&mut self, root: &RendererHandle, slot: usize, request: &OpenRequest) {
        match self.describe(request) {
            Ok(info) => {
                let full = Grid::new(info.dims, request.bbox);
                let whole = Brick::whole(info.dims);
                root.read_volume.do_send(ReadVolume {
                    slot,
                    ticket: request.ticket,
                    source: VolumeSource {
                        path: request.path.clone(),
                        name: volume_name(&info),
                        range: info.range,
                        max_gradient: request.max_gradient,
                    },
                    part: Part {
                        data: whole,
                        owned: whole,
                        full,
                    },
                    grid: full,
                });
            }
            Err(e) => {
                self.log(format!("cannot use {}: {e}", request.path));
                self.t.send(
                    0,
                    &Packet::PartRead(PartRead {
                        ticket: request.ticket,
                        from: root.id.clone(),
                        result: Err(e),
                    }),
                );
            }
        }
    }

    fn down(&mut self, msg: DownMsg) {
        let Some(root) = self.root.clone() else {
            return;
        };
        match msg {
            DownMsg::SetVolume(m) => {
                let full: usize = match &m.part {
                    Some(p) => p.full.dims.iter().product(),
                    None => m.volume.data.len(),
                };
                self.log(format!(
                    "volume {} received: {} of the full volume's {full} voxels",
                    m.slot + 1,
                    m.volume.data.len()
                ));
                root.set_volume.do_send(m)
            }
            DownMsg::SetOpenedVolume {
                slot,
                ticket: _,
                request,
            } => self.read_opened(&root, slot, &request),
            DownMsg::ReadVolume(m) => root.read_volume.do_send(m),
            DownMsg::SetMaxGradient(m) => root.set_max_gradient.do_send(m),
            DownMsg::FreeVolume(m) => root.free_volume.do_send(m),
            DownMsg::SetTfun(m) => root.set_tfun.do_send(m),
            DownMsg::SetView(m) => root.set_view.do_send(m),
            DownMsg::SetSettings(m) => root.set_settings.do_send(m),
            DownMsg::SetPrimitives(m) => root.set_primitives.do_send(m),
            DownMsg::Render(m) => root.render.do_send(m),
            DownMsg::Abort(m) => root.abort.do_send(m),
            DownMsg::Prepare(m) => root.prepare.do_send(m),
            DownMsg::Straddle(m) => root.straddle.do_send(m),
            DownMsg::Trace { frame, tile } => {
                match tile.as_ref().map(WireTile::to_tile).transpose() {
                    Ok(tile) => root.trace.do_send(Trace { frame, tile }),
                    Err(e) => self.t.send(
                        0,
                        &Packet::Log {
                            rank: self.t.rank(),
                            line: format!("dropped a frame: {e}"),
                        },
                    ),
                }
            }
        }
    }
}

impl Handler<Incoming> for Host {
    type Result = ();
    fn handle(&mut self, msg: Incoming, _: &mut Context<Self>) {
        match msg.packet {
            Packet::Build(spec) => self.build(msg.from, spec),
            Packet::Down { gen, msg } if gen == self.gen => self.down(msg),
            Packet::Open(req) => self.open(msg.from, req),
            _ => {}
        }
    }
}

/// The name a volume read from the file `info` describes gets: the file's basename (as
/// [`vfleet::volume::load`] names it).
fn volume_name(info: &VolumeInfo) -> String {
    info.path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Where the hosted root answers: sends each answer up to the parent's rank.
struct UpSink {
    t: &'static Transport,
    parent: i32,
    gen: u64,
}

impl Actor for UpSink {
    type Context = Context<Self>;
}

impl UpSink {
    fn up(&self, msg: UpMsg) {
        self.t.send(self.parent, &Packet::Up { gen: self.gen, msg });
    }
}

impl Handler<Traced> for UpSink {
    type Result = ();
    fn handle(&mut self, msg: Traced, _: &mut Context<Self>) {
        self.up(UpMsg::Traced {
            frame: msg.frame,
            from: msg.from,
            tile: msg.tile.as_ref().map(WireTile::of),
            rect: msg.rect,
            aborted: msg.aborted,
        });
    }
}

impl Handler<Rendered> for UpSink {
    type Result = ();
    fn handle(&mut self, msg: Rendered, _: &mut Context<Self>) {
        self.up(UpMsg::Rendered {
            frame: msg.frame,
            from: msg.from,
            image: ImagePatch::of(&msg.image),
            rect: msg.rect,
            aborted: msg.aborted,
        });
    }
}

impl Handler<Prepared> for UpSink {
    type Result = ();
    fn handle(&mut self, msg: Prepared, _: &mut Context<Self>) {
        self.up(UpMsg::Prepared(msg));
    }
}

impl Handler<RenderFailed> for UpSink {
    type Result = ();
    fn handle(&mut self, mut msg: RenderFailed, _: &mut Context<Self>) {
        if !msg.text.starts_with("[rank ") {
            msg.text = format!("[rank {}] {}", self.t.rank(), msg.text);
        }
        self.up(UpMsg::Failed(msg));
    }
}
