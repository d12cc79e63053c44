//! `camera` and its subcommands. Every change goes through the quantisation of the
//! original's Camera Controls dialog (3 decimals, integer fovea; semantics §6.5, quirk
//! C-38 kept).

use super::session;
use crate::args::{float, tcl_error, wrong_args};
use glam::Vec3;
use molt::types::{ContextID, MoltResult, Value};
use molt::Interp;

/// The subcommands with their arguments, for errors and `help`.
pub const SUBCOMMANDS: &[(&str, &str)] = &[
    ("set_from", "x y z"),
    ("set_at", "x y z"),
    ("set_up", "x y z"),
    ("set_fovea", "degrees"),
    ("set_hither_yon", "hither yon"),
    ("parallel", ""),
    ("perspective", ""),
    ("add_cam_to_list", ""),
];

fn sub_usage(sub: &str) -> String {
    let args = SUBCOMMANDS
        .iter()
        .find(|(n, _)| *n == sub)
        .map_or("", |(_, a)| a);
    if args.is_empty() {
        format!("camera {sub}")
    } else {
        format!("camera {sub} {args}")
    }
}

fn vec3(argv: &[Value]) -> Result<Vec3, molt::types::Exception> {
    Ok(Vec3::new(
        float(&argv[0])?,
        float(&argv[1])?,
        float(&argv[2])?,
    ))
}

/// `camera subcommand ?arg ...?`.
pub fn cmd_camera(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return Err(wrong_args("camera subcommand ?arg ...?"));
    }
    let sub = argv[1].as_str();
    let Some((_, sig)) = SUBCOMMANDS.iter().find(|(n, _)| *n == sub) else {
        let names: Vec<&str> = SUBCOMMANDS.iter().map(|(n, _)| *n).collect();
        let (last, rest) = names.split_last().expect("non-empty");
        return Err(tcl_error(format!(
            "bad subcommand \"{sub}\": must be {}, or {last}",
            rest.join(", ")
        )));
    };
    let want = 2 + sig.split_whitespace().count();
    if argv.len() != want {
        return Err(wrong_args(&sub_usage(sub)));
    }
    let rest = &argv[2..];
    let s = session(interp, ctx)?;
    let mut cam = s.camera;
    match sub {
        "set_from" => cam.from = vec3(rest)?,
        "set_at" => cam.at = vec3(rest)?,
        "set_up" => cam.up = vec3(rest)?,
        "set_fovea" => cam.fovea_deg = float(&rest[0])?,
        "set_hither_yon" => {
            cam.hither = float(&rest[0])?;
            cam.yon = float(&rest[1])?;
        }
        "parallel" => cam.parallel = true,
        "perspective" => cam.parallel = false,
        _ => {
            // add_cam_to_list: the camera as the dialog shows it.
            let c = s.camera;
            s.camera_list.push(c);
            return Ok(Value::empty());
        }
    }
    s.set_camera(cam)
        .map_err(|e| tcl_error(format!("camera {sub}: {e}")))?;
    Ok(Value::empty())
}
