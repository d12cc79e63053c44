//! The ServiceManager actor: allocates the renderers of a tree (semantics §7.2, §7.3) and
//! knows which exist. A renderer granted `p > 1` processors is a [`Compositor`] with two
//! children granted `⌊p/2⌋` and `p − ⌊p/2⌋`; `p = 1` is a [`RayCaster`]. Ray casters are
//! numbered `raycaster 1/N … N/N` and compositors `compositor 1/(N−1) …` in tree order.
//!
//! The ray casters of one tree in one process share one pool of `-T` threads: they trace
//! their tiles at the same time (see the compositor module), each tile one task of the
//! leaf's engine on the pool (see the raycaster module), so `-T` stays the threads the tree keeps
//! busy, and a pool each would only add workers fighting for the same cores. The tiles of
//! the leaves are interleaved on the pool's threads, but every ray is continued by the
//! same code from the same state, so the picture does not depend on that interleaving.

use crate::compositor::Compositor;
use crate::fault::Fault;
use crate::handle::RendererHandle;
use crate::logger::Logger;
use crate::messages::{Log, LogLevel, RendererId};
use crate::raycaster::{Outputs, RayCaster};
use actix::{Actor, Addr, AsyncContext, Context, Handler, Message};
use crossbeam_channel::Sender;
use std::sync::Arc;
use vfleet::partition::{split_axis, split_procs};

/// Build a tree of `procs` renderers (at least 1) whose root answers to `outputs`; the
/// root's handle is sent to `reply`. (In-process only: a request between processes would
/// name its requester instead of carrying a channel.)
#[derive(Message)]
#[rtype(result = "()")]
pub struct BuildTree {
    /// Processors (ray casters) of the tree.
    pub procs: usize,
    /// Threads of each ray caster (0: all cores).
    pub threads: usize,
    /// Where the root pushes its results.
    pub outputs: Outputs,
    /// A fault to plant in one ray caster (tests only).
    pub fault: Option<Fault>,
    /// Where the root's handle goes.
    pub reply: Sender<RendererHandle>,
}

/// The service manager (see the module docs).
pub struct ServiceManager {
    logger: Addr<Logger>,
    /// The renderers of the current tree, in tree order.
    renderers: Vec<RendererId>,
}

impl ServiceManager {
    /// A service manager whose renderers log to `logger`.
    pub fn new(logger: Addr<Logger>) -> Self {
        ServiceManager {
            logger,
            renderers: Vec::new(),
        }
    }

    /// The renderers of the current tree, in tree order.
    pub fn renderers(&self) -> &[RendererId] {
        &self.renderers
    }
}

impl Actor for ServiceManager {
    type Context = Context<Self>;
}

struct Builder<'a> {
    procs: usize,
    /// Threads per ray caster (`-T`; 0: all cores), passed on to other ranks.
    #[cfg_attr(not(feature = "mpi"), allow(dead_code))]
    threads: usize,
    /// The threads every ray caster of the tree in this process traces on (their tiles
    /// share them).
    pool: Option<Arc<rayon::ThreadPool>>,
    fault: Option<Fault>,
    logger: Addr<Logger>,
    next_leaf: usize,
    next_comp: usize,
    made: &'a mut Vec<RendererId>,
    /// The tree's generation (names it to remote ranks; 0 in process).
    #[cfg_attr(not(feature = "mpi"), allow(dead_code))]
    gen: u64,
}

impl Builder<'_> {
    /// Builds a subtree of `procs` ray casters at `depth`, placing remote children on
    /// `ranks` (see [`crate::placement`]; empty: all in this process).
    fn build(
        &mut self,
        procs: usize,
        depth: usize,
        outputs: Outputs,
        ranks: Vec<i32>,
    ) -> RendererHandle {
        if procs <= 1 {
            self.next_leaf += 1;
            let id = RendererId {
                kind: "raycaster".into(),
                index: self.next_leaf,
                count: self.procs,
            };
            self.made.push(id.clone());
            let addr =
                RayCaster::with_pool(id.clone(), self.pool.clone(), outputs, self.fault).start();
            return RendererHandle::of(id, &addr);
        }
        self.next_comp += 1;
        let id = RendererId {
            kind: "compositor".into(),
            index: self.next_comp,
            count: self.procs - 1,
        };
        self.made.push(id.clone());
        let (pl, ph) = split_procs(procs);
        let axis = split_axis(depth);
        let logger = self.logger.clone();
        let comp_id = id.clone();
        let addr = Compositor::create(|ctx| {
            let me = ctx.address();
            let child_out = Outputs {
                rendered: me.clone().recipient(),
                traced: me.clone().recipient(),
                failed: me.clone().recipient(),
                prepared: me.recipient(),
                logger,
            };
            let spans_ranks = !ranks.is_empty();
            let share = crate::placement::share(&ranks, pl, ph);
            let lo = match share.low {
                Some((rank, below)) => self.remote(rank, pl, depth + 1, child_out.clone(), below),
                None => self.build(pl, depth + 1, child_out.clone(), Vec::new()),
            };
            let hi = self.build(ph, depth + 1, child_out, share.high);
            Compositor::new(comp_id, axis, [lo, hi], outputs, spans_ranks)
        });
        RendererHandle::of(id, &addr)
    }

    /// A subtree of `procs` ray casters at `depth` on `rank`, behind a proxy here; its
    /// renderers are numbered as if built here.
    #[cfg(feature = "mpi")]
    fn remote(
        &mut self,
        rank: i32,
        procs: usize,
        depth: usize,
        outputs: Outputs,
        ranks: Vec<i32>,
    ) -> RendererHandle {
        let spec = crate::mpi::wire::BuildSpec {
            gen: self.gen,
            procs,
            depth,
            leaves_before: self.next_leaf,
            comps_before: self.next_comp,
            total: self.procs,
            threads: self.threads,
            ranks,
            fault: self.fault.map(Into::into),
        };
        let id = if procs <= 1 {
            RendererId {
                kind: "raycaster".into(),
                index: self.next_leaf + 1,
                count: self.procs,
            }
        } else {
            RendererId {
                kind: "compositor".into(),
                index: self.next_comp + 1,
                count: self.procs - 1,
            }
        };
        self.next_leaf += procs;
        self.next_comp += procs - 1;
        self.made.push(id.clone());
        crate::mpi::proxy::spawn(rank, spec, id, outputs)
    }

    /// Without the MPI transport there are no other ranks: the subtree nests here.
    #[cfg(not(feature = "mpi"))]
    fn remote(
        &mut self,
        _rank: i32,
        procs: usize,
        depth: usize,
        outputs: Outputs,
        _ranks: Vec<i32>,
    ) -> RendererHandle {
        self.build(procs, depth, outputs, Vec::new())
    }
}

/// The pool of `threads` threads (0: all cores) the ray casters of a tree in this process
/// share; `None` (the global pool) if it cannot be made.
fn tracing_pool(threads: usize) -> Option<Arc<rayon::ThreadPool>> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("raytile-{i}"))
        .build()
        .ok()
        .map(Arc::new)
}

/// The ranks a new tree may use: 1 … K−1 under `mpirun -np K` (rank 0 is the user
/// interface's), none otherwise.
fn tree_ranks() -> Vec<i32> {
    #[cfg(feature = "mpi")]
    {
        crate::mpi::renderer_ranks()
    }
    #[cfg(not(feature = "mpi"))]
    {
        Vec::new()
    }
}

/// Builds, on a server rank, the subtree a parent rank asked for (same numbering and
/// placement rules as a tree built in one piece).
#[cfg(feature = "mpi")]
pub(crate) fn build_subtree(
    spec: &crate::mpi::wire::BuildSpec,
    logger: Addr<Logger>,
    outputs: Outputs,
) -> RendererHandle {
    let mut made = Vec::new();
    let mut b = Builder {
        procs: spec.total,
        threads: spec.threads,
        pool: tracing_pool(spec.threads),
        fault: spec.fault.map(Into::into),
        logger,
        next_leaf: spec.leaves_before,
        next_comp: spec.comps_before,
        made: &mut made,
        gen: spec.gen,
    };
    b.build(spec.procs.max(1), spec.depth, outputs, spec.ranks.clone())
}

impl Handler<BuildTree> for ServiceManager {
    type Result = ();
    fn handle(&mut self, msg: BuildTree, _: &mut Context<Self>) {
        let procs = msg.procs.max(1);
        self.renderers.clear();
        let mut b = Builder {
            procs,
            threads: msg.threads,
            pool: tracing_pool(msg.threads),
            fault: msg.fault,
            logger: self.logger.clone(),
            next_leaf: 0,
            next_comp: 0,
            made: &mut self.renderers,
            gen: 0,
        };
        let ranks = tree_ranks();
        let root = match ranks.split_first() {
            // Under mpirun the whole tree is served from other ranks (rank 0 is the user
            // interface's), as the original's top `netVRen` lived in a `vrenserver`.
            Some((&top, rest)) => {
                #[cfg(feature = "mpi")]
                if let Some(t) = crate::mpi::transport() {
                    b.gen = t.next_number();
                }
                b.remote(top, procs, 0, msg.outputs, rest.to_vec())
            }
            None => b.build(procs, 0, msg.outputs, Vec::new()),
        };
        self.logger.do_send(Log {
            from: None,
            level: LogLevel::Info,
            text: format!(
                "service manager: {} ray caster(s), {} compositor(s)",
                procs,
                procs - 1
            ),
        });
        let _ = msg.reply.send(root);
    }
}
