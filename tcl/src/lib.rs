//! # VFleet Tcl host
//!
//! The molt interpreter with the VFleet session as its context: the VFleet commands, the
//! standard Tcl commands legacy scripts need that molt lacks, the script runner and the
//! REPL.
pub mod stdlib;
