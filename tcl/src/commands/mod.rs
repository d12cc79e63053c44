//! The VFleet Tcl commands (semantics §8.1), one function per command, grouped by topic.
//! Each checks its arguments with Tcl's own messages and translates the command into
//! Session operations; the Session holds the state and talks to the renderer.

use crate::session::Session;
use molt::types::{ContextID, Exception};
use molt::Interp;

pub mod camera;
pub mod control;
pub mod data;
pub mod geometry;
pub mod gui;
pub mod help;
pub mod image;
pub mod render;
pub mod tfun;

/// The VFleet commands with their usage lines (used for `wrong # args` and `help`).
pub const USAGE: &[(&str, &str)] = &[
    ("load_data", "load_data ?-option value ...? filename"),
    ("replace_data", "replace_data index filename"),
    ("load_remote_data", "load_remote_data path"),
    ("replace_remote_data", "replace_remote_data index path"),
    ("load_tfun", "load_tfun filename"),
    ("render", "render"),
    ("save_image", "save_image filename ?-partial?"),
    ("rotate", "rotate angle axis_x axis_y axis_z"),
    ("orient", "orient angle axis_x axis_y axis_z"),
    ("resize_image", "resize_image width height"),
    ("set_control", "set_control key value"),
    ("camera", "camera subcommand ?arg ...?"),
    ("tfun", "tfun subcommand ?arg ...?"),
    (
        "set_orientation",
        "set_orientation m00 m01 m02 m10 m11 m12 m20 m21 m22",
    ),
    ("get_orientation", "get_orientation"),
    ("quit_vfleet", "quit_vfleet"),
    ("get_control", "get_control key"),
    ("set_quality", "set_quality key value"),
    ("get_quality", "get_quality key"),
    ("free_data", "free_data index"),
    ("data_info", "data_info index"),
    ("save_tfun", "save_tfun filename"),
    ("set_image_type", "set_image_type type"),
    (
        "save_slice",
        "save_slice axis index filename ?-alpha_scaled?",
    ),
    (
        "render_preview",
        "render_preview width height angle axis_x axis_y axis_z",
    ),
    ("save_session", "save_session filename"),
    ("geometry", "geometry subcommand ?arg ...?"),
];

/// The usage line of subcommand `sub` of `command`, from its table of
/// `(subcommand, arguments)`: `camera set_from x y z`, `tfun get ?path?`.
pub(crate) fn sub_usage(command: &str, table: &[(&str, &str)], sub: &str) -> String {
    match table.iter().find(|(n, _)| *n == sub) {
        Some((_, args)) if !args.is_empty() => format!("{command} {sub} {args}"),
        _ => format!("{command} {sub}"),
    }
}

/// The usage line of a VFleet command.
pub fn usage(name: &str) -> &'static str {
    USAGE
        .iter()
        .find(|(n, _)| *n == name)
        .map_or("", |(_, u)| u)
}

/// Registers every VFleet command on `interp` with the session as their context.
pub fn install(interp: &mut Interp, session: Session) -> ContextID {
    let ctx = interp.save_context(session);
    interp.add_context_command("load_data", data::cmd_load_data, ctx);
    interp.add_context_command("replace_data", data::cmd_replace_data, ctx);
    interp.add_context_command("load_remote_data", data::cmd_load_remote_data, ctx);
    interp.add_context_command("replace_remote_data", data::cmd_replace_remote_data, ctx);
    interp.add_context_command("load_tfun", tfun::cmd_load_tfun, ctx);
    interp.add_context_command("render", render::cmd_render, ctx);
    interp.add_context_command("save_image", image::cmd_save_image, ctx);
    interp.add_context_command("resize_image", image::cmd_resize_image, ctx);
    interp.add_context_command("rotate", render::cmd_rotate, ctx);
    interp.add_context_command("orient", render::cmd_orient, ctx);
    interp.add_context_command("set_control", control::cmd_set_control, ctx);
    interp.add_context_command("camera", camera::cmd_camera, ctx);
    interp.add_context_command("tfun", tfun::cmd_tfun, ctx);
    interp.add_context_command("set_orientation", render::cmd_set_orientation, ctx);
    interp.add_context_command("get_orientation", render::cmd_get_orientation, ctx);
    interp.add_context_command("quit_vfleet", control::cmd_quit_vfleet, ctx);
    interp.add_context_command("help", cmd_help, ctx);
    interp.add_context_command("get_control", control::cmd_get_control, ctx);
    interp.add_context_command("set_quality", control::cmd_set_quality, ctx);
    interp.add_context_command("get_quality", control::cmd_get_quality, ctx);
    interp.add_context_command("free_data", data::cmd_free_data, ctx);
    interp.add_context_command("data_info", data::cmd_data_info, ctx);
    interp.add_context_command("save_tfun", tfun::cmd_save_tfun, ctx);
    interp.add_context_command("set_image_type", image::cmd_set_image_type, ctx);
    interp.add_context_command("save_slice", image::cmd_save_slice, ctx);
    interp.add_context_command("render_preview", gui::cmd_render_preview, ctx);
    interp.add_context_command("save_session", gui::cmd_save_session, ctx);
    interp.add_context_command("geometry", geometry::cmd_geometry, ctx);
    ctx
}

/// The session behind a command's context. If Ctrl-C was pressed since the last VFleet
/// command, the command fails with `script aborted` instead (the original's *Abort
/// Script*: the next VFleet command sees the flag).
pub(crate) fn session(interp: &mut Interp, ctx: ContextID) -> Result<&mut Session, Exception> {
    if crate::interrupt::take() {
        return Err(crate::args::tcl_error("script aborted"));
    }
    Ok(interp.context::<Session>(ctx))
}

/// A session error as a Tcl error.
pub(crate) fn to_tcl(e: impl std::fmt::Display) -> Exception {
    crate::args::tcl_error(e.to_string())
}

/// `help ?command? ?subcommand?`: lists the VFleet commands, or describes one command
/// (or a `camera`/`tfun` subcommand) with every key, range and default ([`help`]).
pub fn cmd_help(
    _: &mut Interp,
    _: ContextID,
    argv: &[molt::types::Value],
) -> molt::types::MoltResult {
    use molt::types::Value;
    match argv.len() {
        1 => Ok(Value::from(help::overview())),
        2 | 3 => {
            let name = argv[1].as_str();
            let sub = argv.get(2).map(|v| v.as_str());
            help::text(name, sub).map(Value::from).ok_or_else(|| {
                crate::args::tcl_error(match sub {
                    Some(sub) if USAGE.iter().any(|(n, _)| *n == name) => format!(
                        "no help for \"{name} {sub}\": not a subcommand of {name} (help {name} lists them)"
                    ),
                    _ => format!("no help for \"{name}\": not a VFleet command (help lists them)"),
                })
            })
        }
        _ => Err(crate::args::wrong_args("help ?command? ?subcommand?")),
    }
}
