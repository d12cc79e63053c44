//! A ray caster reading its own part of a data file ([`ReadVolume`], `load_remote_data`),
//! and the answer it sends ([`PartRead`]).
//!
//! The ray caster reads the voxels `part.data` of the file — its brick and the ghost layer
//! — with [`vfleet::volume::read_brick`], converting with the whole file's range, and builds
//! the volume a [`SetVolume`] with that part would carry: the same bytes and grid, so that
//! it renders exactly as before. Only `G_max` differs at first: each ray caster knows the
//! gradients of its own voxels, and the user interface, having every answer, sends the
//! largest back down ([`SetMaxGradient`]) — the original's upward `G_max` reduction
//! (semantics §7.4).
//!
//! Answers go straight to rank 0 with the MPI transport (where every ray caster lives on
//! a rank ≥ 1); without it there is no one waiting, and the ray caster only logs.

use crate::messages::*;
use std::path::Path;
use vfleet::volume::{max_gradient_over, read_brick, split_dataset, DataVolume};

/// The log line of a rank that cannot open the file (the original's text, semantics §8.1).
pub const UNREADABLE_LINE: &str = "File does not exist or is not readable.";

/// Reads the part `msg` names for the ray caster `from`: the volume to hold and what to
/// report, or the error text (naming the file). A file that cannot be opened gives
/// `PATH does not exist or is not readable` (log [`UNREADABLE_LINE`] with it).
pub(crate) fn read(msg: &ReadVolume, from: &RendererId) -> Result<(DataVolume, PartRead), String> {
    let spec = Path::new(&msg.source.path);
    let (file, _) = split_dataset(spec);
    if std::fs::File::open(&file).is_err() {
        return Err(format!(
            "{} does not exist or is not readable",
            msg.source.path
        ));
    }
    let part = &msg.part;
    let (bytes, info) =
        read_brick(spec, &part.data, Some(msg.source.range)).map_err(|e| e.to_string())?;
    if info.dims != part.full.dims {
        return Err(format!(
            "{}: holds {:?} voxels here, not the {:?} of the file read for the tree",
            msg.source.path, info.dims, part.full.dims
        ));
    }
    let max_gradient = max_gradient_over(&part.full, &part.data, &bytes, &part.owned)
        .map_err(|e| format!("{}: {e}", msg.source.path))?;
    let facts = PartFacts {
        held: part.data,
        bytes: bytes.len() as u64,
        max_gradient,
    };
    let volume = DataVolume {
        name: msg.source.name.clone(),
        grid: msg.grid,
        data: bytes,
        max_gradient: msg.source.max_gradient.unwrap_or(max_gradient),
        range: vfleet::volume::byte_range(&info),
    };
    Ok((
        volume,
        PartRead {
            ticket: msg.ticket,
            from: from.clone(),
            result: Ok(facts),
        },
    ))
}

/// Sends `answer` to the user interface (rank 0), when the MPI transport runs.
pub(crate) fn report(answer: PartRead) {
    #[cfg(feature = "mpi")]
    if let Some(t) = crate::mpi::transport() {
        t.send(0, &crate::mpi::wire::Packet::PartRead(answer));
    }
    #[cfg(not(feature = "mpi"))]
    let _ = answer;
}
