//! The sample volume: the transfer function applied to every voxel, with the oct-pyramid
//! of averaged cells the ray caster walks (semantics §4).
