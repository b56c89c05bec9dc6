//! scenario: the RON scenario format, the assembly of a world, and the staggered
//! quasi-static coupling loop (DESIGN.md §3).
//!
//! - [`schema`]: the format ([`Scenario`] and its parts), unknown fields refused;
//! - [`load`]: [`load`]/[`parse_str`] with file:line:column errors and value checks;
//! - [`cost`]: particles, memory and steps a scenario asks for, and the limits that
//!   refuse it before any work;
//! - [`world_build`]: terrain (files or the Nanping generator) → fill → dem-core world;
//! - [`moisture`]: initial water content (zones, interpolation, uniform) and sensors;
//! - [`network`]: the contact network hydro sees;
//! - [`plausibility`]: warnings for legal values that are almost certainly a slip;
//! - [`coupling`]: [`run`], the loop, returning a [`RunRecord`];
//! - [`settle_cache`]: the settled state on disk, so a second run on the slope skips
//!   the settle;
//! - [`record`]: the record and the [`FrameSink`] for recordings;
//! - [`infinite_slope`]: the infinite-slope FS per column (TRIGRS form), a map and its
//!   minimum;
//! - [`stability`]: the factor of safety on the recorded states (strength reduction and
//!   the infinite-slope cross-check);
//! - [`movement`]: the mass moved since the rain began, and when the slope failed.
//!
//! Only this crate assembles a world from files: dem-core, hydro, soil-calib and
//! terrain-import each stay ignorant of the others.

pub mod body;
pub mod cohesion_calibration;
pub mod cost;
pub mod coupling;
pub mod error;
pub mod infinite_slope;
pub mod load;
pub mod moisture;
pub mod movement;
pub mod network;
pub mod plausibility;
pub mod record;
pub mod schema;
pub mod settle_cache;
pub mod stability;
pub mod water_mechanics;
pub mod world_build;

pub use coupling::{run, run_cached, run_stoppable, Progress, RunPhase, SettleCache};
pub use error::ScenarioError;
pub use load::{load, parse_str, LoadedScenario};
pub use record::{Frame, FrameSink, NoFrames, RunRecord, StabilityRecord, MOVING_SPEED_M_PER_S};
pub use schema::Scenario;
