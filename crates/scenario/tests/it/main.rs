//! scenario's integration tests: a tiny scene end to end, bad scenario files, and the
//! factor of safety.

mod bad_input;
mod contact_law;
mod end_to_end;
mod stability;

/// A fixture file of this test binary.
pub fn fixture(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/it/fixtures")
        .join(name)
}
