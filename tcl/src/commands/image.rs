//! `save_image` and `resize_image`.

use super::{session, to_tcl, usage};
use crate::args::{expect_args, int, tcl_error};
use molt::types::{ContextID, MoltResult, Value};
use molt::Interp;

/// `save_image filename`: writes the last image (TIFF for `.tif`/`.tiff` and by default,
/// PNG for `.png`). With `set_control progress` on, reports `frame N/M: FILE` on stderr.
pub fn cmd_save_image(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("save_image"))?;
    let s = session(interp, ctx)?;
    s.save_image(argv[1].as_str()).map_err(to_tcl)?;
    s.progress.frame_saved(argv[1].as_str());
    Ok(Value::empty())
}

/// The largest image side accepted (pixels).
pub const MAX_IMAGE_SIDE: i64 = 16384;

/// `resize_image width height`: later renders use that size.
pub fn cmd_resize_image(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 3, usage("resize_image"))?;
    let (w, h) = (int(&argv[1])?, int(&argv[2])?);
    for (v, what) in [(w, "width"), (h, "height")] {
        if !(1..=MAX_IMAGE_SIDE).contains(&v) {
            return Err(tcl_error(format!(
                "bad image {what} \"{v}\": must be 1 to {MAX_IMAGE_SIDE}"
            )));
        }
    }
    session(interp, ctx)?.size = (w as usize, h as usize);
    Ok(Value::empty())
}
