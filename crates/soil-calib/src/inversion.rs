//! Inversion: the particle friction μ that reproduces a lab shear strength, then μ(w).
//!
//! Gu et al. (2022), sect. 2.2 steps (3)–(5) and sect. 3.3: a virtual direct shear test in
//! the DEM gives the peak shear strength τ_f(μ, σₙ) of a sample whose particles have
//! friction μ under normal stress σₙ. For a lab strength τ_lab at σₙ the calibration
//! solves
//!
//! ```text
//! g(μ) = τ_f(μ, σₙ) − τ_lab = 0,   μ ∈ [μ_min, μ_max]
//! ```
//!
//! then, per water-content group, averages the μ found at each σₙ, and fits μ(w) with
//! [`polyfit()`](crate::polyfit::polyfit) (degree 2 gave the paper's eq. 10).
//!
//! ## The seam for the DEM
//!
//! τ_f comes from a [`ShearStrengthOracle`]. The DEM direct shear box on dem-core
//! ([`DirectShearOracle`](crate::DirectShearOracle)) and the grid sampled from it
//! ([`TabulatedOracle`](crate::TabulatedOracle)) implement it; tests here use analytic
//! oracles. Each oracle call may
//! be a full DEM run, so the root finder is economical.
//!
//! ## Root finder
//!
//! Illinois (modified regula falsi): keep a bracket [a, b] with g(a), g(b) of opposite
//! sign, take the secant point c = (a·g(b) − b·g(a)) / (g(b) − g(a)), replace the end with
//! the sign of g(c), and halve the stored g of the end kept twice in a row, which restores
//! superlinear convergence where plain regula falsi stalls. It needs no derivative and
//! tolerates a noisy g (a DEM τ_f) because it never leaves the bracket. Stop when
//! |g(c)| ≤ `stress_tolerance_rel`·τ_lab or the bracket is narrower than `mu_tolerance`.
//!
//! If g(μ_min) and g(μ_max) have the same sign the lab strength is **not reachable** in
//! the bracket ([`InversionError::Unreachable`], saying on which side); if the evaluations
//! run out the best point so far is reported ([`InversionError::NotConverged`]), never
//! returned as if converged. τ_f is expected to rise with μ (macroscopic φ rises with
//! particle friction); the bracket test does not rely on it, but a non-monotonic τ_f can
//! have several roots and the one found is then one of them.

use crate::fit_chart::FitChart;
use crate::friction_law::{FrictionLawSpec, InvalidLaw};
use crate::lab_table::{LabGroup, LabTable};
use crate::mohr_coulomb::{MohrCoulombError, MohrCoulombFit};
use crate::polyfit::{polyfit, PolyFit, PolyFitError};
use serde::{Deserialize, Serialize};

/// Peak shear strength of a sample as a function of particle friction and normal stress.
///
/// The DEM virtual direct shear test implements this: build (or reuse) a sample with
/// particle friction `particle_friction`, consolidate it under `normal_stress_pa`, shear
/// it and return the peak shear stress on the shear plane, in Pa. It takes `&mut self` so
/// an implementation can cache a prepared sample or count runs. Return `Err` when the run
/// itself fails (blow-up, servo not holding the stress); the calibration stops and names
/// the water content and the stress.
pub trait ShearStrengthOracle {
    /// Why a run failed.
    type Error: std::error::Error + 'static;

    /// Peak shear strength τ_f, Pa, at particle friction μ (dimensionless) and normal
    /// stress σₙ (Pa, > 0).
    fn peak_shear_strength_pa(
        &mut self,
        particle_friction: f64,
        normal_stress_pa: f64,
    ) -> Result<f64, Self::Error>;

    /// τ_f, Pa, at every (μ, σₙ in Pa) of `points`, in their order. This provided
    /// method calls [`ShearStrengthOracle::peak_shear_strength_pa`] point by point; an
    /// oracle whose runs are independent of each other (the DEM direct shear) runs
    /// them at once on the available cores.
    fn peak_shear_strengths_pa(&mut self, points: &[(f64, f64)]) -> Vec<Result<f64, Self::Error>> {
        points
            .iter()
            .map(|&(mu, sigma)| self.peak_shear_strength_pa(mu, sigma))
            .collect()
    }
}

/// Settings of one inversion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InversionSettings {
    /// Lower end of the friction bracket, dimensionless. Default 0.05.
    pub mu_min: f64,
    /// Upper end of the friction bracket, dimensionless. Default 1.5.
    pub mu_max: f64,
    /// Converged when |τ_f − τ_lab| ≤ this × τ_lab. Default 1e-3 (0.1 %, finer than a
    /// lab direct shear test is repeatable).
    pub stress_tolerance_rel: f64,
    /// Converged when the bracket is narrower than this, dimensionless. Default 1e-4.
    pub mu_tolerance: f64,
    /// Oracle calls allowed per inversion, the two bracket ends included. Default 30.
    pub max_evaluations: usize,
}

impl Default for InversionSettings {
    fn default() -> Self {
        InversionSettings {
            mu_min: 0.05,
            mu_max: 1.5,
            stress_tolerance_rel: 1e-3,
            mu_tolerance: 1e-4,
            max_evaluations: 30,
        }
    }
}

impl InversionSettings {
    fn check(&self) -> Result<(), (&'static str, String)> {
        if !(self.mu_min.is_finite() && self.mu_min >= 0.0) {
            return Err((
                "mu_min",
                format!("{} must be a finite friction ≥ 0", self.mu_min),
            ));
        }
        if !(self.mu_max.is_finite() && self.mu_max > self.mu_min) {
            return Err((
                "mu_max",
                format!(
                    "{} must be finite and above mu_min = {}",
                    self.mu_max, self.mu_min
                ),
            ));
        }
        if !(self.stress_tolerance_rel.is_finite() && self.stress_tolerance_rel >= 0.0) {
            return Err((
                "stress_tolerance_rel",
                format!("{} must be finite and ≥ 0", self.stress_tolerance_rel),
            ));
        }
        if !(self.mu_tolerance.is_finite() && self.mu_tolerance >= 0.0) {
            return Err((
                "mu_tolerance",
                format!("{} must be finite and ≥ 0", self.mu_tolerance),
            ));
        }
        if self.max_evaluations < 3 {
            return Err((
                "max_evaluations",
                format!(
                    "{} is too few: two go to the bracket ends; allow at least 3",
                    self.max_evaluations
                ),
            ));
        }
        Ok(())
    }
}

/// Which criterion stopped a converged inversion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Converged {
    /// |τ_f − τ_lab| ≤ stress_tolerance_rel·τ_lab.
    Stress,
    /// The bracket became narrower than mu_tolerance.
    Bracket,
}

/// A converged inversion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrictionInversion {
    /// The particle friction found.
    pub mu: f64,
    /// τ_f at that μ, Pa.
    pub shear_strength_pa: f64,
    /// The lab strength aimed at, Pa.
    pub target_pa: f64,
    /// The normal stress, Pa.
    pub normal_stress_pa: f64,
    /// Oracle calls made.
    pub evaluations: usize,
    /// The final bracket (lower, upper μ).
    pub bracket: (f64, f64),
    /// Which criterion was met.
    pub converged: Converged,
}

/// Which side of the bracket an unreachable target lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum OutsideSide {
    /// τ_lab is below τ_f at both ends: even the weaker end is too strong.
    BelowBoth,
    /// τ_lab is above τ_f at both ends: even the stronger end is too weak.
    AboveBoth,
}

/// Why an inversion did not give a μ.
#[derive(Debug, thiserror::Error)]
pub enum InversionError<E: std::error::Error + 'static> {
    /// A setting is invalid.
    #[error("InversionSettings.{field}: {problem}")]
    InvalidSettings {
        /// The field.
        field: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// The target or the normal stress is not a positive finite number.
    #[error(
        "target shear strength {target_pa} Pa at normal stress {normal_stress_pa} Pa: both must \
         be positive finite numbers"
    )]
    InvalidTarget {
        /// Target, Pa.
        target_pa: f64,
        /// Normal stress, Pa.
        normal_stress_pa: f64,
    },
    /// τ_lab is not between τ_f(μ_min) and τ_f(μ_max).
    #[error(
        "the lab strength {:.4} kPa at σ = {:.4} kPa is not reachable with μ in [{mu_min}, {mu_max}]: \
         τ_f({mu_min}) = {:.4} kPa and τ_f({mu_max}) = {:.4} kPa are both {}; {}",
        .target_pa / 1e3, .normal_stress_pa / 1e3, .tau_at_min_pa / 1e3, .tau_at_max_pa / 1e3,
        if matches!(.side, OutsideSide::BelowBoth) { "above it" } else { "below it" },
        if matches!(.side, OutsideSide::BelowBoth) {
            "lower mu_min, or check the lab value"
        } else {
            "raise mu_max, or check the lab value (friction alone may not reach it: cohesion?)"
        }
    )]
    Unreachable {
        /// Target, Pa.
        target_pa: f64,
        /// Normal stress, Pa.
        normal_stress_pa: f64,
        /// Lower bracket end.
        mu_min: f64,
        /// τ_f there, Pa.
        tau_at_min_pa: f64,
        /// Upper bracket end.
        mu_max: f64,
        /// τ_f there, Pa.
        tau_at_max_pa: f64,
        /// Which side.
        side: OutsideSide,
    },
    /// The evaluations ran out before a tolerance was met.
    #[error(
        "no convergence in {evaluations} evaluations for {:.4} kPa at σ = {:.4} kPa: best μ = \
         {best_mu} gives {:.4} kPa, bracket [{}, {}]; raise max_evaluations or loosen the tolerances",
        .target_pa / 1e3, .normal_stress_pa / 1e3, .best_shear_strength_pa / 1e3, .bracket.0, .bracket.1
    )]
    NotConverged {
        /// Target, Pa.
        target_pa: f64,
        /// Normal stress, Pa.
        normal_stress_pa: f64,
        /// The μ with the smallest |τ_f − τ_lab| seen.
        best_mu: f64,
        /// τ_f there, Pa.
        best_shear_strength_pa: f64,
        /// Oracle calls made.
        evaluations: usize,
        /// The final bracket.
        bracket: (f64, f64),
    },
    /// The oracle failed.
    #[error("the shear test failed at μ = {mu}, σ = {normal_stress_pa} Pa: {source}")]
    Oracle {
        /// μ asked for.
        mu: f64,
        /// Normal stress, Pa.
        normal_stress_pa: f64,
        /// The oracle's error.
        source: E,
    },
    /// The oracle returned NaN or ±∞.
    #[error("the shear test returned τ_f = {value} at μ = {mu}, σ = {normal_stress_pa} Pa; it must be finite")]
    OracleNonFinite {
        /// μ asked for.
        mu: f64,
        /// Normal stress, Pa.
        normal_stress_pa: f64,
        /// The value returned.
        value: f64,
    },
}

/// Finds the particle friction at which `oracle` gives `target_pa` at `normal_stress_pa`.
pub fn invert_friction<O: ShearStrengthOracle>(
    oracle: &mut O,
    normal_stress_pa: f64,
    target_pa: f64,
    settings: &InversionSettings,
) -> Result<FrictionInversion, InversionError<O::Error>> {
    settings
        .check()
        .map_err(|(field, problem)| InversionError::InvalidSettings { field, problem })?;
    if !(target_pa.is_finite()
        && target_pa > 0.0
        && normal_stress_pa.is_finite()
        && normal_stress_pa > 0.0)
    {
        return Err(InversionError::InvalidTarget {
            target_pa,
            normal_stress_pa,
        });
    }
    let mut evaluations = 0;
    let mut tau = |mu: f64, evaluations: &mut usize| -> Result<f64, InversionError<O::Error>> {
        *evaluations += 1;
        let t = oracle
            .peak_shear_strength_pa(mu, normal_stress_pa)
            .map_err(|source| InversionError::Oracle {
                mu,
                normal_stress_pa,
                source,
            })?;
        if t.is_finite() {
            Ok(t)
        } else {
            Err(InversionError::OracleNonFinite {
                mu,
                normal_stress_pa,
                value: t,
            })
        }
    };
    let tol_pa = settings.stress_tolerance_rel * target_pa;
    let done = |mu: f64, t: f64, evaluations: usize, bracket: (f64, f64), converged: Converged| {
        FrictionInversion {
            mu,
            shear_strength_pa: t,
            target_pa,
            normal_stress_pa,
            evaluations,
            bracket,
            converged,
        }
    };

    let (mut a, mut b) = (settings.mu_min, settings.mu_max);
    let tau_a = tau(a, &mut evaluations)?;
    let tau_b = tau(b, &mut evaluations)?;
    let (mut ga, mut gb) = (tau_a - target_pa, tau_b - target_pa);
    if ga.abs() <= tol_pa {
        return Ok(done(a, tau_a, evaluations, (a, b), Converged::Stress));
    }
    if gb.abs() <= tol_pa {
        return Ok(done(b, tau_b, evaluations, (a, b), Converged::Stress));
    }
    if ga.signum() == gb.signum() {
        let side = if ga > 0.0 {
            OutsideSide::BelowBoth
        } else {
            OutsideSide::AboveBoth
        };
        return Err(InversionError::Unreachable {
            target_pa,
            normal_stress_pa,
            mu_min: a,
            tau_at_min_pa: tau_a,
            mu_max: b,
            tau_at_max_pa: tau_b,
            side,
        });
    }
    let mut best = if ga.abs() < gb.abs() {
        (a, tau_a)
    } else {
        (b, tau_b)
    };
    let mut side = 0i8;
    while evaluations < settings.max_evaluations {
        let mut c = (a * gb - b * ga) / (gb - ga);
        if !(c > a.min(b) && c < a.max(b)) {
            c = 0.5 * (a + b);
        }
        let tau_c = tau(c, &mut evaluations)?;
        let gc = tau_c - target_pa;
        if gc.abs() < (best.1 - target_pa).abs() {
            best = (c, tau_c);
        }
        if gc.abs() <= tol_pa {
            return Ok(done(
                c,
                tau_c,
                evaluations,
                (a.min(b), a.max(b)),
                Converged::Stress,
            ));
        }
        if gc.signum() == gb.signum() {
            b = c;
            gb = gc;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            ga = gc;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
        if (b - a).abs() <= settings.mu_tolerance {
            return Ok(done(
                best.0,
                best.1,
                evaluations,
                (a.min(b), a.max(b)),
                Converged::Bracket,
            ));
        }
    }
    Err(InversionError::NotConverged {
        target_pa,
        normal_stress_pa,
        best_mu: best.0,
        best_shear_strength_pa: best.1,
        evaluations,
        bracket: (a.min(b), a.max(b)),
    })
}

/// What each group's μ is inverted against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum GroupTarget {
    /// Each lab test's own shear strength.
    EachTest,
    /// The group's lab Mohr–Coulomb envelope c + σ·tan φ at each tested σ, which smooths
    /// scatter between the tests of a group (needs two or more distinct stresses).
    MohrCoulombEnvelope,
}

/// Settings of a calibration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CalibrationSettings {
    /// Per-inversion settings.
    pub inversion: InversionSettings,
    /// What μ is inverted against. Default [`GroupTarget::EachTest`].
    pub target: GroupTarget,
    /// Degree of the fitted μ(w). Default 2, as eq. 10.
    pub degree: usize,
    /// Points of the fitted curve in the chart data. Default 101.
    pub chart_samples: usize,
}

impl Default for CalibrationSettings {
    fn default() -> Self {
        CalibrationSettings {
            inversion: InversionSettings::default(),
            target: GroupTarget::EachTest,
            degree: 2,
            chart_samples: 101,
        }
    }
}

/// One inversion inside a group.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TestInversion {
    /// Line of the lab test in its file.
    pub lab_line: usize,
    /// The inversion at that test's normal stress.
    pub inversion: FrictionInversion,
}

/// The μ of one water-content group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroupInversion {
    /// Water content, %.
    pub water_content_pct: f64,
    /// The lab envelope of the group, if it has two or more distinct stresses.
    pub lab_envelope: Option<MohrCoulombFit>,
    /// One inversion per lab test, by increasing normal stress.
    pub tests: Vec<TestInversion>,
    /// Mean of the tests' μ: the group's point in the μ(w) fit.
    pub mu: f64,
    /// Largest minus smallest μ in the group: how far one μ is from explaining all stresses.
    pub mu_spread: f64,
}

/// Result of [`calibrate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    /// Per water content, by increasing water content.
    pub groups: Vec<GroupInversion>,
    /// The fit of the groups' μ against w (%).
    pub fit: PolyFit,
    /// The fitted law, range = the lab's water contents; write it with
    /// [`FrictionLawSpec::to_ron_string`].
    pub law: FrictionLawSpec,
    /// Data for a chart of the fit.
    pub chart: FitChart,
}

impl Calibration {
    /// The fitted law as RON, preceded by `//` comment lines saying where it came from
    /// (`source_name`, degree, R², the groups' μ); [`FrictionLawSpec::load_ron_str`] reads
    /// it back (RON allows comments).
    pub fn law_ron_string(&self, source_name: &str) -> Result<String, crate::FrictionLawError> {
        let mut out = format!(
            "// Friction law μ(w), w in %, fitted by soil-calib to {source_name}:\n\
             // degree {}, R² = {}, {} water-content groups (w %: μ):\n",
            self.fit.degree(),
            self.fit.r_squared,
            self.groups.len()
        );
        for g in &self.groups {
            out.push_str(&format!(
                "//   {}: {} (spread over the normal stresses {})\n",
                g.water_content_pct, g.mu, g.mu_spread
            ));
        }
        out.push_str(&self.law.to_ron_string()?);
        out.push('\n');
        Ok(out)
    }
}

/// Why a calibration failed.
#[derive(Debug, thiserror::Error)]
pub enum CalibrationError<E: std::error::Error + 'static> {
    /// An inversion failed.
    #[error("{source_name}:{lab_line}: w = {water_content_pct} %: {error}")]
    Inversion {
        /// Lab table file.
        source_name: String,
        /// Line of the lab test.
        lab_line: usize,
        /// Water content, %.
        water_content_pct: f64,
        /// The inversion error.
        error: InversionError<E>,
    },
    /// A group's lab envelope could not be fitted.
    #[error("{source_name}: w = {water_content_pct} %: the lab envelope: {error}")]
    Envelope {
        /// Lab table file.
        source_name: String,
        /// Water content, %.
        water_content_pct: f64,
        /// The fit error.
        error: MohrCoulombError,
    },
    /// Fewer than two water contents.
    #[error(
        "{source_name}: {groups} water-content group(s): fitting μ(w) needs tests at two or more \
         water contents"
    )]
    TooFewGroups {
        /// Lab table file.
        source_name: String,
        /// Groups found.
        groups: usize,
    },
    /// The μ(w) fit failed.
    #[error("{source_name}: fitting μ(w) over {groups} water contents: {error}")]
    Fit {
        /// Lab table file.
        source_name: String,
        /// Groups found.
        groups: usize,
        /// The fit error.
        error: PolyFitError,
    },
    /// The fitted polynomial is not a valid law (μ ≤ 0 somewhere in the range).
    #[error("{source_name}: the fitted μ(w) is not a valid friction law: {invalid}")]
    Law {
        /// Lab table file.
        source_name: String,
        /// What is invalid.
        invalid: InvalidLaw,
    },
}

/// Inverts every lab test of `table` with `oracle` and fits μ(w).
pub fn calibrate<O: ShearStrengthOracle>(
    table: &LabTable,
    oracle: &mut O,
    settings: &CalibrationSettings,
) -> Result<Calibration, CalibrationError<O::Error>> {
    let source_name = table.source_name.clone();
    let lab_groups = table.groups();
    if lab_groups.len() < 2 {
        return Err(CalibrationError::TooFewGroups {
            source_name,
            groups: lab_groups.len(),
        });
    }
    let mut groups = Vec::with_capacity(lab_groups.len());
    for group in &lab_groups {
        groups.push(invert_group(group, &source_name, oracle, settings)?);
    }
    let w: Vec<f64> = groups.iter().map(|g| g.water_content_pct).collect();
    let mu: Vec<f64> = groups.iter().map(|g| g.mu).collect();
    let fit = polyfit(&w, &mu, settings.degree).map_err(|error| CalibrationError::Fit {
        source_name: source_name.clone(),
        groups: groups.len(),
        error,
    })?;
    let law = FrictionLawSpec::Polynomial {
        coefficients: fit.coefficients.clone(),
        w_min_pct: w[0],
        w_max_pct: w[w.len() - 1],
    };
    let validated = law.validate().map_err(|invalid| CalibrationError::Law {
        source_name: source_name.clone(),
        invalid,
    })?;
    let per_test: Vec<[f64; 2]> = groups
        .iter()
        .flat_map(|g| {
            g.tests
                .iter()
                .map(move |t| [g.water_content_pct, t.inversion.mu])
        })
        .collect();
    let group_points: Vec<[f64; 2]> = w.iter().zip(&mu).map(|(&w, &m)| [w, m]).collect();
    let chart = FitChart::new(
        group_points,
        per_test,
        &validated,
        settings.chart_samples,
        fit.r_squared,
    );
    Ok(Calibration {
        groups,
        fit,
        law,
        chart,
    })
}

fn invert_group<O: ShearStrengthOracle>(
    group: &LabGroup,
    source_name: &str,
    oracle: &mut O,
    settings: &CalibrationSettings,
) -> Result<GroupInversion, CalibrationError<O::Error>> {
    let envelope = group.mohr_coulomb();
    let lab_envelope = match (&envelope, settings.target) {
        (Ok(fit), _) => Some(fit.clone()),
        (Err(_), GroupTarget::EachTest) => None,
        (Err(error), GroupTarget::MohrCoulombEnvelope) => {
            return Err(CalibrationError::Envelope {
                source_name: source_name.to_string(),
                water_content_pct: group.water_content_pct,
                error: error.clone(),
            })
        }
    };
    let mut tests = Vec::with_capacity(group.tests.len());
    for t in &group.tests {
        let target = match (settings.target, &lab_envelope) {
            (GroupTarget::MohrCoulombEnvelope, Some(env)) => {
                env.shear_strength_pa(t.normal_stress_pa)
            }
            _ => t.shear_strength_pa,
        };
        let inversion = invert_friction(oracle, t.normal_stress_pa, target, &settings.inversion)
            .map_err(|error| CalibrationError::Inversion {
                source_name: source_name.to_string(),
                lab_line: t.line,
                water_content_pct: group.water_content_pct,
                error,
            })?;
        tests.push(TestInversion {
            lab_line: t.line,
            inversion,
        });
    }
    let n = tests.len() as f64;
    let mu = tests.iter().map(|t| t.inversion.mu).sum::<f64>() / n;
    let (lo, hi) = tests
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
            (lo.min(t.inversion.mu), hi.max(t.inversion.mu))
        });
    Ok(GroupInversion {
        water_content_pct: group.water_content_pct,
        lab_envelope,
        tests,
        mu,
        mu_spread: hi - lo,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    /// τ_f = σ·μ: the root is μ = τ_lab/σ.
    struct Linear;
    impl ShearStrengthOracle for Linear {
        type Error = Infallible;
        fn peak_shear_strength_pa(&mut self, mu: f64, sigma: f64) -> Result<f64, Infallible> {
            Ok(sigma * mu)
        }
    }

    #[test]
    fn linear_oracle_is_inverted_exactly() {
        let r = invert_friction(&mut Linear, 100e3, 55e3, &InversionSettings::default()).unwrap();
        // A secant step is exact on a line: ends + one step.
        assert_eq!(r.evaluations, 3);
        assert!((r.mu - 0.55).abs() < 1e-12);
        assert_eq!(r.converged, Converged::Stress);
    }

    #[test]
    fn unreachable_targets_say_which_side() {
        let e =
            invert_friction(&mut Linear, 100e3, 200e3, &InversionSettings::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the lab strength 200.0000 kPa at σ = 100.0000 kPa is not reachable with μ in [0.05, 1.5]: \
             τ_f(0.05) = 5.0000 kPa and τ_f(1.5) = 150.0000 kPa are both below it; raise mu_max, \
             or check the lab value (friction alone may not reach it: cohesion?)"
        );
        let e =
            invert_friction(&mut Linear, 100e3, 1e3, &InversionSettings::default()).unwrap_err();
        assert!(matches!(
            e,
            InversionError::Unreachable {
                side: OutsideSide::BelowBoth,
                ..
            }
        ));
    }

    #[test]
    fn running_out_of_evaluations_is_reported_with_the_best_point() {
        struct Cubic;
        impl ShearStrengthOracle for Cubic {
            type Error = Infallible;
            fn peak_shear_strength_pa(&mut self, mu: f64, sigma: f64) -> Result<f64, Infallible> {
                Ok(sigma * mu.powi(5))
            }
        }
        let settings = InversionSettings {
            max_evaluations: 3,
            stress_tolerance_rel: 1e-12,
            ..Default::default()
        };
        let e = invert_friction(&mut Cubic, 100e3, 10e3, &settings).unwrap_err();
        let InversionError::NotConverged {
            evaluations,
            best_mu,
            bracket,
            ..
        } = e
        else {
            panic!("{e}")
        };
        assert_eq!(evaluations, 3);
        assert!(bracket.0 <= best_mu && best_mu <= bracket.1);
    }

    #[test]
    fn oracle_failure_and_nan_are_reported() {
        #[derive(Debug, thiserror::Error)]
        #[error("servo lost the normal stress")]
        struct Lost;
        struct Failing;
        impl ShearStrengthOracle for Failing {
            type Error = Lost;
            fn peak_shear_strength_pa(&mut self, mu: f64, _s: f64) -> Result<f64, Lost> {
                if mu > 1.0 {
                    Err(Lost)
                } else {
                    Ok(f64::NAN)
                }
            }
        }
        let e =
            invert_friction(&mut Failing, 50e3, 20e3, &InversionSettings::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the shear test returned τ_f = NaN at μ = 0.05, σ = 50000 Pa; it must be finite"
        );
        let s = InversionSettings {
            mu_min: 1.1,
            mu_max: 1.2,
            ..Default::default()
        };
        let e = invert_friction(&mut Failing, 50e3, 20e3, &s).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the shear test failed at μ = 1.1, σ = 50000 Pa: servo lost the normal stress"
        );
    }

    #[test]
    fn bad_settings_and_targets_are_refused() {
        let s = InversionSettings {
            mu_max: 0.01,
            ..Default::default()
        };
        let e = invert_friction(&mut Linear, 50e3, 20e3, &s).unwrap_err();
        assert_eq!(
            e.to_string(),
            "InversionSettings.mu_max: 0.01 must be finite and above mu_min = 0.05"
        );
        let e = invert_friction(&mut Linear, 50e3, f64::NAN, &InversionSettings::default())
            .unwrap_err();
        assert!(matches!(e, InversionError::InvalidTarget { .. }));
    }
}
