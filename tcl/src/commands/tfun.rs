//! `load_tfun`, `save_tfun`, and `tfun`: the transfer-function editor's operations as Tcl
//! (docs/gui.md, "Node paths and the Tcl commands behind the editor").
//!
//! A node is named by its path, a Tcl list of 0-based child indices from the root (`{}`
//! is the root; in a Sum/SSum child i is i; in a Mask 0 is the mask child and 1 the input
//! child). Every edit is made on a copy of the tree and stored only when it succeeded, so
//! a failed edit changes nothing; a successful one goes through [`Session::tfun_mut`] or
//! [`Session::set_tfun`], which set the "transfer function changed" flag, so the next
//! `render` rebuilds the sample volume (semantics §10.1).

use super::{session, to_tcl, usage};
use crate::args::{boolean, expect_args, float, int, tcl_error, wrong_args};
use crate::session::{Session, SessionError};
use molt::types::{ContextID, Exception, MoltResult, Value};
use molt::Interp;
use std::path::Path;
use vfleet::tfun::edit::{self, Channel, EditError, NodeKind, NodePath};
use vfleet::tfun::TransferFunction;

/// `load_tfun filename`: reads a `.tfn` file as the transfer function.
pub fn cmd_load_tfun(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("load_tfun"))?;
    session(interp, ctx)?
        .load_tfun(&crate::args::file_name(&argv[1]))
        .map_err(to_tcl)?;
    Ok(Value::empty())
}

/// `save_tfun filename`: writes the whole transfer function in the `.tfn` format (written
/// to a temporary file and renamed; a Mask missing a child is an error, not a cut file).
pub fn cmd_save_tfun(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("save_tfun"))?;
    session(interp, ctx)?
        .save_tfun(&crate::args::file_name(&argv[1]))
        .map_err(|e| tcl_error(format!("save_tfun: {e}")))?;
    Ok(Value::empty())
}

/// The `tfun` subcommands with their arguments, for errors and `help`.
pub const SUBCOMMANDS: &[(&str, &str)] = &[
    ("new", "kind"),
    ("add", "path kind"),
    ("add_file", "path filename"),
    ("delete", "path"),
    ("set_entries", "path channel first value ?value ...?"),
    ("set_volume", "path index"),
    ("set_weight", "path weight"),
    ("set_param", "path key value ?value ...?"),
    ("get", "?path?"),
    ("save", "path filename"),
];

/// The `set_param` keys with their values, for errors and `help`.
pub const PARAM_KEYS: &[(&str, &str)] = &[
    ("mask_weight", "weight"),
    ("input_weight", "weight"),
    ("min", "fx fy fz"),
    ("max", "fx fy fz"),
    ("color", "r g b a"),
    ("inside", "boolean"),
    ("volumes", "x y z"),
    ("range", "lo hi"),
    ("alpha_volume", "index"),
];

fn sub_usage(sub: &str) -> String {
    super::sub_usage("tfun", SUBCOMMANDS, sub)
}

/// Tcl's `bad WHAT "x": must be a, b, or c`.
fn bad_choice(what: &str, got: &str, names: impl Iterator<Item = &'static str>) -> Exception {
    let names: Vec<&str> = names.collect();
    let (last, rest) = names.split_last().expect("non-empty");
    tcl_error(format!(
        "bad {what} \"{got}\": must be {}, or {last}",
        rest.join(", ")
    ))
}

/// A node path: a Tcl list of non-negative integers.
pub fn node_path(v: &Value) -> Result<NodePath, Exception> {
    let bad = || {
        tcl_error(format!(
            "expected a node path (a list of child indices 0, 1, ...) but got \"{}\"",
            v.as_str()
        ))
    };
    let list = tcl86::lists::as_list(v).map_err(|_| bad())?;
    list.iter()
        .map(|e| {
            int(e)
                .ok()
                .and_then(|i| usize::try_from(i).ok())
                .ok_or_else(bad)
        })
        .collect::<Result<Vec<usize>, _>>()
        .map(NodePath)
}

/// A path as a Tcl list value (`0 2`; the root is the empty list).
fn path_value(p: &NodePath) -> Value {
    Value::from(
        p.as_slice()
            .iter()
            .map(|&i| Value::from(i as i64))
            .collect::<Vec<Value>>(),
    )
}

/// An integer 0..=255, or `expected integer 0..255 but got "x"`.
pub fn byte(v: &Value) -> Result<u8, Exception> {
    int(v)
        .ok()
        .and_then(|i| u8::try_from(i).ok())
        .ok_or_else(|| {
            tcl_error(format!(
                "expected integer 0..255 but got \"{}\"",
                v.as_str()
            ))
        })
}

fn kind(v: &Value) -> Result<NodeKind, Exception> {
    v.as_str().parse::<NodeKind>().map_err(|_| {
        bad_choice(
            "kind",
            v.as_str(),
            NodeKind::ALL.into_iter().map(NodeKind::name),
        )
    })
}

/// Runs `f` on a copy of the transfer function and stores the result (through
/// [`Session::tfun_mut`], which marks it changed) only when `f` succeeded.
fn edit_tfun<R>(
    s: &mut Session,
    sub: &str,
    f: impl FnOnce(&mut TransferFunction) -> Result<R, EditError>,
) -> Result<R, Exception> {
    let mut tf = current(s, sub)?.clone();
    let r = f(&mut tf).map_err(|e| tcl_error(format!("tfun {sub}: {e}")))?;
    *s.tfun_mut().expect("checked by current") = tf;
    Ok(r)
}

fn current<'a>(s: &'a Session, sub: &str) -> Result<&'a TransferFunction, Exception> {
    s.tfun()
        .ok_or_else(|| tcl_error(format!("tfun {sub}: no transfer function loaded")))
}

fn node<'a>(s: &'a Session, sub: &str, path: &NodePath) -> Result<&'a TransferFunction, Exception> {
    current(s, sub)?
        .node(path.as_slice())
        .map_err(|e| tcl_error(format!("tfun {sub}: {e}")))
}

/// `tfun subcommand ?arg ...?`: the transfer-function editor (see the module
/// documentation and docs/gui.md).
pub fn cmd_tfun(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    if argv.len() < 2 {
        return Err(wrong_args("tfun subcommand ?arg ...?"));
    }
    let sub = argv[1].as_str();
    let Some((_, sig)) = SUBCOMMANDS.iter().find(|(n, _)| *n == sub) else {
        return Err(bad_choice(
            "subcommand",
            sub,
            SUBCOMMANDS.iter().map(|(n, _)| *n),
        ));
    };
    // The words before the first optional one (`?value ...?`, `?path?`).
    let fixed = sig
        .split_whitespace()
        .take_while(|w| !w.starts_with('?'))
        .count();
    let rest = &argv[2..];
    let arity_ok = match sub {
        "get" => rest.len() <= 1,
        "set_entries" | "set_param" => rest.len() >= fixed,
        _ => rest.len() == fixed,
    };
    if !arity_ok {
        return Err(wrong_args(&sub_usage(sub)));
    }
    let s = session(interp, ctx)?;
    match sub {
        "new" => {
            let k = kind(&rest[0])?;
            s.set_tfun(Some(TransferFunction::default_of(k)))
                .map_err(|e| match e {
                    SessionError::NotReady(what) => tcl_error(format!("tfun new: {what}")),
                    e => tcl_error(format!("tfun new: {e}")),
                })?;
            Ok(Value::empty())
        }
        "add" => {
            let path = node_path(&rest[0])?;
            let k = kind(&rest[1])?;
            let p = edit_tfun(s, sub, |tf| {
                tf.add_child(path.as_slice(), TransferFunction::default_of(k))
            })?;
            Ok(path_value(&p))
        }
        "add_file" => {
            let path = node_path(&rest[0])?;
            let file = &crate::args::file_name(&rest[1]);
            current(s, sub)?;
            let child = vfleet::tfun::read_tfn(Path::new(file))
                .map_err(|e| tcl_error(format!("tfun add_file: {e}")))?;
            let p = edit_tfun(s, sub, |tf| tf.add_child(path.as_slice(), child))?;
            Ok(path_value(&p))
        }
        "delete" => {
            let path = node_path(&rest[0])?;
            let mut tf = Some(current(s, sub)?.clone());
            edit::delete(&mut tf, path.as_slice())
                .map_err(|e| tcl_error(format!("tfun delete: {e}")))?;
            match tf {
                Some(tf) => *s.tfun_mut().expect("checked by current") = tf,
                None => s.set_tfun(None).map_err(to_tcl)?,
            }
            Ok(Value::empty())
        }
        "set_entries" => {
            let path = node_path(&rest[0])?;
            let channel = rest[1].as_str().parse::<Channel>().map_err(|_| {
                bad_choice(
                    "channel",
                    rest[1].as_str(),
                    ["r", "g", "b", "a"].into_iter(),
                )
            })?;
            let first = byte(&rest[2])? as usize;
            let values = rest[3..].iter().map(byte).collect::<Result<Vec<u8>, _>>()?;
            edit_tfun(s, sub, |tf| {
                tf.set_table_entries(path.as_slice(), channel, first, &values)
            })?;
            Ok(Value::empty())
        }
        "set_volume" => {
            let path = node_path(&rest[0])?;
            let index = int(&rest[1])?;
            let n = s.volumes().len();
            if index < 1 || index as usize > n {
                return Err(tcl_error(format!(
                    "tfun set_volume: no data volume {index} ({n} loaded)"
                )));
            }
            edit_tfun(s, sub, |tf| {
                tf.table_mut(path.as_slice())?.dvol = (index - 1) as i32;
                Ok(())
            })?;
            Ok(Value::empty())
        }
        "set_weight" => {
            let path = node_path(&rest[0])?;
            let w = float(&rest[1])?;
            edit_tfun(s, sub, |tf| tf.set_weight(path.as_slice(), w))?;
            Ok(Value::empty())
        }
        "set_param" => set_param(s, rest),
        "get" => {
            let path = match rest.first() {
                Some(p) => node_path(p)?,
                None => NodePath::root(),
            };
            let text = vfleet::tfun::write_tfn(node(s, sub, &path)?)
                .map_err(|e| tcl_error(format!("tfun get: {e}")))?;
            Ok(Value::from(text))
        }
        _ => {
            // save
            let path = node_path(&rest[0])?;
            let file = &crate::args::file_name(&rest[1]);
            vfleet::tfun::save_tfn(Path::new(file), node(s, sub, &path)?)
                .map_err(|e| tcl_error(format!("tfun save: {e}")))?;
            s.log(format!("Tfun {path} saved to {file}"));
            Ok(Value::empty())
        }
    }
}

/// `tfun set_param path key value ...`: Mask `mask_weight W`, `input_weight W`; Block
/// `min FX FY FZ`, `max FX FY FZ`, `color R G B A`, `inside BOOL`; VectorMagnitude and
/// CurlMagnitude `volumes X Y Z` (1-based data volumes of the components), `range LO HI`
/// (the magnitudes mapped to bytes 0 and 255; `HI ≤ LO` automatic); RgbDirect `volumes R G
/// B`, `alpha_volume INDEX` (1-based; 0: no opacity volume, the table is indexed by the
/// brightest channel).
fn set_param(s: &mut Session, rest: &[Value]) -> MoltResult {
    let path = node_path(&rest[0])?;
    let key = rest[1].as_str();
    let Some((_, sig)) = PARAM_KEYS.iter().find(|(n, _)| *n == key) else {
        return Err(bad_choice("key", key, PARAM_KEYS.iter().map(|(n, _)| *n)));
    };
    let vals = &rest[2..];
    if vals.len() != sig.split_whitespace().count() {
        return Err(wrong_args(&format!("tfun set_param path {key} {sig}")));
    }
    let p = path.as_slice();
    match key {
        "mask_weight" | "input_weight" => {
            let w = float(&vals[0])?;
            edit_tfun(s, "set_param", |tf| {
                let m = tf.mask_mut(p)?;
                if key == "mask_weight" {
                    m.set_mask_weight(w)
                } else {
                    m.set_input_weight(w)
                }
            })?;
        }
        "min" | "max" => {
            let f = [float(&vals[0])?, float(&vals[1])?, float(&vals[2])?];
            edit_tfun(s, "set_param", |tf| {
                let b = tf.block_mut(p)?;
                if key == "min" {
                    b.set_min(f)
                } else {
                    b.set_max(f)
                }
            })?;
        }
        "color" => {
            let c = [
                byte(&vals[0])?,
                byte(&vals[1])?,
                byte(&vals[2])?,
                byte(&vals[3])?,
            ];
            edit_tfun(s, "set_param", |tf| {
                tf.block_mut(p)?.color = vfleet::color::Rgba8(c);
                Ok(())
            })?;
        }
        "volumes" | "alpha_volume" => {
            let n = s.volumes().len();
            let mut idx = Vec::new();
            for v in vals {
                let i = int(v)?;
                let none_ok = key == "alpha_volume" && i == 0;
                if !none_ok && (i < 1 || i as usize > n) {
                    return Err(tcl_error(format!(
                        "tfun set_param: no data volume {i} ({n} loaded)"
                    )));
                }
                idx.push(i as i32 - 1);
            }
            edit_tfun(s, "set_param", |tf| {
                if key == "alpha_volume" {
                    tf.rgb_mut(p)?.alpha_dvol = (idx[0] >= 0).then_some(idx[0]);
                    return Ok(());
                }
                let d = [idx[0], idx[1], idx[2]];
                if let TransferFunction::RgbDirect(r) = tf.node_mut(p)? {
                    r.dvols = d;
                    return Ok(());
                }
                tf.vector_mut(p)?.dvols = d;
                Ok(())
            })?;
        }
        "range" => {
            let (lo, hi) = (float(&vals[0])?, float(&vals[1])?);
            edit_tfun(s, "set_param", |tf| tf.vector_mut(p)?.set_range(lo, hi))?;
        }
        _ => {
            // inside
            let inside = boolean(&vals[0])?;
            edit_tfun(s, "set_param", |tf| {
                tf.block_mut(p)?.inside = inside;
                Ok(())
            })?;
        }
    }
    Ok(Value::empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_bytes_and_kinds_convert_with_tcl_messages() {
        assert_eq!(node_path(&Value::from("")).unwrap(), NodePath::root());
        assert_eq!(
            node_path(&Value::from("{0 1}"))
                .unwrap_err()
                .value()
                .as_str(),
            "expected a node path (a list of child indices 0, 1, ...) but got \"{0 1}\""
        );
        assert_eq!(
            node_path(&Value::from("0 12")).unwrap(),
            NodePath(vec![0, 12])
        );
        assert!(node_path(&Value::from("0 -1")).is_err());
        assert!(node_path(&Value::from("x")).is_err());
        assert!(node_path(&Value::from("{")).is_err());
        // molt's list parser panicked on an unterminated quote (the command fuzzer).
        assert!(node_path(&Value::from("0 \"1")).is_err());
        assert_eq!(path_value(&NodePath(vec![0, 2])).as_str(), "0 2");
        assert_eq!(path_value(&NodePath::root()).as_str(), "");
        assert_eq!(byte(&Value::from("255")).unwrap(), 255);
        assert_eq!(byte(&Value::from("0x10")).unwrap(), 16);
        for bad in ["300", "-1", "x", "1.5"] {
            assert_eq!(
                byte(&Value::from(bad)).unwrap_err().value().as_str(),
                format!("expected integer 0..255 but got \"{bad}\"")
            );
        }
        assert_eq!(kind(&Value::from("ssum")).unwrap(), NodeKind::SSum);
        assert_eq!(
            kind(&Value::from("Cone")).unwrap_err().value().as_str(),
            "bad kind \"Cone\": must be Table, GradTable, Sum, SSum, Mask, Block, BoundBox, VectorMagnitude, CurlMagnitude, or RgbDirect"
        );
    }

    #[test]
    fn usage_lines() {
        assert_eq!(sub_usage("set_weight"), "tfun set_weight path weight");
        assert_eq!(sub_usage("get"), "tfun get ?path?");
    }
}
