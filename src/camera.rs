//! The camera (from, at, up, fovea, hither, yon, projection), the model orientation and the
//! rays they imply (semantics §6).
