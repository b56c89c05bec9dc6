//! soil-calib integration tests: one binary, one module per subject.
//!
//! Run from the package root (cargo's working directory for tests), so fixture paths in
//! error messages are `tests/fixtures/...`.

mod bonded_strength;
mod direct_shear;
mod friction_laws;
mod inversion_round_trip;
mod lab_csv;
mod polyfit_props;
mod synthetic_table;
