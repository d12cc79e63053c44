//! The commands the GUI added to the language (so that a script can do what the page
//! does): `render_preview`, the trackball's live preview, and `save_session`, *Save
//! session as script*.

use super::{session, to_tcl, usage};
use crate::args::{expect_args, finite_float, int, tcl_error};
use glam::Vec3;
use molt::types::{ContextID, MoltResult, Value};
use molt::Interp;
use std::path::Path;

/// Largest preview side, in pixels.
pub const MAX_PREVIEW: i64 = 1024;

/// `render_preview width height angle ax ay az`: renders the current state at
/// `width × height` pixels with `R(axis, angle)` pre-multiplied onto the model rotation
/// (what `rotate angle ax ay az` would give), without changing the orientation, the image
/// size or the last image. The picture is kept for the GUI, which shows it while the
/// trackball is dragged; the result is `WIDTHxHEIGHT`.
pub fn cmd_render_preview(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 7, usage("render_preview"))?;
    let side = |v: &Value| -> Result<usize, molt::types::Exception> {
        let n = int(v)?;
        if !(1..=MAX_PREVIEW).contains(&n) {
            return Err(tcl_error(format!(
                "bad preview size \"{}\": must be 1 to {MAX_PREVIEW}",
                v.as_str()
            )));
        }
        Ok(n as usize)
    };
    let (w, h) = (side(&argv[1])?, side(&argv[2])?);
    let angle = finite_float(&argv[3])?;
    let axis = Vec3::new(
        finite_float(&argv[4])?,
        finite_float(&argv[5])?,
        finite_float(&argv[6])?,
    );
    if !angle.is_finite() || !axis.is_finite() {
        return Err(tcl_error(
            "render_preview: angle and axis must be finite numbers",
        ));
    }
    let s = session(interp, ctx)?;
    let image = s
        .render_preview(w, h, angle, axis, crate::interrupt::take)
        .map_err(to_tcl)?;
    s.keep_preview(image);
    Ok(Value::from(format!("{w}x{h}")))
}

/// `save_session filename`: writes a Tcl script that replays the session to the same
/// picture (`vfleet FILE ?IMAGE?`, see [`crate::session_script`]). The transfer function
/// goes beside it, as the script's name with `.tfn` for its extension. Both files are
/// written to temporary names and renamed.
pub fn cmd_save_session(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("save_session"))?;
    let file = &crate::args::file_name(&argv[1]);
    let path = Path::new(file);
    let s = session(interp, ctx)?;
    let stem = path
        .file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .filter(|n| !n.is_empty())
        .ok_or_else(|| tcl_error(format!("save_session: \"{file}\" is not a file name")))?;
    let tfn_name = format!("{stem}.tfn");
    if let Some(tf) = s.tfun() {
        let tfn_path = path.with_file_name(&tfn_name);
        vfleet::tfun::save_tfn(&tfn_path, tf)
            .map_err(|e| tcl_error(format!("save_session: {e}")))?;
    }
    let text = crate::session_script::session_script(s, &tfn_name);
    vfleet::atomic::write_atomically(path, text.as_bytes())
        .map_err(|e| tcl_error(format!("save_session: cannot write {file}: {e}")))?;
    s.log(format!("Session saved to {file}"));
    Ok(Value::empty())
}
