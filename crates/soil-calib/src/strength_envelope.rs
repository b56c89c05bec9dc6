//! The macroscopic strength c′ (kPa) and φ′ of a DEM soil's micro-parameters, and the
//! micro-parameters that give a stated c′ and φ′: the calibration of a bonded material
//! as PFC users do it, on the virtual direct shear test ([`crate::direct_shear`]).
//!
//! The micro-parameters are the particle friction μ and the strength σ_b of the contact
//! bonds (tensile = shear, on the bond area π·min(rᵢ, rⱼ)², dem-core's linear contact
//! bond) made in the consolidated sample before it is sheared, as the slope's body is
//! bonded where it settled. Their envelope is the Mohr–Coulomb line through the peaks
//! at the lab's normal stresses (Gu et al. 2022, sect. 2.2 step 2, fig. 5a):
//!
//! ```text
//! τ_f(σₙ; μ, σ_b) = c′ + σₙ·tan φ′          (least squares over every σₙ and seed)
//! ```
//!
//! A DEM sample's peak scatters with its packing, so the envelope is measured on several
//! packings (seeds) at every stress: the pooled fit is the estimate and the spread of the
//! per-seed fits says how well it is known. The intercept is the least well known: over
//! σₙ = 50/100/200 kPa its standard error is ≈ 1.2 times that of one peak
//! (√(1/n + σ̄²/Sₓₓ)), so a cohesion much smaller than the peaks' scatter cannot be
//! told from zero at those stresses; [`StrengthEnvelope::c_spread_pa`] shows it.
//!
//! ## Measured (`cargo xtask strength`: 400 particles of 0.25–0.40 m, three seeds, μ = 0.5)
//!
//! ```text
//! σₙ (kPa)      σ_b (kPa)   c′ (kPa), seeds' range     φ′ (°), seeds' range   bonds made → left
//! 50/100/200        0        −3.8  (−10.7 … 0.4)       41.6 (39.3 … 42.7)
//! 50/100/200       25        −3.4  (−11.1 … 1.5)       41.6 (38.4 … 43.5)     8 602 → 0
//! 50/100/200      100        −0.8  (−7.2 … 6.2)        41.4 (37.9 … 44.4)     8 602 → 47
//! 50/100/200      400       107.5  (98.1 … 115.5)      30.3 (25.3 … 33.7)     8 602 → 965
//! 10/25/50          0        −0.4  (−3.1 … 2.0)        41.2 (36.5 … 45.1)
//! 10/25/50        400        82.8  (59.5 … 96.8)       49.0 (37.9 … 58.3)     8 149 → 3 686
//! ```
//!
//!
//! The ductile contact cohesion c_c (dem-core's `ContactCohesion`: a pull and a sliding
//! strength of c_c·π r̄² at every touching contact, never broken), μ = 0.5, three seeds:
//!
//! ```text
//! particles (m)   σₙ (kPa)     c_c (kPa)   c′ (kPa), seeds' range   φ′ (°), seeds' range
//! 0.40–0.55       10/25/50         0          0.6  (0.3 … 0.9)       41.1 (39.3 … 42.7)
//! 0.40–0.55       10/25/50        10          4.1  (2.4 … 5.4)       45.4 (44.1 … 46.7)
//! 0.40–0.55       10/25/50        20          7.8  (6.6 … 8.7)       47.2 (46.2 … 48.1)
//! 0.40–0.55       10/25/50        30         11.2  (9.9 … 12.4)      47.9 (47.7 … 48.0)
//! 0.25–0.40       10/25/50        20          5.5  (2.1 … 8.5)       47.4 (43.9 … 51.0)
//! 0.25–0.40       50/100/200       0 (μ 0.1)  2.0  (−8.0 … 11.5)     25.3, six seeds
//! 0.25–0.40       50/100/200       2 (μ 0.1)  4.0  (−5.2 … 11.1)     26.0, six seeds
//! 0.25–0.40       50/100/200      10 (μ 0.1) 12.5  (5.5 … 16.8)      27.1, six seeds
//! ```
//!
//! At a slope's stresses c′ grows about in proportion to c_c (≈ 0.37 c_c) and is known
//! to ±1–3 kPa on three packings; φ′ rises by 4–7° as well. The pull matters: sheared,
//! a packing dilates and opens its contacts, so a sliding strength alone acts as more
//! friction and hardly moves the intercept. The same common-packing comparison at
//! 50/100/200 kPa scatters by ±2–4 kPa per shear (the sheared packings part ways as
//! soon as anything differs), so there too a c′ of 1 kPa is below what the test
//! resolves, with bonds or with the contact cohesion.
//!
//! c′(σ_b) is far from linear: a bond weaker than the friction its contact already
//! carries (σ_b·π r² below μ·F_n) breaks before the peak and adds nothing, so up to
//! ≈ 100 kPa at these stresses the bonded intercept stays inside the unbonded one's
//! scatter, and a strong bond lowers φ′ at 50–200 kPa while it raises it at 10–50 kPa
//! (the envelope of a bonded packing is curved). The unbonded intercept of one packing
//! scatters by ±4–7 kPa and the pooled one of three by ±2–4 kPa: a cohesion of 1 kPa
//! (the paper's) is below what this test resolves at 50–200 kPa, and the calibration
//! refuses it rather than return a bond strength that the scatter chose.
//!
//! ## Calibration ([`calibrate_strength`])
//!
//! φ′ is set by μ and c′ by σ_b (or by c_c, [`CohesionBy`]). Each is found by regula falsi (Illinois) on its own
//! monotone relation, the other held: μ on tan φ′(μ) in [`StrengthCalibrationSettings::mu_bracket`],
//! then σ_b on c′(σ_b) in [0, [`StrengthCalibrationSettings::bond_max_pa`]] (refused
//! when the target is within the scatter of the unbonded packings' intercepts, which
//! needs two seeds or more to be seen), then μ
//! again with the bonds (bonds that survive the peak add to the slope too), until both
//! are within tolerance. A target the bracket cannot reach, or one not met within
//! [`StrengthCalibrationSettings::max_rounds`], is an error that says which and how
//! far; it never returns micro-parameters that miss the target silently.

use crate::direct_shear::{
    peak_strength_pa, prepare_sample, DirectShearError, DirectShearResult, DirectShearSettings,
    PreparedSample,
};
use crate::mohr_coulomb::{fit_mohr_coulomb, MohrCoulombFit};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The micro-parameters whose strength is measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MicroParameters {
    /// Particle friction coefficient μ (≥ 0).
    pub particle_friction: f64,
    /// Contact bond strength σ_b, tensile = shear, Pa (≥ 0; 0: no bonds).
    pub bond_strength_pa: f64,
    /// Contact cohesion c_c (dem-core's `ContactCohesion`, ductile), Pa (≥ 0; 0: none).
    #[serde(default)]
    pub contact_cohesion_pa: f64,
}

impl MicroParameters {
    /// Friction alone: no bonds, no cohesion.
    pub fn frictional(particle_friction: f64) -> Self {
        MicroParameters {
            particle_friction,
            bond_strength_pa: 0.0,
            contact_cohesion_pa: 0.0,
        }
    }
}

/// The envelope of one set of micro-parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrengthEnvelope {
    /// What was sheared.
    pub micro: MicroParameters,
    /// The line through every peak of every seed: c′ (Pa) and φ′.
    pub pooled: MohrCoulombFit,
    /// The line of each seed's peaks, in seed order.
    pub per_seed: Vec<MohrCoulombFit>,
    /// Smallest and largest c′ of the seeds' lines, Pa.
    pub c_spread_pa: (f64, f64),
    /// Smallest and largest φ′ of the seeds' lines, degrees.
    pub phi_spread_deg: (f64, f64),
    /// Mean peak τ over the seeds at each normal stress (in the order given), Pa.
    pub mean_peak_pa: Vec<f64>,
    /// Bonds made before shearing, summed over every test.
    pub bonds_made: usize,
    /// Bonds intact at the end of the shears, summed over every test.
    pub bonds_left: usize,
    /// Every shear, seed-major.
    pub runs: Vec<DirectShearSummary>,
}

impl StrengthEnvelope {
    /// The envelope in one line: `c′ = … kPa (…, …), φ′ = …° (…, …), bonds made → left`,
    /// each figure followed by the packings' range.
    pub fn summary(&self) -> String {
        format!(
            "c′ = {:.2} kPa (packings {:.2} … {:.2}), φ′ = {:.2}° (packings {:.2} … {:.2}), \
             bonds {} → {}",
            self.pooled.c_pa / 1e3,
            self.c_spread_pa.0 / 1e3,
            self.c_spread_pa.1 / 1e3,
            self.pooled.phi_deg,
            self.phi_spread_deg.0,
            self.phi_spread_deg.1,
            self.bonds_made,
            self.bonds_left
        )
    }
}

/// The figures of one shear kept in an envelope (its curve is dropped).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DirectShearSummary {
    /// Packing seed.
    pub seed: u64,
    /// Normal stress, Pa.
    pub normal_stress_pa: f64,
    /// Peak τ, Pa.
    pub peak_shear_stress_pa: f64,
    /// Bonds made before shearing.
    pub bonds_made: usize,
    /// Bonds intact at the end.
    pub bonds_left: usize,
    /// Largest servo error over the shear, relative.
    pub normal_stress_error_max_rel: f64,
    /// Wall time, s.
    pub seconds: f64,
}

/// What measures the envelope of a set of micro-parameters: the DEM's
/// [`StrengthSamples`], or a closed form standing in for it.
pub trait EnvelopeOracle {
    /// c′ (Pa) and tan φ′ of `micro` as one pooled line, with whatever else is known.
    fn envelope(&self, micro: MicroParameters) -> Result<StrengthEnvelope, DirectShearError>;
}

impl EnvelopeOracle for StrengthSamples {
    fn envelope(&self, micro: MicroParameters) -> Result<StrengthEnvelope, DirectShearError> {
        StrengthSamples::envelope(self, micro)
    }
}

/// Consolidated samples, one per (seed, normal stress): every envelope shears copies
/// of the same ones, so two micro-parameter sets are compared on the same packings.
#[derive(Debug, Clone)]
pub struct StrengthSamples {
    settings: DirectShearSettings,
    stresses_pa: Vec<f64>,
    seeds: Vec<u64>,
    /// Seed-major: `samples[k * stresses.len() + i]` is seed k at stress i.
    samples: Vec<PreparedSample>,
}

impl StrengthSamples {
    /// Consolidates a sample at every stress for every seed (`settings.seed` is
    /// replaced by each), in parallel on the current rayon pool. Two distinct stresses
    /// and one seed at least.
    pub fn prepare(
        settings: &DirectShearSettings,
        stresses_pa: &[f64],
        seeds: &[u64],
    ) -> Result<Self, DirectShearError> {
        let mut distinct = stresses_pa.to_vec();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        if distinct.len() < 2 || distinct.len() != stresses_pa.len() {
            return Err(DirectShearError::Invalid {
                field: "normal_stresses_pa",
                value: format!("{stresses_pa:?}"),
                problem: "an envelope needs two or more distinct normal stresses, each once".into(),
            });
        }
        if seeds.is_empty() {
            return Err(DirectShearError::Invalid {
                field: "seeds",
                value: "[]".into(),
                problem: "give at least one packing seed".into(),
            });
        }
        let jobs: Vec<(u64, f64)> = seeds
            .iter()
            .flat_map(|&seed| stresses_pa.iter().map(move |&s| (seed, s)))
            .collect();
        let samples = jobs
            .par_iter()
            .map(|&(seed, sigma)| prepare_sample(&DirectShearSettings { seed, ..*settings }, sigma))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(StrengthSamples {
            settings: *settings,
            stresses_pa: stresses_pa.to_vec(),
            seeds: seeds.to_vec(),
            samples,
        })
    }

    /// The normal stresses, Pa.
    pub fn stresses_pa(&self) -> &[f64] {
        &self.stresses_pa
    }

    /// The packing seeds.
    pub fn seeds(&self) -> &[u64] {
        &self.seeds
    }

    /// The shear box settings (their `seed` is the first of [`StrengthSamples::seeds`]
    /// only by chance: each sample has its own).
    pub fn settings(&self) -> &DirectShearSettings {
        &self.settings
    }

    /// Shears every sample with `micro` (in parallel) and fits the envelopes. A curve
    /// that did not peak is an error, as for the friction calibration.
    pub fn envelope(&self, micro: MicroParameters) -> Result<StrengthEnvelope, DirectShearError> {
        let results: Vec<DirectShearResult> = self
            .samples
            .par_iter()
            .map(|p| {
                p.shear_with_strength(
                    micro.particle_friction,
                    micro.bond_strength_pa,
                    micro.contact_cohesion_pa,
                )
            })
            .collect::<Result<_, _>>()?;
        let n = self.stresses_pa.len();
        let mut peaks = Vec::with_capacity(results.len());
        for r in &results {
            peaks.push(peak_strength_pa(r)?);
        }
        let sigmas: Vec<f64> = (0..results.len())
            .map(|j| self.stresses_pa[j % n])
            .collect();
        let pooled = fit_mohr_coulomb(&sigmas, &peaks).map_err(DirectShearError::Envelope)?;
        let per_seed = peaks
            .chunks(n)
            .map(|t| fit_mohr_coulomb(&self.stresses_pa, t).map_err(DirectShearError::Envelope))
            .collect::<Result<Vec<_>, _>>()?;
        let spread = |f: &dyn Fn(&MohrCoulombFit) -> f64| {
            per_seed
                .iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                })
        };
        let mean_peak_pa = (0..n)
            .map(|i| peaks.iter().skip(i).step_by(n).sum::<f64>() / self.seeds.len() as f64)
            .collect();
        let runs: Vec<DirectShearSummary> = results
            .iter()
            .enumerate()
            .map(|(j, r)| DirectShearSummary {
                seed: self.seeds[j / n],
                normal_stress_pa: r.normal_stress_pa,
                peak_shear_stress_pa: r.peak_shear_stress_pa,
                bonds_made: r.bonds_made,
                bonds_left: r.bonds_left,
                normal_stress_error_max_rel: r.normal_stress_error_max_rel,
                seconds: r.seconds,
            })
            .collect();
        Ok(StrengthEnvelope {
            micro,
            c_spread_pa: spread(&|f| f.c_pa),
            phi_spread_deg: spread(&|f| f.phi_deg),
            pooled,
            per_seed,
            mean_peak_pa,
            bonds_made: runs.iter().map(|r| r.bonds_made).sum(),
            bonds_left: runs.iter().map(|r| r.bonds_left).sum(),
            runs,
        })
    }
}

/// What a strength calibration aims at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StrengthTarget {
    /// Effective cohesion c′, Pa (≥ 0).
    pub cohesion_pa: f64,
    /// Effective friction angle φ′, degrees, in (0, 90).
    pub friction_angle_deg: f64,
}

impl StrengthTarget {
    /// Checks the target; the error names the field.
    pub fn validate(&self) -> Result<(), StrengthCalibrationError> {
        check_cohesion_target(self.cohesion_pa)?;
        let phi = self.friction_angle_deg;
        if !(phi.is_finite() && phi > 0.0 && phi < 90.0) {
            return Err(StrengthCalibrationError::InvalidTarget {
                field: "friction_angle_deg",
                value: phi,
                problem: "φ′ is an angle in (0°, 90°)",
            });
        }
        Ok(())
    }
}

/// How a strength calibration searches.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StrengthCalibrationSettings {
    /// Bracket of the particle friction searched for φ′. Default (0.01, 1.0).
    pub mu_bracket: (f64, f64),
    /// Which micro-parameter sets c′. Default [`CohesionBy::Bonds`].
    #[serde(default)]
    pub cohesion_by: CohesionBy,
    /// Largest bond strength σ_b (or contact cohesion c_c) searched for c′, Pa.
    /// Default 1 MPa.
    pub bond_max_pa: f64,
    /// Accepted |c′ − target|, Pa. Default 100 (10 % of the paper's 1 kPa).
    pub cohesion_tolerance_pa: f64,
    /// Accepted |φ′ − target|, degrees. Default 0.5.
    pub friction_angle_tolerance_deg: f64,
    /// Evaluations inside the bracket per search (regula falsi). Default 6.
    pub root_steps: usize,
    /// Rounds of (μ, then σ_b). Default 3.
    pub max_rounds: usize,
}

impl Default for StrengthCalibrationSettings {
    fn default() -> Self {
        StrengthCalibrationSettings {
            mu_bracket: (0.01, 1.0),
            cohesion_by: CohesionBy::Bonds,
            bond_max_pa: 1e6,
            cohesion_tolerance_pa: 100.0,
            friction_angle_tolerance_deg: 0.5,
            root_steps: 6,
            max_rounds: 3,
        }
    }
}

/// The micro-parameter a strength calibration searches for c′.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum CohesionBy {
    /// The strength σ_b of brittle contact bonds made before shearing.
    #[default]
    Bonds,
    /// The ductile contact cohesion c_c (dem-core's `ContactCohesion`).
    ContactCohesion,
}

impl CohesionBy {
    /// `micro` with this micro-parameter set to `pa` and the other cohesive one 0.
    pub fn with(self, micro: MicroParameters, pa: f64) -> MicroParameters {
        match self {
            CohesionBy::Bonds => MicroParameters {
                bond_strength_pa: pa,
                contact_cohesion_pa: 0.0,
                ..micro
            },
            CohesionBy::ContactCohesion => MicroParameters {
                bond_strength_pa: 0.0,
                contact_cohesion_pa: pa,
                ..micro
            },
        }
    }

    /// This micro-parameter's value in `micro`, Pa.
    pub fn strength_of(self, micro: &MicroParameters) -> f64 {
        match self {
            CohesionBy::Bonds => micro.bond_strength_pa,
            CohesionBy::ContactCohesion => micro.contact_cohesion_pa,
        }
    }

    /// Its symbol, for messages.
    pub fn name(self) -> &'static str {
        match self {
            CohesionBy::Bonds => "σ_b (Pa)",
            CohesionBy::ContactCohesion => "c_c (Pa)",
        }
    }
}

/// The calibrated micro-parameters and how they were found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrengthCalibration {
    /// The target.
    pub target: StrengthTarget,
    /// The micro-parameters found.
    pub micro: MicroParameters,
    /// Their envelope (the pooled c′ and φ′ are the calibrated ones).
    pub envelope: StrengthEnvelope,
    /// Every envelope measured, in order.
    pub history: Vec<(MicroParameters, f64, f64)>,
}

/// Why a strength calibration failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StrengthCalibrationError {
    /// The target is out of range.
    #[error("target {field} = {value}: {problem}")]
    InvalidTarget {
        /// `cohesion_pa` or `friction_angle_deg`.
        field: &'static str,
        /// The value.
        value: f64,
        /// What is accepted.
        problem: &'static str,
    },
    /// A shear failed.
    #[error("the direct shear test failed: {0}")]
    Shear(#[from] DirectShearError),
    /// The bracket does not contain the target.
    #[error(
        "{what} = {target} is outside what the bracket reaches ({low:.4} at {param} = {lo}, \
         {high:.4} at {param} = {hi}); {advice}"
    )]
    OutOfReach {
        /// The quantity aimed at (`c′ (Pa)` or `φ′ (°)`).
        what: &'static str,
        /// Its target.
        target: f64,
        /// The micro-parameter searched.
        param: &'static str,
        /// The bracket's ends.
        lo: f64,
        /// The bracket's ends.
        hi: f64,
        /// The quantity at each end.
        low: f64,
        /// The quantity at each end.
        high: f64,
        /// What to do.
        advice: &'static str,
    },
    /// The target cohesion is within the scatter of the unbonded samples' intercepts:
    /// no bond strength can be told to give it.
    #[error(
        "c′ = {target_pa:.0} Pa is within the scatter of the unbonded samples' intercept \
         ({unbonded_pa:.0} Pa pooled, {:.0} … {:.0} Pa over {seeds} packings): the direct shear at \
         these normal stresses cannot resolve it; shear at lower normal stresses (the slope's), \
         or with more particles, or state the bond strength and report the c′ it gives",
        spread_pa.0,
        spread_pa.1
    )]
    BelowResolution {
        /// Target c′, Pa.
        target_pa: f64,
        /// The unbonded pooled intercept, Pa.
        unbonded_pa: f64,
        /// Its per-seed range, Pa.
        spread_pa: (f64, f64),
        /// Packings.
        seeds: usize,
    },
    /// Not within tolerance after every round.
    #[error(
        "not converged after {rounds} rounds: c′ = {c_pa:.0} Pa (target {target_c_pa:.0} ± \
         {tol_c_pa:.0}), φ′ = {phi_deg:.2}° (target {target_phi_deg:.2} ± {tol_phi_deg:.2}) at μ = \
         {mu:.4}, {param} = {bond_pa:.0}; the samples' scatter may exceed the tolerance: use more \
         seeds or particles, or a wider tolerance"
    )]
    NotConverged {
        /// Rounds run.
        rounds: usize,
        /// c′ reached, Pa.
        c_pa: f64,
        /// Target c′, Pa.
        target_c_pa: f64,
        /// Tolerance, Pa.
        tol_c_pa: f64,
        /// φ′ reached.
        phi_deg: f64,
        /// Target φ′.
        target_phi_deg: f64,
        /// Tolerance.
        tol_phi_deg: f64,
        /// Last μ.
        mu: f64,
        /// The cohesive micro-parameter searched (`σ_b (Pa)` or `c_c (Pa)`).
        param: &'static str,
        /// Its last value, Pa.
        bond_pa: f64,
    },
}

/// Finds (μ, σ_b) whose pooled envelope on `samples` has the target c′ and φ′ (module
/// docs). `on_envelope` hears of every envelope measured.
pub fn calibrate_strength(
    samples: &dyn EnvelopeOracle,
    target: StrengthTarget,
    settings: &StrengthCalibrationSettings,
    on_envelope: &mut dyn FnMut(&StrengthEnvelope),
) -> Result<StrengthCalibration, StrengthCalibrationError> {
    target.validate()?;
    // The unbonded envelope at the μ of the first round is both the φ′ search's answer
    // and the c′ search's lower end: the memo shears it once.
    let memo = Measured::new(samples, on_envelope);
    let measure = |micro| memo.measure(micro);
    let tan_target = target.friction_angle_deg.to_radians().tan();
    let phi_tol = settings.friction_angle_tolerance_deg.to_radians();
    // tan φ′ tolerance from the angle's: d(tan φ) = dφ / cos² φ.
    let tan_tol = phi_tol / target.friction_angle_deg.to_radians().cos().powi(2);
    let mut micro = MicroParameters::frictional(settings.mu_bracket.0);
    let by = settings.cohesion_by;
    let mut last = None;
    for round in 0..settings.max_rounds {
        // φ′ from μ with the bonds or the cohesion held.
        let held = micro;
        let (mu, e) = find_root(
            settings.mu_bracket,
            settings.root_steps,
            tan_target,
            tan_tol,
            |mu| {
                let e = measure(MicroParameters {
                    particle_friction: mu,
                    ..held
                })?;
                Ok((e.pooled.tan_phi, e))
            },
            |lo, hi, low, high| StrengthCalibrationError::OutOfReach {
                what: "tan φ′",
                target: tan_target,
                param: "μ",
                lo,
                hi,
                low,
                high,
                advice: "widen mu_bracket, or check that the rolling resistance is the slope \
                         model's (it raises φ′ at a given μ)",
            },
        )?;
        micro.particle_friction = mu;
        if round == 0 {
            // The first envelope at μ is unbonded: the seeds' scatter of its intercept is
            // the resolution of c′.
            check_resolution(&e, target.cohesion_pa)?;
        }
        // c′ from σ_b (or c_c) with μ held, unless it is already there.
        let (strength, e) =
            if (e.pooled.c_pa - target.cohesion_pa).abs() <= settings.cohesion_tolerance_pa {
                (by.strength_of(&held), e)
            } else {
                search_cohesion(&measure, mu, target.cohesion_pa, settings)?
            };
        micro = by.with(micro, strength);
        let c_ok = (e.pooled.c_pa - target.cohesion_pa).abs() <= settings.cohesion_tolerance_pa;
        let phi_ok = (e.pooled.phi_deg - target.friction_angle_deg).abs()
            <= settings.friction_angle_tolerance_deg;
        if c_ok && phi_ok {
            return Ok(StrengthCalibration {
                target,
                micro,
                envelope: e,
                history: memo.history(),
            });
        }
        last = Some((round + 1, e));
    }
    let (rounds, e) = last.ok_or(StrengthCalibrationError::InvalidTarget {
        field: "max_rounds",
        value: 0.0,
        problem: "at least one round",
    })?;
    Err(StrengthCalibrationError::NotConverged {
        rounds,
        c_pa: e.pooled.c_pa,
        target_c_pa: target.cohesion_pa,
        tol_c_pa: settings.cohesion_tolerance_pa,
        phi_deg: e.pooled.phi_deg,
        target_phi_deg: target.friction_angle_deg,
        tol_phi_deg: settings.friction_angle_tolerance_deg,
        mu: micro.particle_friction,
        param: by.name(),
        bond_pa: by.strength_of(&micro),
    })
}

/// Refuses a target c′ that is not a finite stress ≥ 0 Pa, naming `cohesion_pa`.
fn check_cohesion_target(cohesion_pa: f64) -> Result<(), StrengthCalibrationError> {
    if cohesion_pa.is_finite() && cohesion_pa >= 0.0 {
        return Ok(());
    }
    Err(StrengthCalibrationError::InvalidTarget {
        field: "cohesion_pa",
        value: cohesion_pa,
        problem: "c′ is a finite stress ≥ 0 Pa",
    })
}

/// Every envelope a calibration has measured: a point two searches share is sheared
/// once, and each new one is told to the caller's `on_envelope`.
struct Measured<'a> {
    samples: &'a dyn EnvelopeOracle,
    on_envelope: std::cell::RefCell<&'a mut dyn FnMut(&StrengthEnvelope)>,
    done: std::cell::RefCell<Vec<StrengthEnvelope>>,
}

impl<'a> Measured<'a> {
    fn new(
        samples: &'a dyn EnvelopeOracle,
        on_envelope: &'a mut dyn FnMut(&StrengthEnvelope),
    ) -> Self {
        Measured {
            samples,
            on_envelope: std::cell::RefCell::new(on_envelope),
            done: Default::default(),
        }
    }

    /// The envelope of `micro`, sheared unless it was already.
    fn measure(&self, micro: MicroParameters) -> Result<StrengthEnvelope, DirectShearError> {
        if let Some(e) = self.done.borrow().iter().find(|e| e.micro == micro) {
            return Ok(e.clone());
        }
        let e = self.samples.envelope(micro)?;
        (self.on_envelope.borrow_mut())(&e);
        self.done.borrow_mut().push(e.clone());
        Ok(e)
    }

    /// (micro-parameters, c′ Pa, φ′ °) of every envelope, in the order measured.
    fn history(&self) -> Vec<(MicroParameters, f64, f64)> {
        self.done
            .borrow()
            .iter()
            .map(|e| (e.micro, e.pooled.c_pa, e.pooled.phi_deg))
            .collect()
    }
}

/// Refuses a target c′ within half the frictional packings' spread of their intercept
/// (`frictional` is the envelope without bonds or cohesion).
fn check_resolution(
    frictional: &StrengthEnvelope,
    target_pa: f64,
) -> Result<(), StrengthCalibrationError> {
    let e = frictional;
    let half = 0.5 * (e.c_spread_pa.1 - e.c_spread_pa.0);
    if (target_pa - e.pooled.c_pa).abs() <= half {
        return Err(StrengthCalibrationError::BelowResolution {
            target_pa,
            unbonded_pa: e.pooled.c_pa,
            spread_pa: e.c_spread_pa,
            seeds: e.per_seed.len(),
        });
    }
    Ok(())
}

/// The c′ search at friction `mu`: regula falsi on c′(σ_b) or c′(c_c) over
/// [0, `bond_max_pa`] to within `cohesion_tolerance_pa` of `target_pa`.
fn search_cohesion(
    measure: &dyn Fn(MicroParameters) -> Result<StrengthEnvelope, DirectShearError>,
    mu: f64,
    target_pa: f64,
    settings: &StrengthCalibrationSettings,
) -> Result<(f64, StrengthEnvelope), StrengthCalibrationError> {
    let by = settings.cohesion_by;
    find_root(
        (0.0, settings.bond_max_pa),
        settings.root_steps,
        target_pa,
        settings.cohesion_tolerance_pa,
        |b| {
            let e = measure(by.with(MicroParameters::frictional(mu), b))?;
            Ok((e.pooled.c_pa, e))
        },
        |lo, hi, low, high| StrengthCalibrationError::OutOfReach {
            what: "c′ (Pa)",
            target: target_pa,
            param: by.name(),
            lo,
            hi,
            low,
            high,
            advice: "raise bond_max_pa; a c′ below the unbonded sample's intercept \
                                 is within its scatter: check c_spread_pa",
        },
    )
}

/// Finds the contact cohesion c_c (or bond strength, [`StrengthCalibrationSettings::cohesion_by`])
/// whose pooled envelope on `samples` at the particle friction `mu` has the c′
/// `target_pa` (Pa), φ′ left to what μ and the cohesion give: the calibration of a
/// scenario that states its soil's c′ and takes its friction from μ(w). Refused, as in
/// [`calibrate_strength`], when the target is within the frictional packings' scatter.
/// The search stops within `cohesion_tolerance_pa` of the target or after `root_steps`
/// evaluations and returns the envelope measured nearest the target: the caller checks
/// `envelope.pooled.c_pa` against its tolerance (a noisy c′(c_c) can end outside it).
/// `on_envelope` hears of every envelope measured.
pub fn calibrate_cohesion(
    samples: &dyn EnvelopeOracle,
    mu: f64,
    target_pa: f64,
    settings: &StrengthCalibrationSettings,
    on_envelope: &mut dyn FnMut(&StrengthEnvelope),
) -> Result<StrengthCalibration, StrengthCalibrationError> {
    check_cohesion_target(target_pa)?;
    if !(mu.is_finite() && mu >= 0.0) {
        return Err(StrengthCalibrationError::InvalidTarget {
            field: "particle_friction",
            value: mu,
            problem: "μ is a finite coefficient ≥ 0",
        });
    }
    let memo = Measured::new(samples, on_envelope);
    let measure = |micro| memo.measure(micro);
    check_resolution(&measure(MicroParameters::frictional(mu))?, target_pa)?;
    let (strength, e) = search_cohesion(&measure, mu, target_pa, settings)?;
    // φ′ is not searched: the target records the one μ and the cohesion give.
    let target = StrengthTarget {
        cohesion_pa: target_pa,
        friction_angle_deg: e.pooled.phi_deg,
    };
    let history = memo.history();
    Ok(StrengthCalibration {
        target,
        micro: settings
            .cohesion_by
            .with(MicroParameters::frictional(mu), strength),
        envelope: e,
        history,
    })
}

/// A root of an increasing `f` (value, payload) at `target` on [lo, hi] by regula
/// falsi with the Illinois modification (the end kept twice has its value's distance
/// halved), stopping when a value is within `tol` of the target or after `steps`
/// evaluations inside; returns the point measured nearest the target, with its
/// payload. The ends are measured first; a target outside them is
/// `out_of_reach(lo, hi, f(lo), f(hi))`.
fn find_root<T>(
    (lo, hi): (f64, f64),
    steps: usize,
    target: f64,
    tol: f64,
    mut f: impl FnMut(f64) -> Result<(f64, T), DirectShearError>,
    out_of_reach: impl Fn(f64, f64, f64, f64) -> StrengthCalibrationError,
) -> Result<(f64, T), StrengthCalibrationError> {
    let (fa, pa) = f(lo)?;
    let (fb, pb) = f(hi)?;
    if !(fa - tol <= target && target <= fb + tol) {
        return Err(out_of_reach(lo, hi, fa, fb));
    }
    let mut best = if (fa - target).abs() <= (fb - target).abs() {
        (lo, fa, pa)
    } else {
        (hi, fb, pb)
    };
    let (mut a, mut b) = (lo, hi);
    let (mut ga, mut gb) = (fa - target, fb - target);
    let mut side = 0i8;
    for _ in 0..steps {
        if (best.1 - target).abs() <= tol {
            break;
        }
        let m = if gb - ga > 0.0 {
            (a - ga * (b - a) / (gb - ga)).clamp(a, b)
        } else {
            0.5 * (a + b)
        };
        let (fm, pm) = f(m)?;
        let gm = fm - target;
        if gm.abs() < (best.1 - target).abs() {
            best = (m, fm, pm);
        }
        if gm < 0.0 {
            (a, ga) = (m, gm);
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        } else {
            (b, gb) = (m, gm);
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        }
    }
    Ok((best.0, best.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed-form soil: tan φ′ = 0.2 + 0.5 μ − 10⁻⁷ σ_b/Pa and c′ = 0.25 σ_b + 2 kPa·μ,
    /// sampled at 50/100/200 kPa and fitted as the DEM's envelopes are; the coupling
    /// terms make one round of (μ, then σ_b) miss and the next one fix it.
    struct ClosedForm;

    impl ClosedForm {
        /// Bonds and contact cohesion act alike here (their sum).
        fn line(m: MicroParameters) -> (f64, f64) {
            let b = m.bond_strength_pa + m.contact_cohesion_pa;
            let tan_phi = 0.2 + 0.5 * m.particle_friction - 1e-7 * b;
            let c = 0.25 * b + 2e3 * m.particle_friction;
            (c, tan_phi)
        }
    }

    impl EnvelopeOracle for ClosedForm {
        fn envelope(&self, micro: MicroParameters) -> Result<StrengthEnvelope, DirectShearError> {
            let (c, t) = Self::line(micro);
            let sigma = [5e4, 1e5, 2e5];
            let tau: Vec<f64> = sigma.iter().map(|s| c + s * t).collect();
            let pooled = fit_mohr_coulomb(&sigma, &tau).map_err(DirectShearError::Envelope)?;
            Ok(StrengthEnvelope {
                micro,
                c_spread_pa: (pooled.c_pa, pooled.c_pa),
                phi_spread_deg: (pooled.phi_deg, pooled.phi_deg),
                per_seed: vec![pooled.clone()],
                pooled,
                mean_peak_pa: tau,
                bonds_made: 0,
                bonds_left: 0,
                runs: Vec::new(),
            })
        }
    }

    #[test]
    fn the_calibration_finds_the_micro_parameters_of_a_closed_form_soil() {
        for by in [CohesionBy::Bonds, CohesionBy::ContactCohesion] {
            closed_form_soil_by(by);
        }
    }

    fn closed_form_soil_by(by: CohesionBy) {
        let target = StrengthTarget {
            cohesion_pa: 1e3,
            friction_angle_deg: 20.0,
        };
        let settings = StrengthCalibrationSettings {
            cohesion_by: by,
            cohesion_tolerance_pa: 10.0,
            friction_angle_tolerance_deg: 0.01,
            root_steps: 40,
            ..StrengthCalibrationSettings::default()
        };
        let cal = calibrate_strength(&ClosedForm, target, &settings, &mut |_| {}).unwrap();
        // Only the micro-parameter asked for is searched.
        let other = match by {
            CohesionBy::Bonds => cal.micro.contact_cohesion_pa,
            CohesionBy::ContactCohesion => cal.micro.bond_strength_pa,
        };
        assert_eq!(other, 0.0, "{by:?}: {:?}", cal.micro);
        let (c, t) = ClosedForm::line(cal.micro);
        assert!((c - 1e3).abs() <= 10.0, "c′ = {c} Pa");
        assert!((t.atan().to_degrees() - 20.0).abs() <= 0.01, "tan φ′ = {t}");
        // The exact solution of the two linear equations.
        let tan20 = 20f64.to_radians().tan();
        // μ = (tan20 − 0.2 + 1e-7 σ_b)/0.5, σ_b = (1e3 − 2e3 μ)/0.25.
        let sb = (1e3 - 4e3 * (tan20 - 0.2)) / (0.25 + 4e3 * 1e-7);
        let mu = (tan20 - 0.2 + 1e-7 * sb) / 0.5;
        assert!(
            (by.strength_of(&cal.micro) - sb).abs() < 50.0,
            "{cal:?} vs σ_b {sb}"
        );
        assert!((cal.micro.particle_friction - mu).abs() < 1e-3, "μ {mu}");
        assert!(cal.history.len() >= 4, "every envelope is in the history");
        // No point is sheared twice: the unbonded envelope at the first round's μ ends the
        // φ′ search and starts the c′ search.
        for (k, a) in cal.history.iter().enumerate() {
            assert!(
                cal.history[..k].iter().all(|b| b.0 != a.0),
                "{:?} measured twice",
                a.0
            );
        }
    }

    #[test]
    fn the_cohesion_alone_is_found_at_a_given_friction() {
        let settings = StrengthCalibrationSettings {
            cohesion_by: CohesionBy::ContactCohesion,
            cohesion_tolerance_pa: 10.0,
            root_steps: 40,
            ..StrengthCalibrationSettings::default()
        };
        let cal = calibrate_cohesion(&ClosedForm, 0.4, 5e3, &settings, &mut |_| {}).unwrap();
        // c′ = 0.25 c_c + 2 kPa·μ ⇒ c_c = (5e3 − 800)/0.25 = 16 800 Pa.
        assert!(
            (cal.micro.contact_cohesion_pa - 16_800.0).abs() < 50.0,
            "{cal:?}"
        );
        assert_eq!(
            (cal.micro.particle_friction, cal.micro.bond_strength_pa),
            (0.4, 0.0)
        );
        let (_, t) = ClosedForm::line(cal.micro);
        assert!((cal.target.friction_angle_deg - t.atan().to_degrees()).abs() < 1e-9);
        let e = calibrate_cohesion(&Scattered, 0.4, 1e3, &settings, &mut |_| {}).unwrap_err();
        assert!(
            matches!(e, StrengthCalibrationError::BelowResolution { .. }),
            "{e}"
        );
        let e = calibrate_cohesion(&ClosedForm, f64::NAN, 5e3, &settings, &mut |_| {}).unwrap_err();
        assert!(e.to_string().contains("particle_friction"), "{e}");
        let e = calibrate_cohesion(&ClosedForm, 0.4, -1.0, &settings, &mut |_| {}).unwrap_err();
        assert!(e.to_string().contains("cohesion_pa"), "{e}");
    }

    /// The closed form with the intercepts of its packings spread by ±2 kPa.
    struct Scattered;

    impl EnvelopeOracle for Scattered {
        fn envelope(&self, micro: MicroParameters) -> Result<StrengthEnvelope, DirectShearError> {
            let mut e = ClosedForm.envelope(micro)?;
            e.c_spread_pa = (e.pooled.c_pa - 2e3, e.pooled.c_pa + 2e3);
            Ok(e)
        }
    }

    #[test]
    fn a_cohesion_inside_the_unbonded_scatter_is_refused() {
        let target = StrengthTarget {
            cohesion_pa: 1e3,
            friction_angle_deg: 20.0,
        };
        let e = calibrate_strength(
            &Scattered,
            target,
            &StrengthCalibrationSettings::default(),
            &mut |_| {},
        )
        .unwrap_err();
        assert!(
            matches!(e, StrengthCalibrationError::BelowResolution { .. }),
            "{e}"
        );
        // Far above the scatter it calibrates.
        let cal = calibrate_strength(
            &Scattered,
            StrengthTarget {
                cohesion_pa: 50e3,
                ..target
            },
            &StrengthCalibrationSettings::default(),
            &mut |_| {},
        )
        .unwrap();
        assert!((cal.envelope.pooled.c_pa - 50e3).abs() <= 100.0, "{cal:?}");
    }

    #[test]
    fn an_unreachable_cohesion_and_a_tolerance_too_tight_are_errors() {
        let target = StrengthTarget {
            cohesion_pa: 1e6,
            friction_angle_deg: 20.0,
        };
        let e = calibrate_strength(
            &ClosedForm,
            target,
            &StrengthCalibrationSettings {
                bond_max_pa: 1e5,
                ..StrengthCalibrationSettings::default()
            },
            &mut |_| {},
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                StrengthCalibrationError::OutOfReach {
                    param: "σ_b (Pa)",
                    ..
                }
            ),
            "{e}"
        );
        let tight = StrengthCalibrationSettings {
            cohesion_tolerance_pa: 1e-9,
            friction_angle_tolerance_deg: 1e-12,
            root_steps: 2,
            max_rounds: 1,
            ..StrengthCalibrationSettings::default()
        };
        let e = calibrate_strength(
            &ClosedForm,
            StrengthTarget {
                cohesion_pa: 1e3,
                friction_angle_deg: 20.0,
            },
            &tight,
            &mut |_| {},
        )
        .unwrap_err();
        assert!(
            e.to_string().starts_with("not converged after 1 rounds"),
            "{e}"
        );
    }

    #[test]
    fn regula_falsi_finds_the_root_of_an_increasing_function() {
        let (x, v) = find_root(
            (0.0, 1.0),
            30,
            0.3,
            1e-12,
            |x| Ok((x * x, x * x)),
            |_, _, _, _| panic!("0.3 is inside [0, 1]"),
        )
        .unwrap();
        assert!((x - 0.3f64.sqrt()).abs() < 1e-8, "{x}");
        assert!((v - 0.3).abs() < 1e-8);
    }

    #[test]
    fn a_target_outside_the_bracket_is_named() {
        let e = find_root(
            (0.0, 1.0),
            5,
            2.0,
            1e-3,
            |x| Ok((x, ())),
            |lo, hi, low, high| StrengthCalibrationError::OutOfReach {
                what: "c′ (Pa)",
                target: 2.0,
                param: "σ_b (Pa)",
                lo,
                hi,
                low,
                high,
                advice: "raise bond_max_pa",
            },
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("c′ (Pa) = 2 is outside"), "{e}");
    }

    #[test]
    fn bad_targets_are_refused_by_field() {
        for (c, phi, field) in [
            (-1.0, 20.0, "cohesion_pa"),
            (f64::NAN, 20.0, "cohesion_pa"),
            (1e3, 0.0, "friction_angle_deg"),
            (1e3, 90.0, "friction_angle_deg"),
        ] {
            let t = StrengthTarget {
                cohesion_pa: c,
                friction_angle_deg: phi,
            };
            let e = t.validate().unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
