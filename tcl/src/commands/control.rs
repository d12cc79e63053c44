//! `set_control` and `quit_vfleet`.

use super::{session, usage};
use crate::args::{boolean, expect_args, float, tcl_error};
use molt::types::{ContextID, MoltResult, Value};
use molt::Interp;

/// The `set_control` keys in the order the original tests them; a key matches when the
/// word *starts with* one of these (so `use_lighting` is `use_light`).
pub const CONTROL_KEYS: &[&str] = &[
    "use_light",
    "fast_light",
    "trilin",
    "specular",
    "mipmap",
    "opacity",
];

/// `set_control key value`: a rendering option (Tcl boolean) or the opacity scale (real).
/// The opacity scale is remembered for sample volumes built later (quirk C-16 fixed).
pub fn cmd_set_control(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 3, usage("set_control"))?;
    let key = argv[1].as_str();
    let Some(matched) = CONTROL_KEYS.iter().find(|k| key.starts_with(**k)) else {
        return Err(tcl_error(format!(
            "bad key \"{key}\": must be use_light, fast_light, trilin, specular, mipmap, or opacity"
        )));
    };
    let s = session(interp, ctx)?;
    let o = &mut s.settings.options;
    match *matched {
        "use_light" => o.use_light = boolean(&argv[2])?,
        "fast_light" => o.fast_light = boolean(&argv[2])?,
        "trilin" => o.trilinear = boolean(&argv[2])?,
        "specular" => o.specular = boolean(&argv[2])?,
        "mipmap" => o.mipmap = boolean(&argv[2])?,
        _ => {
            let v = float(&argv[2])?;
            if !v.is_finite() || v < 0.0 {
                return Err(tcl_error(format!(
                    "bad opacity scale \"{}\": must be a non-negative number",
                    argv[2].as_str()
                )));
            }
            s.settings.opacity_scale = v;
        }
    }
    Ok(Value::empty())
}

/// `quit_vfleet`: shuts the renderers down and exits with status 0.
pub fn cmd_quit_vfleet(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 1, usage("quit_vfleet"))?;
    session(interp, ctx)?.shutdown();
    crate::stdlib::io::flush_all();
    std::process::exit(0)
}
