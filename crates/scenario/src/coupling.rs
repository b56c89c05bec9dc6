//! The staggered quasi-static loop of DESIGN.md §3.
//!
//! 1. Build the world and settle it under gravity (dry weight plus the initial water,
//!    friction from the initial θ) until the unbalanced-force ratio reaches the target.
//! 2. Each coupling interval Δt_c (minutes of rain), with the contact network frozen:
//!    advance moisture on its own clock (hydro, explicit at its stability limit or
//!    implicit); the saturated-water-content model instead ramps θ to θs over the rain.
//! 3. Update each particle: friction μ(θ) from the law (soil-calib), mass
//!    m = ρ_dry V_s + ρ_w θ V (if the weight changes with water), seepage force
//!    F = γ_w I V (eqs. 7–8, hydro), as the model variant asks.
//! 4. Relax the mechanics to equilibrium; read the sensors and the wall gauge; rebuild
//!    the network from the new contacts (θ is kept).
//! 5. A relaxation that runs out of steps is recorded as not in equilibrium, and the
//!    record's `equilibrium_reached` is false: no quasi-static answer that did not
//!    converge is passed off as one. An instability while settling is an error; one
//!    during the rain ends the run with the record so far and the diagnosis in its
//!    `failure`.
//!
//! 6. The factor of safety (`stability.rs`), when the scenario asks: on the settled
//!    state and the last recorded state, or on every recorded state.
//!
//! The progress callback may stop the run (Ctrl-C): the record then holds what was
//! done, with `stopped_early` set.

use crate::body::{body_state, BodyState};
use crate::error::ScenarioError;
use crate::load::{hyetograph, soil_params, LoadedScenario};
use crate::moisture::{initial_theta, place_sensors, read_sensor, sensor_positions};
use crate::network::contact_network;
use crate::record::*;
use crate::schema::*;
use crate::world_build::{build, Built};
use dem_core::{DVec3, RelaxOutcome, RelaxStop, World};
use hydro::{FluxLaw, HydroConfig, HydroModel, Scheme, SeepageDirection};
use std::ops::ControlFlow;
use std::time::Instant;
use terrain_import::rain_surface::{
    contact_count_surface, rain_catchment, ContactCountParams, RainParams,
};

/// Density of water, kg/m³.
pub const WATER_DENSITY_KG_PER_M3: f64 = 1000.0;

/// What the loop reports while it works.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    /// Simulated time from the start of the rain, s.
    pub time_s: f64,
    /// The run's duration, s.
    pub duration_s: f64,
    /// Rain so far, m.
    pub rain_depth_m: f64,
    /// Mean unbalanced-force ratio after the last relaxation.
    pub ratio: f64,
    /// "settling", "settling, bonds made" (relaxing on the bonds alone), "interval".
    pub phase: &'static str,
    /// Mechanics steps taken in this phase so far.
    pub steps: u64,
    /// Number of particles.
    pub particles: usize,
}

/// What a relaxation ended with: dem-core's outcome (its ratio the one judged) and
/// the body and loose grains at the end (`body.rs`).
#[derive(Debug, Clone)]
pub struct Relaxed {
    /// Whether the target was reached, the steps, and the judged ratios.
    pub outcome: RelaxOutcome,
    /// The body and the loose grains at the end.
    pub state: BodyState,
}

/// What a relaxation judges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Judge {
    /// Every particle's ratio: the settle, where nothing may still be falling.
    Everything,
    /// The body's ratio and the loose grains still moving (`body.rs`): the
    /// relaxations during the rain.
    Body,
}

/// Relaxes until the judged state (see [`Judge`]) has stayed in equilibrium, mean
/// unbalanced-force ratio at or below `target`, at every check (one per 100 steps)
/// over `hold_steps`, or `max_steps` are spent; reports (steps so far, ratio) every
/// 2 000 steps and at the end. The report may stop it (the outcome then says the
/// target was not reached).
pub fn relax_reporting(
    world: &mut World,
    judge: Judge,
    target: f64,
    hold_steps: u64,
    max_steps: u64,
    report: &mut dyn FnMut(u64, f64) -> ControlFlow<()>,
) -> Result<Relaxed, dem_core::StepError> {
    const CHECK: u64 = 100;
    let need = hold_steps.div_ceil(CHECK).max(1);
    let bonds = world.contact_model().bond.any();
    let n_all = world.len();
    let (mut done, mut held) = (0u64, 0u64);
    loop {
        let n = CHECK.min(max_steps - done);
        world.run(n)?;
        done += n;
        // The body (bonds walked, a union–find) is needed at every check only when it
        // is what is judged; the settle needs it once, for its record.
        let state = (judge == Judge::Body).then(|| body_state(world, bonds));
        let (ratio, ok) = match &state {
            None => {
                let r = world.unbalanced_force();
                (r, r.mean_ratio <= target)
            }
            Some(b) => (b.ratio, b.in_equilibrium(target, n_all)),
        };
        held = if ok { held + 1 } else { 0 };
        let reached = held >= need;
        let end = reached || done >= max_steps;
        let flow = if end || done.is_multiple_of(2000) {
            report(done, ratio.mean_ratio)
        } else {
            ControlFlow::Continue(())
        };
        if end || flow.is_break() {
            let state = state.unwrap_or_else(|| body_state(world, bonds));
            return Ok(Relaxed {
                outcome: RelaxOutcome {
                    stop: if reached {
                        RelaxStop::ReachedTarget
                    } else {
                        RelaxStop::StepBudget
                    },
                    steps: done,
                    ratio,
                },
                state,
            });
        }
    }
}

fn relax_record(r: &Relaxed) -> RelaxRecord {
    let o = &r.outcome;
    RelaxRecord {
        reached: o.reached(),
        steps: o.steps,
        mean_ratio: o.ratio.mean_ratio,
        max_ratio: o.ratio.max_ratio,
        mean_ratio_all: r.state.ratio_all.mean_ratio,
        moving_particles: r.state.moving,
        loose_particles: r.state.loose,
        loose_moving: r.state.loose_moving,
    }
}

/// A settled world kept for the next run whose settling inputs are the same (the
/// Nanping events differ only in their rain: one settle serves all four runs).
/// Settling is deterministic, so reusing it changes no number.
#[derive(Debug, Clone)]
pub struct SettleCache {
    key: String,
    built: Built,
    settle: Relaxed,
    notes: Vec<String>,
    /// The initial θ, set on the fill's positions (before settling moved them).
    theta0: Vec<f64>,
    /// The stability record after the assessment of the settled state, for the
    /// stability block it was made with (as text): the same for every run that shares
    /// the settle, so a search of minutes is not repeated.
    start_stability: Option<(String, StabilityRecord)>,
}

/// Everything the settled state depends on, as text.
fn settle_key(l: &LoadedScenario) -> String {
    let s = &l.scenario;
    serde_json::json!({
        "base_dir": l.base_dir,
        "terrain": s.terrain,
        "particles": s.particles,
        "mechanics": s.mechanics,
        "soil": s.soil,
        "friction_law": s.friction_law,
        "initial_moisture": s.initial_moisture,
        "sensors": s.sensors,
        "weight_with_water": s.physics.weight_with_water,
        "equilibrium_ratio": s.numerics.equilibrium_ratio,
        "max_settle_steps": s.numerics.max_settle_steps,
        "equilibrium_hold_steps": s.numerics.equilibrium_hold_steps,
    })
    .to_string()
}

/// Runs a scenario to its end; frames go to `sink`, progress to `progress`.
pub fn run(
    l: &LoadedScenario,
    sink: &mut dyn FrameSink,
    progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
) -> Result<RunRecord, ScenarioError> {
    run_cached(l, &mut None, sink, progress)
}

/// As [`run`], starting from the settled state in `cache` when it was made from the
/// same settling inputs, and leaving this run's settled state there otherwise.
pub fn run_cached(
    l: &LoadedScenario,
    cache: &mut Option<SettleCache>,
    sink: &mut dyn FrameSink,
    progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
) -> Result<RunRecord, ScenarioError> {
    let t_start = Instant::now();
    let s = &l.scenario;
    let f = l.file.as_str();
    let key = settle_key(l);
    let hit = cache.as_ref().filter(|c| c.key == key).cloned();
    let mut built = match &hit {
        Some(c) => c.built.clone(),
        None => build(l)?,
    };
    let mut assumptions = built.terrain.notes.clone();
    let porosity = built.fill.porosity;
    let world = &mut built.world;
    let n = world.len();
    let centers: Vec<DVec3> = world.particles().positions().to_vec();
    let sensor_pos = sensor_positions(f, &s.sensors, &built.terrain.ground)?;
    let mut theta = match &hit {
        Some(c) => c.theta0.clone(),
        None => initial_theta(&s.initial_moisture, &s.sensors, &sensor_pos, &centers),
    };
    let theta0 = theta.clone();
    let soil = soil_params(s)
        .build()
        .map_err(|source| ScenarioError::Hydro {
            file: f.into(),
            field: "soil".into(),
            source,
        })?;
    let law = s.friction_law.validate().map_err(|e| {
        ScenarioError::invalid(f, format!("friction_law.{}", e.field), "", e.to_string())
    })?;
    let volume: Vec<f64> = (0..n)
        .map(|i| world.particles().volume(i) / (1.0 - porosity))
        .collect();
    let solid: Vec<f64> = (0..n).map(|i| world.particles().volume(i)).collect();
    let rho = s.mechanics.density_kg_per_m3;
    let variant = s.model;
    let changes_strength = variant != ModelVariant::SeepageForce;
    let weight_with_water = s.physics.weight_with_water;
    let mut clamp = soil_calib::ClampRecord::default();
    let dem_err = |field: &'static str| {
        move |source| ScenarioError::Dem {
            file: f.into(),
            field: field.into(),
            source,
        }
    };
    // Particle properties from θ (friction and weight); `strength` says whether the
    // friction and weight follow θ (else they stay at the initial θ).
    let apply = |world: &mut World,
                 th: &[f64],
                 clamp: &mut soil_calib::ClampRecord|
     -> Result<(), ScenarioError> {
        for i in 0..n {
            let mu = law.mu_recorded(th[i], clamp);
            world.set_friction(i, mu).map_err(dem_err("friction_law"))?;
            let m = rho * solid[i]
                + if weight_with_water {
                    WATER_DENSITY_KG_PER_M3 * th[i] * volume[i]
                } else {
                    0.0
                };
            world
                .set_mass(i, m)
                .map_err(dem_err("mechanics.density_kg_per_m3"))?;
        }
        Ok(())
    };
    apply(world, &theta, &mut clamp)?;
    let nu = &s.numerics;
    let mut stopped = false;
    let t_settle = Instant::now();
    let bonded = s.mechanics.bond.is_some();
    let settle = if let Some(c) = hit {
        assumptions.extend(c.notes);
        assumptions.push(
            "the settled state was reused from an earlier run with the same terrain, particles, \
             mechanics, soil and initial water (settling is deterministic)"
                .into(),
        );
        c.settle
    } else {
        let notes_before = assumptions.len();
        let dt = world.recommended_time_step();
        world
            .set_time_step(dt)
            .map_err(dem_err("mechanics.time_step_safety"))?;
        if let Some(b) = &s.mechanics.bond {
            // The body forms in place: every contact made while it settles is bonded.
            world.set_bonding(true).map_err(dem_err("mechanics.bond"))?;
            assumptions.push(format!(
                "cohesion: contact bonds of tensile strength {} kPa and shear strength {} kPa on \
             π·min(r)² (particle to particle{}; they resist bending up to σ_t π r³/4), made \
             while the body settles and only broken afterwards; they stand for the apparent \
             cohesion that lets the field slope stand steeper than its friction angle, which \
             the paper's model does not state (data/nanping/cohesion.md for a Nanping run)",
                b.tensile_strength_pa / 1e3,
                b.shear_strength_pa / 1e3,
                if b.to_bed {
                    ", and to the bed in shear and bending"
                } else {
                    ""
                }
            ));
        }
        let unstable = |source| ScenarioError::Unstable {
            file: f.into(),
            phase: "settling".into(),
            source,
        };
        let mut settle_phase = |world: &mut World,
                                phase: &'static str,
                                offset: u64,
                                budget: u64|
         -> Result<Relaxed, ScenarioError> {
            let mut out = relax_reporting(
                world,
                Judge::Everything,
                nu.equilibrium_ratio,
                nu.equilibrium_hold_steps,
                budget,
                &mut |steps, ratio| {
                    let flow = progress(&Progress {
                        time_s: 0.0,
                        duration_s: s.duration_s,
                        rain_depth_m: 0.0,
                        ratio,
                        phase,
                        steps: offset + steps,
                        particles: n,
                    });
                    stopped |= flow.is_break();
                    flow
                },
            )
            .map_err(unstable)?;
            out.outcome.steps += offset;
            Ok(out)
        };
        let mut settle = settle_phase(world, "settling", 0, nu.max_settle_steps)?;
        if bonded {
            // Bonds made; from now on they only break. The body must stand on them
            // alone: relax again with bonding off, on what is left of the budget.
            world
                .set_bonding(false)
                .map_err(dem_err("mechanics.bond"))?;
            let first = settle.outcome.steps;
            let left = nu.max_settle_steps.saturating_sub(first).max(1000);
            settle = settle_phase(world, "settling, bonds made", first, left)?;
        }
        *cache = Some(SettleCache {
            key,
            built: Built {
                world: world.clone(),
                bed_wall: built.bed_wall,
                terrain: built.terrain.clone(),
                gauge: built.gauge,
                fill: built.fill.clone(),
                build_s: built.build_s,
            },
            settle: settle.clone(),
            notes: assumptions[notes_before..].to_vec(),
            theta0: theta.clone(),
            start_stability: None,
        });
        settle
    };
    let settle_s = t_settle.elapsed().as_secs_f64();
    world.reset_counters();
    // Sensors read the settled positions.
    let settled: Vec<DVec3> = world.particles().positions().to_vec();
    let sensors = place_sensors(f, &s.sensors, &sensor_pos, &settled)?;

    // Hydro on the settled network.
    let rain = hyetograph(l)?;
    let flux_law = match s.physics.flux_law {
        FluxLawSpec::Paper => FluxLaw::Paper,
        FluxLawSpec::Richards => FluxLaw::default(),
    };
    let config = HydroConfig {
        flux_law,
        ..HydroConfig::default()
    };
    let hydro_err = |field: &'static str| {
        move |source| ScenarioError::Hydro {
            file: f.into(),
            field: field.into(),
            source,
        }
    };
    let net = contact_network(world, porosity);
    let mut hydro = HydroModel::new(&net, soil, &theta, config).map_err(hydro_err("soil"))?;
    let radii = world.particles().radii().to_vec();
    let surface: Vec<(usize, f64)> = if s.physics.rain_by_rays {
        let c = rain_catchment(&settled, &radii, &built.terrain.bed, &RainParams::default())
            .map_err(|source| ScenarioError::Terrain {
                file: f.into(),
                source: Box::new(source),
            })?;
        assumptions.push(format!(
            "rain: vertical rays on {:.3} m cells; {:.1} m² of the rained plan falls on bare bed or \
             misses and leaves as surface water, not counted as rain on the body",
            c.cell_m,
            c.bare_area_m2() + c.missed_area_m2
        ));
        c.surface_particles()
            .into_iter()
            .map(|i| (i, c.area_m2[i]))
            .collect()
    } else {
        let flags = contact_count_surface(&settled, &radii, &ContactCountParams::default())
            .map_err(|source| ScenarioError::Terrain {
                file: f.into(),
                source: Box::new(source),
            })?;
        assumptions.push(
            "rain: the paper's contact-count heuristic picks the surface particles; each gets its plan \
             cross-section πr² of rain"
                .into(),
        );
        (0..n)
            .filter(|&i| flags[i])
            .map(|i| (i, std::f64::consts::PI * radii[i] * radii[i]))
            .collect()
    };
    hydro
        .set_rain(&surface, rain.clone())
        .map_err(hydro_err("rainfall"))?;
    let scheme = match nu.hydro_scheme {
        HydroScheme::Explicit => Scheme::Explicit,
        HydroScheme::Implicit => Scheme::Implicit,
    };
    let direction = match s.physics.seepage_direction {
        SeepageDirectionSpec::AlongGradient => SeepageDirection::AlongGradient,
        SeepageDirectionSpec::Fixed((x, y, z)) => SeepageDirection::Fixed(DVec3::new(x, y, z)),
    };
    let seepage_on = s.physics.seepage_force && variant != ModelVariant::SaturatedWaterContent;
    // The end of the rain, for the saturated model's ramp.
    let rain_end = rain
        .steps()
        .filter(|&(_, i)| i > 0.0)
        .map(|(t, _)| rain.next_change_after(t).unwrap_or(s.duration_s))
        .fold(0.0, f64::max)
        .min(s.duration_s)
        .max(nu.coupling_interval_s.min(s.duration_s));
    match variant {
        ModelVariant::SaturatedWaterContent => assumptions.push(format!(
            "model saturated_water_content: θ ramps linearly from its initial value to θs = {} over the \
             rain ({rain_end} s); friction and weight follow θ; no transfer, no seepage force",
            soil.theta_s()
        )),
        ModelVariant::SeepageForce => assumptions.push(
            "model seepage_force: moisture moves as in the proposed model, but only the seepage force acts; \
             friction and weight keep their initial values"
                .into(),
        ),
        ModelVariant::Proposed => {}
    }

    let mut rec = RunRecord {
        scenario: s.name.clone(),
        model: variant,
        assumptions,
        particles: n,
        porosity,
        bed_facets: built.terrain.bed.triangles_in_group(0).len(),
        settle: relax_record(&settle),
        times_s: Vec::new(),
        rain_depth_m: Vec::new(),
        sensors: sensors
            .iter()
            .map(|p| SensorSeries {
                name: p.name.clone(),
                position_m: p.position_m.to_array(),
                radius_m: p.radius_m,
                particles: p.particles.len(),
                theta: Vec::new(),
            })
            .collect(),
        wall: built.gauge.map(|g| WallSeries {
            name: s
                .wall_gauge
                .as_ref()
                .map(|w| w.name.clone())
                .unwrap_or_default(),
            area_m2: g.area_m2,
            normal: g.normal.to_array(),
            force_n: Vec::new(),
            pressure_pa: Vec::new(),
        }),
        relaxations: Vec::new(),
        equilibrium_reached: settle.outcome.reached(),
        mean_theta: Vec::new(),
        bonds: Vec::new(),
        friction_clamped: 0,
        stopped_early: false,
        failure: None,
        mass_balance: MassBalanceRecord::default(),
        timings: Timings {
            build_s: built.build_s,
            settle_s,
            ..Timings::default()
        },
        stability: None,
    };
    let gauge = built.gauge;
    let bed_wall = built.bed_wall;
    let mut seepage = vec![DVec3::ZERO; n];
    let mut record_state = |rec: &mut RunRecord,
                            world: &World,
                            theta: &[f64],
                            seepage: &[DVec3],
                            t: f64|
     -> Result<(), ScenarioError> {
        rec.times_s.push(t);
        rec.rain_depth_m.push(rain.depth_between_m(0.0, t));
        for (series, placed) in rec.sensors.iter_mut().zip(&sensors) {
            series.theta.push(read_sensor(placed, theta, &volume));
        }
        if let (Some(w), Some(g)) = (rec.wall.as_mut(), gauge) {
            let force = world.wall(bed_wall).group_force(g.group);
            w.force_n.push(force.to_array());
            w.pressure_pa.push(-force.dot(g.normal) / g.area_m2);
        }
        let total_v: f64 = volume.iter().sum();
        rec.mean_theta
            .push(theta.iter().zip(&volume).map(|(t, v)| t * v).sum::<f64>() / total_v);
        if bonded {
            rec.bonds.push(world.bond_count() + world.wall_bond_count());
        }
        let p = world.particles();
        sink.frame(&Frame {
            time_s: t,
            positions_m: p.positions(),
            radii_m: p.radii(),
            theta,
            friction: p.frictions(),
            seepage_force_n: seepage,
            velocity_m_per_s: p.velocities(),
        })?;
        Ok(())
    };
    record_state(&mut rec, world, &theta, &seepage, 0.0)?;
    // The factor of safety (stability.rs): on the settled state, then as asked.
    let probe = crate::stability::Probe::new(l, &built.terrain, porosity, &radii)?;
    let mut stability = probe.as_ref().map(|p| p.record());
    let assess = |stability: &mut Option<StabilityRecord>,
                  world: &World,
                  theta: &[f64],
                  t: f64|
     -> Result<(), ScenarioError> {
        if let (Some(p), Some(r)) = (&probe, stability.as_mut()) {
            p.assess(r, world, t, theta, &volume, &soil, &law, f)?;
        }
        Ok(())
    };
    let stability_key = serde_json::to_string(&s.stability).unwrap_or_default();
    let cached_start = cache
        .as_ref()
        .and_then(|c| c.start_stability.as_ref())
        .filter(|(k, _)| *k == stability_key)
        .map(|(_, r)| r.clone());
    match (cached_start, stability.is_some()) {
        (Some(r), true) => stability = Some(r),
        _ => {
            assess(&mut stability, world, &theta, 0.0)?;
            if let (Some(c), Some(r)) = (cache.as_mut(), &stability) {
                c.start_stability = Some((stability_key, r.clone()));
            }
        }
    }

    let mut t = 0.0;
    let mut hydro_s = 0.0;
    let mut mech_s = 0.0;
    let storage0 = hydro.storage_m3();
    // The water balance as of the last recorded state: a run that fails mid-interval
    // reports the balance its series end at, not that of the interval it lost.
    let mut balance = (hydro.mass_balance(), storage0);
    while !stopped && t < s.duration_s * (1.0 - 1e-12) {
        let step = nu.coupling_interval_s.min(s.duration_s - t);
        let th = Instant::now();
        match variant {
            ModelVariant::SaturatedWaterContent => {
                let frac = ((t + step) / rain_end).min(1.0);
                for i in 0..n {
                    theta[i] = theta0[i] + (soil.theta_s() - theta0[i]) * frac;
                }
            }
            _ => {
                hydro
                    .advance(step, scheme)
                    .map_err(hydro_err("numerics.hydro_scheme"))?;
                theta.copy_from_slice(hydro.theta());
            }
        }
        if seepage_on {
            seepage = match s.physics.seepage_form {
                SeepageForm::PorePressure => hydro.pore_pressure_forces_n(),
                SeepageForm::TotalHead => hydro.seepage_forces_n(direction),
            };
        }
        hydro_s += th.elapsed().as_secs_f64();
        t += step;
        let tm = Instant::now();
        if changes_strength {
            apply(world, &theta, &mut clamp)?;
        }
        world.external_forces_mut().copy_from_slice(&seepage);
        let out = match relax_reporting(
            world,
            Judge::Body,
            nu.equilibrium_ratio,
            nu.equilibrium_hold_steps,
            nu.max_relax_steps,
            &mut |_, _| ControlFlow::Continue(()),
        ) {
            Ok(out) => out,
            Err(source) => {
                // The slope blew up: keep the record so far, and say why it stops.
                let e = ScenarioError::Unstable {
                    file: f.into(),
                    phase: format!("the interval ending at t = {t} s"),
                    source,
                };
                rec.failure = Some(e.to_string());
                rec.equilibrium_reached = false;
                break;
            }
        };
        mech_s += tm.elapsed().as_secs_f64();
        rec.relaxations.push(relax_record(&out));
        rec.equilibrium_reached &= out.outcome.reached();
        record_state(&mut rec, world, &theta, &seepage, t)?;
        if probe.as_ref().is_some_and(|p| p.every_interval()) {
            assess(&mut stability, world, &theta, t)?;
        }
        balance = (hydro.mass_balance(), hydro.storage_m3());
        if variant != ModelVariant::SaturatedWaterContent {
            let net = contact_network(world, porosity);
            hydro.set_network(&net).map_err(hydro_err("network"))?;
        }
        stopped |= progress(&Progress {
            time_s: t,
            duration_s: s.duration_s,
            rain_depth_m: rain.depth_between_m(0.0, t),
            ratio: out.outcome.ratio.mean_ratio,
            phase: "interval",
            steps: out.outcome.steps,
            particles: n,
        })
        .is_break();
    }
    // The end of the event, when only the start and the end are asked for (not after a
    // failure: the world is then past its last recorded state; not when the caller
    // stopped the run: a search takes minutes).
    if probe.as_ref().is_some_and(|p| !p.every_interval())
        && rec.times_s.len() > 1
        && rec.failure.is_none()
        && !stopped
    {
        assess(&mut stability, world, &theta, t)?;
    }
    rec.stability = stability;
    rec.stopped_early = stopped;
    rec.friction_clamped = (clamp.below_range + clamp.above_range) as usize;
    if clamp.below_range + clamp.above_range > 0 {
        rec.assumptions.push(format!(
            "friction law clamped outside its calibrated range: {} evaluations below, {} above",
            clamp.below_range, clamp.above_range
        ));
    }
    rec.mass_balance = if variant == ModelVariant::SaturatedWaterContent {
        let stored: f64 = theta
            .iter()
            .zip(&theta0)
            .zip(&volume)
            .map(|((a, b), v)| (a - b) * v)
            .sum();
        MassBalanceRecord {
            rain_in_m3: 0.0,
            storage_change_m3: stored,
            runoff_m3: 0.0,
            boundary_out_m3: 0.0,
            closure_relative: 0.0,
        }
    } else {
        let (b, storage) = balance;
        let storage_change = storage - storage0;
        let residual =
            b.rain_in_m3 + b.boundary_in_m3 - storage_change - b.runoff_m3 - b.boundary_out_m3;
        let scale = b.rain_in_m3.abs().max(storage_change.abs());
        MassBalanceRecord {
            rain_in_m3: b.rain_in_m3,
            storage_change_m3: storage_change,
            runoff_m3: b.runoff_m3,
            boundary_out_m3: b.boundary_out_m3,
            closure_relative: if scale > 0.0 {
                residual.abs() / scale
            } else {
                residual.abs()
            },
        }
    };
    let c = world.counters();
    rec.timings.hydro_s = hydro_s;
    rec.timings.mechanics_s = mech_s;
    rec.timings.dem_neighbours_s = c.neighbours.as_secs_f64();
    rec.timings.dem_contacts_s = c.contacts.as_secs_f64();
    rec.timings.dem_forces_s = c.forces.as_secs_f64();
    rec.timings.dem_integration_s = c.integration.as_secs_f64();
    rec.timings.total_s = t_start.elapsed().as_secs_f64();
    Ok(rec)
}
