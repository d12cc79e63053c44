//! `geometry` and its subcommands: geometric primitives drawn with the volume
//! ([`vfleet::primitives`]; the engine calls them primitives, since "geometry" is the
//! original's word for the volume object's placement).
//!
//! Coordinates are in the data volume's object space (the model frame of its box:
//! `−0.5 … 0.5` per axis for a volume loaded with default dimensions), colours straight
//! RGBA in `0..1`. Creating a primitive returns its id (1, 2, … never reused in a
//! session). `geometry list` returns a Tcl list with one element per primitive, in order of
//! creation: `ID KIND ARGS…`, the arguments as the creating subcommand takes them (so
//! `lindex $e 0` is the id and `lrange $e 2 end` the arguments). `geometry save FILE`
//! writes those creating commands as a script (atomically: a temporary file beside the
//! target, then a rename; an existing file keeps its mode).

use super::session;
use crate::args::{file_name, finite_float, int, tcl_error, wrong_args};
use glam::Vec3;
use molt::types::{ContextID, Exception, MoltResult, Value};
use molt::Interp;
use vfleet::primitives::Primitive;

/// The subcommands with their arguments, for errors and `help`.
pub const SUBCOMMANDS: &[(&str, &str)] = &[
    ("sphere", "x y z radius r g b a"),
    (
        "polygon",
        "r g b a x1 y1 z1 x2 y2 z2 x3 y3 z3 ?x4 y4 z4 ...?",
    ),
    ("line", "width r g b a x1 y1 z1 x2 y2 z2"),
    ("delete", "id"),
    ("clear", ""),
    ("list", ""),
    ("save", "filename"),
];

fn sub_usage(sub: &str) -> String {
    super::sub_usage("geometry", SUBCOMMANDS, sub)
}

/// Every argument read as a finite real number.
fn numbers(argv: &[Value]) -> Result<Vec<f32>, Exception> {
    argv.iter().map(finite_float).collect()
}

fn v3(x: &[f32]) -> Vec3 {
    Vec3::new(x[0], x[1], x[2])
}

fn rgba(x: &[f32]) -> [f32; 4] {
    [x[0], x[1], x[2], x[3]]
}

/// `geometry subcommand ?arg ...?`.
pub fn cmd_geometry(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return Err(wrong_args("geometry subcommand ?arg ...?"));
    }
    let sub = argv[1].as_str();
    if !SUBCOMMANDS.iter().any(|(n, _)| *n == sub) {
        let names: Vec<&str> = SUBCOMMANDS.iter().map(|(n, _)| *n).collect();
        let (last, rest) = names.split_last().expect("non-empty");
        return Err(tcl_error(format!(
            "bad subcommand \"{sub}\": must be {}, or {last}",
            rest.join(", ")
        )));
    }
    let rest = &argv[2..];
    let count_ok = match sub {
        "sphere" => rest.len() == 8,
        "polygon" => rest.len() >= 13 && (rest.len() - 4) % 3 == 0,
        "line" => rest.len() == 11,
        "delete" | "save" => rest.len() == 1,
        _ => rest.is_empty(),
    };
    if !count_ok {
        return Err(wrong_args(&sub_usage(sub)));
    }
    let made = match sub {
        "sphere" => {
            let x = numbers(rest)?;
            Some(Primitive::Sphere {
                centre: v3(&x[0..3]),
                radius: x[3],
                rgba: rgba(&x[4..8]),
            })
        }
        "polygon" => {
            let x = numbers(rest)?;
            Some(Primitive::Polygon {
                rgba: rgba(&x[0..4]),
                vertices: x[4..].chunks(3).map(v3).collect(),
            })
        }
        "line" => {
            let x = numbers(rest)?;
            Some(Primitive::Line {
                width: x[0],
                rgba: rgba(&x[1..5]),
                a: v3(&x[5..8]),
                b: v3(&x[8..11]),
            })
        }
        _ => None,
    };
    let s = session(interp, ctx)?;
    if let Some(p) = made {
        let id = s
            .add_primitive(p)
            .map_err(|e| tcl_error(format!("geometry {sub}: {e}")))?;
        return Ok(Value::from(id as i64));
    }
    match sub {
        "delete" => {
            let id = int(&rest[0])?;
            if id < 1 || !s.delete_primitive(id as u64) {
                return Err(tcl_error(format!(
                    "geometry delete: no primitive {id} (geometry list shows them)"
                )));
            }
        }
        "clear" => s.clear_primitives(),
        "list" => {
            let items: Vec<Value> = s
                .primitives()
                .iter()
                .map(|(id, p)| {
                    let mut words = vec![Value::from(id as i64), Value::from(p.kind())];
                    words.extend(p.args().iter().map(|x| Value::from(format!("{x}"))));
                    Value::from(words)
                })
                .collect();
            return Ok(Value::from(items));
        }
        "save" => {
            let file = file_name(&rest[0]);
            s.save_primitives(&file)
                .map_err(|e| tcl_error(format!("geometry save: {e}")))?;
        }
        _ => unreachable!("subcommand checked above"),
    }
    Ok(Value::empty())
}
