//! # VFleet actors
//!
//! Every renderer is an actix actor whose messages mirror the original's renderer
//! interface (baseVRen: set volume, set transfer function, set view and settings, render,
//! abort) and transport (baseNet: the same messages in-process or across machines).
