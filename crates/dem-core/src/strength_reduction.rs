//! The factor of safety by strength reduction (the shear strength reduction method of
//! Dawson et al. 1999 and Griffiths & Lane 1999, as PFC users run it by hand).
//!
//! From a recorded equilibrium state, every trial takes a copy of the world (a
//! [`World`] clone carries positions, velocities and every contact history, so no trial
//! drifts from the one before), divides every contact's friction coefficient tan φ
//! (sphere–sphere and sphere–wall), both bond strengths and the contact cohesion by a factor F
//! ([`World::set_strength_factor`]), and steps it. The factor of safety is the smallest
//! F at which the body fails:
//!
//! ```text
//! μ_F = μ / F,   σ_t,F = σ_t / F,   τ_b,F = τ_b / F,   c_c,F = c_c / F   (k_n, k_s, μ_r unchanged)
//! FS  = min { F : the body fails under μ_F, σ_t,F, τ_b,F, c_c,F }
//! ```
//!
//! **When a trial fails.** A trial is stepped in windows of `check_every` steps. After
//! each window, in this order:
//!
//! 1. *displacement* — more than `displaced_fraction` of the watched particles (the
//!    sliding body, or every particle with free translation) have moved from the saved
//!    state by more than `displacement_threshold_fraction_of_mean_radius` × the
//!    watched particles' mean radius: the body has moved, whatever happens after →
//!    **failed** (a fraction, not one particle: a loose grain rolling off the surface
//!    is debris, not the slope failing; 0 makes a single particle count);
//! 2. *equilibrium* — the mean unbalanced-force ratio (`equilibrium.rs`) of the
//!    watched particles (`World::unbalanced_force_over`; of every particle when none
//!    are given) is at most `ratio_target` → **holds**. The recorded state must meet
//!    the same test: a slope's body in equilibrium with a few loose grains still
//!    rolling off its face is a state to assess, as the run's relaxations judge it;
//! 3. *kinetic energy* — the watched particles' kinetic energy (translation and
//!    rotation, J) has grown
//!    from each window to the next for `ke_growth_windows` windows in a row: the body
//!    is accelerating, not settling → **failed**;
//! 4. *budget* — `max_steps_per_trial` steps without equilibrium → **failed** (no
//!    equilibrium within the budget is failure, never a quasi-static answer).
//!
//! **Resolution.** A body slipping under a small net force can still show a ratio below
//! the target. For a block of weight W on a plane of angle β at the sliding limit the
//! contact force is W and the unbalanced force W·sin β·(1 − F_c/F), so every F with
//! F/F_c − 1 ≤ `ratio_target`/sin β is judged to hold: the search finds F within
//! `[F_c − tol, F_c·(1 + ratio_target/sin β) + tol]`, tol the bisection tolerance.
//!
//! **Search.** `f_min` is tried first: if the body fails there, the outcome says so and
//! no FS is claimed. Then the upper end: `f_max`, or, given a guess g (the FS of an
//! earlier state of the same body, [`factor_of_safety_near`]), the narrow bracket
//! `[g − w, g + w]` with w = 2·`tolerance`, each end tried and the bracket widened to
//! `f_min` or `f_max` on the side where the guess was wrong:
//!
//! ```text
//! holds at g + w            → lo = g + w, try f_max
//! fails at g + w, holds g − w → [g − w, g + w]
//! fails at g + w and g − w  → [f_min, g − w]
//! ```
//!
//! A body that holds at `f_max` gets no FS either. Otherwise bisection keeps a holding
//! F below and a failing F above until they are at most `tolerance` apart; FS is the
//! middle of the last bracket. A good guess leaves 2 halvings instead of
//! log₂((f_max − f_min)/tolerance); a wrong one costs at most two trials more.
//!
//! **Warm start** (`warm_start`, the default). Every trial is a trial of a larger F than
//! every factor that held before it, so it starts from the end state of the highest
//! holding trial — an equilibrium under a larger reduction than the recorded state's —
//! instead of the recorded state, as PFC users reduce strength step by step on one
//! model. Displacements are still measured from the recorded state. Without it, every
//! trial starts from the recorded state. Either way every stage of [`World::step`] is
//! deterministic on any thread count, so the same state gives the same FS on 1 and N
//! threads.

use crate::error::StepError;
use crate::world::World;
use thiserror::Error;

/// Settings of a strength-reduction search. Each field has its default and unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrengthReductionSettings {
    /// Lowest factor tried (dimensionless, > 0). Default 1.0 (a state in equilibrium
    /// must hold at full strength).
    pub f_min: f64,
    /// Highest factor tried (> `f_min`). Default 4.0.
    pub f_max: f64,
    /// Bisection stops when the holding and failing factors are at most this far apart
    /// (dimensionless, > 0). Default 0.02.
    pub tolerance: f64,
    /// Step budget of one trial (> 0). Default 20 000.
    pub max_steps_per_trial: u64,
    /// Steps between two checks of the criteria (> 0). Default 200.
    pub check_every: u64,
    /// Mean unbalanced-force ratio at which a trial holds (> 0). Default 1e-3.
    pub ratio_target: f64,
    /// Displacement of a watched particle that counts as failure, as a fraction of the
    /// watched particles' mean radius (> 0). Default 0.5.
    pub displacement_threshold_fraction_of_mean_radius: f64,
    /// Windows of growing kinetic energy in a row that count as failure (≥ 1).
    /// Default 10 (with `check_every` 200: 2 000 steps of acceleration).
    pub ke_growth_windows: u32,
    /// Fraction of the watched particles that must be displaced beyond the threshold
    /// for the body to have failed (0 ≤ f < 1; 0: any one particle). Default 0.01.
    pub displaced_fraction: f64,
    /// Start each trial from the end state of the highest factor that held before it
    /// (true), or every trial from the recorded state (false). Default true.
    pub warm_start: bool,
}

impl Default for StrengthReductionSettings {
    fn default() -> Self {
        Self {
            f_min: 1.0,
            f_max: 4.0,
            tolerance: 0.02,
            max_steps_per_trial: 20_000,
            check_every: 200,
            ratio_target: 1e-3,
            displacement_threshold_fraction_of_mean_radius: 0.5,
            ke_growth_windows: 10,
            displaced_fraction: 0.01,
            warm_start: true,
        }
    }
}

impl StrengthReductionSettings {
    /// Checks every field; the error names the field.
    pub fn validate(&self) -> Result<(), StrengthReductionError> {
        let bad = |field: &'static str, value: f64, expected: &'static str| {
            Err(StrengthReductionError::InvalidSetting {
                field,
                value,
                expected,
            })
        };
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(self.f_min) {
            return bad("f_min", self.f_min, "a finite factor > 0");
        }
        if !(self.f_max.is_finite() && self.f_max > self.f_min) {
            return bad("f_max", self.f_max, "a finite factor above f_min");
        }
        if !pos(self.tolerance) {
            return bad("tolerance", self.tolerance, "a finite tolerance on F > 0");
        }
        if self.max_steps_per_trial == 0 {
            return bad("max_steps_per_trial", 0.0, "a step budget > 0");
        }
        if self.check_every == 0 {
            return bad("check_every", 0.0, "a number of steps > 0");
        }
        if !pos(self.ratio_target) {
            return bad("ratio_target", self.ratio_target, "a finite ratio > 0");
        }
        if !pos(self.displacement_threshold_fraction_of_mean_radius) {
            return bad(
                "displacement_threshold_fraction_of_mean_radius",
                self.displacement_threshold_fraction_of_mean_radius,
                "a finite fraction of the mean radius > 0",
            );
        }
        if !(self.displaced_fraction.is_finite() && (0.0..1.0).contains(&self.displaced_fraction)) {
            return bad(
                "displaced_fraction",
                self.displaced_fraction,
                "a fraction in [0, 1)",
            );
        }
        if self.ke_growth_windows == 0 {
            return bad("ke_growth_windows", 0.0, "a number of windows >= 1");
        }
        Ok(())
    }

    /// Trials the search takes at most without a guess: the two ends and the
    /// bisections.
    pub fn max_trials(&self) -> usize {
        2 + self.halvings(self.f_max - self.f_min)
    }

    /// Bisections that bring a bracket of `width` down to the tolerance.
    fn halvings(&self, width: f64) -> usize {
        (width / self.tolerance).log2().ceil().max(0.0) as usize
    }

    /// Trials the search takes at most from a guess: `f_min`, then both ends of the
    /// narrow bracket or its upper end and `f_max`, and the bisections of the widest
    /// bracket they can leave.
    pub fn max_trials_near(&self) -> usize {
        3 + self.halvings(self.f_max - self.f_min)
    }
}

/// Why a strength-reduction search cannot run.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StrengthReductionError {
    /// A setting out of its range.
    #[error("strength reduction setting `{field}` = {value} is invalid: {expected}")]
    InvalidSetting {
        /// The field's name.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// What would be accepted.
        expected: &'static str,
    },
    /// The world has not been stepped, so its equilibrium is unknown.
    #[error(
        "the world has not been stepped, so whether it is in equilibrium is unknown; \
         relax it to equilibrium first (World::relax_to_equilibrium)"
    )]
    NotStepped,
    /// The saved state is not in equilibrium: a factor of safety from it means nothing.
    #[error(
        "the saved state is not in equilibrium (mean unbalanced-force ratio of the watched \
         particles {ratio:e} > target {target:e}); relax it first: a factor of safety needs \
         an equilibrium state"
    )]
    NotInEquilibrium {
        /// The state's mean ratio.
        ratio: f64,
        /// The target of the settings.
        target: f64,
    },
    /// A watched index names no particle, or no watched particle is free.
    #[error("watched particles: {0}")]
    BadWatchList(String),
    /// A trial became unstable.
    #[error("the trial at F = {factor} became unstable: {source}")]
    Unstable {
        /// The trial's factor.
        factor: f64,
        /// dem-core's diagnosis.
        source: StepError,
    },
}

/// Why a trial ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrialVerdict {
    /// The ratio target was reached with the watched body in place.
    Holds,
    /// A watched particle moved more than the threshold.
    Displaced,
    /// The kinetic energy kept growing.
    KineticEnergyGrowing,
    /// The step budget ran out without equilibrium.
    NoEquilibrium,
}

impl TrialVerdict {
    /// True for every verdict but [`TrialVerdict::Holds`].
    pub fn failed(self) -> bool {
        self != TrialVerdict::Holds
    }

    /// A short name (`holds`, `displaced`, `kinetic_energy_growing`, `no_equilibrium`).
    pub fn name(self) -> &'static str {
        match self {
            TrialVerdict::Holds => "holds",
            TrialVerdict::Displaced => "displaced",
            TrialVerdict::KineticEnergyGrowing => "kinetic_energy_growing",
            TrialVerdict::NoEquilibrium => "no_equilibrium",
        }
    }
}

/// One trial of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trial {
    /// The strength-reduction factor F.
    pub factor: f64,
    /// How it ended.
    pub verdict: TrialVerdict,
    /// Steps taken.
    pub steps: u64,
    /// Largest displacement of a watched particle from the saved state, m.
    pub max_displacement_m: f64,
    /// Mean unbalanced-force ratio at the end.
    pub final_ratio: f64,
    /// Kinetic energy at the first check, J.
    pub kinetic_first_j: f64,
    /// Kinetic energy at the end, J.
    pub kinetic_last_j: f64,
    /// Windows of growing kinetic energy in a row at the end.
    pub ke_growing_windows: u32,
    /// The factor of the holding trial whose end state this trial started from, or
    /// `None` when it started from the recorded state.
    pub started_from: Option<f64>,
}

/// Whether the bracket held the factor of safety.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bracket {
    /// Holds at `f_min`, fails at `f_max`: FS lies between, found by bisection.
    Held,
    /// The body fails already at `f_min`: FS ≤ `f_min`, not found.
    FailsAtLowest,
    /// The body holds even at `f_max`: FS > `f_max`, not found.
    HoldsAtHighest,
}

/// The outcome of a search: honest about the bracket.
#[derive(Debug, Clone, PartialEq)]
pub struct StrengthReductionOutcome {
    /// Whether the bracket held FS.
    pub bracket: Bracket,
    /// The factor of safety (the middle of the last bracket) when `bracket` is
    /// [`Bracket::Held`], else `None`.
    pub factor_of_safety: Option<f64>,
    /// The largest factor seen to hold (`f_min`'s trial if it held), if any.
    pub highest_holding: Option<f64>,
    /// The smallest factor seen to fail, if any.
    pub lowest_failing: Option<f64>,
    /// Every trial, in the order taken.
    pub trials: Vec<Trial>,
    /// The mean unbalanced-force ratio of the saved state (of the watched particles).
    pub start_ratio: f64,
    /// The displacement counted as failure, m.
    pub displacement_threshold_m: f64,
}

/// Finds the factor of safety of `world`'s current state by strength reduction.
///
/// `watched` are the particles of the sliding body whose displacement is judged (all
/// particles with free translation when `None`). The world is not changed: every
/// trial steps a clone of it.
pub fn factor_of_safety(
    world: &World,
    watched: Option<&[usize]>,
    settings: &StrengthReductionSettings,
) -> Result<StrengthReductionOutcome, StrengthReductionError> {
    factor_of_safety_near(world, watched, settings, None)
}

/// As [`factor_of_safety`], the search started from the narrow bracket around `guess`
/// (an earlier FS of the same body; see the module doc) when it is given, finite and
/// inside `(f_min, f_max)`.
pub fn factor_of_safety_near(
    world: &World,
    watched: Option<&[usize]>,
    settings: &StrengthReductionSettings,
    guess: Option<f64>,
) -> Result<StrengthReductionOutcome, StrengthReductionError> {
    settings.validate()?;
    if world.step_count() == 0 {
        return Err(StrengthReductionError::NotStepped);
    }
    let p = world.particles();
    let watch: Vec<usize> = match watched {
        Some(w) => {
            if let Some(&i) = w.iter().find(|&&i| i >= p.len()) {
                return Err(StrengthReductionError::BadWatchList(format!(
                    "index {i} is out of range (the world has {} particles)",
                    p.len()
                )));
            }
            w.to_vec()
        }
        None => (0..p.len())
            .filter(|&i| !p.fixities()[i].translation)
            .collect(),
    };
    if watch.is_empty() {
        return Err(StrengthReductionError::BadWatchList(
            "no particle to watch (none given, or none free to move)".into(),
        ));
    }
    let start_ratio = watched_ratio(world, watched);
    // A NaN ratio is not equilibrium either.
    if start_ratio.is_nan() || start_ratio > settings.ratio_target {
        return Err(StrengthReductionError::NotInEquilibrium {
            ratio: start_ratio,
            target: settings.ratio_target,
        });
    }
    let mean_r = watch.iter().map(|&i| p.radii()[i]).sum::<f64>() / watch.len() as f64;
    let threshold_m = settings.displacement_threshold_fraction_of_mean_radius * mean_r;
    let mut search = Search {
        saved: world,
        judged: watched,
        x0: watch.iter().map(|&i| p.positions()[i]).collect(),
        watch,
        threshold_m,
        settings,
        warm: None,
        trials: Vec::new(),
    };
    let (f_min, f_max) = (settings.f_min, settings.f_max);
    let outcome = |bracket, fs, hold, fail, trials| StrengthReductionOutcome {
        bracket,
        factor_of_safety: fs,
        highest_holding: hold,
        lowest_failing: fail,
        trials,
        start_ratio,
        displacement_threshold_m: threshold_m,
    };
    if search.fails(f_min)? {
        return Ok(outcome(
            Bracket::FailsAtLowest,
            None,
            None,
            Some(f_min),
            search.trials,
        ));
    }
    // The holding end, and the failing one once found.
    let mut lo = f_min;
    let mut hi = None;
    let w = 2.0 * settings.tolerance;
    if let Some(g) = guess.filter(|g| g.is_finite() && *g > f_min && *g < f_max) {
        let b = (g + w).min(f_max);
        if search.fails(b)? {
            hi = Some(b);
            if g - w > f_min {
                if search.fails(g - w)? {
                    hi = Some(g - w);
                } else {
                    lo = g - w;
                }
            }
        } else {
            lo = b;
        }
    }
    let mut hi = match hi {
        Some(h) => h,
        None if lo < f_max && search.fails(f_max)? => f_max,
        None => {
            return Ok(outcome(
                Bracket::HoldsAtHighest,
                None,
                Some(f_max),
                None,
                search.trials,
            ))
        }
    };
    // A bracket halved down to the tolerance is there, whatever the last bit of its
    // subtraction says: one more trial would cost thousands of steps for nothing.
    while hi - lo > settings.tolerance * (1.0 + 1e-9) {
        let mid = 0.5 * (lo + hi);
        if search.fails(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(outcome(
        Bracket::Held,
        Some(0.5 * (lo + hi)),
        Some(lo),
        Some(hi),
        search.trials,
    ))
}

/// A search in progress: the recorded state, what is watched, the trials so far and
/// the end state of the highest factor that held (the warm start).
struct Search<'a> {
    saved: &'a World,
    /// The particles whose ratio is judged (every particle when `None`).
    judged: Option<&'a [usize]>,
    watch: Vec<usize>,
    /// The watched particles' positions at the recorded state, m.
    x0: Vec<glam::DVec3>,
    threshold_m: f64,
    settings: &'a StrengthReductionSettings,
    /// (factor, end state) of the highest holding trial, when warm starts are on.
    warm: Option<(f64, World)>,
    trials: Vec<Trial>,
}

impl Search<'_> {
    /// Runs the trial at `f` and records it; true when the body failed.
    fn fails(&mut self, f: f64) -> Result<bool, StrengthReductionError> {
        let from = self.warm.as_ref().filter(|(g, _)| *g < f);
        let (mut t, end) = self.trial(from.map_or(self.saved, |(_, w)| w), f)?;
        t.started_from = from.map(|(g, _)| *g);
        self.trials.push(t);
        let failed = t.verdict.failed();
        if !failed && self.settings.warm_start && self.warm.as_ref().is_none_or(|(g, _)| *g < f) {
            self.warm = Some((f, end));
        }
        Ok(failed)
    }

    /// One trial at factor `f` from `start`, displacements measured from the recorded
    /// state; the trial (`started_from` for the caller to fill) and its end state.
    fn trial(&self, start: &World, f: f64) -> Result<(Trial, World), StrengthReductionError> {
        let (s, watch, threshold_m) = (self.settings, &self.watch[..], self.threshold_m);
        let mut w = start.clone();
        w.set_strength_factor(f)
            .map_err(|e| StrengthReductionError::InvalidSetting {
                field: "factor",
                value: f,
                expected: match e {
                    crate::DemError::InvalidContactParameter { expected, .. } => expected,
                    _ => "a finite factor > 0",
                },
            })?;
        let mut steps = 0u64;
        let mut ke_prev = f64::NAN;
        let mut ke_first = f64::NAN;
        let mut growing = 0u32;
        loop {
            let n = s.check_every.min(s.max_steps_per_trial - steps);
            w.run(n)
                .map_err(|source| StrengthReductionError::Unstable { factor: f, source })?;
            steps += n;
            let pos = w.particles().positions();
            let d2: Vec<f64> = watch
                .iter()
                .zip(&self.x0)
                .map(|(&i, x)| (pos[i] - *x).length_squared())
                .collect();
            let disp = d2.iter().copied().fold(0.0, f64::max).sqrt();
            let displaced = d2
                .iter()
                .filter(|&&d| d > threshold_m * threshold_m)
                .count();
            let ratio = watched_ratio(&w, self.judged);
            let ke = kinetic_j(&w, watch);
            if ke_first.is_nan() {
                ke_first = ke;
            }
            if ke > ke_prev {
                growing += 1;
            } else {
                growing = 0;
            }
            ke_prev = ke;
            let verdict = if displaced as f64 > s.displaced_fraction * watch.len() as f64 {
                Some(TrialVerdict::Displaced)
            } else if ratio <= s.ratio_target {
                Some(TrialVerdict::Holds)
            } else if growing >= s.ke_growth_windows {
                Some(TrialVerdict::KineticEnergyGrowing)
            } else if steps >= s.max_steps_per_trial {
                Some(TrialVerdict::NoEquilibrium)
            } else {
                None
            };
            if let Some(verdict) = verdict {
                let t = Trial {
                    factor: f,
                    verdict,
                    steps,
                    max_displacement_m: disp,
                    final_ratio: ratio,
                    kinetic_first_j: ke_first,
                    kinetic_last_j: ke,
                    ke_growing_windows: growing,
                    started_from: None,
                };
                return Ok((t, w));
            }
        }
    }
}

/// The mean unbalanced-force ratio of `watched` (of every particle when `None`).
fn watched_ratio(w: &World, watched: Option<&[usize]>) -> f64 {
    match watched {
        Some(list) => w.unbalanced_force_over(list).mean_ratio,
        None => w.unbalanced_force().mean_ratio,
    }
}

/// Kinetic energy of the watched particles, J (translation and rotation, from the
/// stored velocities).
fn kinetic_j(w: &World, watch: &[usize]) -> f64 {
    let p = w.particles();
    let (m, v, inertia, om) = (
        p.masses(),
        p.velocities(),
        p.inertias(),
        p.angular_velocities(),
    );
    watch
        .iter()
        .map(|&i| 0.5 * m[i] * v[i].length_squared() + 0.5 * inertia[i] * om[i].length_squared())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_out_of_range_are_refused_by_name() {
        let d = StrengthReductionSettings::default();
        assert_eq!(d.validate(), Ok(()));
        let cases = [
            (StrengthReductionSettings { f_max: 0.9, ..d }, "f_max"),
            (StrengthReductionSettings { f_min: 0.0, ..d }, "f_min"),
            (
                StrengthReductionSettings {
                    tolerance: -0.01,
                    ..d
                },
                "tolerance",
            ),
            (
                StrengthReductionSettings {
                    tolerance: f64::NAN,
                    ..d
                },
                "tolerance",
            ),
            (
                StrengthReductionSettings {
                    max_steps_per_trial: 0,
                    ..d
                },
                "max_steps_per_trial",
            ),
            (
                StrengthReductionSettings {
                    ratio_target: 0.0,
                    ..d
                },
                "ratio_target",
            ),
            (
                StrengthReductionSettings {
                    displacement_threshold_fraction_of_mean_radius: 0.0,
                    ..d
                },
                "displacement_threshold_fraction_of_mean_radius",
            ),
            (
                StrengthReductionSettings {
                    ke_growth_windows: 0,
                    ..d
                },
                "ke_growth_windows",
            ),
        ];
        for (s, field) in cases {
            let e = s.validate().unwrap_err();
            assert!(
                e.to_string()
                    .starts_with(&format!("strength reduction setting `{field}` = ")),
                "{e}"
            );
        }
    }

    #[test]
    fn the_trial_count_is_the_two_ends_and_the_halvings() {
        let s = StrengthReductionSettings {
            f_min: 1.0,
            f_max: 2.0,
            tolerance: 0.125,
            ..Default::default()
        };
        // 1.0 → 0.5 → 0.25 → 0.125: three halvings.
        assert_eq!(s.max_trials(), 5);
    }

    #[test]
    fn an_unstepped_world_is_refused() {
        let w = World::new(
            crate::ContactModel::linear(1e6, 1e6),
            crate::IntegrationParameters::default(),
        )
        .unwrap();
        let e = factor_of_safety(&w, None, &StrengthReductionSettings::default()).unwrap_err();
        assert_eq!(e, StrengthReductionError::NotStepped);
    }
}
