//! `load_data` and `replace_data`.

use super::{session, to_tcl, usage};
use crate::args::{expect_args, int, tcl_error};
use molt::types::{ContextID, MoltResult, Value};
use molt::Interp;

/// `load_data filename`: appends a data volume read from an HDF4 or HDF5 file.
pub fn cmd_load_data(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 2, usage("load_data"))?;
    session(interp, ctx)?
        .load_data(argv[1].as_str(), None)
        .map_err(to_tcl)?;
    Ok(Value::empty())
}

/// `replace_data index filename`: replaces volume `index` (1-based). An index ≤ 0 appends,
/// as in the original (quirk C-20, kept and documented); an index past the end is an
/// error (the original appended silently, hiding typos in scripts).
pub fn cmd_replace_data(interp: &mut Interp, ctx: ContextID, argv: &[Value]) -> MoltResult {
    expect_args(argv, 3, usage("replace_data"))?;
    let index = int(&argv[1])?;
    let s = session(interp, ctx)?;
    let loaded = s.volumes().len();
    let which = if index <= 0 {
        None
    } else if index as usize <= loaded {
        Some(index as usize - 1)
    } else {
        return Err(tcl_error(format!(
            "replace_data: no data volume {index} to replace ({loaded} loaded)"
        )));
    };
    s.load_data(argv[2].as_str(), which).map_err(to_tcl)?;
    Ok(Value::empty())
}
