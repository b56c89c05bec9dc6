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
//!
//! A relaxation ([`World::relax`]) steps in checks of [`RelaxPlan::check_every`]
//! steps; after each check an [`EquilibriumJudge`] says whether the state is in
//! equilibrium, and the relaxation ends when it has been at every check over the hold
//! window (PFC's `solve ratio` holds for one check), or when the step budget is spent
//! (then the outcome says equilibrium was not reached). [`MeanRatio`] judges every
//! free particle's mean ratio; a caller may judge part of the assembly (scenario
//! judges a slope's body without the grains that left it).

use std::ops::ControlFlow;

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

/// How a relaxation runs: its target, budget, check interval, hold window and
/// report interval (all in steps).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxPlan {
    /// The mean unbalanced-force ratio at or below which a check is in equilibrium.
    pub target_ratio: f64,
    /// Steps the relaxation may take.
    pub max_steps: u64,
    /// Steps between checks (at least 1 is used).
    pub check_every: u64,
    /// Steps over which every check must be in equilibrium: ⌈hold / check_every⌉
    /// consecutive checks, at least one.
    pub hold_steps: u64,
    /// The report is called when the steps taken are a multiple of this (0: only at
    /// the end), and at the end.
    pub report_every: u64,
}

impl RelaxPlan {
    /// Target `target_ratio`, at most `max_steps`, one check each `check_every` steps
    /// that suffices alone, reported only at the end.
    pub fn new(target_ratio: f64, max_steps: u64, check_every: u64) -> Self {
        Self {
            target_ratio,
            max_steps,
            check_every,
            hold_steps: 0,
            report_every: 0,
        }
    }
}

/// Says after each check of a relaxation whether the world is in equilibrium.
pub trait EquilibriumJudge {
    /// The judged ratios of the world's last step, and whether that state is in
    /// equilibrium at `target_ratio`.
    fn judge(&mut self, world: &World, target_ratio: f64) -> (UnbalancedForce, bool);
}

/// Judges the mean ratio over every particle with free translation.
#[derive(Debug, Clone, Copy, Default)]
pub struct MeanRatio;

impl EquilibriumJudge for MeanRatio {
    fn judge(&mut self, world: &World, target_ratio: f64) -> (UnbalancedForce, bool) {
        let r = world.unbalanced_force();
        (r, r.mean_ratio <= target_ratio)
    }
}

impl World {
    /// Relaxes as `plan` says, `judge` deciding each check, `report` told (steps so
    /// far, judged mean ratio) at the plan's report interval and at the end; a
    /// [`ControlFlow::Break`] from it stops the relaxation, whose outcome then says
    /// the target was not reached. With a budget of 0 steps the state is judged as it
    /// is. An instability is an error.
    pub fn relax(
        &mut self,
        plan: &RelaxPlan,
        judge: &mut impl EquilibriumJudge,
        report: &mut dyn FnMut(u64, f64) -> ControlFlow<()>,
    ) -> Result<RelaxOutcome, StepError> {
        let every = plan.check_every.max(1);
        let need = plan.hold_steps.div_ceil(every).max(1);
        let (mut done, mut held) = (0u64, 0u64);
        loop {
            let n = every.min(plan.max_steps - done);
            self.run(n)?;
            done += n;
            let (ratio, ok) = judge.judge(self, plan.target_ratio);
            held = if ok { held + 1 } else { 0 };
            let reached = held >= need;
            let end = reached || done >= plan.max_steps;
            let due = plan.report_every > 0 && done.is_multiple_of(plan.report_every);
            let flow = if end || due {
                report(done, ratio.mean_ratio)
            } else {
                ControlFlow::Continue(())
            };
            if end || flow.is_break() {
                return Ok(RelaxOutcome {
                    stop: if reached {
                        RelaxStop::ReachedTarget
                    } else {
                        RelaxStop::StepBudget
                    },
                    steps: done,
                    ratio,
                });
            }
        }
    }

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
    /// taken: [`World::relax`] with [`MeanRatio`] and one check's hold. The outcome
    /// says which stopped it; an instability is an error.
    pub fn relax_to_equilibrium(
        &mut self,
        target_ratio: f64,
        max_steps: u64,
        check_every: u64,
    ) -> Result<RelaxOutcome, StepError> {
        let plan = RelaxPlan::new(target_ratio, max_steps, check_every);
        self.relax(&plan, &mut MeanRatio, &mut |_, _| ControlFlow::Continue(()))
    }
}
