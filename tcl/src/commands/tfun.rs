//! `load_tfun`.

use super::{session, to_tcl, usage};
use crate::args::expect_args;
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
