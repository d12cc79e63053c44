//! The ray caster: rays from the camera walk the sample volume's oct-pyramid front to back
//! (semantics §5).
