//! `camera` and its subcommands. Every change goes through the quantisation of the
//! original's Camera Controls dialog (3 decimals, integer fovea; semantics §6.5, quirk
//! C-38 kept).

use super::session;
use crate::args::{finite_float, int, tcl_error, wrong_args};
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
    ("get", ""),
    ("dolly", "amount"),
    ("twist", "degrees"),
    ("save_list", "filename"),
    ("list_size", ""),
    ("choose", "index"),
    ("clear_list", ""),
    ("load_list", "filename"),
    ("shift", "dx dy at|both"),
];

fn sub_usage(sub: &str) -> String {
    super::sub_usage("camera", SUBCOMMANDS, sub)
}

fn vec3(argv: &[Value]) -> Result<Vec3, molt::types::Exception> {
    Ok(Vec3::new(
        finite_float(&argv[0])?,
        finite_float(&argv[1])?,
        finite_float(&argv[2])?,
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
    if sub == "load_list" {
        return load_list(interp, ctx, &crate::args::file_name(&rest[0]));
    }
    let s = session(interp, ctx)?;
    let mut cam = s.camera;
    match sub {
        "set_from" => cam.from = vec3(rest)?,
        "set_at" => cam.at = vec3(rest)?,
        "set_up" => cam.up = vec3(rest)?,
        "set_fovea" => cam.fovea_deg = finite_float(&rest[0])?,
        "set_hither_yon" => {
            cam.hither = finite_float(&rest[0])?;
            cam.yon = finite_float(&rest[1])?;
        }
        "parallel" => cam.parallel = true,
        "perspective" => cam.parallel = false,
        "dolly" => cam = dolly(&cam, finite_float(&rest[0])?),
        "twist" => cam = twist(&cam, finite_float(&rest[0])?),
        "add_cam_to_list" => {
            // The camera as the dialog shows it.
            let c = s.camera;
            s.camera_list.push(c);
            return Ok(Value::empty());
        }
        "get" => return Ok(Value::from(describe(&s.camera))),
        "list_size" => return Ok(Value::from(s.camera_list.len() as i64)),
        "clear_list" => {
            s.camera_list.clear();
            return Ok(Value::empty());
        }
        "choose" => {
            let index = int(&rest[0])?;
            let n = s.camera_list.len();
            if index < 1 || index as usize > n {
                return Err(tcl_error(match n {
                    0 => format!("camera choose: no camera {index}: the camera list is empty"),
                    1 => format!("camera choose: no camera {index}: the camera list has 1 camera"),
                    n => {
                        format!("camera choose: no camera {index}: the camera list has {n} cameras")
                    }
                }));
            }
            cam = s.camera_list[index as usize - 1];
        }
        "shift" => {
            let (dx, dy) = (finite_float(&rest[0])?, finite_float(&rest[1])?);
            let both = match rest[2].as_str() {
                "at" => false,
                "both" => true,
                other => {
                    return Err(tcl_error(format!(
                        "bad mode \"{other}\": must be at or both"
                    )))
                }
            };
            cam = shift(&cam, dx, dy, both).map_err(|e| tcl_error(format!("camera shift: {e}")))?;
        }
        _ => {
            // save_list
            let text: String = s.camera_list.iter().map(list_entry).collect();
            let file = &crate::args::file_name(&rest[0]);
            vfleet::image::write_atomically(std::path::Path::new(file), text.as_bytes())
                .map_err(|e| tcl_error(format!("camera save_list: cannot write {file}: {e}")))?;
            return Ok(Value::empty());
        }
    }
    s.set_camera(cam)
        .map_err(|e| tcl_error(format!("camera {sub}: {e}")))?;
    Ok(Value::empty())
}

/// `camera load_list FILE`: empties the camera list, then evaluates the camera-list file
/// (a Tcl script of `camera` commands, semantics §6.5, such as `camera save_list` writes)
/// in this interpreter, which rebuilds the list. Like the original's *Load Tcl Script* of
/// such a file, it also leaves the current camera at the last camera the file set. A file
/// that cannot be read is an error naming it, and the list is then left as it was.
fn load_list(interp: &mut Interp, ctx: ContextID, file: &str) -> MoltResult {
    let text = std::fs::read_to_string(file)
        .map_err(|e| tcl_error(format!("camera load_list: cannot read {file}: {e}")))?;
    session(interp, ctx)?.camera_list.clear();
    match interp.eval(&tcl86::prepare_script(&text)) {
        Err(e) if e.is_error() => Err(tcl_error(format!(
            "camera load_list: error in {file}: {}",
            e.value()
        ))),
        // `return`, `break` or `continue` at the file's top level end it quietly.
        _ => Ok(Value::empty()),
    }
}

/// *Drag shift* (the middle-button drag of the original's image window, semantics §6.5):
/// `shift = −D·sin(φ/2)·(Δx·(L × u⊥) + Δy·u⊥)`, with `D` the from–at distance, `φ` the
/// fovea, `L` the viewing direction and `u⊥` the unit part of up perpendicular to `L`
/// (the screen basis of [`vfleet::camera::Camera::basis`]); `dx`, `dy` are fractions of
/// the larger window dimension, y upward. The shift is added to `at`, and to `from` too
/// when `both`.
///
/// A parallel camera uses the same formula: its view is `2D·tan(φ/2)` wide across the
/// smaller window dimension (semantics §6.2), set by the same `D` and `φ` as a
/// perspective view through `at`, so a drag moves the scene by the same fraction of the
/// view in either projection.
pub fn shift(
    c: &vfleet::camera::Camera,
    dx: f32,
    dy: f32,
    both: bool,
) -> Result<vfleet::camera::Camera, vfleet::camera::CameraError> {
    let b = c.basis()?;
    let k = -b.distance * (c.fovea_deg.to_radians() / 2.0).sin();
    let step = (b.right * dx + b.up * dy) * k;
    let mut out = *c;
    out.at += step;
    if both {
        out.from += step;
    }
    Ok(out)
}

/// A real as Tcl prints it, from the `f32` the camera stores (shortest form of the `f32`,
/// so that `0.05` prints as `0.05`).
fn real(x: f32) -> String {
    let x = x + 0.0; // -0.0 → 0.0
    let shortest: f64 = format!("{x}").parse().unwrap_or(x as f64);
    tcl86::format::tcl_double(shortest)
}

fn triple(v: Vec3) -> String {
    format!("{{{} {} {}}}", real(v.x), real(v.y), real(v.z))
}

/// `camera get`: a Tcl dict of the current camera as the Camera Controls dialog shows it
/// (3 decimals, integer fovea); hither and yon as positive distances.
pub fn describe(c: &vfleet::camera::Camera) -> String {
    let c = &c.quantised();
    format!(
        "from {} at {} up {} fovea {} hither {} yon {} projection {}",
        triple(c.from),
        triple(c.at),
        triple(c.up),
        real(c.fovea_deg),
        real(c.hither),
        real(c.yon),
        if c.parallel {
            "parallel"
        } else {
            "perspective"
        }
    )
}

/// One camera of a camera-list file (semantics §6.5): a Tcl script that rebuilds it.
pub fn list_entry(c: &vfleet::camera::Camera) -> String {
    let f = |x: f32| format!("{:.6}", (x + 0.0) as f64); // no "-0.000000"
    format!(
        "camera set_from {} {} {}\ncamera set_at {} {} {}\ncamera set_up {} {} {}\n\
         camera set_fovea {}\ncamera set_hither_yon {} {}\ncamera {}\ncamera add_cam_to_list\n",
        f(c.from.x),
        f(c.from.y),
        f(c.from.z),
        f(c.at.x),
        f(c.at.y),
        f(c.at.z),
        f(c.up.x),
        f(c.up.y),
        f(c.up.z),
        f(c.fovea_deg),
        f(c.hither),
        f(c.yon),
        if c.parallel {
            "parallel"
        } else {
            "perspective"
        }
    )
}

/// *Dolly*: moves the eye `amount` world units along the viewing direction (negative:
/// back); when the amount is not smaller than the eye–target distance the target moves by
/// the same amount too, so the eye never passes it.
pub fn dolly(c: &vfleet::camera::Camera, amount: f32) -> vfleet::camera::Camera {
    let mut out = *c;
    let d = c.at - c.from;
    let dist = d.length();
    if dist == 0.0 {
        return out;
    }
    let step = d / dist * amount;
    out.from += step;
    if amount >= dist {
        out.at += step;
    }
    out
}

/// *Twist*: turns the up vector by `degrees` about the viewing direction:
/// `up ← cos θ·u⊥ + sin θ·(L × u⊥)`, `u⊥` the unit part of up perpendicular to `L`.
pub fn twist(c: &vfleet::camera::Camera, degrees: f32) -> vfleet::camera::Camera {
    let mut out = *c;
    let l = (c.at - c.from).normalize_or_zero();
    let perp = (c.up - l * c.up.dot(l)).normalize_or_zero();
    if l == Vec3::ZERO || perp == Vec3::ZERO {
        return out;
    }
    let t = degrees.to_radians();
    out.up = perp * t.cos() + l.cross(perp) * t.sin();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use vfleet::camera::Camera;

    #[test]
    fn dolly_stops_at_the_target_and_twist_turns_up() {
        let c = Camera::for_bbox(&vfleet::grid::BBox::UNIT);
        let d = dolly(&c, 1.0);
        assert_eq!(d.from, Vec3::new(0.0, 0.0, 4.0));
        assert_eq!(d.at, c.at);
        let far = dolly(&c, 6.0);
        assert_eq!(far.at, Vec3::new(0.0, 0.0, -6.0));
        let t = twist(&c, 90.0);
        // L = -z, up = +y: L × up = +x.
        assert!((t.up - Vec3::X).length() < 1e-6, "{}", t.up);
    }

    #[test]
    fn shift_moves_against_the_drag_in_screen_axes() {
        let c = Camera::for_bbox(&vfleet::grid::BBox::UNIT);
        // D = 5, φ = 15°: a drag of the whole window width moves by 5·sin(7.5°).
        let k = 5.0 * 7.5f32.to_radians().sin();
        let s = shift(&c, 1.0, 0.0, false).unwrap();
        assert!((s.at - Vec3::new(-k, 0.0, 0.0)).length() < 1e-6, "{}", s.at);
        assert_eq!(s.from, c.from);
        let s = shift(&c, 0.0, 0.5, true).unwrap();
        assert!((s.at - Vec3::new(0.0, -0.5 * k, 0.0)).length() < 1e-6);
        assert!((s.from - Vec3::new(0.0, -0.5 * k, 5.0)).length() < 1e-6);
        // Screen axes follow the camera: looking along −x with up tilted towards the view
        // (u⊥ = +z), right is L × u⊥ = +y.
        let side = Camera {
            from: Vec3::new(4.0, 0.0, 0.0),
            at: Vec3::ZERO,
            up: Vec3::new(0.3, 0.0, 2.0),
            ..c
        };
        let s = shift(&side, 1.0, 1.0, false).unwrap();
        let d = 4.0 * 7.5f32.to_radians().sin();
        assert!((s.at - Vec3::new(0.0, -d, -d)).length() < 1e-5, "{}", s.at);
        let mut bad = c;
        bad.at = bad.from;
        assert!(shift(&bad, 1.0, 0.0, false).is_err());
    }

    #[test]
    fn get_and_list_entries_read_as_tcl() {
        let c = Camera::for_bbox(&vfleet::grid::BBox::UNIT);
        assert_eq!(
            describe(&c),
            "from {0.0 0.0 5.0} at {0.0 0.0 0.0} up {0.0 1.0 0.0} fovea 15.0 hither 0.05 yon 7.5 projection perspective"
        );
        let e = list_entry(&c);
        assert!(e.starts_with("camera set_from 0.000000 0.000000 5.000000\n"));
        assert!(e.contains(
            "camera set_hither_yon 0.050000 7.500000\ncamera perspective\ncamera add_cam_to_list\n"
        ));
    }
}
