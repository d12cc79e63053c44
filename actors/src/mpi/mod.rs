//! The MPI transport (cargo feature `mpi`): the renderer tree spread over the ranks of
//! `mpirun -np K`, the baseNet side of the design (semantics §7.1–§7.3).
//!
//! * Rank 0 runs the user interface (the Tcl host), the [`crate::service::ServiceManager`] and the
//!   [`crate::logger::Logger`]. With K > 1 its service manager places the top renderer on
//!   rank 1; at every split of a renderer on rank r the low-half child (the original's
//!   remote child) goes to a further rank while ranks remain, the high half stays on r, and
//!   what is left nests in-process as actors (see [`crate::placement`]).
//! * A remote subtree is driven by a [`proxy::RemoteRenderer`] on its parent's rank: an
//!   actor with the same handlers as any renderer, so `RendererHandle::of(proxy)` is all a
//!   compositor (or the user interface) ever sees. On the child rank a [`server`] hosts an
//!   ordinary in-process subtree built by the same service-manager code.
//! * Every rank has one communication thread that owns MPI: it posts non-blocking sends,
//!   probes for incoming messages and hands them to actors; nothing else calls MPI, and
//!   no call blocks, so two ranks sending each other large messages cannot deadlock.
//! * Messages are the actor messages serialised with postcard ([`wire`]); ray states and
//!   images travel as the rectangle that changed; a data volume travels as the receiving
//!   subtree's own part, and a volume loaded remotely travels not at all: each ray caster
//!   reads its own part of the file ([`crate::part_read`]). A packet longer than the chunk
//!   limit goes in pieces ([`chunk`]), as MPI counts a message's bytes in a C `int`.
//! * Every log line of every rank goes to rank 0's Logger tagged `[rank r]`.
//! * Every wait has a bound: rank 0's render waits are bounded by the user interface;
//!   each server rank gives up (and ends the job) when rank 0 has not been heard from for
//!   [`liveness_timeout`]; shutting down waits at most [`QUIT_TIMEOUT`] for every rank.

pub mod chunk;
pub mod codec;
pub mod proxy;
pub mod server;
pub mod wire;

use crate::logger::Logger;
use crate::messages::{Log, LogLevel};
use actix::{Addr, Recipient};
use crossbeam_channel::{unbounded, Receiver, RecvTimeoutError, Sender};
use mpi::request::{Request, StaticScope};
use mpi::topology::{Communicator, SimpleCommunicator};
use mpi::traits::*;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock, Weak};
use std::time::{Duration, Instant};
use vfleet::grid::BBox;
use vfleet::volume::{DataVolume, VolumeInfo};
use wire::{OpenRequest, Packet};

/// How long shutting down waits for every rank to acknowledge `Quit`.
pub const QUIT_TIMEOUT: Duration = Duration::from_secs(20);

/// How often rank 0 tells the other ranks it is alive.
const PING_EVERY: Duration = Duration::from_secs(1);

/// Why the transport could not do something.
#[derive(Debug, thiserror::Error)]
pub enum MpiError {
    /// MPI could not be initialised.
    #[error("MPI could not be initialised (was the program started by mpirun?)")]
    Init,
    /// The transport thread could not be started.
    #[error("cannot start the MPI transport thread: {0}")]
    Thread(#[from] std::io::Error),
    /// There is no renderer on another rank.
    #[error("no renderer runs on another MPI rank")]
    NoRemote,
    /// No answer within the bound.
    #[error("no answer from rank {rank} within {waited:?}")]
    Timeout {
        /// Who did not answer.
        rank: i32,
        /// How long we waited.
        waited: Duration,
    },
    /// The remote rank reported a failure.
    #[error("{0}")]
    Remote(String),
}

/// Whether this process was started by an MPI launcher (`mpirun`, `srun`, …).
pub fn launched_by_mpirun() -> bool {
    ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"]
        .iter()
        .any(|v| std::env::var_os(v).is_some())
}

/// How long a server rank waits to hear from rank 0 before it ends the job:
/// `VFLEET_MPI_TIMEOUT` seconds, 30 by default.
pub fn liveness_timeout() -> Duration {
    std::env::var("VFLEET_MPI_TIMEOUT")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|s| *s > 0.0)
        .map(Duration::from_secs_f64)
        .unwrap_or(Duration::from_secs(30))
}

/// Work for the communication thread.
enum Outgoing {
    /// Send these bytes to that rank; `true`: a renderer message (else log, ping, …).
    Send(i32, Vec<u8>, bool),
    /// Send what is queued, finalise MPI and end the thread.
    Finish,
    /// End the whole job now with this code.
    Abort(i32),
}

/// A packet for an actor on this rank, from rank `from`.
#[derive(actix::Message)]
#[rtype(result = "()")]
pub struct Incoming {
    /// The sending rank.
    pub from: i32,
    /// What it sent.
    pub packet: Packet,
}

/// The transport of this process: one per process, set up by [`start`].
pub struct Transport {
    rank: i32,
    /// No log lines on stderr (`-q`).
    quiet: bool,
    size: i32,
    out: Sender<Outgoing>,
    /// Proxies by the rank of the subtree they drive.
    routes: Mutex<HashMap<i32, Recipient<Incoming>>>,
    /// Packets for the server (ranks ≥ 1) or for waiting callers (rank 0).
    inbox: Receiver<(i32, Packet)>,
    /// Rank 0's logger.
    log_sink: Mutex<Option<Addr<Logger>>>,
    /// On ranks ≥ 1: the server's host actor, which the communication thread hands the
    /// renderer packets to itself (see [`Transport::set_host`]).
    host: Mutex<Option<Recipient<Incoming>>>,
    /// Volumes read on the top renderer's rank, known here by shape only.
    remote_shapes: Mutex<Vec<(Weak<DataVolume>, OpenRequest)>>,
    /// Tree generations (rank 0) and `Open` tickets.
    counter: AtomicU64,
    /// What this rank sent (see [`Traffic`]).
    counts: Counters,
    thread: Mutex<Option<std::thread::JoinHandle<()>>>,
    /// Serialises the callers that wait on `inbox` on rank 0.
    waiting: Mutex<()>,
}

static TRANSPORT: OnceLock<Transport> = OnceLock::new();

/// The transport, if [`start`] set one up.
pub fn transport() -> Option<&'static Transport> {
    TRANSPORT.get()
}

/// The ranks a tree built on rank 0 may use (1 … K−1), empty without MPI or with K = 1.
pub fn renderer_ranks() -> Vec<i32> {
    match transport() {
        Some(t) if t.rank == 0 => (1..t.size).collect(),
        _ => Vec::new(),
    }
}

/// What [`start`] found.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Role {
    /// Not started by an MPI launcher: everything in this process.
    Alone,
    /// Rank 0 of `size` ranks: the user interface (renderers on ranks 1 … size−1).
    Host {
        /// K.
        size: i32,
    },
}

/// Starts MPI if this process was started by an MPI launcher. On rank 0 it returns
/// [`Role::Host`]; on every other rank it serves renderer subtrees until rank 0 says
/// `Quit`, and then ends the process (exit status 0), never returning. Without a launcher
/// it returns [`Role::Alone`] and MPI is not touched.
pub fn start(quiet: bool) -> Result<Role, MpiError> {
    if !launched_by_mpirun() {
        return Ok(Role::Alone);
    }
    let (ready_tx, ready_rx) = crossbeam_channel::bounded(1);
    let (out_tx, out_rx) = unbounded::<Outgoing>();
    let (inbox_tx, inbox_rx) = unbounded::<(i32, Packet)>();
    let counts: Counters = Arc::new(Default::default());
    let c = counts.clone();
    let thread = std::thread::Builder::new()
        .name("vfleet-mpi".into())
        .spawn(move || {
            let Some((universe, _)) = mpi::initialize_with_threading(mpi::Threading::Serialized)
            else {
                let _ = ready_tx.send(None);
                return;
            };
            let world = universe.world();
            let _ = ready_tx.send(Some((world.rank(), world.size())));
            comm_loop(&world, out_rx, inbox_tx, c);
            drop(universe); // MPI_Finalize
        })?;
    let (rank, size) = ready_rx.recv().ok().flatten().ok_or(MpiError::Init)?;
    let t = Transport {
        rank,
        quiet,
        size,
        out: out_tx,
        routes: Mutex::new(HashMap::new()),
        inbox: inbox_rx,
        log_sink: Mutex::new(None),
        host: Mutex::new(None),
        remote_shapes: Mutex::new(Vec::new()),
        counter: AtomicU64::new(0),
        counts,
        thread: Mutex::new(Some(thread)),
        waiting: Mutex::new(()),
    };
    let t = match TRANSPORT.set(t) {
        Ok(()) => transport().expect("just set"),
        Err(_) => return Err(MpiError::Init), // started twice
    };
    if rank == 0 {
        return Ok(Role::Host { size });
    }
    let code = server::serve(t, quiet);
    t.finish();
    std::process::exit(code);
}

/// A send in flight and the buffer it reads (leaked until the send completes).
type InFlight = (Request<'static, [u8], StaticScope>, *mut [u8]);

/// Bytes and messages sent: renderer messages, then the rest.
type Counters = Arc<[AtomicU64; 4]>;

/// What one rank has sent so far: the renderer messages (the tree's messages, remote
/// reads) and the rest (log lines, pings, these statistics, shutdown).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Traffic {
    /// Bytes of renderer messages.
    pub bytes: u64,
    /// Renderer messages.
    pub messages: u64,
    /// Bytes of the rest.
    pub other_bytes: u64,
    /// Messages of the rest.
    pub other_messages: u64,
}

impl Traffic {
    fn of(c: &Counters) -> Traffic {
        let get = |i: usize| c[i].load(Ordering::Relaxed);
        Traffic {
            bytes: get(0),
            messages: get(1),
            other_bytes: get(2),
            other_messages: get(3),
        }
    }
}

impl std::ops::Sub for Traffic {
    type Output = Traffic;
    fn sub(self, o: Traffic) -> Traffic {
        Traffic {
            bytes: self.bytes - o.bytes,
            messages: self.messages - o.messages,
            other_bytes: self.other_bytes - o.other_bytes,
            other_messages: self.other_messages - o.other_messages,
        }
    }
}

impl std::ops::Add for Traffic {
    type Output = Traffic;
    fn add(self, o: Traffic) -> Traffic {
        Traffic {
            bytes: self.bytes + o.bytes,
            messages: self.messages + o.messages,
            other_bytes: self.other_bytes + o.other_bytes,
            other_messages: self.other_messages + o.other_messages,
        }
    }
}

/// The communication thread: the only caller of MPI.
fn comm_loop(
    world: &SimpleCommunicator,
    out: Receiver<Outgoing>,
    inbox: Sender<(i32, Packet)>,
    counts: Counters,
) {
    let rank = world.rank();
    let mut pending: Vec<InFlight> = Vec::new();
    let mut finishing = false;
    let mut last_ping = Instant::now();
    let mut last_busy = Instant::now();
    let limit = chunk::chunk_limit();
    let mut joining = chunk::Reassembly::default();
    let post = |pending: &mut Vec<_>, dest: i32, data: Vec<u8>, renderer: bool| {
        let at = if renderer { 0 } else { 2 };
        counts[at].fetch_add(data.len() as u64, Ordering::Relaxed);
        counts[at + 1].fetch_add(1, Ordering::Relaxed);
        // In pieces of at most `limit` bytes (MPI counts in a C int; see `chunk`).
        for (piece, tag) in chunk::split(data, limit) {
            let raw: *mut [u8] = Box::into_raw(piece.into_boxed_slice());
            // SAFETY: `raw` came from `Box::into_raw` just above and is freed only after
            // the request completed (below), so the buffer outlives the send that reads it.
            let buf: &'static [u8] = unsafe { &*raw };
            let req = world
                .process_at_rank(dest)
                .immediate_send_with_tag(StaticScope, buf, tag);
            pending.push((req, raw));
        }
    };
    loop {
        let mut busy = false;
        while let Ok(o) = out.try_recv() {
            busy = true;
            match o {
                Outgoing::Send(dest, data, r) => post(&mut pending, dest, data, r),
                Outgoing::Finish => finishing = true,
                Outgoing::Abort(code) => world.abort(code),
            }
        }
        if rank == 0 && world.size() > 1 && !finishing && last_ping.elapsed() >= PING_EVERY {
            last_ping = Instant::now();
            let ping = wire::encode(&Packet::Ping);
            for r in 1..world.size() {
                post(&mut pending, r, ping.clone(), false);
            }
        }
        let mut still = Vec::with_capacity(pending.len());
        for (req, raw) in pending.drain(..) {
            match req.test() {
                // SAFETY: the send that read the buffer is complete; nothing else holds it.
                Ok(_) => drop(unsafe { Box::from_raw(raw) }),
                Err(req) => still.push((req, raw)),
            }
        }
        pending = still;
        while let Some(probed) = world.any_process().immediate_matched_probe() {
            busy = true;
            let (piece, status) = probed.matched_receive_vec::<u8>();
            let from = status.source_rank();
            let Some(data) = joining.push(from, status.tag(), piece) else {
                continue; // more pieces of this packet follow
            };
            match wire::decode(&data) {
                Ok(Packet::StatsRequest) => {
                    let p = Packet::Stats(Traffic::of(&counts));
                    post(&mut pending, from, wire::encode(&p), false);
                }
                Ok(packet) => deliver(from, packet, &inbox),
                Err(e) => eprintln!("[rank {rank}] dropped a message from rank {from}: {e}"),
            }
        }
        if finishing && pending.is_empty() && out.is_empty() {
            return;
        }
        if busy {
            last_busy = Instant::now();
        } else {
            // Quick to answer while messages flow; easy on the CPU when all is quiet.
            let nap = if last_busy.elapsed() < Duration::from_millis(100) {
                Duration::from_micros(200)
            } else {
                Duration::from_millis(2)
            };
            match out.recv_timeout(nap) {
                Ok(Outgoing::Send(dest, data, r)) => post(&mut pending, dest, data, r),
                Ok(Outgoing::Finish) => finishing = true,
                Ok(Outgoing::Abort(code)) => world.abort(code),
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => finishing = true,
            }
        }
    }
}

/// Whether a packet is for a server rank's host actor (see [`Transport::set_host`]).
fn for_host(packet: &Packet) -> bool {
    matches!(
        packet,
        Packet::Build(_) | Packet::Down { .. } | Packet::Open(_)
    )
}

/// Hands a received packet to its actor or to the inbox.
fn deliver(from: i32, packet: Packet, inbox: &Sender<(i32, Packet)>) {
    let Some(t) = transport() else {
        let _ = inbox.send((from, packet));
        return;
    };
    match packet {
        Packet::Up { .. } => {
            let route = t.routes.lock().expect("routes").get(&from).cloned();
            if let Some(r) = route {
                r.do_send(Incoming { from, packet });
            }
        }
        Packet::Log { rank, line } => {
            let sink = t.log_sink.lock().expect("log sink").clone();
            match sink.filter(|s| s.connected()) {
                Some(s) => s.do_send(Log {
                    from: None,
                    level: LogLevel::Info,
                    text: format!("[rank {rank}] {line}"),
                }),
                // Rank 0's logger is gone (shutting down): print it here.
                None if !t.quiet => eprintln!("[rank {rank}] {line}"),
                None => {}
            }
        }
        packet if for_host(&packet) => {
            // Under the lock, so that a packet queued here before `set_host` is in the
            // inbox when `set_host` drains it, ahead of every later one.
            let host = t.host.lock().expect("host");
            match host.as_ref() {
                Some(h) => h.do_send(Incoming { from, packet }),
                None => {
                    let _ = inbox.send((from, packet));
                }
            }
        }
        other => {
            let _ = inbox.send((from, other));
        }
    }
}

impl Transport {
    /// This process's rank.
    pub fn rank(&self) -> i32 {
        self.rank
    }

    /// How many ranks the job has (K).
    pub fn size(&self) -> i32 {
        self.size
    }

    /// Sends a packet to `dest` (non-blocking; it leaves in order with the others to
    /// `dest`).
    pub fn send(&self, dest: i32, packet: &Packet) {
        let renderer = matches!(
            packet,
            Packet::Build(_)
                | Packet::Down { .. }
                | Packet::Up { .. }
                | Packet::Open(_)
                | Packet::Opened { .. }
                | Packet::PartRead(_)
        );
        let _ = self
            .out
            .send(Outgoing::Send(dest, wire::encode(packet), renderer));
    }

    /// A fresh number (tree generations, tickets).
    pub(crate) fn next_number(&self) -> u64 {
        self.counter.fetch_add(1, Ordering::SeqCst) + 1
    }

    /// Routes the answers of the subtree on `rank` to `to`.
    pub(crate) fn route(&self, rank: i32, to: Recipient<Incoming>) {
        self.routes.lock().expect("routes").insert(rank, to);
    }

    /// Makes `host` the destination of the renderer packets (`Build`, `Down`, `Open`)
    /// that reach this rank: the communication thread hands each to it at once, in the
    /// order received, rather than through the server's main thread. On a machine whose
    /// cores are all busy tracing, every hand-off to a sleeping thread waits for a
    /// scheduler tick (measured on the 2-core VM, HZ = 250: a 200 µs nap of the
    /// communication thread took 4.3 ms in the median), so a hop less for every tile
    /// matters. Pings and `Quit` still go to the inbox, whose reader watches rank 0's
    /// liveness. The packets already in the inbox are taken out first, under the lock the
    /// communication thread takes to deliver: the renderer ones go to `host` before any
    /// later packet can, and the others are returned, in order, for the caller to handle
    /// before it reads the inbox again.
    pub(crate) fn set_host(&self, host: Recipient<Incoming>) -> Vec<(i32, Packet)> {
        let mut slot = self.host.lock().expect("host");
        let mut rest = Vec::new();
        while let Ok((from, packet)) = self.inbox.try_recv() {
            if for_host(&packet) {
                host.do_send(Incoming { from, packet });
            } else {
                rest.push((from, packet));
            }
        }
        *slot = Some(host);
        rest
    }

    /// Makes `logger` rank 0's destination for the other ranks' log lines.
    pub(crate) fn set_log_sink(&self, logger: Addr<Logger>) {
        *self.log_sink.lock().expect("log sink") = Some(logger);
    }

    /// Waits at most `timeout` for an inbox packet `pick` accepts (others are dropped).
    fn wait_for<T>(
        &self,
        rank: i32,
        timeout: Duration,
        mut pick: impl FnMut(i32, Packet) -> Option<T>,
    ) -> Result<T, MpiError> {
        let _one = self.waiting.lock().expect("waiting");
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.inbox.recv_timeout(left) {
                Ok((from, p)) => {
                    if let Some(v) = pick(from, p) {
                        return Ok(v);
                    }
                }
                Err(_) => {
                    return Err(MpiError::Timeout {
                        rank,
                        waited: timeout,
                    })
                }
            }
        }
    }

    /// What every rank (index = rank) has sent so far, asked of each.
    pub fn traffic(&self, timeout: Duration) -> Result<Vec<Traffic>, MpiError> {
        let mut all = vec![Traffic::default(); self.size as usize];
        all[self.rank as usize] = Traffic::of(&self.counts);
        let others: Vec<i32> = (0..self.size).filter(|&r| r != self.rank).collect();
        for &r in &others {
            self.send(r, &Packet::StatsRequest);
        }
        let mut missing = others.len();
        let mut last = 0;
        while missing > 0 {
            let (r, t) = self.wait_for(last, timeout, |from, p| match p {
                Packet::Stats(t) => Some((from, t)),
                _ => None,
            })?;
            last = r;
            all[r as usize] = t;
            missing -= 1;
        }
        Ok(all)
    }

    /// Describes a data file on the top renderer's rank (rank 1): `load_remote_data`.
    /// Rank 1 reads the file's header (and its values only when it stores no range, to
    /// find it), not its voxels. Returns a shape-only volume (dims, box and name; no
    /// voxels) for the user interface's list and the file's description; handing that
    /// volume to the tree (`SetVolume`) makes every ray caster read its own part of the
    /// file ([`crate::messages::ReadVolume`]), whose answers
    /// [`Transport::await_parts`] collects. The voxels never come to this rank, and no
    /// rank holds more of them than its ray casters' parts.
    pub fn open_remote(
        &self,
        path: &str,
        bbox: BBox,
        timeout: Duration,
    ) -> Result<(Arc<DataVolume>, VolumeInfo), MpiError> {
        if self.rank != 0 || self.size < 2 {
            return Err(MpiError::NoRemote);
        }
        let ticket = self.next_number();
        let req = OpenRequest {
            ticket,
            path: path.to_string(),
            bbox,
            max_gradient: None,
        };
        self.send(1, &Packet::Open(req.clone()));
        let meta = self.wait_for(1, timeout, |_, p| match p {
            Packet::Opened { ticket: t, result } if t == ticket => Some(result),
            _ => None,
        })?;
        let meta = meta.map_err(MpiError::Remote)?;
        let shape = Arc::new(meta.shape);
        let mut list = self.remote_shapes.lock().expect("remote shapes");
        list.retain(|(w, _)| w.strong_count() > 0);
        list.push((Arc::downgrade(&shape), req));
        Ok((shape, meta.info))
    }

    /// Waits at most `timeout` for the answers of the `leaves` ray casters told to read
    /// `volume` (the shape-only volume of [`Transport::open_remote`], handed to the tree).
    /// On success the whole volume's `G_max` (the largest of the parts') is kept for later
    /// reads of the file and returned with every answer. The first failure is returned as
    /// `rank R: TEXT`, naming the rank whose ray caster could not read its part.
    pub fn await_parts(
        &self,
        volume: &Arc<DataVolume>,
        leaves: usize,
        timeout: Duration,
    ) -> Result<RemoteParts, MpiError> {
        let request = self.remote_request(volume).ok_or(MpiError::NoRemote)?;
        let ticket = request.ticket;
        let mut parts: Vec<(i32, crate::messages::RendererId, crate::messages::PartFacts)> =
            Vec::new();
        while parts.len() < leaves.max(1) {
            let (from, answer) = self.wait_for(1, timeout, |from, p| match p {
                Packet::PartRead(a) if a.ticket == ticket => Some((from, a)),
                _ => None,
            })?;
            match answer.result {
                Ok(facts) => {
                    parts.retain(|(_, id, _)| *id != answer.from);
                    parts.push((from, answer.from, facts));
                }
                Err(text) => return Err(MpiError::Remote(format!("rank {from}: {text}"))),
            }
        }
        let max_gradient = parts
            .iter()
            .map(|(_, _, f)| f.max_gradient)
            .fold(0.0f32, f32::max);
        let mut list = self.remote_shapes.lock().expect("remote shapes");
        for (w, r) in list.iter_mut() {
            if std::ptr::eq(w.as_ptr(), Arc::as_ptr(volume)) {
                r.max_gradient = Some(max_gradient);
            }
        }
        Ok(RemoteParts {
            max_gradient,
            parts,
        })
    }

    /// The request that read `volume` remotely, if it is the shape-only volume
    /// [`Transport::open_remote`] returned.
    pub(crate) fn remote_request(&self, volume: &Arc<DataVolume>) -> Option<OpenRequest> {
        let list = self.remote_shapes.lock().expect("remote shapes");
        list.iter()
            .find(|(w, _)| std::ptr::eq(w.as_ptr(), Arc::as_ptr(volume)))
            .map(|(_, r)| r.clone())
    }

    /// Ends the run on every rank (rank 0; idempotent): `Quit` to all, waits at most
    /// [`QUIT_TIMEOUT`] for their acknowledgements, then finalises MPI. A rank that does
    /// not answer makes it end the whole job instead (MPI_Abort, exit status 1).
    pub fn shutdown(&self) -> Result<(), MpiError> {
        if self.rank == 0 && self.size > 1 {
            for r in 1..self.size {
                self.send(r, &Packet::Quit);
            }
            let mut left = self.size - 1;
            while left > 0 {
                let acked = self.wait_for(0, QUIT_TIMEOUT, |_, p| {
                    matches!(p, Packet::QuitAck).then_some(())
                });
                if acked.is_err() {
                    eprintln!(
                        "vfleet: {left} rank(s) did not acknowledge the shutdown within {QUIT_TIMEOUT:?}; ending the MPI job"
                    );
                    self.abort(1);
                }
                left -= 1;
            }
        }
        self.finish();
        Ok(())
    }

    /// Sends what is queued, finalises MPI and waits for the communication thread.
    fn finish(&self) {
        let _ = self.out.send(Outgoing::Finish);
        if let Some(t) = self.thread.lock().expect("thread").take() {
            let _ = t.join();
        }
    }

    /// Ends the whole MPI job at once with `code`.
    pub fn abort(&self, code: i32) -> ! {
        let _ = self.out.send(Outgoing::Abort(code));
        std::thread::sleep(Duration::from_secs(5));
        std::process::exit(code);
    }
}

/// What the ray casters read of a volume loaded remotely ([`Transport::await_parts`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RemoteParts {
    /// The whole volume's `G_max` (per unit world length).
    pub max_gradient: f32,
    /// Every ray caster's answer: its rank, its id and what it read and holds.
    pub parts: Vec<(i32, crate::messages::RendererId, crate::messages::PartFacts)>,
}

/// Shuts every rank down if MPI was started (see [`Transport::shutdown`]); nothing
/// otherwise. Call it before the process exits.
pub fn finish() {
    if let Some(t) = transport() {
        let _ = t.shutdown();
    }
}
