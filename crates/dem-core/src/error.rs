//! Errors at dem-core's boundary.
//!
//! Two kinds: [`DemError`] for bad input when a world is built or changed (a
//! non-positive radius, a NaN vertex, a time step above the stability limit), and
//! [`StepError`] for an instability caught while stepping (a non-finite state, a
//! particle that jumps further in one step than a stable run allows). The hot loops
//! return no `Result`: they raise flags that the pipeline turns into one `StepError`
//! per step.

use thiserror::Error;

/// Bad input to dem-core: a value that no physics can use. Each variant names the
/// offending value and says what to change.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DemError {
    /// A particle was given a radius that is not a finite positive number.
    #[error(
        "particle {index}: radius {value} m is not a finite positive number; give a radius > 0"
    )]
    InvalidRadius {
        /// Index the particle would have had.
        index: usize,
        /// The rejected radius, m.
        value: f64,
    },
    /// A particle was given a mass or density that is not a finite positive number.
    #[error("particle {index}: {what} {value} is not a finite positive number; give a value > 0")]
    InvalidMass {
        /// Index of the particle.
        index: usize,
        /// `"mass (kg)"` or `"density (kg/m^3)"`.
        what: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A friction coefficient that is negative or not finite.
    #[error("{owner}: friction coefficient {value} is not a finite number >= 0")]
    InvalidFriction {
        /// Which particle or wall carries it.
        owner: String,
        /// The rejected value.
        value: f64,
    },
    /// A position or vector with a NaN or infinite component.
    #[error("{owner}: {what} has a non-finite component ({value:?})")]
    NonFiniteVector {
        /// Which particle or wall carries it.
        owner: String,
        /// Which quantity (position, velocity, vertex ...).
        what: &'static str,
        /// The rejected vector.
        value: [f64; 3],
    },
    /// A stiffness, damping ratio or other contact parameter out of its range.
    #[error("contact parameter `{field}` = {value} is invalid: {expected}")]
    InvalidContactParameter {
        /// The parameter's name, as in the struct field.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// What would be accepted.
        expected: &'static str,
    },
    /// An integration parameter (time step, damping, skin) out of its range.
    #[error("integration parameter `{field}` = {value} is invalid: {expected}")]
    InvalidIntegrationParameter {
        /// The parameter's name.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// What would be accepted.
        expected: &'static str,
    },
    /// A saved state ([`crate::WorldState`]) that does not fit the world it is read
    /// into, or is damaged.
    #[error("saved world state: {0}")]
    InvalidState(String),
    /// A wall mesh that cannot be used.
    #[error("wall `{wall}`: {reason}")]
    InvalidWall {
        /// The wall's name.
        wall: String,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A time step above the critical (stability) estimate.
    #[error(
        "time step {dt_s:e} s is above the stability limit {limit_s:e} s \
         (sqrt(m/k) for the lightest particle and the stiffest contact); \
         use a step <= {limit_s:e} s, e.g. {suggested_s:e} s"
    )]
    TimeStepAboveLimit {
        /// The requested step, s.
        dt_s: f64,
        /// The critical step estimate, s.
        limit_s: f64,
        /// A step with the default safety factor, s.
        suggested_s: f64,
    },
    /// An index that names no particle.
    #[error("particle index {index} is out of range (the world has {len} particles)")]
    NoSuchParticle {
        /// The index given.
        index: usize,
        /// Number of particles.
        len: usize,
    },
}

/// An instability caught while stepping. The world is left as it was at the end of
/// the failed step, so it can be inspected, but it should not be stepped further.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StepError {
    /// The time step, checked when it was set, is now above the critical estimate
    /// (particles were added or made lighter since).
    #[error(
        "time step {dt_s:e} s is above the stability limit {limit_s:e} s of the current \
         particles; set a smaller step (World::set_time_step)"
    )]
    TimeStepAboveLimit {
        /// The step in use, s.
        dt_s: f64,
        /// The critical estimate, s.
        limit_s: f64,
    },
    /// A position, velocity or force became NaN or infinite.
    #[error(
        "step {step}: particle {particle} has a non-finite {what}; the run is unstable \
         (time step too large for the stiffness, or a bad external force)"
    )]
    NonFinite {
        /// Step count at which it was caught.
        step: u64,
        /// The first particle found (lowest index).
        particle: usize,
        /// Which quantity.
        what: &'static str,
    },
    /// A particle moved further in one step than a stable run allows.
    #[error(
        "step {step}: runaway kinetic energy: particle {particle} moved {moved_m:e} m in one \
         step (> {limit_m:e} m, half the smallest radius); time step {dt_s:e} s, stability \
         limit {dt_crit_s:e} s: {likely_cause}"
    )]
    Runaway {
        /// Step count at which it was caught.
        step: u64,
        /// The particle that moved furthest.
        particle: usize,
        /// Its displacement in the step, m.
        moved_m: f64,
        /// The allowed displacement per step, m.
        limit_m: f64,
        /// The time step in use, s.
        dt_s: f64,
        /// The critical step estimate, s.
        dt_crit_s: f64,
        /// What most likely caused it, from the two steps above.
        likely_cause: &'static str,
    },
}
