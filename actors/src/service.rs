//! The ServiceManager actor: allocates the renderers of a tree (semantics §7.2, §7.3) and
//! knows which exist. A renderer granted `p > 1` processors is a [`Compositor`] with two
//! children granted `⌊p/2⌋` and `p − ⌊p/2⌋`; `p = 1` is a [`RayCaster`]. Ray casters are
//! numbered `raycaster 1/N … N/N` and compositors `compositor 1/(N−1) …` in tree order.
//!
//! The ray casters of one tree share one pool of `-T` threads: they trace one after
//! another (see the compositor module), so a pool each would only leave idle workers
//! spinning against the one at work. Each keeps its own engine thread for its state.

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
    /// The threads every ray caster of the tree traces on (they take turns).
    pool: Option<Arc<rayon::ThreadPool>>,
    fault: Option<Fault>,
    logger: Addr<Logger>,
    next_leaf: usize,
    next_comp: usize,
    made: &'a mut Vec<RendererId>,
}

impl Builder<'_> {
    fn build(&mut self, procs: usize, depth: usize, outputs: Outputs) -> RendererHandle {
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
                failed: me.recipient(),
                logger,
            };
            let lo = self.build(pl, depth + 1, child_out.clone());
            let hi = self.build(ph, depth + 1, child_out);
            Compositor::new(comp_id, axis, [lo, hi], outputs)
        });
        RendererHandle::of(id, &addr)
    }
}

impl Handler<BuildTree> for ServiceManager {
    type Result = ();
    fn handle(&mut self, msg: BuildTree, _: &mut Context<Self>) {
        let procs = msg.procs.max(1);
        self.renderers.clear();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(msg.threads)
            .thread_name(|i| format!("raytile-{i}"))
            .build()
            .ok()
            .map(Arc::new);
        let mut b = Builder {
            procs,
            pool,
            fault: msg.fault,
            logger: self.logger.clone(),
            next_leaf: 0,
            next_comp: 0,
            made: &mut self.renderers,
        };
        let root = b.build(procs, 0, msg.outputs);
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
