//! Per-stage timers and event counts, so a slow step can be explained without a
//! profiler (after rapier's `counters`).

use std::time::Duration;

/// Time spent in each pipeline stage and how often the expensive events happened,
/// summed since the world was made or [`Counters::reset`] was called.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Counters {
    /// Steps taken.
    pub steps: u64,
    /// Neighbour-list rebuilds.
    pub rebuilds: u64,
    /// Stage 1: displacement check and neighbour-list rebuilds.
    pub neighbours: Duration,
    /// Stage 2: sphere–wall contact detection.
    pub contacts: Duration,
    /// Stage 3: contact forces (sphere–sphere and sphere–wall).
    pub forces: Duration,
    /// Stage 4: integration, damping and the step's checks.
    pub integration: Duration,
}

impl Counters {
    /// Total time in all stages.
    pub fn total(&self) -> Duration {
        self.neighbours + self.contacts + self.forces + self.integration
    }

    /// Sets everything to zero.
    pub fn reset(&mut self) {
        *self = Counters::default();
    }
}
