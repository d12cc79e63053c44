//! Deterministic synthetic demo data (vortex tubes and rings), so that examples and tests
//! need no third-party files.
