//! `load_tfun`.

use super::{session, to_tcl, usage};
use crate::args::{expect_args, tcl_error};
use molt::types::{ContextID, MoltResult, Value};
use molt::Interp;

/// `load_tfun filename`: reads a `.tfn` file as the transfer function.
pub fn cmd_load_tfun(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("load_tfun"))?;
    session(interp, ctx)?
        .load_tfun(argv[1].as_str())
        .map_err(to_tcl)?;
    Ok(Value::empty())
}

/// `save_tfun filename`: writes the whole transfer function in the `.tfn` format (written
/// to a temporary file and renamed; a Mask missing a child is an error, not a cut file).
pub fn cmd_save_tfun(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("save_tfun"))?;
    session(interp, ctx)?
        .save_tfun(argv[1].as_str())
        .map_err(|e| tcl_error(format!("save_tfun: {e}")))?;
    Ok(Value::empty())
}
