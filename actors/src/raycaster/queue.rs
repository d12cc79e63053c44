//! The queue of a ray caster's engine: its jobs run in order as tasks on the ray
//! caster's thread pool, never inside another engine's job.

use super::{Engine, Job};
use crossbeam_channel::{unbounded, Receiver, Sender};
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// A ray caster's engine and the jobs waiting for it, run as tasks on its pool: one task
/// at a time drains the queue in order ([`EngineQueue::drain`]), so the engine sees its
/// messages strictly in mailbox order, as on a thread of its own, but a job costs one
/// wake-up of a pool thread instead of a thread hand-off each way (the engine thread
/// waking, then waiting for the pool and being woken again): with pipelined tiles that
/// is several hundred jobs a frame per ray caster.
pub(super) struct EngineQueue {
    jobs: Sender<Job>,
    pending: Receiver<Job>,
    /// Whether a drain task is queued or running (at most one is).
    scheduled: AtomicBool,
    engine: Mutex<Engine>,
    /// Where the drain tasks run (`None`: rayon's global pool).
    pool: Option<Arc<rayon::ThreadPool>>,
}

impl EngineQueue {
    /// The queue of `engine`, whose drain tasks run on `pool` (`None`: rayon's global
    /// pool).
    pub(super) fn new(engine: Engine, pool: Option<Arc<rayon::ThreadPool>>) -> Arc<Self> {
        let (jobs, pending) = unbounded::<Job>();
        Arc::new(EngineQueue {
            jobs,
            pending,
            scheduled: AtomicBool::new(false),
            engine: Mutex::new(engine),
            pool,
        })
    }

    /// Queues `job` and makes sure a drain task will see it.
    pub(super) fn push(self: &Arc<Self>, job: Job) {
        let _ = self.jobs.send(job);
        self.schedule();
    }

    /// Starts a drain task unless one is queued or running.
    fn schedule(self: &Arc<Self>) {
        if self.scheduled.swap(true, Ordering::AcqRel) {
            return;
        }
        self.spawn_drain();
    }

    /// Queues a drain task on the pool.
    fn spawn_drain(self: &Arc<Self>) {
        let me = self.clone();
        match &self.pool {
            Some(p) => p.spawn(move || me.drain()),
            None => rayon::spawn(move || me.drain()),
        }
    }

    /// Handles every queued job in order, then (with nothing queued) builds the sample
    /// volume ahead when it is due; returns once the queue is empty. A job that arrives
    /// while the task is finishing is taken by this task or by one it starts, never
    /// dropped. A panic in a job is caught here (the renderer reports it and goes on),
    /// not left to abort the pool.
    ///
    /// A drain task that a pool thread has taken up while it waits inside another
    /// engine's job (rayon lets a thread blocked in a parallel loop run queued tasks) is
    /// put back instead ([`DEFERRED`]): run there, it would hold that thread, and so the
    /// other job's end and the tile it sends on, for as long as all its own jobs take.
    /// Timed per visit in `tree_bench --perf tree 8` (256³ demo volume at 512², two
    /// threads), a front part's visit of a tile took 112 ms that way, most of it other
    /// parts' visits run inside it, while the part behind waited for that tile; with the
    /// tasks put back, the longest visit took 20–33 ms, and the pool threads slept 4.4–5.0 %
    /// of their running time instead of 6.5–8.1 % (`perf sched timehist`).
    fn drain(self: Arc<Self>) {
        if IN_DRAIN.with(Cell::get) {
            let mut deferred = DEFERRED.lock().unwrap_or_else(|e| e.into_inner());
            deferred.push(self);
            HAS_DEFERRED.store(true, Ordering::Release);
            return;
        }
        IN_DRAIN.with(|d| d.set(true));
        let _reset = DrainMark;
        loop {
            {
                let mut engine = self.engine.lock().unwrap_or_else(|e| e.into_inner());
                while let Ok(job) = self.pending.try_recv() {
                    let run = std::panic::AssertUnwindSafe(|| engine.handle(job));
                    if let Err(p) = std::panic::catch_unwind(run) {
                        engine.crashed(p);
                    }
                    respawn_deferred();
                }
                engine.prepare_ahead();
            }
            self.scheduled.store(false, Ordering::Release);
            // A job queued after the last `try_recv` saw `scheduled` still set and
            // started nothing: take it up here unless another task already did.
            if self.pending.is_empty() || self.scheduled.swap(true, Ordering::AcqRel) {
                return;
            }
        }
    }
}

thread_local! {
    /// Whether this thread is running an engine's drain task ([`EngineQueue::drain`]).
    static IN_DRAIN: Cell<bool> = const { Cell::new(false) };
}

/// Drain tasks put back by [`EngineQueue::drain`] because the thread that took them up
/// was inside another one; queued again on their pools after every job of a drain task
/// and when one ends ([`respawn_deferred`]), so that a thread not inside a job takes them.
static DEFERRED: Mutex<Vec<Arc<EngineQueue>>> = Mutex::new(Vec::new());

/// Whether [`DEFERRED`] may hold tasks (read without its lock after every job).
static HAS_DEFERRED: AtomicBool = AtomicBool::new(false);

/// Queues the [`DEFERRED`] drain tasks on their pools again.
fn respawn_deferred() {
    if !HAS_DEFERRED.swap(false, Ordering::AcqRel) {
        return;
    }
    let tasks = std::mem::take(&mut *DEFERRED.lock().unwrap_or_else(|e| e.into_inner()));
    for q in tasks {
        q.spawn_drain();
    }
}

/// Ends a drain task, however it ends: clears [`IN_DRAIN`], then queues the tasks put
/// back meanwhile.
struct DrainMark;

impl Drop for DrainMark {
    fn drop(&mut self) {
        IN_DRAIN.with(|d| d.set(false));
        respawn_deferred();
    }
}
