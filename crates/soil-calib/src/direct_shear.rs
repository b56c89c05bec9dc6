//! The virtual direct shear test on dem-core: a split box of walls, a servo-controlled
//! platen, and the peak shear strength τ_f(μ, σₙ) that the calibration inverts.
//!
//! Gu et al. (2022), sect. 2.2 step (3) and sect. 3.3, Fig. 5a: a DEM model of the lab
//! direct shear test, run at σₙ = 50, 100 and 200 kPa; the Mohr–Coulomb line through the
//! peaks gave their c = 1 kPa, φ = 20° ([`crate::mohr_coulomb`]), and the particle
//! friction that reproduces each lab strength gave eq. 10 ([`crate::inversion`]).
//!
//! ## Geometry (x: shear direction, z: up)
//!
//! ```text
//!            ┌═════ platen (servo, moves in z only) ═════┐            z = H
//!            │            upper half (fixed)             │
//!            │                                           │═══════     upper flange
//!     ═══════│- - - - - - - - shear plane - - - - - - - -│            z = H/2
//!   lower    │         lower half (moves +x at v)        │
//!   flange   └───────────────────────────────────────────┘            z = 0
//!            x = 0 (+u)                              x = L (+u)
//! ```
//!
//! Both halves are L × W in plan; the lower half (floor, four sides and a flange at
//! z = H/2 that closes the gap opening behind its leading side) translates at v; the
//! upper half (four sides and a flange over the gap ahead of it) is fixed. All walls are
//! frictionless by default, as in PFC's direct shear examples, so the sample's strength
//! is all that resists. Gravity is **off**: with the paper's 0.25–0.40 m particles the
//! upper half's own weight (ρ_b·g·H/2 ≈ 20–30 kPa) would add to σₙ on the shear plane,
//! whereas the weight of a 20 mm lab sample is negligible (< 0.5 kPa); without gravity
//! σₙ on the plane is the platen stress.
//!
//! ## Stresses (nominal area, as lab direct shear reports)
//!
//! ```text
//! σₙ = F_platen,z / (L·W)
//! τ  = F_upper,x / (L·W)          (the fixed half's reaction)
//! ```
//!
//! F are the forces the particles exert on each half (dem-core's wall resultants);
//! both halves' reactions are recorded ([`ShearRecord`]). They would be equal in a
//! quasi-static test but for dem-core's local damping (next section), which drags
//! the particles the lower half carries along: the lower reaction exceeds the upper
//! by that drag, 1–3 % of τ in the tests. The particles of the fixed half are at rest
//! on average and feel no mean drag, so the fixed half's reaction is the force the
//! sample transmits across the shear plane. The area is not corrected for the offset u: the normal force over the plane
//! shrinks with the same overlap W·(L − u) as the shear force (the flanges carry the
//! rest, frictionless), so τ/σₙ — what the calibration uses — is unaffected to first
//! order, and a lab table reduced on the nominal area compares like with like.
//!
//! ## Servo (PFC's, with integral action while shearing)
//!
//! ```text
//! e = σ_measured − σ_target,   G = α_s·L·W / (k_n·max(N_c, 1)·Δt)
//! v_z = G·(e + Σₖ eₖ / T_i),   |v_z| ≤ v_max,   |G·Σₖ eₖ / T_i| ≤ v_max (anti-windup)
//! ```
//!
//! N_c is the number of particles touching the platen. With the platen's contact
//! stiffness k_n·N_c a platen step of v_z·Δt changes the stress by α_s times the error,
//! so α_s < 1 ([`DirectShearSettings::servo_relaxation`], 0.5 as PFC's examples)
//! converges without overshoot; the sample behind the platen is softer than its
//! contacts, which only slows the servo. PFC's servo is the proportional term alone;
//! a dilating sample pushing the platen at v_dil then leaves a steady error v_dil/G
//! (measured: +2 % mean, 2.9 % worst window at I = 2·10⁻³ on 500 particles). The
//! integral term (T_i = [`DirectShearSettings::servo_integral_steps`] steps, used only
//! while shearing, reset at its start) removes that error: 0.05 % mean, 0.6 % worst
//! window at I = 10⁻³. The test measures σₙ in every averaging window of the shearing
//! phase and reports the largest deviation.
//!
//! ## Quasi-static rate: the inertial number
//!
//! ```text
//! I = γ̇·d̄·√(ρ/σₙ),   γ̇ = v / (5·d̄)   ⇒   v = 5·I·√(σₙ/ρ)
//! ```
//!
//! taking the shear zone as thin as 5 mean diameters (the narrow end of the 5–15 d
//! measured in sheared granular layers), which overestimates γ̇ and so I. Below
//! I ≈ 10⁻³ granular flow is quasi-static (GDR MiDi 2004); by the μ(I) rheology
//! (Jop, Forterre & Pouliquen 2006: μ = μ_s + (μ₂ − μ_s)/(1 + I₀/I), μ₂ − μ_s ≈ 0.26,
//! I₀ ≈ 0.28) the rate adds 0.26·I/I₀ ≈ 0.001 to the friction coefficient at I = 10⁻³.
//! The default is [`DEFAULT_INERTIAL_NUMBER`] = 10⁻³; a rate above
//! [`MAX_QUASI_STATIC_INERTIAL_NUMBER`] is refused.
//!
//! **Rate check, and a caveat.** The measured peak is more rate-sensitive than μ(I)
//! says: at μ = 0.5, σₙ = 100 kPa, 500 particles, τ_peak/σₙ = 0.914, 0.874, 0.850 at
//! I = 2·10⁻³, 10⁻³, 5·10⁻⁴ (mean of the two halves' reactions; one sample, so part
//! of it is the sample's own noise). One
//! cause is dem-core's local damping, F − α|F|·sgn(v): it is not Galilean invariant,
//! so the particles carried along by the moving half feel a drag α·|F_unbalanced|
//! against their motion, which grows with the force fluctuations and so with the rate
//! (the lower half's reaction exceeds the upper's by 1–3 % of τ at I = 10⁻³, which
//! is why τ is read on the fixed half). Lowering α instead made the peak move more, not less
//! (α = 0.2: 0.946 and 0.966). At the default the rate error is a few per cent of τ,
//! below the scatter of a lab direct shear test; set `inertial_number` lower (cost ∝
//! 1/I) where it matters.
//!
//! ## Sample preparation and stiffness scaling
//!
//! Particles: the paper's Table 1 (r uniform in 0.25–0.40 m, ρ = 1600 kg/m³,
//! k_n = k_s = 5·10⁷ N/m), so the calibrated μ belongs to the same DEM soil the slope
//! uses. A box of 2 000–5 000 such spheres is ≈ 9–13 m long: the test is on the DEM
//! soil, not on a lab-sized specimen, as PFC calibrations are. To use smaller particles
//! scale the stiffness with the diameter, k_n ∝ d: the response depends on the
//! dimensionless stiffness κ = k_n/(σₙ·d̄) (≈ 400 at 200 kPa to 1 500 at 50 kPa
//! here), on μ, on the size ratio and on I, and keeping κ keeps it.
//!
//! Preparation ([`prepare_sample`]): the loose lattice of `sample_packing.rs` in a
//! closed box, frictionless particles and walls, compacted by the servo platen to σₙ
//! and relaxed until the stress is within
//! [`DirectShearSettings::consolidation_tolerance_rel`] and the mean unbalanced-force ratio is at most
//! [`DirectShearSettings::consolidation_ratio`]. Frictionless compaction gives the
//! same dense fabric for every μ; the split box is then built around the compacted
//! sample with the shear plane at half its height (with the rolling resistance
//! [`DirectShearSettings::rolling_resistance`], which the compaction does without),
//! and [`PreparedSample::shear`] copies it, sets μ on every particle, and shears.
//!
//! ## Peak and residual
//!
//! The lower half is sheared to [`DirectShearSettings::shear_displacement_fraction`]
//! of L; τ and σₙ are averaged over windows of the shearing phase
//! ([`DirectShearSettings::records`] windows up to there). The peak is the largest
//! window τ; the residual is the mean over the last fifth of the displacement. If the largest window
//! is in the last tenth of the displacement *and* the mean τ of that tenth exceeds the
//! mean of the tenth before it by more than [`STILL_RISING_REL`]·τ_peak, the curve has
//! not peaked: the shear goes on, a quarter of the aim at a time, up to
//! [`DirectShearSettings::max_shear_displacement_fraction`]; if it is still rising
//! there the result says [`PeakStatus::StillRising`], and the oracle refuses to call
//! the maximum a strength. (A curve that peaks, softens and hardens again — stick-slip
//! in a small sample — has peaked; a flat plateau has too, its maximum being the
//! strength.) The "residual" is the post-peak value at the end of the shear, ≈ 0.8 d̄
//! of displacement: softened, not the large-displacement residual of a ring shear.
//!
//! ## Measured (2 000 particles, the defaults; `cargo xtask calibrate`)
//!
//! Mohr–Coulomb through the peaks at 50/100/200 kPa, by particle friction:
//!
//! ```text
//! μ      0.02   0.05   0.10   0.15   0.20   0.25   0.30   0.40
//! φ (°)  14.8   19.6   26.3   28.5   31.6   33.1   34.7   36.4
//! c (kPa) 1.6   −0.5   −3.1   −1.5   −2.3   −0.8    0.6    3.7
//! ```
//!
//! (R² ≥ 0.994 each; τ read on the fixed half; no rolling resistance.) The paper's calibrated φ = 20° corresponds to μ ≈ 0.05 in these
//! dense, frictionlessly compacted samples; φ rises ever more slowly with μ (rolling
//! spheres), so above μ ≈ 0.4 a strength hardly determines μ. |c| of a few kPa is the
//! sample's scatter: the assembly is cohesionless. The servo held σₙ within 0.56 % in
//! every averaging window of all 24 runs.

use crate::inversion::ShearStrengthOracle;
use crate::mohr_coulomb::{fit_mohr_coulomb, MohrCoulombError, MohrCoulombFit};
use crate::sample_packing::{loose_fcc_packing, plan_side_m, LATTICE_GAP};
use dem_core::{
    BondStrength, ContactModel, DVec3, DemError, IntegrationParameters, ParticleSpec, StepError,
    TriMeshWall, WallId, WallMaterial, World,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Default inertial number of the shearing (see the module docs).
pub const DEFAULT_INERTIAL_NUMBER: f64 = 1e-3;
/// Largest inertial number accepted as quasi-static.
pub const MAX_QUASI_STATIC_INERTIAL_NUMBER: f64 = 1e-2;
/// Shear-zone thickness assumed in the inertial number, mean diameters.
pub const SHEAR_ZONE_DIAMETERS: f64 = 5.0;
/// Relative rise over the last tenth of the displacement above which the curve is
/// still rising (no peak).
pub const STILL_RISING_REL: f64 = 0.02;

/// Settings of a virtual direct shear test. Defaults are the paper's particles and the
/// benchmark's size; tests use fewer particles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirectShearSettings {
    /// Number of spheres (≥ 20). Default 2 000 (the benchmark's size).
    pub particle_count: usize,
    /// Smallest radius, m. Default 0.25 (Table 1).
    pub radius_min_m: f64,
    /// Largest radius, m. Default 0.40 (Table 1).
    pub radius_max_m: f64,
    /// Particle density, kg/m³. Default 1600 (Table 1).
    pub density_kg_per_m3: f64,
    /// Normal contact stiffness, N/m, particles and walls. Default 5e7 (Table 1).
    pub kn_n_per_m: f64,
    /// Shear contact stiffness, N/m. Default 5e7 (Table 1).
    pub ks_n_per_m: f64,
    /// Friction of the box walls during shearing. Default 0.
    pub wall_friction: f64,
    /// Rolling resistance μ_r of the contacts while shearing (dem-core's PFC
    /// `rrlinear`), ≥ 0. Default 0: the paper's plain linear model. Give the value the
    /// slope model uses: μ_r raises φ at a given μ, so a μ calibrated without it does
    /// not belong to a soil simulated with it.
    pub rolling_resistance: f64,
    /// Height of the compacted sample over its length (sizes the box). Default 0.5.
    pub height_to_length: f64,
    /// Seed of the packing. Default 1.
    pub seed: u64,
    /// Local damping α, [0, 1). Default 0.7 (PFC's).
    pub local_damping: f64,
    /// Viscous normal damping ratio ζ of the contacts, [0, 1). Default 0.
    pub contact_damping_ratio: f64,
    /// Time step as a fraction of dem-core's critical estimate, (0, 1]. Default 0.5.
    pub time_step_fraction: f64,
    /// Servo relaxation α_s, (0, 1). Default 0.5.
    pub servo_relaxation: f64,
    /// Integral time of the servo while shearing, steps (0: proportional only, as
    /// PFC's). Default 2 000. Removes the steady error v_dil/G of a dilating sample.
    pub servo_integral_steps: u64,
    /// Fastest platen speed, in smallest radii per step. Default 0.01.
    pub servo_max_radii_per_step: f64,
    /// Consolidated when |σ − σ_target| ≤ this × σ_target (window mean). Default 0.005.
    pub consolidation_tolerance_rel: f64,
    /// …and the mean unbalanced-force ratio is at most this. Default 1e-2 (Yade's usual
    /// `unbalancedForce() < 0.01` for a static sample).
    pub consolidation_ratio: f64,
    /// Step budget of the consolidation. Default 400 000.
    pub consolidation_max_steps: u64,
    /// Inertial number of the shearing (sets the rate). Default [`DEFAULT_INERTIAL_NUMBER`].
    pub inertial_number: f64,
    /// Shear rate, m/s, overriding `inertial_number` when set. Default `None`.
    pub shear_rate_m_per_s: Option<f64>,
    /// Shear displacement aimed at, as a fraction of the box length. Default 0.05
    /// (the dense samples here peak at 1–3 % of L).
    pub shear_displacement_fraction: f64,
    /// Shear displacement allowed, fraction of L (sizes the flanges): a curve still
    /// rising at the aim is sheared on, a quarter of the aim at a time, up to this.
    /// Default 0.15.
    pub max_shear_displacement_fraction: f64,
    /// Averaging windows (records) over the shearing. Default 160.
    pub records: usize,
    /// Suction stress of the sample's water, as its magnitude −σˢ (Pa, ≥ 0; hydro
    /// `suction_stress.rs`). Bishop's effective stress with χ = Se: in the closed box
    /// the water's uniform tension pulls on every wall by −σˢ and presses the skeleton
    /// by as much, so the servo holds the particles' push on the platen at
    /// σₙ − σˢ while σₙ (the total stress, what the records and results report) is
    /// the test's. τ is the same for skeleton and total (the water carries no shear).
    /// Default 0: a dry sample.
    #[serde(default)]
    pub suction_stress_pa: f64,
}

impl Default for DirectShearSettings {
    fn default() -> Self {
        DirectShearSettings {
            particle_count: 2000,
            radius_min_m: 0.25,
            radius_max_m: 0.40,
            density_kg_per_m3: 1600.0,
            kn_n_per_m: 5e7,
            ks_n_per_m: 5e7,
            wall_friction: 0.0,
            rolling_resistance: 0.0,
            height_to_length: 0.5,
            seed: 1,
            local_damping: 0.7,
            contact_damping_ratio: 0.0,
            time_step_fraction: 0.5,
            servo_relaxation: 0.5,
            servo_integral_steps: 2000,
            servo_max_radii_per_step: 0.01,
            consolidation_tolerance_rel: 0.005,
            consolidation_ratio: 1e-2,
            consolidation_max_steps: 400_000,
            inertial_number: DEFAULT_INERTIAL_NUMBER,
            shear_rate_m_per_s: None,
            shear_displacement_fraction: 0.05,
            max_shear_displacement_fraction: 0.15,
            records: 160,
            suction_stress_pa: 0.0,
        }
    }
}

/// Why a direct shear test could not give a result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DirectShearError {
    /// A setting or an argument is out of range.
    #[error("{field} = {value}: {problem}")]
    Invalid {
        /// The setting (`DirectShearSettings.…`) or argument.
        field: &'static str,
        /// The value as given.
        value: String,
        /// What is wrong and what to do.
        problem: String,
    },
    /// The shear rate is too fast to be quasi-static.
    #[error(
        "shear rate {rate_m_per_s} m/s at σₙ = {normal_stress_pa} Pa is not quasi-static: inertial \
         number {inertial_number:.3e} > {max:.0e}; lower shear_rate_m_per_s to at most \
         {max_rate_m_per_s:.4} m/s or set inertial_number"
    )]
    NotQuasiStatic {
        /// The rate, m/s.
        rate_m_per_s: f64,
        /// Normal stress, Pa.
        normal_stress_pa: f64,
        /// Its inertial number.
        inertial_number: f64,
        /// The largest accepted.
        max: f64,
        /// The fastest accepted rate, m/s.
        max_rate_m_per_s: f64,
    },
    /// dem-core refused the setup.
    #[error("building the shear box: {0}")]
    Dem(#[from] DemError),
    /// A step was unstable.
    #[error("the DEM step failed ({phase}): {error}; lower time_step_fraction")]
    Step {
        /// `consolidation` or `shearing`.
        phase: &'static str,
        /// dem-core's error.
        error: StepError,
    },
    /// The servo did not bring the sample to the target stress in equilibrium.
    #[error(
        "consolidation to {target_pa} Pa did not converge in {steps} steps: σ = {stress_pa:.1} Pa, \
         unbalanced-force ratio {ratio:.2e} (want ≤ {ratio_target:.0e}); raise \
         consolidation_max_steps or loosen consolidation_tolerance_rel / consolidation_ratio"
    )]
    NotConsolidated {
        /// Target, Pa.
        target_pa: f64,
        /// Platen stress at the end (window mean), Pa.
        stress_pa: f64,
        /// Mean unbalanced-force ratio at the end.
        ratio: f64,
        /// The target ratio.
        ratio_target: f64,
        /// Steps taken.
        steps: u64,
    },
    /// Particles left the box (a wall gap, or a blow-up that stayed finite).
    #[error(
        "{count} particle(s) left the shear box (first: particle {first}); the test is void; \
         lower the rate or max_shear_displacement_fraction"
    )]
    Escaped {
        /// How many.
        count: usize,
        /// The first one's index.
        first: usize,
    },
    /// The shear stress was still rising at the end of the displacement.
    #[error(
        "no peak at μ = {particle_friction}, σₙ = {normal_stress_pa} Pa: τ was still rising at \
         u = {displacement_m:.4} m (max {max_shear_stress_pa:.1} Pa); raise \
         max_shear_displacement_fraction (and shear_displacement_fraction)"
    )]
    NoPeak {
        /// Particle friction.
        particle_friction: f64,
        /// Normal stress, Pa.
        normal_stress_pa: f64,
        /// Final displacement, m.
        displacement_m: f64,
        /// Largest τ seen, Pa.
        max_shear_stress_pa: f64,
    },
    /// The Mohr–Coulomb line through the peaks could not be fitted.
    #[error("the Mohr–Coulomb fit of the peaks: {0}")]
    Envelope(MohrCoulombError),
}

/// One averaging window of the shearing phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShearRecord {
    /// Shear displacement of the lower half at the end of the window, m.
    pub shear_displacement_m: f64,
    /// Shear stress on the nominal area, window mean, Pa: the fixed upper half's
    /// reaction (module docs).
    pub shear_stress_pa: f64,
    /// The lower half's part: −F_lower,x/(L·W), window mean, Pa.
    pub lower_half_shear_stress_pa: f64,
    /// The upper half's part: F_upper,x/(L·W), window mean, Pa.
    pub upper_half_shear_stress_pa: f64,
    /// Mean platen normal stress over the window, Pa.
    pub normal_stress_pa: f64,
    /// Platen height change since the start of shearing, m (> 0: dilation).
    pub dilation_m: f64,
}

/// Whether the curve peaked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PeakStatus {
    /// τ rose to a maximum and did not rise at the end: the maximum is the strength.
    Peaked,
    /// τ was still rising over the last tenth: no strength can be read.
    StillRising,
}

/// What consolidation reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Consolidation {
    /// Target normal stress, Pa.
    pub target_pa: f64,
    /// Platen stress at the end (window mean), Pa.
    pub stress_pa: f64,
    /// Mean unbalanced-force ratio at the end.
    pub ratio: f64,
    /// Steps taken.
    pub steps: u64,
    /// Sample height, m.
    pub sample_height_m: f64,
    /// Solid fraction of the compacted sample.
    pub solid_fraction: f64,
    /// Wall time, s.
    pub seconds: f64,
}

/// Result of one shear test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DirectShearResult {
    /// Particle friction μ.
    pub particle_friction: f64,
    /// Target normal stress, Pa.
    pub normal_stress_pa: f64,
    /// Particles.
    pub particle_count: usize,
    /// Box length L (shear direction), m.
    pub box_length_m: f64,
    /// Box width W, m.
    pub box_width_m: f64,
    /// The consolidation the shear started from.
    pub consolidation: Consolidation,
    /// Shear rate, m/s.
    pub shear_rate_m_per_s: f64,
    /// Its inertial number (module docs).
    pub inertial_number: f64,
    /// Time step, s.
    pub time_step_s: f64,
    /// Shearing steps.
    pub shear_steps: u64,
    /// The τ–u curve, one record per window.
    pub curve: Vec<ShearRecord>,
    /// Largest window τ, Pa.
    pub peak_shear_stress_pa: f64,
    /// Displacement at the peak, m.
    pub peak_displacement_m: f64,
    /// Mean τ over the last fifth of the displacement, Pa.
    pub residual_shear_stress_pa: f64,
    /// Whether the curve peaked.
    pub peak_status: PeakStatus,
    /// Largest |σ_window − σ_target| / σ_target over the shearing phase (σ of the
    /// skeleton, σₙ − σˢ, in the denominator: the stress the servo holds).
    pub normal_stress_error_max_rel: f64,
    /// Mean (σ_window − σ_target) / σ_target over the shearing phase.
    pub normal_stress_error_mean_rel: f64,
    /// Strength of the contact bonds made before shearing (tensile = shear, on the
    /// bond area π·min(rᵢ, rⱼ)²), Pa; 0: none.
    #[serde(default)]
    pub bond_strength_pa: f64,
    /// Bonds made in the consolidated sample before shearing.
    #[serde(default)]
    pub bonds_made: usize,
    /// Bonds left intact at the end of the shear.
    #[serde(default)]
    pub bonds_left: usize,
    /// Wall time of the shearing, s.
    pub seconds: f64,
}

impl DirectShearResult {
    /// Peak friction coefficient τ_peak/σₙ (= tan φ of a cohesionless line through 0).
    pub fn peak_stress_ratio(&self) -> f64 {
        self.peak_shear_stress_pa / self.normal_stress_pa
    }
}

/// Box geometry of a prepared sample.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BoxGeometry {
    length_m: f64,
    width_m: f64,
    height_m: f64,
    target_shear_m: f64,
    max_shear_m: f64,
}

/// A sample consolidated at one normal stress, in its split box, frictionless and at
/// rest: the start of every shear test at that stress.
#[derive(Debug, Clone)]
pub struct PreparedSample {
    settings: DirectShearSettings,
    normal_stress_pa: f64,
    world: World,
    lower: WallId,
    upper: WallId,
    platen: WallId,
    geometry: BoxGeometry,
    consolidation: Consolidation,
}

fn invalid(field: &'static str, value: impl std::fmt::Debug, problem: &str) -> DirectShearError {
    DirectShearError::Invalid {
        field,
        value: format!("{value:?}"),
        problem: problem.to_string(),
    }
}

impl DirectShearSettings {
    /// Checks every field; the error names it and says what is accepted.
    pub fn validate(&self) -> Result<(), DirectShearError> {
        let pos = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(field, v, "must be a finite number > 0"))
            }
        };
        if self.particle_count < 20 {
            return Err(invalid(
                "DirectShearSettings.particle_count",
                self.particle_count,
                "a shear box needs at least 20 particles (use 200+ for a meaningful strength)",
            ));
        }
        pos("DirectShearSettings.radius_min_m", self.radius_min_m)?;
        pos("DirectShearSettings.radius_max_m", self.radius_max_m)?;
        if self.radius_max_m < self.radius_min_m {
            return Err(invalid(
                "DirectShearSettings.radius_max_m",
                self.radius_max_m,
                "must be ≥ radius_min_m",
            ));
        }
        pos(
            "DirectShearSettings.density_kg_per_m3",
            self.density_kg_per_m3,
        )?;
        pos("DirectShearSettings.kn_n_per_m", self.kn_n_per_m)?;
        pos("DirectShearSettings.ks_n_per_m", self.ks_n_per_m)?;
        if !(self.wall_friction.is_finite() && self.wall_friction >= 0.0) {
            return Err(invalid(
                "DirectShearSettings.wall_friction",
                self.wall_friction,
                "must be a finite friction ≥ 0",
            ));
        }
        if !(self.height_to_length.is_finite() && (0.1..=2.0).contains(&self.height_to_length)) {
            return Err(invalid(
                "DirectShearSettings.height_to_length",
                self.height_to_length,
                "must be in [0.1, 2]",
            ));
        }
        if !(self.suction_stress_pa.is_finite() && self.suction_stress_pa >= 0.0) {
            return Err(invalid(
                "DirectShearSettings.suction_stress_pa",
                self.suction_stress_pa,
                "must be a finite stress ≥ 0 (Pa): the magnitude −σˢ of the suction stress",
            ));
        }
        if !(self.rolling_resistance.is_finite() && self.rolling_resistance >= 0.0) {
            return Err(invalid(
                "DirectShearSettings.rolling_resistance",
                self.rolling_resistance,
                "must be a finite coefficient ≥ 0",
            ));
        }
        if !(self.contact_damping_ratio.is_finite()
            && (0.0..1.0).contains(&self.contact_damping_ratio))
        {
            return Err(invalid(
                "DirectShearSettings.contact_damping_ratio",
                self.contact_damping_ratio,
                "must be in [0, 1)",
            ));
        }
        if !(self.local_damping.is_finite() && (0.0..1.0).contains(&self.local_damping)) {
            return Err(invalid(
                "DirectShearSettings.local_damping",
                self.local_damping,
                "must be in [0, 1)",
            ));
        }
        let unit = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 && v <= 1.0 {
                Ok(())
            } else {
                Err(invalid(field, v, "must be in (0, 1]"))
            }
        };
        unit(
            "DirectShearSettings.time_step_fraction",
            self.time_step_fraction,
        )?;
        if !(self.servo_relaxation.is_finite()
            && self.servo_relaxation > 0.0
            && self.servo_relaxation < 1.0)
        {
            return Err(invalid(
                "DirectShearSettings.servo_relaxation",
                self.servo_relaxation,
                "must be in (0, 1): 1 or more overshoots",
            ));
        }
        if !(self.servo_max_radii_per_step.is_finite()
            && self.servo_max_radii_per_step > 0.0
            && self.servo_max_radii_per_step <= 0.1)
        {
            return Err(invalid(
                "DirectShearSettings.servo_max_radii_per_step",
                self.servo_max_radii_per_step,
                "must be in (0, 0.1]",
            ));
        }
        unit(
            "DirectShearSettings.consolidation_tolerance_rel",
            self.consolidation_tolerance_rel,
        )?;
        pos(
            "DirectShearSettings.consolidation_ratio",
            self.consolidation_ratio,
        )?;
        if self.consolidation_max_steps == 0 {
            return Err(invalid(
                "DirectShearSettings.consolidation_max_steps",
                0,
                "must be ≥ 1",
            ));
        }
        if !(self.inertial_number.is_finite()
            && self.inertial_number > 0.0
            && self.inertial_number <= MAX_QUASI_STATIC_INERTIAL_NUMBER)
        {
            return Err(invalid(
                "DirectShearSettings.inertial_number",
                self.inertial_number,
                &format!(
                    "must be in (0, {MAX_QUASI_STATIC_INERTIAL_NUMBER:e}] for a quasi-static test"
                ),
            ));
        }
        if let Some(v) = self.shear_rate_m_per_s {
            pos("DirectShearSettings.shear_rate_m_per_s", v)?;
        }
        if !(self.shear_displacement_fraction.is_finite()
            && self.shear_displacement_fraction > 0.0
            && self.shear_displacement_fraction <= self.max_shear_displacement_fraction)
        {
            return Err(invalid(
                "DirectShearSettings.shear_displacement_fraction",
                self.shear_displacement_fraction,
                "must be > 0 and ≤ max_shear_displacement_fraction",
            ));
        }
        if !(self.max_shear_displacement_fraction.is_finite()
            && self.max_shear_displacement_fraction > 0.0
            && self.max_shear_displacement_fraction <= 0.3)
        {
            return Err(invalid(
                "DirectShearSettings.max_shear_displacement_fraction",
                self.max_shear_displacement_fraction,
                "must be in (0, 0.3] of the box length",
            ));
        }
        if self.records < 20 {
            return Err(invalid(
                "DirectShearSettings.records",
                self.records,
                "must be ≥ 20 (the peak test compares tenths of the curve)",
            ));
        }
        Ok(())
    }

    /// Inertial number of shearing at `rate_m_per_s` under `normal_stress_pa`.
    pub fn inertial_number_of(&self, rate_m_per_s: f64, normal_stress_pa: f64) -> f64 {
        rate_m_per_s / SHEAR_ZONE_DIAMETERS * (self.density_kg_per_m3 / normal_stress_pa).sqrt()
    }

    /// The shear rate for `inertial_number` under `normal_stress_pa`, m/s.
    pub fn rate_for_inertial_number(&self, inertial_number: f64, normal_stress_pa: f64) -> f64 {
        SHEAR_ZONE_DIAMETERS * inertial_number * (normal_stress_pa / self.density_kg_per_m3).sqrt()
    }

    fn model(&self) -> ContactModel {
        ContactModel::linear_damped(self.kn_n_per_m, self.ks_n_per_m, self.contact_damping_ratio)
    }

    fn params(&self) -> IntegrationParameters {
        IntegrationParameters {
            gravity_m_per_s2: DVec3::ZERO,
            local_damping: self.local_damping,
            ..IntegrationParameters::default()
        }
    }

    fn wall(&self, friction: f64) -> WallMaterial {
        WallMaterial {
            kn_n_per_m: self.kn_n_per_m,
            ks_n_per_m: self.ks_n_per_m,
            friction,
            normal_damping_ratio: self.contact_damping_ratio,
        }
    }
}

fn check_bond_strength(bond_strength_pa: f64) -> Result<(), DirectShearError> {
    if bond_strength_pa.is_finite() && bond_strength_pa >= 0.0 {
        Ok(())
    } else {
        Err(DirectShearError::Invalid {
            field: "bond_strength_pa",
            value: bond_strength_pa.to_string(),
            problem: "a contact bond strength is a finite stress ≥ 0 Pa (0: no bonds)".into(),
        })
    }
}

fn check_stress(normal_stress_pa: f64) -> Result<(), DirectShearError> {
    if normal_stress_pa.is_finite() && normal_stress_pa > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            "normal_stress_pa",
            normal_stress_pa,
            "a direct shear test needs a finite compressive normal stress > 0 Pa",
        ))
    }
}

fn check_friction(mu: f64) -> Result<(), DirectShearError> {
    if mu.is_finite() && mu >= 0.0 {
        Ok(())
    } else {
        Err(invalid(
            "particle_friction",
            mu,
            "must be a finite friction coefficient ≥ 0",
        ))
    }
}

/// Quads as a mesh: each `(corner, e1, e2, group)` adds corner, +e1, +e1+e2, +e2.
fn quads_mesh(
    name: &str,
    quads: &[(DVec3, DVec3, DVec3, u32)],
    material: WallMaterial,
) -> Result<TriMeshWall, DemError> {
    let mut v = Vec::with_capacity(quads.len() * 4);
    let mut t = Vec::with_capacity(quads.len() * 2);
    let mut g = Vec::with_capacity(quads.len() * 2);
    for &(c, e1, e2, group) in quads {
        let k = v.len() as u32;
        v.extend([c, c + e1, c + e1 + e2, c + e2]);
        t.extend([[k, k + 1, k + 2], [k, k + 2, k + 3]]);
        g.extend([group, group]);
    }
    TriMeshWall::new(name, v, t, Some(g), material)
}

/// An open-topped box x ∈ [x0, x0 + l], y ∈ [0, w], z ∈ [z0, z1], with or without floor.
fn box_quads(
    x0: f64,
    l: f64,
    w: f64,
    z0: f64,
    z1: f64,
    floor: bool,
) -> Vec<(DVec3, DVec3, DVec3, u32)> {
    let (ex, ey, ez) = (DVec3::X * l, DVec3::Y * w, DVec3::Z * (z1 - z0));
    let o = DVec3::new(x0, 0.0, z0);
    let mut q = vec![
        (o, ey, ez, 1),
        (o + ex, ey, ez, 1),
        (o, ex, ez, 2),
        (o + ey, ex, ez, 2),
    ];
    if floor {
        q.push((o, ex, ey, 0));
    }
    q
}

/// Platen servo (module docs).
#[derive(Debug, Clone, Copy)]
struct Servo {
    target_pa: f64,
    area_m2: f64,
    relaxation: f64,
    kn: f64,
    v_max: f64,
    /// Integral time T_i in steps; 0 = proportional only.
    integral_steps: u64,
    /// Σ e / T_i, Pa (the integral term, in stress units).
    integral_pa: f64,
}

impl Servo {
    /// Measured stress, Pa, after setting the new platen velocity.
    fn update(&mut self, world: &mut World, platen: WallId) -> Result<f64, DemError> {
        let sigma = world.wall(platen).force().z / self.area_m2;
        let n_c = world
            .wall_contacts()
            .filter(|c| c.wall == platen)
            .count()
            .max(1);
        let g = self.relaxation * self.area_m2 / (self.kn * n_c as f64 * world.time_step());
        let e = sigma - self.target_pa;
        if self.integral_steps > 0 {
            // Anti-windup: the integral alone never asks for more than v_max.
            let cap = self.v_max / g;
            self.integral_pa = (self.integral_pa + e / self.integral_steps as f64).clamp(-cap, cap);
        }
        let v = (g * (e + self.integral_pa)).clamp(-self.v_max, self.v_max);
        world.set_wall_velocity(platen, DVec3::new(0.0, 0.0, v))?;
        Ok(sigma)
    }
}

/// Compacts a sample at `normal_stress_pa` and builds its split box (module docs).
pub fn prepare_sample(
    settings: &DirectShearSettings,
    normal_stress_pa: f64,
) -> Result<PreparedSample, DirectShearError> {
    settings.validate()?;
    check_stress(normal_stress_pa)?;
    let t0 = Instant::now();
    let s = settings;
    let l = plan_side_m(
        s.particle_count,
        s.radius_min_m,
        s.radius_max_m,
        s.height_to_length,
    )
    .max(2.0 * s.radius_max_m * (1.0 + LATTICE_GAP) * 2.0);
    let w = l;
    let spheres = loose_fcc_packing(
        s.particle_count,
        s.radius_min_m,
        s.radius_max_m,
        l,
        w,
        s.seed,
    );
    let top = spheres.iter().map(|(x, r)| x.z + r).fold(0.0, f64::max);
    let z_wall = top + 2.0 * s.radius_max_m;

    // Consolidation world: a closed frictionless box and the platen.
    let mut prep = World::new(s.model(), s.params())?;
    let frictionless = s.wall(0.0);
    prep.add_wall(quads_mesh(
        "box",
        &box_quads(0.0, l, w, 0.0, z_wall, true),
        frictionless,
    )?)?;
    let platen = prep.add_wall(quads_mesh(
        "platen",
        &[(DVec3::new(0.0, 0.0, top), DVec3::X * l, DVec3::Y * w, 0)],
        frictionless,
    )?)?;
    for &(x, r) in &spheres {
        prep.add_particle(ParticleSpec {
            position_m: x,
            radius_m: r,
            density_kg_per_m3: s.density_kg_per_m3,
            friction: 0.0,
        })?;
    }
    let dt = s.time_step_fraction * prep.critical_time_step();
    prep.set_time_step(dt)?;
    let skeleton_pa = normal_stress_pa + s.suction_stress_pa;
    let mut servo = Servo {
        target_pa: skeleton_pa,
        area_m2: l * w,
        relaxation: s.servo_relaxation,
        kn: s.kn_n_per_m,
        v_max: s.servo_max_radii_per_step * s.radius_min_m / dt,
        integral_steps: 0,
        integral_pa: 0.0,
    };
    let check_every = 200u64;
    let mut steps = 0u64;
    let mut window = 0.0;
    let (stress, ratio) = loop {
        prep.step().map_err(|error| DirectShearError::Step {
            phase: "consolidation",
            error,
        })?;
        steps += 1;
        window += servo.update(&mut prep, platen)?;
        if steps.is_multiple_of(check_every) || steps == s.consolidation_max_steps {
            let mean = window / ((steps - 1) % check_every + 1) as f64;
            window = 0.0;
            let ratio = prep.unbalanced_force().mean_ratio;
            let ok = (mean - skeleton_pa).abs() <= s.consolidation_tolerance_rel * skeleton_pa
                && ratio <= s.consolidation_ratio;
            if ok {
                break (mean - s.suction_stress_pa, ratio);
            }
            if steps >= s.consolidation_max_steps {
                return Err(DirectShearError::NotConsolidated {
                    target_pa: normal_stress_pa,
                    stress_pa: mean - s.suction_stress_pa,
                    ratio,
                    ratio_target: s.consolidation_ratio,
                    steps,
                });
            }
        }
    };
    let height = top + prep.wall(platen).offset().z;
    let solid: f64 = (0..prep.len()).map(|i| prep.particles().volume(i)).sum();
    let consolidation = Consolidation {
        target_pa: normal_stress_pa,
        stress_pa: stress,
        ratio,
        steps,
        sample_height_m: height,
        solid_fraction: solid / (l * w * height),
        seconds: 0.0,
    };

    // The split box around the compacted sample.
    let u_max = s.max_shear_displacement_fraction * l;
    let half = 0.5 * height;
    let z_top = height + 4.0 * s.radius_max_m;
    let mat = s.wall(s.wall_friction);
    let shear_model = ContactModel {
        rolling_resistance: s.rolling_resistance,
        ..s.model()
    };
    let mut world = World::new(shear_model, s.params())?;
    let mut lower_q = box_quads(0.0, l, w, 0.0, half, true);
    lower_q.push((
        DVec3::new(-u_max, 0.0, half),
        DVec3::X * u_max,
        DVec3::Y * w,
        3,
    ));
    let lower = world.add_wall(quads_mesh("lower half", &lower_q, mat)?)?;
    let mut upper_q = box_quads(0.0, l, w, half, z_top, false);
    upper_q.push((DVec3::new(l, 0.0, half), DVec3::X * u_max, DVec3::Y * w, 3));
    let upper = world.add_wall(quads_mesh("upper half", &upper_q, mat)?)?;
    let platen_s = world.add_wall(quads_mesh(
        "platen",
        &[(DVec3::new(0.0, 0.0, height), DVec3::X * l, DVec3::Y * w, 0)],
        mat,
    )?)?;
    let p = prep.particles();
    for i in 0..prep.len() {
        world.add_particle(ParticleSpec {
            position_m: p.positions()[i],
            radius_m: p.radii()[i],
            density_kg_per_m3: s.density_kg_per_m3,
            friction: 0.0,
        })?;
    }
    world.set_time_step(dt)?;
    Ok(PreparedSample {
        settings: *settings,
        normal_stress_pa,
        world,
        lower,
        upper,
        platen: platen_s,
        geometry: BoxGeometry {
            length_m: l,
            width_m: w,
            height_m: height,
            target_shear_m: s.shear_displacement_fraction * l,
            max_shear_m: u_max,
        },
        consolidation: Consolidation {
            seconds: t0.elapsed().as_secs_f64(),
            ..consolidation
        },
    })
}

impl PreparedSample {
    /// What the consolidation reached.
    pub fn consolidation(&self) -> &Consolidation {
        &self.consolidation
    }

    /// The target normal stress, Pa.
    pub fn normal_stress_pa(&self) -> f64 {
        self.normal_stress_pa
    }

    /// Particles in the sample.
    pub fn particle_count(&self) -> usize {
        self.world.len()
    }

    /// Shears a copy of the sample with every particle's friction set to
    /// `particle_friction`, holding the normal stress with the servo.
    pub fn shear(&self, particle_friction: f64) -> Result<DirectShearResult, DirectShearError> {
        self.shear_bonded(particle_friction, 0.0)
    }

    /// Shears a copy of the sample as [`PreparedSample::shear`], with every touching
    /// pair of particles first bonded by a contact bond of tensile and shear strength
    /// `bond_strength_pa` (Pa, ≥ 0; 0: no bonds), as the slope's body is bonded where
    /// it settled (dem-core's linear contact bond; no bonds to the box). Bonds only
    /// break while shearing.
    pub fn shear_bonded(
        &self,
        particle_friction: f64,
        bond_strength_pa: f64,
    ) -> Result<DirectShearResult, DirectShearError> {
        self.shear_with_strength(particle_friction, bond_strength_pa, 0.0)
    }

    /// Shears a copy of the sample as [`PreparedSample::shear_bonded`], with a contact
    /// cohesion c_c = `contact_cohesion_pa` (Pa, ≥ 0; 0: none) at every particle–particle
    /// contact besides (dem-core's `ContactCohesion`, not at the box's walls): the sliding
    /// limit of a contact is μ·F_n + c_c·π r̄², at every step of the shear.
    pub fn shear_with_strength(
        &self,
        particle_friction: f64,
        bond_strength_pa: f64,
        contact_cohesion_pa: f64,
    ) -> Result<DirectShearResult, DirectShearError> {
        check_friction(particle_friction)?;
        check_bond_strength(bond_strength_pa)?;
        if !(contact_cohesion_pa.is_finite() && contact_cohesion_pa >= 0.0) {
            return Err(DirectShearError::Invalid {
                field: "contact_cohesion_pa",
                value: contact_cohesion_pa.to_string(),
                problem: "a contact cohesion is a finite stress ≥ 0 Pa (0: none)".into(),
            });
        }
        let s = &self.settings;
        let sigma_t = self.normal_stress_pa;
        // The skeleton's stress: what the servo holds and what sets the rate.
        let suction = s.suction_stress_pa;
        let skeleton_pa = sigma_t + suction;
        let g = self.geometry;
        let rate = match s.shear_rate_m_per_s {
            Some(v) => v,
            None => s.rate_for_inertial_number(s.inertial_number, skeleton_pa),
        };
        let inertial = s.inertial_number_of(rate, skeleton_pa);
        if inertial > MAX_QUASI_STATIC_INERTIAL_NUMBER {
            return Err(DirectShearError::NotQuasiStatic {
                rate_m_per_s: rate,
                normal_stress_pa: sigma_t,
                inertial_number: inertial,
                max: MAX_QUASI_STATIC_INERTIAL_NUMBER,
                max_rate_m_per_s: s
                    .rate_for_inertial_number(MAX_QUASI_STATIC_INERTIAL_NUMBER, skeleton_pa),
            });
        }
        let t0 = Instant::now();
        let mut world = self.world.clone();
        world.frictions_mut().fill(particle_friction);
        let bonded = bond_strength_pa > 0.0;
        if bonded {
            world.set_bond_strength(BondStrength {
                tensile_pa: bond_strength_pa,
                shear_pa: bond_strength_pa,
                to_walls: false,
            })?;
            world.set_bonding(true)?;
        }
        if contact_cohesion_pa > 0.0 {
            world.set_contact_cohesion(dem_core::ContactCohesion {
                stress_pa: contact_cohesion_pa,
                to_walls: false,
            })?;
        }
        let dt = world.time_step();
        let area = g.length_m * g.width_m;
        let mut servo = Servo {
            target_pa: skeleton_pa,
            area_m2: area,
            relaxation: s.servo_relaxation,
            kn: s.kn_n_per_m,
            v_max: s.servo_max_radii_per_step * s.radius_min_m / dt,
            integral_steps: s.servo_integral_steps,
            integral_pa: 0.0,
        };
        let aim = ((g.target_shear_m / (rate * dt)).ceil() as u64).max(1);
        let limit = ((g.max_shear_m / (rate * dt)).floor() as u64).max(aim);
        let every = (aim / s.records as u64).max(1);
        world.set_wall_velocity(self.lower, DVec3::new(rate, 0.0, 0.0))?;
        let mut curve = Vec::with_capacity(s.records + 1);
        let (mut sum_lo, mut sum_up, mut sum_sigma, mut n) = (0.0, 0.0, 0.0, 0u64);
        let (mut k, mut end) = (0u64, aim);
        let mut bonds_made = 0;
        let peak = loop {
            while k < end {
                world.step().map_err(|error| DirectShearError::Step {
                    phase: "shearing",
                    error,
                })?;
                k += 1;
                if k == 1 && bonded {
                    // The first step bonded every touching pair; from here they break.
                    world.set_bonding(false)?;
                    bonds_made = world.bond_count();
                }
                sum_sigma += servo.update(&mut world, self.platen)?;
                sum_lo += -world.wall(self.lower).force().x / area;
                sum_up += world.wall(self.upper).force().x / area;
                n += 1;
                if k.is_multiple_of(every) || k == end {
                    curve.push(ShearRecord {
                        shear_displacement_m: world.wall(self.lower).offset().x,
                        shear_stress_pa: sum_up / n as f64,
                        lower_half_shear_stress_pa: sum_lo / n as f64,
                        upper_half_shear_stress_pa: sum_up / n as f64,
                        normal_stress_pa: sum_sigma / n as f64 - suction,
                        dilation_m: world.wall(self.platen).offset().z,
                    });
                    (sum_lo, sum_up, sum_sigma, n) = (0.0, 0.0, 0.0, 0);
                }
            }
            let peak = read_peak(&curve);
            if peak.status == PeakStatus::Peaked || end >= limit {
                break peak;
            }
            end = (end + aim.div_ceil(4)).min(limit);
        };
        self.check_contained(&world)?;
        let steps = k;
        let errs: Vec<f64> = curve
            .iter()
            .map(|r| (r.normal_stress_pa - sigma_t) / skeleton_pa)
            .collect();
        Ok(DirectShearResult {
            particle_friction,
            normal_stress_pa: sigma_t,
            particle_count: world.len(),
            box_length_m: g.length_m,
            box_width_m: g.width_m,
            consolidation: self.consolidation,
            shear_rate_m_per_s: rate,
            inertial_number: inertial,
            time_step_s: dt,
            shear_steps: steps,
            peak_shear_stress_pa: peak.shear_stress_pa,
            peak_displacement_m: curve[peak.index].shear_displacement_m,
            residual_shear_stress_pa: peak.residual_pa,
            peak_status: peak.status,
            normal_stress_error_max_rel: errs.iter().fold(0.0, |a: f64, e| a.max(e.abs())),
            normal_stress_error_mean_rel: errs.iter().sum::<f64>() / errs.len() as f64,
            bond_strength_pa,
            bonds_made,
            bonds_left: world.bond_count(),
            curve,
            seconds: t0.elapsed().as_secs_f64(),
        })
    }

    fn check_contained(&self, world: &World) -> Result<(), DirectShearError> {
        let g = self.geometry;
        let top = g.height_m + world.wall(self.platen).offset().z;
        let p = world.particles();
        let outside: Vec<usize> = (0..world.len())
            .filter(|&i| {
                let (x, r) = (p.positions()[i], p.radii()[i]);
                let tol = 0.5 * r;
                x.x < -g.max_shear_m - tol
                    || x.x > g.length_m + g.max_shear_m + tol
                    || x.y < -tol
                    || x.y > g.width_m + tol
                    || x.z < -tol
                    || x.z > top + tol
            })
            .collect();
        match outside.first() {
            None => Ok(()),
            Some(&first) => Err(DirectShearError::Escaped {
                count: outside.len(),
                first,
            }),
        }
    }
}

/// The peak of a curve (module docs).
struct Peak {
    index: usize,
    shear_stress_pa: f64,
    residual_pa: f64,
    status: PeakStatus,
}

fn read_peak(curve: &[ShearRecord]) -> Peak {
    let (index, peak) = curve
        .iter()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |(ib, b), (i, r)| {
            if r.shear_stress_pa > b {
                (i, r.shear_stress_pa)
            } else {
                (ib, b)
            }
        });
    let m = curve.len();
    let mean = |a: usize, b: usize| {
        curve[a..b].iter().map(|r| r.shear_stress_pa).sum::<f64>() / (b - a).max(1) as f64
    };
    let tenth = (m / 10).max(1);
    let rising = m < 2 * tenth
        || (index >= m - tenth
            && mean(m - tenth, m) - mean(m - 2 * tenth, m - tenth) > STILL_RISING_REL * peak);
    Peak {
        index,
        shear_stress_pa: peak,
        residual_pa: mean(m - (m / 5).max(1).min(m), m),
        status: if rising {
            PeakStatus::StillRising
        } else {
            PeakStatus::Peaked
        },
    }
}

/// Prepares a sample at `normal_stress_pa` and shears it at `particle_friction`.
pub fn run_direct_shear(
    settings: &DirectShearSettings,
    particle_friction: f64,
    normal_stress_pa: f64,
) -> Result<DirectShearResult, DirectShearError> {
    check_friction(particle_friction)?;
    prepare_sample(settings, normal_stress_pa)?.shear(particle_friction)
}

/// The DEM direct shear test as a [`ShearStrengthOracle`]: one prepared sample per
/// normal stress (kept), one shear run per call.
#[derive(Debug, Clone)]
pub struct DirectShearOracle {
    settings: DirectShearSettings,
    samples: Vec<PreparedSample>,
    runs: Vec<DirectShearResult>,
}

impl DirectShearOracle {
    /// An oracle with these settings (checked on the first call).
    pub fn new(settings: DirectShearSettings) -> Self {
        DirectShearOracle {
            settings,
            samples: Vec::new(),
            runs: Vec::new(),
        }
    }

    /// The sample at `normal_stress_pa`, prepared on first use.
    pub fn sample(&mut self, normal_stress_pa: f64) -> Result<&PreparedSample, DirectShearError> {
        check_stress(normal_stress_pa)?;
        let i = match self
            .samples
            .iter()
            .position(|p| p.normal_stress_pa == normal_stress_pa)
        {
            Some(i) => i,
            None => {
                self.samples
                    .push(prepare_sample(&self.settings, normal_stress_pa)?);
                self.samples.len() - 1
            }
        };
        Ok(&self.samples[i])
    }

    /// Runs one test (kept in [`DirectShearOracle::runs`]).
    pub fn run(
        &mut self,
        particle_friction: f64,
        normal_stress_pa: f64,
    ) -> Result<&DirectShearResult, DirectShearError> {
        self.run_many(&[(particle_friction, normal_stress_pa)])
            .pop()
            .expect("one result per point")?;
        Ok(self.runs.last().expect("run_many kept it"))
    }

    /// Runs the tests at every (μ, σₙ in Pa) of `points` at once on the current rayon
    /// pool: first the samples of stresses not prepared before (one per stress, in
    /// parallel), then every shear on its own copy of its sample. Each test is the one
    /// [`DirectShearOracle::run`] would give (a shear reads its sample and nothing
    /// else); results come back, and are kept in [`DirectShearOracle::runs`], in the
    /// order of `points`.
    pub fn run_many(
        &mut self,
        points: &[(f64, f64)],
    ) -> Vec<Result<DirectShearResult, DirectShearError>> {
        // Only a point that can run asks for a sample.
        let mut new_stresses: Vec<f64> = Vec::new();
        for &(mu, sigma) in points {
            let known = self.samples.iter().any(|p| p.normal_stress_pa == sigma);
            if !known
                && !new_stresses.contains(&sigma)
                && check_stress(sigma).is_ok()
                && check_friction(mu).is_ok()
            {
                new_stresses.push(sigma);
            }
        }
        let settings = &self.settings;
        let prepared: Vec<(f64, Result<PreparedSample, DirectShearError>)> = new_stresses
            .par_iter()
            .map(|&sigma| (sigma, prepare_sample(settings, sigma)))
            .collect();
        let mut failed = Vec::new();
        for (sigma, p) in prepared {
            match p {
                Ok(p) => self.samples.push(p),
                Err(e) => failed.push((sigma, e)),
            }
        }
        let samples = &self.samples;
        let results: Vec<Result<DirectShearResult, DirectShearError>> = points
            .par_iter()
            .map(|&(mu, sigma)| {
                check_friction(mu)?;
                check_stress(sigma)?;
                if let Some((_, e)) = failed.iter().find(|(s, _)| *s == sigma) {
                    return Err(e.clone());
                }
                samples
                    .iter()
                    .find(|p| p.normal_stress_pa == sigma)
                    .expect("every valid stress was prepared or failed above")
                    .shear(mu)
            })
            .collect();
        self.runs
            .extend(results.iter().filter_map(|r| r.as_ref().ok()).cloned());
        results
    }

    /// Every test run so far, in order.
    pub fn runs(&self) -> &[DirectShearResult] {
        &self.runs
    }
}

/// The peak of a finished test as a strength: an error when the curve was still
/// rising at the largest displacement allowed.
pub fn peak_strength_pa(r: &DirectShearResult) -> Result<f64, DirectShearError> {
    match r.peak_status {
        PeakStatus::Peaked => Ok(r.peak_shear_stress_pa),
        PeakStatus::StillRising => Err(DirectShearError::NoPeak {
            particle_friction: r.particle_friction,
            normal_stress_pa: r.normal_stress_pa,
            displacement_m: r.curve.last().map_or(0.0, |c| c.shear_displacement_m),
            max_shear_stress_pa: r.peak_shear_stress_pa,
        }),
    }
}

impl ShearStrengthOracle for DirectShearOracle {
    type Error = DirectShearError;

    fn peak_shear_strength_pa(
        &mut self,
        particle_friction: f64,
        normal_stress_pa: f64,
    ) -> Result<f64, DirectShearError> {
        peak_strength_pa(self.run(particle_friction, normal_stress_pa)?)
    }

    fn peak_shear_strengths_pa(
        &mut self,
        points: &[(f64, f64)],
    ) -> Vec<Result<f64, DirectShearError>> {
        self.run_many(points)
            .iter()
            .map(|r| r.as_ref().map_err(Clone::clone).and_then(peak_strength_pa))
            .collect()
    }
}

/// Mohr–Coulomb c and φ through the peaks of `results` (two or more stresses).
pub fn envelope_of(results: &[DirectShearResult]) -> Result<MohrCoulombFit, DirectShearError> {
    let s: Vec<f64> = results.iter().map(|r| r.normal_stress_pa).collect();
    let t: Vec<f64> = results.iter().map(|r| r.peak_shear_stress_pa).collect();
    fit_mohr_coulomb(&s, &t).map_err(DirectShearError::Envelope)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertial_number_and_rate_are_inverse() {
        let s = DirectShearSettings::default();
        // v = 5·I·√(σ/ρ) = 5·1e-3·√(1e5/1600) = 5e-3·7.90569 m/s.
        let v = s.rate_for_inertial_number(1e-3, 1e5);
        assert!((v - 5e-3 * (1e5f64 / 1600.0).sqrt()).abs() < 1e-15);
        assert!((s.inertial_number_of(v, 1e5) - 1e-3).abs() < 1e-15);
    }

    #[test]
    fn bad_input_is_named() {
        let s = DirectShearSettings::default();
        assert_eq!(
            prepare_sample(&s, -5e4).unwrap_err().to_string(),
            "normal_stress_pa = -50000.0: a direct shear test needs a finite compressive normal \
             stress > 0 Pa"
        );
        let z = DirectShearSettings {
            particle_count: 0,
            ..s
        };
        assert_eq!(
            run_direct_shear(&z, 0.5, 5e4).unwrap_err().to_string(),
            "DirectShearSettings.particle_count = 0: a shear box needs at least 20 particles (use \
             200+ for a meaningful strength)"
        );
        assert!(matches!(
            run_direct_shear(&s, f64::NAN, 5e4),
            Err(DirectShearError::Invalid {
                field: "particle_friction",
                ..
            })
        ));
        let fast = DirectShearSettings {
            inertial_number: 0.5,
            ..s
        };
        assert!(fast
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("DirectShearSettings.inertial_number = 0.5: must be in (0, 1e-2]"));
    }
}
