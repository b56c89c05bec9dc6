//! The contact cohesion c_c of a scenario that states its soil's c′ in kPa
//! (`mechanics.cohesion: Some(Soil(c_prime_kpa: …))`), calibrated as PFC users calibrate
//! a micro-parameter: on the virtual direct shear of the scenario's own particles
//! (soil-calib `strength_envelope.rs`).
//!
//! The sample is `numerics.cohesion_calibration_particles` ([`SHEAR_PARTICLES`] by
//! default) spheres of the scenario's radii, density,
//! stiffnesses and rolling resistance, consolidated on [`SHEAR_SEEDS`] packings at
//! each of [`SHEAR_STRESSES_KPA`] (the overburden of a body 0.6–3 m deep, the stresses
//! a slide's base carries); every contact has the particle friction μ(θ₀) of the
//! scenario's friction law at its mean initial water content. The Mohr–Coulomb line
//! through the peaks of every packing,
//!
//! ```text
//! τ_f = c′(c_c) + σₙ tan φ′(μ, c_c)
//! ```
//!
//! is searched for the c_c whose intercept is the stated c′ (regula falsi, soil-calib
//! `calibrate_cohesion`) to within [`C_PRIME_TOLERANCE`] of it; φ′ is what μ(θ₀) and
//! c_c give, and is reported, not searched (the friction law fixes μ). A c′ within the
//! frictional packings' scatter of their intercept is refused: no c_c can be told to
//! give it. A search that ends farther from the target than the tolerance is an error
//! too, never a silent approximation.
//!
//! One calibration takes a few envelopes of 3 × 3 shears (five, 18 s in all, for the
//! tiny basin's 150-particle box on two cores, release build); the result is kept for
//! the process, keyed by everything it depends on, so the runs of a validation that
//! share the particles calibrate once.

use crate::error::ScenarioError;
use crate::load::LoadedScenario;
use crate::schema::{Cohesion, InitialMoisture};
use serde::{Deserialize, Serialize};
use soil_calib::{
    calibrate_cohesion, CohesionBy, DirectShearSettings, FrictionLaw, StrengthCalibrationSettings,
    StrengthSamples,
};
use std::sync::Mutex;
use std::time::Instant;

/// Particles in the shear box by default (`numerics.cohesion_calibration_particles`).
pub const SHEAR_PARTICLES: usize = 400;
/// Normal stresses of the shear tests, kPa.
pub const SHEAR_STRESSES_KPA: [f64; 3] = [10.0, 25.0, 50.0];
/// Packing seeds.
pub const SHEAR_SEEDS: [u64; 3] = [1, 2, 3];
/// Accepted |c′ − target| as a fraction of the target.
pub const C_PRIME_TOLERANCE: f64 = 0.1;

/// What the calibration found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CohesionCalibration {
    /// The stated c′, Pa.
    pub target_pa: f64,
    /// The contact cohesion found, Pa.
    pub contact_pa: f64,
    /// The c′ measured with it (pooled over the packings), Pa.
    pub c_prime_pa: f64,
    /// The packings' smallest and largest c′, Pa.
    pub c_prime_range_pa: (f64, f64),
    /// The φ′ measured with it, degrees.
    pub phi_deg: f64,
    /// The particle friction of the shears (μ(θ₀)).
    pub particle_friction: f64,
    /// The mean initial water content μ was taken at.
    pub theta0: f64,
    /// Particles in the shear box.
    pub particles: usize,
    /// Envelopes measured.
    pub envelopes: usize,
    /// Wall time of the calibration, s.
    pub seconds: f64,
}

impl CohesionCalibration {
    /// The run's assumption sentence.
    pub fn assumption(&self, to_bed: bool) -> String {
        format!(
            "cohesion: the soil's c′ = {:.2} kPa as stated, given by a contact cohesion c_c = \
             {:.2} kPa (a pull and a sliding strength of c_c·π r² at every touching contact{}, \
             never broken) calibrated on the virtual direct shear of {} of these particles at \
             σₙ = {:?} kPa on {} packings with μ = {:.4} (the friction law at θ₀ = {:.4}): c′ = \
             {:.2} kPa (packings {:.2} … {:.2}), φ′ = {:.2}°, {} envelopes in {:.0} s",
            self.target_pa / 1e3,
            self.contact_pa / 1e3,
            if to_bed { " and at the bed" } else { "" },
            self.particles,
            SHEAR_STRESSES_KPA,
            SHEAR_SEEDS.len(),
            self.particle_friction,
            self.theta0,
            self.c_prime_pa / 1e3,
            self.c_prime_range_pa.0 / 1e3,
            self.c_prime_range_pa.1 / 1e3,
            self.phi_deg,
            self.envelopes,
            self.seconds
        )
    }
}

/// The shear box of the scenario's particles with `particles` spheres: its radii,
/// density, stiffnesses and rolling resistance.
pub fn shear_settings(l: &LoadedScenario, particles: usize) -> DirectShearSettings {
    let s = &l.scenario;
    let m = &s.mechanics;
    DirectShearSettings {
        particle_count: particles,
        radius_min_m: s.particles.radius_min_m,
        radius_max_m: s.particles.radius_max_m,
        density_kg_per_m3: m.density_kg_per_m3,
        kn_n_per_m: m.kn_n_per_m,
        ks_n_per_m: m.ks_n_per_m,
        rolling_resistance: m.rolling_resistance,
        ..DirectShearSettings::default()
    }
}

/// The mean initial water content of the scenario and the particle friction its
/// friction law gives there.
pub fn initial_friction(l: &LoadedScenario) -> Result<(f64, f64), ScenarioError> {
    let s = &l.scenario;
    let theta0 = match &s.initial_moisture {
        InitialMoisture::Uniform { theta } => *theta,
        _ => s.sensors.iter().map(|x| x.initial_theta).sum::<f64>() / s.sensors.len() as f64,
    };
    let law = crate::load::friction_law(l)?;
    Ok((theta0, law.mu_at(theta0).mu))
}

/// The calibrations of this process, by key.
static DONE: Mutex<Vec<(String, CohesionCalibration)>> = Mutex::new(Vec::new());

/// The contact cohesion of a stated c′ (module docs), calibrated once per process for
/// the same particles, mechanics, friction and target.
pub fn calibrate(
    l: &LoadedScenario,
    c_prime_kpa: f64,
) -> Result<CohesionCalibration, ScenarioError> {
    let field = "mechanics.cohesion.c_prime_kpa";
    let settings = shear_settings(l, l.scenario.numerics.cohesion_calibration_particles);
    let (theta0, mu) = initial_friction(l)?;
    let key = serde_json::json!({
        "settings": settings, "mu": mu, "c_prime_kpa": c_prime_kpa,
        "stresses": SHEAR_STRESSES_KPA, "seeds": SHEAR_SEEDS,
    })
    .to_string();
    if let Some((_, c)) = DONE
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .iter()
        .find(|(k, _)| *k == key)
    {
        return Ok(c.clone());
    }
    let failed = |message: String| ScenarioError::Invalid {
        file: l.file.clone(),
        field: field.into(),
        value: c_prime_kpa.to_string(),
        message,
    };
    let t0 = Instant::now();
    let stresses: Vec<f64> = SHEAR_STRESSES_KPA.iter().map(|k| k * 1e3).collect();
    let samples = StrengthSamples::prepare(&settings, &stresses, &SHEAR_SEEDS)
        .map_err(|e| failed(format!("the shear box of these particles: {e}")))?;
    let target_pa = c_prime_kpa * 1e3;
    let search = StrengthCalibrationSettings {
        cohesion_by: CohesionBy::ContactCohesion,
        cohesion_tolerance_pa: C_PRIME_TOLERANCE * target_pa,
        // c′ ≈ 0.3–0.4 c_c at these stresses (strength_envelope.rs): the bracket
        // [0, 20 c′] holds the root with room to spare.
        bond_max_pa: 20.0 * target_pa,
        root_steps: 8,
        ..StrengthCalibrationSettings::default()
    };
    let cal = calibrate_cohesion(&samples, mu, target_pa, &search, &mut |_| {}).map_err(|e| {
        failed(format!(
            "calibrating the contact cohesion on the direct shear of these particles: {e}"
        ))
    })?;
    let e = &cal.envelope;
    if (e.pooled.c_pa - target_pa).abs() > C_PRIME_TOLERANCE * target_pa {
        return Err(failed(format!(
            "the nearest contact cohesion measured, c_c = {:.0} Pa, gives c′ = {:.2} kPa (packings \
             {:.2} … {:.2}), more than {:.0} % from the target: the packings' scatter is larger \
             than the tolerance; state a larger c′, or state the micro-parameter \
             (`Contact(contact_pa: …)`) and read its c′ from `raindem check --strength`",
            cal.micro.contact_cohesion_pa,
            e.pooled.c_pa / 1e3,
            e.c_spread_pa.0 / 1e3,
            e.c_spread_pa.1 / 1e3,
            C_PRIME_TOLERANCE * 100.0
        )));
    }
    let out = CohesionCalibration {
        target_pa,
        contact_pa: cal.micro.contact_cohesion_pa,
        c_prime_pa: e.pooled.c_pa,
        c_prime_range_pa: e.c_spread_pa,
        phi_deg: e.pooled.phi_deg,
        particle_friction: mu,
        theta0,
        particles: settings.particle_count,
        envelopes: cal.history.len(),
        seconds: t0.elapsed().as_secs_f64(),
    };
    DONE.lock()
        .unwrap_or_else(|p| p.into_inner())
        .push((key, out.clone()));
    Ok(out)
}

/// dem-core's contact cohesion of the scenario's `mechanics.cohesion`, with the
/// calibration when it states a c′ (`None` there for a stated micro-parameter).
pub fn contact_cohesion(
    l: &LoadedScenario,
) -> Result<Option<(dem_core::ContactCohesion, Option<CohesionCalibration>)>, ScenarioError> {
    Ok(match l.scenario.mechanics.cohesion {
        None => None,
        Some(Cohesion::Contact {
            contact_pa, to_bed, ..
        }) => Some((
            dem_core::ContactCohesion {
                stress_pa: contact_pa,
                to_walls: to_bed,
            },
            None,
        )),
        Some(Cohesion::Soil {
            c_prime_kpa,
            to_bed,
        }) => {
            let c = calibrate(l, c_prime_kpa)?;
            Some((
                dem_core::ContactCohesion {
                    stress_pa: c.contact_pa,
                    to_walls: to_bed,
                },
                Some(c),
            ))
        }
    })
}
