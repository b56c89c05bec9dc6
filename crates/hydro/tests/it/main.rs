//! hydro integration tests: physics against analytic solutions and an independent
//! reference solver, property tests, stability and determinism.

mod celia;
mod column_tool;
mod common;
mod conservation;
mod coupling;
mod determinism;
mod diffusion_erfc;
mod pressure;
mod rain_runoff;
mod stability;
