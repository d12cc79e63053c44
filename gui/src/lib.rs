//! # VFleet GUI
//!
//! The original's windows (main window, menus, transfer-function editor, camera,
//! renderer and quality dialogs, slice views, logger, Tcl console) as one web page,
//! served by `vfleet --gui` with actix-web. The page is one more client of the Tcl
//! session, like a script or the REPL: every action is a Tcl command, sent as a
//! [`Request`] to the interpreter's thread, and the thread publishes the session's state
//! to the [`Hub`], which pushes it to every open page as server-sent events.
//!
//! This crate knows nothing of the Tcl interpreter: the binary wires a channel of
//! [`Request`]s to the thread that owns the interpreter (see `vfleet_tcl::gui_host`).
//! The contract between page and server is `docs/gui.md`.
//!
//! * [`protocol`] — what the server asks of the interpreter's thread, and its answers.
//! * [`hub`] — what the interpreter's thread publishes (state, image, scene, events).
//! * [`security`] — the access token, the same-origin rule, paths confined to the root.
//! * [`server`] — the HTTP routes and the server's start.
//! * [`assets`] — the page's files, built into the binary.

pub mod assets;
pub mod hub;
pub mod protocol;
pub mod security;
pub mod server;

pub use hub::{Hub, Scene};
pub use protocol::{Command, Reply, Request, Source};
pub use server::{start, GuiConfig, Running};
