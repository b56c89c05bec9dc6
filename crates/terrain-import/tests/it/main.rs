//! The terrain-import integration tests: one binary, one module per subject.

mod fill;
mod fixtures;
mod fuzz;
mod mesh_checks;
mod nanping_data;
mod rain;

use std::path::{Path, PathBuf};

/// A path under `tests/fixtures/`.
pub fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(rel)
}

/// A path relative to the workspace root.
pub fn workspace(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}
