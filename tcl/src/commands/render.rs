//! `render`, `rotate` and `orient`.

use super::{session, to_tcl, usage};
use crate::args::{expect_args, float};
use crate::progress::RenderSpinner;
use glam::Vec3;
use molt::types::{ContextID, MoltResult, Value};
use molt::Interp;

/// `render`: renders the current state and waits for the image. With no data or no
/// transfer function it is a Tcl error (the original showed a dialog and returned OK,
/// quirk C-36; a script is better told). A render longer than a second shows a spinner on
/// a terminal's stderr (see [`crate::progress`]).
pub fn cmd_render(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 1, usage("render"))?;
    let s = session(interp, ctx)?;
    let mut spinner = RenderSpinner::new(s.progress.mode, s.size.0, s.size.1);
    let result = s.render(|| {
        spinner.tick();
        crate::interrupt::take()
    });
    drop(spinner);
    result.map_err(to_tcl)?;
    Ok(Value::empty())
}

fn angle_axis(argv: &[Value], name: &str) -> Result<(f32, Vec3), molt::types::Exception> {
    expect_args(argv, 5, usage(name))?;
    let angle = float(&argv[1])?;
    let axis = Vec3::new(float(&argv[2])?, float(&argv[3])?, float(&argv[4])?);
    Ok((angle, axis))
}

/// `rotate angle ax ay az`: `M ← R(axis, angle)·M`, about a world axis, cumulative.
pub fn cmd_rotate(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    let (angle, axis) = angle_axis(argv, "rotate")?;
    session(interp, ctx)?.rotate(angle, axis);
    Ok(Value::empty())
}

/// `orient angle ax ay az`: `M ← R(axis, angle)`.
pub fn cmd_orient(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    let (angle, axis) = angle_axis(argv, "orient")?;
    session(interp, ctx)?.orient(angle, axis);
    Ok(Value::empty())
}
