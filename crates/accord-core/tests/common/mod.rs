//! Helpers shared by the integration tests: where the benchmark data lives.
//!
//! Use from a test file with `mod common;`.
#![allow(dead_code)]

use std::path::PathBuf;

/// The benchmark data directory (`shared/data`, see its README), or `None` when it is absent.
///
/// The location is `$ACCORD_DATA` if set, else `../../../shared/data` relative to this
/// crate's directory (the `shared/` folder beside the repository). When the directory is
/// missing, a skip reason is printed and `None` returned, so the calling test can `return`
/// early, unless `ACCORD_REQUIRE_DATA=1` (as in CI), in which case this panics.
///
/// ```ignore
/// let Some(data) = common::data_dir() else { return };
/// ```
pub fn data_dir() -> Option<PathBuf> {
    let (dir, source) = match std::env::var_os("ACCORD_DATA") {
        Some(dir) => (PathBuf::from(dir), "ACCORD_DATA"),
        None => (
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"),
            "the default location (set ACCORD_DATA to override)",
        ),
    };
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("ACCORD_REQUIRE_DATA").is_ok_and(|v| v == "1") {
        panic!(
            "ACCORD_REQUIRE_DATA=1 but the data directory {} from {source} does not exist",
            dir.display()
        );
    }
    eprintln!(
        "skipping: data directory {} from {source} does not exist \
         (ACCORD_REQUIRE_DATA=1 turns this into a failure)",
        dir.display()
    );
    None
}
