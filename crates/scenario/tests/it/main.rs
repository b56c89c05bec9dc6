//! scenario's integration tests: a tiny scene end to end, bad scenario files, the
//! factor of safety, and a world built on a terrain source of the tests' own.

mod bad_input;
mod cohesion_calibration;
mod contact_law;
mod cost;
mod end_to_end;
mod stability;
mod suction_stress;
mod terrain_source;

/// A fixture file of this test binary.
pub fn fixture(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/it/fixtures")
        .join(name)
}
