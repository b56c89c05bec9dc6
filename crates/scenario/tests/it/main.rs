//! scenario's integration tests: a tiny scene end to end, and bad scenario files.

mod bad_input;
mod end_to_end;

/// A fixture file of this test binary.
pub fn fixture(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/it/fixtures")
        .join(name)
}
