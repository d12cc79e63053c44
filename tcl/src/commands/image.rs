//! `save_image`, `set_image_type`, `save_slice` and `resize_image`.
//!
//! Which format a file is written in (both `save_image` and `save_slice`):
//!
//! 1. after `set_image_type TYPE`, always TYPE, whatever the file name says (the
//!    original's rule: the type chosen in the Save Image dialog, extension ignored; legacy
//!    scripts rely on it). A file name whose extension names another format is written
//!    in TYPE all the same, and the log says so. `set_image_type auto` returns to rule 2;
//! 2. otherwise the extension: `.tif`/`.tiff`, `.ps`/`.eps`, `.png`, `.ppm`,
//!    `.jpg`/`.jpeg` (any case);
//! 3. otherwise (no or another extension) TIFF, the original's default.

use super::{session, to_tcl, usage};
use crate::args::{expect_args, int, tcl_error, wrong_args};
use molt::types::{ContextID, MoltResult, Value};
use molt::Interp;
use vfleet::image::ImageFormat;
use vfleet::slice::{SliceAxis, SliceMode};

/// The option word of `save_image` that saves the picture of an aborted render.
pub const PARTIAL: &str = "-partial";

/// `save_image filename ?-partial?`: writes the last image (format: see the module doc).
/// With `set_control progress` on, reports `frame N/M: FILE` on stderr.
///
/// After a render that was aborted (`render aborted`) the last image is partial: tiles
/// the render did not reach are empty. `save_image` then refuses, unless told
/// `-partial`, and the log says the file saved is partial. A legacy script that never
/// aborts a render never sees the difference.
pub fn cmd_save_image(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    if !(2..=3).contains(&argv.len()) {
        return Err(wrong_args(usage("save_image")));
    }
    let partial = match argv.get(2).map(|v| v.as_str()) {
        None => false,
        Some(PARTIAL) => true,
        Some(other) => {
            return Err(tcl_error(format!(
                "bad option \"{other}\": must be {PARTIAL}"
            )))
        }
    };
    let file = &crate::args::file_name(&argv[1]);
    let s = session(interp, ctx)?;
    let aborted = s.last_image().is_some() && s.last_render().is_some_and(|(_, a)| a);
    if aborted && !partial {
        return Err(tcl_error(format!(
            "cannot save {file}: the last render was aborted and its picture is partial \
             (render again, or save it anyway with \"save_image {file} {PARTIAL}\")"
        )));
    }
    s.save_image(file).map_err(to_tcl)?;
    if aborted {
        s.log(format!(
            "{file} holds a partial picture: its render was aborted"
        ));
    }
    s.progress.frame_saved(file);
    Ok(Value::empty())
}

/// The word of `set_image_type` that returns to choosing by extension.
pub const AUTO_TYPE: &str = "auto";

/// `set_image_type tiff|ps|png|ppm|jpeg|auto`: the format later `save_image` and
/// `save_slice` calls write, whatever the file's extension; `auto` returns to choosing by
/// extension (the start-up state). See the module doc.
pub fn cmd_set_image_type(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("set_image_type"))?;
    let word = argv[1].as_str();
    let chosen = if word == AUTO_TYPE {
        None
    } else {
        Some(ImageFormat::from_name(word).ok_or_else(|| {
            let names: Vec<&str> = ImageFormat::ALL.iter().map(|f| f.name()).collect();
            tcl_error(format!(
                "bad image type \"{word}\": must be {}, or {AUTO_TYPE}",
                names.join(", ")
            ))
        })?)
    };
    session(interp, ctx)?.image_type = chosen;
    Ok(Value::empty())
}

/// The option word of `save_slice`.
pub const ALPHA_SCALED: &str = "-alpha_scaled";

/// `save_slice x|y|z index filename ?-alpha_scaled?`: writes the slice image of plane
/// `index` (1-based, 1 to the voxel count along the axis, as the Slices dialog's slider
/// counts) perpendicular to the axis, from the data volumes and the transfer function
/// (semantics §9.4; layout and pixels in [`vfleet::slice`]). Without `-alpha_scaled` the
/// image is the transfer function's colour, opaque; with it, the colour weighted by its
/// opacity, with the opacity as alpha. Format: see the module doc.
pub fn cmd_save_slice(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    if !(4..=5).contains(&argv.len()) {
        return Err(wrong_args(usage("save_slice")));
    }
    let axis_word = argv[1].as_str();
    let axis = SliceAxis::from_name(axis_word)
        .ok_or_else(|| tcl_error(format!("bad axis \"{axis_word}\": must be x, y, or z")))?;
    let index = int(&argv[2])?;
    let mode = match argv.get(4).map(|v| v.as_str()) {
        None => SliceMode::Raw,
        Some(ALPHA_SCALED) => SliceMode::AlphaScaled,
        Some(other) => {
            return Err(tcl_error(format!(
                "bad option \"{other}\": must be {ALPHA_SCALED}"
            )))
        }
    };
    let s = session(interp, ctx)?;
    let count = s
        .volumes()
        .first()
        .map(|v| v.dims()[axis.index()])
        .ok_or_else(|| tcl_error("cannot make slice: no data volume loaded"))?;
    if index < 1 || index as u64 > count as u64 {
        return Err(tcl_error(format!(
            "bad {axis} index \"{}\": must be 1 to {count}",
            argv[2].as_str()
        )));
    }
    s.save_slice(
        axis,
        index as usize - 1,
        mode,
        &crate::args::file_name(&argv[3]),
    )
    .map_err(to_tcl)?;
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
