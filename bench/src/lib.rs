//! Shared helpers for the VFleet benchmark binaries.
