//! `render`, `rotate`, `orient`, `set_orientation` and `get_orientation`.

use super::{session, to_tcl, usage};
use crate::args::{expect_args, finite_float, float};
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
    let angle = finite_float(&argv[1])?;
    let axis = Vec3::new(
        finite_float(&argv[2])?,
        finite_float(&argv[3])?,
        finite_float(&argv[4])?,
    );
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

/// One matrix entry: parsed straight to `f32` when it is a decimal number (so that the
/// shortest-round-trip text `get_orientation` prints gives back the same bits, with no
/// detour through `f64`), otherwise as any Tcl real.
fn entry(v: &Value) -> Result<f32, molt::types::Exception> {
    match v.as_str().trim().parse::<f32>() {
        Ok(x) => Ok(x),
        Err(_) => float(v),
    }
}

/// `set_orientation m00 m01 m02 m10 m11 m12 m20 m21 m22`: sets the model rotation `M`
/// (object → world) to the row-major entries given, exactly as given (what
/// `get_orientation` printed gives back the same matrix bit for bit). The nine numbers may
/// also come as one list of nine (`set_orientation [get_orientation]`). The matrix must be
/// finite, orthonormal (every entry of `M·Mᵀ` within
/// [`vfleet::camera::Orientation::TOLERANCE`] = 10⁻³ of the identity's) and a rotation,
/// not a reflection (determinant > 0). Takes effect at the next render; the sample volume
/// is not rebuilt.
pub fn cmd_set_orientation(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    let words: Vec<Value> = match argv.len() {
        10 => argv[1..].to_vec(),
        2 => {
            let list = tcl86::lists::as_list(&argv[1])?;
            if list.len() != 9 {
                return Err(crate::args::tcl_error(format!(
                    "set_orientation: expected 9 matrix entries but got {}",
                    list.len()
                )));
            }
            list.to_vec()
        }
        _ => return Err(crate::args::wrong_args(usage("set_orientation"))),
    };
    let mut rows = [[0.0f32; 3]; 3];
    for (i, w) in words.iter().enumerate() {
        rows[i / 3][i % 3] = entry(w)?;
    }
    let o = vfleet::camera::Orientation::from_rows(rows)
        .map_err(|e| crate::args::tcl_error(format!("set_orientation: {e}")))?;
    session(interp, ctx)?.orientation = o;
    Ok(Value::empty())
}

/// `get_orientation`: the model rotation `M` (object → world) as a list of its nine
/// entries, row-major, each printed as the shortest text that reads back as the same
/// `f32` (Rust's `Display`), so `set_orientation [get_orientation]` restores it exactly.
pub fn cmd_get_orientation(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 1, usage("get_orientation"))?;
    let rows = session(interp, ctx)?.orientation.rows();
    Ok(Value::from(orientation_text(rows)))
}

/// The nine entries of `rows`, space-separated, shortest round-trip `f32` text.
pub fn orientation_text(rows: [[f32; 3]; 3]) -> String {
    rows.iter()
        .flatten()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_text_round_trips_through_entry() {
        let mut o = vfleet::camera::Orientation::default();
        o.rotate(17.0, Vec3::new(1.0, 2.0, 3.0));
        o.rotate(-123.4, Vec3::new(0.3, -1.0, 0.2));
        let text = orientation_text(o.rows());
        let back: Vec<f32> = text
            .split(' ')
            .map(|w| entry(&Value::from(w)).unwrap())
            .collect();
        let want: Vec<f32> = o.rows().iter().flatten().copied().collect();
        assert_eq!(
            back.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            want.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(
            orientation_text(vfleet::camera::Orientation::default().rows()),
            "1 0 0 0 1 0 0 0 1"
        );
        assert_eq!(entry(&Value::from("0x1")).unwrap(), 1.0);
        assert!(entry(&Value::from("x")).is_err());
    }
}
