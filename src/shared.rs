//! Locating the project's shared legacy files (`../shared/` beside the checkout, or
//! `$VFLEET_SHARED`) for tests and benchmarks.
//!
//! The legacy files of the original distribution are not ours to redistribute, so they are
//! never copied into the project. A user's clone has no `../shared`: tests that need it
//! skip with a visible note. Under `VFLEET_REQUIRE_SHARED=1` (set by `.ci/run`) a missing
//! file is a failure instead.

use std::path::PathBuf;

/// The shared folder: `$VFLEET_SHARED` if set, else `../shared` next to the workspace root.
pub fn shared_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("VFLEET_SHARED") {
        return PathBuf::from(d);
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("shared")
}

/// Whether a missing shared file must fail the test (`VFLEET_REQUIRE_SHARED=1`).
pub fn shared_required() -> bool {
    std::env::var("VFLEET_REQUIRE_SHARED").is_ok_and(|v| v == "1")
}

/// The path of `rel` inside the shared folder, if it exists. When it does not, prints a
/// visible skip note to stderr and returns `None`, or panics under
/// `VFLEET_REQUIRE_SHARED=1`.
pub fn shared_file(rel: &str) -> Option<PathBuf> {
    let p = shared_dir().join(rel);
    if p.exists() {
        Some(p)
    } else if shared_required() {
        panic!(
            "VFLEET_REQUIRE_SHARED=1 but the shared file {} is missing",
            p.display()
        );
    } else {
        eprintln!(
            "note: skipping: shared file {} not found (set VFLEET_SHARED)",
            p.display()
        );
        None
    }
}

/// Evaluates to the path of a shared file, or returns from the enclosing test (after the
/// skip note of [`shared_file`]).
#[macro_export]
macro_rules! shared_or_skip {
    ($rel:expr) => {
        match $crate::shared::shared_file($rel) {
            Some(p) => p,
            None => return,
        }
    };
}
