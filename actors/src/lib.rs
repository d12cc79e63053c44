//! # VFleet actors
//!
//! Every renderer is an actix actor whose messages mirror the original's renderer
//! interface (baseVRen: set volume, set transfer function, set view and settings, render,
//! abort; rendered, error) and whose addresses are the transport (baseNet: the same
//! messages in this process, or — later — on another MPI rank).
//!
//! * [`messages`] — the serde message types.
//! * [`raycaster`] — the leaf renderer: owns its volumes and sample volume and renders on
//!   a thread of its own, so its mailbox stays free for `Abort`.
//! * [`compositor`] — a renderer with two children: splits its part of the volume and runs
//!   the children front to back.
//! * [`service`] — the service manager: builds the tree of `-n N` renderers.
//! * [`handle`] — the address of any renderer, for every message.
//! * [`fault`] — fault injection for tests.
//! * [`limits`] — how many ray casters (`-n`) this machine can run.
//! * [`logger`] — collects log lines from every renderer, tagged with who sent them.
//! * [`placement`] — which MPI rank each renderer of a tree runs on.
//! * `mpi` (cargo feature `mpi`) — the MPI transport: subtrees on other ranks behind
//!   proxy actors with the same face as any renderer.
//! * [`local`] — [`local::LocalRenderer`], the synchronous handle the Tcl thread uses to
//!   talk to the root renderer through crossbeam channels.

pub mod compositor;
pub mod fault;
pub mod handle;
pub mod limits;
pub mod local;
pub mod logger;
pub mod messages;
#[cfg(feature = "mpi")]
pub mod mpi;
pub mod part_read;
pub mod placement;
pub mod raycaster;
pub mod service;

pub use local::{LocalRenderer, RendererConfig};
pub use messages::RendererId;
