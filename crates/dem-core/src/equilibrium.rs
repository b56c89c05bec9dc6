//! Quasi-static control: the unbalanced-force ratio and relaxation to equilibrium.
//!
//! As PFC's `solve ratio` and Yade's `unbalancedForce`:
//!
//! ```text
//! ratio_mean = ( Σᵢ |Fᵢ| / N_free ) / ( Σ_c |F_c| / N_c )
//! ratio_max  = ( maxᵢ |Fᵢ| )        / ( Σ_c |F_c| / N_c )
//! ```
//!
//! Fᵢ is the unbalanced force on particle i (contacts + gravity + external, before
//! local damping) over the particles with free translation, and F_c the force of each
//! sphere–sphere and sphere–wall contact. With no contacts the ratio is infinite (a
//! falling cloud is not in equilibrium).

use crate::error::StepError;
use crate::world::World;

/// The unbalanced-force ratios of the last step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnbalancedForce {
    /// Mean unbalanced force over mean contact force.
    pub mean_ratio: f64,
    /// Largest unbalanced force over mean contact force.
    pub max_ratio: f64,
    /// Mean unbalanced force, N.
    pub mean_unbalanced_n: f64,
    /// Mean contact force, N.
    pub mean_contact_force_n: f64,
}

impl UnbalancedForce {
    /// The ratios of a mean and a largest unbalanced force (N) to a mean contact force
    /// (N); infinite when something is unbalanced and nothing touches.
    fn of(mean_u: f64, max_u: f64, mean_c: f64) -> Self {
        let ratio = |x: f64| {
            if mean_c > 0.0 {
                x / mean_c
            } else if x == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        };
        UnbalancedForce {
            mean_ratio: ratio(mean_u),
            max_ratio: ratio(max_u),
            mean_unbalanced_n: mean_u,
            mean_contact_force_n: mean_c,
        }
    }
}

/// What stopped a relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RelaxStop {
    /// The mean ratio fell to the target.
    ReachedTarget,
    /// The step budget ran out first: equilibrium was **not** reached.
    StepBudget,
}

/// The honest result of [`World::relax_to_equilibrium`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxOutcome {
    /// Which condition stopped it.
    pub stop: RelaxStop,
    /// Steps taken.
    pub steps: u64,
    /// The ratios at the end.
    pub ratio: UnbalancedForce,
}

impl RelaxOutcome {
    /// True when the target was reached.
    pub fn reached(&self) -> bool {
        self.stop == RelaxStop::ReachedTarget
    }
}

impl World {
    /// The unbalanced-force ratios after the last step.
    pub fn unbalanced_force(&self) -> UnbalancedForce {
        let s = &self.stats;
        let mean_u = if s.free_count > 0 {
            s.unbalanced_sum / s.free_count as f64
        } else {
            0.0
        };
        UnbalancedForce::of(mean_u, s.unbalanced_max, self.mean_contact_force_n())
    }

    /// The mean force of the last step's sphere–sphere and sphere–wall contacts, N
    /// (0 with none): the scale of every unbalanced-force ratio.
    fn mean_contact_force_n(&self) -> f64 {
        let s = &self.stats;
        let nc = s.contact_count + s.wall_contact_count;
        if nc > 0 {
            s.contact_force_sum / nc as f64
        } else {
            0.0
        }
    }

    /// The unbalanced-force ratios of the last step over some particles only (e.g.
    /// a slope's body without the loose grains that have left it): the mean and the
    /// largest |Fᵢ| over those of `particles` with free translation, over the mean
    /// force of all contacts. Indices out of range are ignored.
    pub fn unbalanced_force_over(&self, particles: &[usize]) -> UnbalancedForce {
        let p = &self.particles;
        let g = self.params.gravity_m_per_s2;
        let (mut sum, mut max, mut free) = (0.0f64, 0.0f64, 0usize);
        for &i in particles {
            if i >= p.len() || p.fixity[i].translation {
                continue;
            }
            let f = (p.force[i] + p.external_force[i] + p.mass[i] * g).length();
            sum += f;
            max = max.max(f);
            free += 1;
        }
        let mean_u = if free > 0 { sum / free as f64 } else { 0.0 };
        UnbalancedForce::of(mean_u, max, self.mean_contact_force_n())
    }

    /// Steps until the mean unbalanced-force ratio is at most `target_ratio`
    /// (checked every `check_every` steps, at least 1), or `max_steps` have been
    /// taken. The outcome says which stopped it; an instability is an error.
    pub fn relax_to_equilibrium(
        &mut self,
        target_ratio: f64,
        max_steps: u64,
        check_every: u64,
    ) -> Result<RelaxOutcome, StepError> {
        let every = check_every.max(1);
        let mut steps = 0;
        while steps < max_steps {
            let n = every.min(max_steps - steps);
            self.run(n)?;
            steps += n;
            let r = self.unbalanced_force();
            if r.mean_ratio <= target_ratio {
                return Ok(RelaxOutcome {
                    stop: RelaxStop::ReachedTarget,
                    steps,
                    ratio: r,
                });
            }
        }
        Ok(RelaxOutcome {
            stop: RelaxStop::StepBudget,
            steps,
            ratio: self.unbalanced_force(),
        })
    }
}
