//! The factor of safety on the recorded states of a run.
//!
//! At the times the scenario's `stability.factor_of_safety` asks for (the settled state
//! before the rain and the last recorded state, or every recorded state), two numbers:
//!
//! - the **strength-reduction FS** of the DEM body (dem-core `strength_reduction.rs`):
//!   from the recorded equilibrium, every contact's μ and bond strengths are divided by
//!   F and the body relaxed; FS is the smallest F at which it fails (a particle moves
//!   more than a fraction of the mean radius, the kinetic energy keeps growing, or no
//!   equilibrium within the step budget), found by bisection. A recorded state that is
//!   not in equilibrium gets no FS, and the record says why;
//! - the **infinite-slope FS** per plan column on the same terrain and water field
//!   (`infinite_slope.rs`), as a map and its minimum.
//!
//! The coupling loop calls [`Probe::assess`] on the recorded states; nothing here
//! changes the run's world (every trial steps a clone of it).

use crate::error::ScenarioError;
use crate::infinite_slope::{ColumnGrid, ColumnSoil, ParticleWater, TanPhi};
use crate::load::LoadedScenario;
use crate::record::{FsMapRecord, FsPoint, StabilityRecord, TrialRecord};
use crate::schema::{FsSchedule, Stability};
use crate::world_build::TerrainMeshes;
use dem_core::{
    factor_of_safety_near, Bracket, StrengthReductionError, StrengthReductionSettings, World,
};
use std::time::Instant;

/// The water of a recorded state, and the soil it is in: what the infinite-slope map
/// reads besides the world.
#[derive(Clone, Copy)]
pub struct StateWater<'a> {
    /// Water content θ per particle.
    pub theta: &'a [f64],
    /// Equivalent volumes V = V_solid/(1 − n) per particle, m³.
    pub volumes_m3: &'a [f64],
    /// The soil's retention curve.
    pub retention: &'a hydro::VanGenuchten,
    /// The friction law μ(θ), tan φ' of a column whose scenario gives no angle.
    pub law: &'a dyn soil_calib::FrictionLaw,
}

/// The failure criteria of the strength reduction, in words (for records and reports).
pub const CRITERIA: &str = "a trial at F fails when more than displaced_fraction of the \
    body's particles (when the scenario bonds, those joined to the bed by a chain of \
    intact bonds at the recorded state, else all) move more than the displacement \
    threshold (a fraction of the mean radius) from the recorded state, when the body's \
    kinetic energy grows for ke_growth_windows windows of 200 steps in a row, or when \
    the body does not reach the equilibrium ratio within max_steps_per_trial steps (it \
    holds when it does: the ratio over the body, as the relaxations judge it, so loose \
    grains rolling off the face neither refuse a state nor fail a trial); each trial \
    above the largest F that held starts from that trial's end state (warm_start); FS \
    is the middle of the last bisection bracket [largest F that held, smallest F that \
    failed]";

/// The dem-core settings of a scenario's stability block; `ratio_target` is the ratio
/// the recorded states were relaxed to (`numerics.equilibrium_ratio`).
pub fn settings(s: &Stability, ratio_target: f64) -> StrengthReductionSettings {
    let r = &s.strength_reduction;
    StrengthReductionSettings {
        f_min: r.f_min,
        f_max: r.f_max,
        tolerance: r.tolerance,
        max_steps_per_trial: r.max_steps_per_trial,
        check_every: 200,
        ratio_target,
        displacement_threshold_fraction_of_mean_radius: r.displacement_fraction_of_mean_radius,
        ke_growth_windows: r.ke_growth_windows,
        displaced_fraction: r.displaced_fraction,
        warm_start: r.warm_start,
    }
}

/// Checks the stability block; errors name the field as written in the scenario.
pub(crate) fn validate_spec(
    f: &str,
    s: &Stability,
    ratio_target: f64,
) -> Result<(), ScenarioError> {
    settings(s, ratio_target).validate().map_err(|e| match e {
        StrengthReductionError::InvalidSetting {
            field,
            value,
            expected,
        } => {
            let field = match field {
                "displacement_threshold_fraction_of_mean_radius" => {
                    "displacement_fraction_of_mean_radius"
                }
                other => other,
            };
            ScenarioError::invalid(
                f,
                format!("stability.strength_reduction.{field}"),
                value,
                expected,
            )
        }
        other => ScenarioError::invalid(f, "stability.strength_reduction", "", other.to_string()),
    })?;
    let i = &s.infinite_slope;
    if !(i.cohesion_pa.is_finite() && i.cohesion_pa >= 0.0) {
        return Err(ScenarioError::invalid(
            f,
            "stability.infinite_slope.cohesion_pa",
            i.cohesion_pa,
            "must be a finite cohesion >= 0 Pa",
        ));
    }
    if let Some(phi) = i.phi_deg {
        if !(phi.is_finite() && (0.0..90.0).contains(&phi)) {
            return Err(ScenarioError::invalid(
                f,
                "stability.infinite_slope.phi_deg",
                phi,
                "must be a friction angle in [0, 90) degrees, or None to take μ(θ) of the friction law",
            ));
        }
    }
    if !(i.cell_m.is_finite() && i.cell_m > 0.0) {
        return Err(ScenarioError::invalid(
            f,
            "stability.infinite_slope.cell_m",
            i.cell_m,
            "must be a finite cell side > 0 m",
        ));
    }
    let g = &s.failure;
    if let Some(d) = g.displacement_m {
        if !(d.is_finite() && d > 0.0) {
            return Err(ScenarioError::invalid(
                f,
                "stability.failure.displacement_m",
                d,
                "must be a finite displacement > 0 m, or None for one mean particle diameter",
            ));
        }
    }
    if !(g.moved_fraction.is_finite() && g.moved_fraction > 0.0 && g.moved_fraction <= 1.0) {
        return Err(ScenarioError::invalid(
            f,
            "stability.failure.moved_fraction",
            g.moved_fraction,
            "must be a share of the body's volume in (0, 1]",
        ));
    }
    Ok(())
}

/// The strength-reduction FS of a world's state, as a record point (without the
/// infinite-slope part), the search started around `guess` when given (dem-core
/// `factor_of_safety_near`). Errors of the search become a point without FS and a
/// note.
pub fn strength_reduction_point(
    world: &World,
    time_s: f64,
    settings: &StrengthReductionSettings,
    guess: Option<f64>,
) -> FsPoint {
    let t0 = Instant::now();
    // The body: when the world has bonds, the particles joined to the bed by intact
    // bonds at this state (a loose grain or fragment is debris, not the slope); else
    // every particle (`body.rs`).
    let body = crate::body::body_particles(world);
    let result = factor_of_safety_near(world, body.as_deref(), settings, guess);
    let mut p = FsPoint {
        time_s,
        factor_of_safety: None,
        bracket: String::new(),
        highest_holding: None,
        lowest_failing: None,
        trials: Vec::new(),
        wall_s: 0.0,
        note: None,
        infinite_slope_min: None,
        infinite_slope_min_at_m: None,
    };
    match result {
        Ok(o) => {
            p.factor_of_safety = o.factor_of_safety;
            p.highest_holding = o.highest_holding;
            p.lowest_failing = o.lowest_failing;
            p.bracket = match o.bracket {
                Bracket::Held => "held",
                Bracket::FailsAtLowest => "fails_at_lowest",
                Bracket::HoldsAtHighest => "holds_at_highest",
            }
            .into();
            p.note = match o.bracket {
                Bracket::Held => None,
                Bracket::FailsAtLowest => Some(format!(
                    "the body fails already at F = f_min = {}: FS <= {}",
                    settings.f_min, settings.f_min
                )),
                Bracket::HoldsAtHighest => Some(format!(
                    "the body holds even at F = f_max = {}: FS > {}",
                    settings.f_max, settings.f_max
                )),
            };
            p.trials = o
                .trials
                .iter()
                .map(|t| TrialRecord {
                    factor: t.factor,
                    verdict: t.verdict.name().into(),
                    steps: t.steps,
                    max_displacement_m: t.max_displacement_m,
                    final_ratio: t.final_ratio,
                    kinetic_first_j: t.kinetic_first_j,
                    kinetic_last_j: t.kinetic_last_j,
                    started_from: t.started_from,
                })
                .collect();
        }
        Err(e) => {
            p.bracket = match e {
                StrengthReductionError::NotInEquilibrium { .. }
                | StrengthReductionError::NotStepped => "not_in_equilibrium",
                _ => "unstable",
            }
            .into();
            p.note = Some(e.to_string());
        }
    }
    p.wall_s = t0.elapsed().as_secs_f64();
    p
}

/// What the coupling loop needs to assess a recorded state.
#[derive(Debug, Clone)]
pub struct Probe {
    schedule: FsSchedule,
    spec: Stability,
    settings: StrengthReductionSettings,
    grid: ColumnGrid,
    base_layer_m: f64,
    porosity: f64,
    particle_density_kg_per_m3: f64,
    weight_with_water: bool,
}

impl Probe {
    /// The probe of a scenario, `None` when it asks for no FS. `radii_m` are the
    /// particles' radii (one mean diameter is the base layer of a column).
    pub fn new(
        l: &LoadedScenario,
        terrain: &TerrainMeshes,
        porosity: f64,
        radii_m: &[f64],
    ) -> Result<Option<Self>, ScenarioError> {
        let s = &l.scenario;
        let spec = s.stability;
        if spec.factor_of_safety == FsSchedule::Never {
            return Ok(None);
        }
        let grid = ColumnGrid::new(&terrain.bed, &terrain.ground, spec.infinite_slope.cell_m)
            .map_err(|e| {
                ScenarioError::invalid(
                    &l.file,
                    format!("stability.infinite_slope.{}", e.field),
                    e.value,
                    e.expected,
                )
            })?;
        let mean_r = radii_m.iter().sum::<f64>() / radii_m.len().max(1) as f64;
        Ok(Some(Self {
            schedule: spec.factor_of_safety,
            spec,
            settings: settings(&spec, s.numerics.equilibrium_ratio),
            grid,
            base_layer_m: 2.0 * mean_r,
            porosity,
            particle_density_kg_per_m3: s.mechanics.density_kg_per_m3,
            weight_with_water: s.physics.weight_with_water,
        }))
    }

    /// True when every recorded state is assessed, not only the first and the last.
    pub fn every_interval(&self) -> bool {
        self.schedule == FsSchedule::EveryInterval
    }

    /// An empty record for this probe.
    pub fn record(&self) -> StabilityRecord {
        StabilityRecord {
            schedule: self.schedule.record_name().into(),
            criteria: CRITERIA.into(),
            points: Vec::new(),
            maps: Vec::new(),
        }
    }

    /// Assesses a recorded state and adds it to `rec` (the maps keep the first and the
    /// latest state).
    pub fn assess(
        &self,
        rec: &mut StabilityRecord,
        world: &World,
        time_s: f64,
        water: &StateWater<'_>,
        file: &str,
    ) -> Result<(), ScenarioError> {
        let StateWater {
            theta,
            volumes_m3,
            retention,
            law,
        } = *water;
        // The search starts around the last FS found on this body.
        let guess = match self.spec.strength_reduction.guess_from_previous {
            true => rec.points.iter().rev().find_map(|p| p.factor_of_safety),
            false => None,
        };
        let mut point = strength_reduction_point(world, time_s, &self.settings, guess);
        let i = &self.spec.infinite_slope;
        let map = self
            .grid
            .evaluate(
                &ParticleWater {
                    positions_m: world.particles().positions(),
                    volumes_m3,
                    theta,
                },
                &ColumnSoil {
                    retention,
                    tan_phi: match i.phi_deg {
                        Some(phi) => TanPhi::Fixed(phi.to_radians().tan()),
                        None => TanPhi::Law(law),
                    },
                    cohesion_pa: i.cohesion_pa,
                    particle_density_kg_per_m3: self.particle_density_kg_per_m3,
                    porosity: self.porosity,
                    weight_with_water: self.weight_with_water,
                    base_layer_m: self.base_layer_m,
                },
            )
            .map_err(|e| {
                ScenarioError::invalid(
                    file,
                    format!("stability.infinite_slope ({})", e.field),
                    e.value,
                    e.expected,
                )
            })?;
        if let Some((v, at)) = map.minimum() {
            point.infinite_slope_min = Some(v);
            point.infinite_slope_min_at_m = Some(at);
        }
        rec.points.push(point);
        let m = FsMapRecord {
            time_s,
            origin_m: map.origin_m,
            cell_m: map.cell_m,
            nx: map.nx,
            ny: map.ny,
            fs: map.fs,
        };
        if rec.maps.len() == 2 {
            rec.maps[1] = m;
        } else {
            rec.maps.push(m);
        }
        Ok(())
    }
}
