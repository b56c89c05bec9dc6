//! Explicit stepping (eq. 6, forward Euler) with the automatic stable step.
//!
//! `θᵢ^(t+Δt) = θᵢ^t + Δt/Vᵢ · (Σⱼ Q_ij + boundary + rain)` (eq. 6). Writing the diffusive
//! part of every flux as `c_ij·(θⱼ − θᵢ)` with c_ij ≥ 0 (`d_ij/L_ij` for the paper law, the
//! secant `K_ij·G_ij·(hⱼ − hᵢ)/(θⱼ − θᵢ)` for Richards), the update is a convex combination
//! of the old values, so no oscillation and no new extremum, as long as
//!
//! ```text
//! Δt ≤ Δt_stab = minᵢ Vᵢ / (Σⱼ c_ij + dK/dθ(θᵢ)·Σⱼ G_ij·|Δz_ij|)
//! ```
//!
//! (the gravity term is the linearised advective share of Richards' law). Rain adds a
//! second, accuracy limit: one step may fill at most `rain_fill_fraction` of a node's pore
//! capacity, `Δt_rain = minᵢ f·Vᵢ(θs − θr) / (I·Aᵢ)`, and an accuracy limit keeps every
//! node's change per step below `max_theta_change`, `Δt_acc = minᵢ δθ_max·Vᵢ/|netᵢ|`. [`HydroModel::advance`] sub-steps
//! with `safety·min(Δt_stab, Δt_rain, Δt_acc)`, cut at hyetograph changes and at the end of the
//! interval. [`HydroModel::step_explicit`] refuses a step above `Δt_stab` (the state is
//! left untouched) instead of letting it oscillate; [`HydroModel::step_explicit_unchecked`]
//! takes it anyway and returns the limit it broke, for demonstrations.
//!
//! Near saturation D(θ) grows without bound (capped by `se_max`), so Δt_stab collapses:
//! this is where the explicit scheme fails, reported as
//! [`HydroError::TooManySubsteps`]; use the implicit scheme there. Under positive
//! pressure the limit is `Vᵢ·Ss/Σ K·G` (the storage is stiff: about a millisecond for a
//! 5 cm node of sand); when the node setting it is pressed and the budget cannot cover
//! the interval at that step, the error comes before the first step.

use crate::error::HydroError;
use crate::model::{AdvanceReport, HydroModel, Scheme, StepLimit};

impl HydroModel {
    /// One explicit step of `dt_s`, refused with [`HydroError::UnstableStep`] (state
    /// unchanged) if it exceeds the stability limit of the current state.
    pub fn step_explicit(&mut self, dt_s: f64) -> Result<StepLimit, HydroError> {
        check_dt(dt_s)?;
        let lim = self.evaluate_current();
        if dt_s > lim.stability_s {
            return Err(HydroError::UnstableStep {
                requested_s: dt_s,
                limit_s: lim.stability_s,
                node: lim.stability_node,
            });
        }
        self.apply(dt_s);
        Ok(lim)
    }

    /// One explicit step of `dt_s` whatever the limit (for demonstrations and tests of the
    /// failure mode). Returns the limit of the state it started from.
    pub fn step_explicit_unchecked(&mut self, dt_s: f64) -> StepLimit {
        let lim = self.evaluate_current();
        if dt_s > 0.0 && dt_s.is_finite() {
            self.apply(dt_s);
        }
        lim
    }

    /// Advances the model by `interval_s` with the given scheme, sub-stepping
    /// automatically (explicit: stable step; implicit: adaptive step).
    pub fn advance(
        &mut self,
        interval_s: f64,
        scheme: Scheme,
    ) -> Result<AdvanceReport, HydroError> {
        if !(interval_s >= 0.0 && interval_s.is_finite()) {
            return Err(HydroError::InvalidParameter {
                field: "interval_s",
                value: interval_s,
                reason: "the interval must be finite and >= 0".into(),
            });
        }
        let runoff0 = self.balance.runoff_m3;
        let mut rep = match scheme {
            Scheme::Explicit => self.advance_explicit(interval_s)?,
            Scheme::Implicit => self.advance_implicit(interval_s)?,
        };
        rep.runoff_m3 = self.balance.runoff_m3 - runoff0;
        Ok(rep)
    }

    /// Length of the next step toward `t_end`, cut at the next hyetograph change; the
    /// second value is the time to land on exactly when the step reaches the cut.
    pub(crate) fn cut_step(&self, dt: f64, t_end: f64) -> (f64, Option<f64>) {
        let target = self
            .hyetograph
            .next_change_after(self.time_s)
            .map_or(t_end, |tc| tc.min(t_end));
        let remaining = target - self.time_s;
        if dt >= remaining {
            (remaining, Some(target))
        } else {
            (dt, None)
        }
    }

    fn advance_explicit(&mut self, interval_s: f64) -> Result<AdvanceReport, HydroError> {
        let t_end = self.time_s + interval_s;
        let settings = self.config.explicit;
        let mut rep = AdvanceReport {
            min_dt_s: f64::INFINITY,
            ..Default::default()
        };
        while self.time_s < t_end {
            self.check_stop()?;
            let lim = self.evaluate_current();
            let auto = settings.safety * lim.stability_s.min(lim.rain_s).min(lim.accuracy_s);
            let (dt, landing) = self.cut_step(auto, t_end);
            // A node under positive pressure keeps its limit (V·Ss/ΣK·G) while it stays
            // pressed: when that limit cannot cover the interval within the budget,
            // say so now rather than after the budget's worth of steps.
            let node = lim.stability_node;
            let pressed = self
                .theta
                .get(node)
                .is_some_and(|&t| t > self.geo.theta_s[node]);
            let budget_left = settings.max_substeps.saturating_sub(rep.steps) as f64;
            if rep.steps >= settings.max_substeps
                || dt.is_nan()
                || dt <= 0.0
                || (pressed && (t_end - self.time_s) / auto > budget_left)
            {
                return Err(HydroError::TooManySubsteps {
                    interval_s,
                    max_substeps: settings.max_substeps,
                    limit_s: lim.stability_s,
                    node: lim.stability_node,
                });
            }
            self.apply(dt);
            if let Some(target) = landing {
                // Land exactly on the cut (no drift from repeated additions).
                self.time_s = target;
            }
            rep.steps += 1;
            rep.min_dt_s = rep.min_dt_s.min(dt);
            rep.max_dt_s = rep.max_dt_s.max(dt);
        }
        if rep.steps == 0 {
            rep.min_dt_s = 0.0;
        }
        Ok(rep)
    }
}

pub(crate) fn check_dt(dt_s: f64) -> Result<(), HydroError> {
    if dt_s > 0.0 && dt_s.is_finite() {
        Ok(())
    } else {
        Err(HydroError::InvalidParameter {
            field: "dt_s",
            value: dt_s,
            reason: "the step must be finite and > 0".into(),
        })
    }
}
