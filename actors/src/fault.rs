//! Fault injection for tests: makes one ray caster of a tree fail in the middle of one
//! frame, so that tests can check how the tree reports it, that no wait hangs, and that the
//! next render works again. Nothing in the program sets it; only
//! [`crate::RendererConfig::fault`] (a test's choice) does.

use crate::messages::RendererId;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// What the chosen ray caster does.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum FaultKind {
    /// Panics after it started the frame (caught, reported as a fatal error).
    Panic,
    /// Never answers the frame: waits until the frame is aborted, or at most the given
    /// time, and then drops it without a reply.
    Hang(Duration),
}

/// A fault planned for ray caster number `leaf` (1-based, as in its id `raycaster i/N`)
/// at frame `frame`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Fault {
    /// Which ray caster.
    pub leaf: usize,
    /// At which frame (frames count from 1 for the life of the [`crate::LocalRenderer`]).
    pub frame: u64,
    /// What happens.
    pub kind: FaultKind,
}

/// The marker a [`FaultKind::Hang`] leaves so the engine drops the frame silently.
pub(crate) const HANG_MARK: &str = "fault injected: hang";

impl Fault {
    /// Called by a ray caster when it starts `frame`: strikes if this is the planned one.
    /// A hang returns after the wait, and the caller then panics with [`HANG_MARK`].
    pub(crate) fn strike(&self, frame: u64, id: &RendererId, abort: &AtomicBool) {
        if id.kind != "raycaster" || id.index != self.leaf || frame != self.frame {
            return;
        }
        match self.kind {
            FaultKind::Panic => panic!("fault injected into {id} at frame {frame}"),
            FaultKind::Hang(most) => {
                let until = Instant::now() + most;
                while !abort.load(Ordering::SeqCst) && Instant::now() < until {
                    std::thread::sleep(Duration::from_millis(10));
                }
                std::panic::panic_any(HANG_MARK);
            }
        }
    }
}
