//! The staggered quasi-static loop of DESIGN.md §3.
//!
//! 1. Build the world and settle it under gravity (dry weight plus the initial water,
//!    friction from the initial θ) until the unbalanced-force ratio reaches the target.
//! 2. Each coupling interval Δt_c (minutes of rain), with the contact network frozen:
//!    advance moisture on its own clock (hydro, explicit at its stability limit or
//!    implicit); the saturated-water-content model instead ramps θ to θs over the rain.
//! 3. Update each particle as the model of Table 3 says (`water_mechanics.rs`):
//!    friction μ(θ) from the law (soil-calib), mass m = ρ_dry V_s + ρ_w θ V (if the
//!    weight changes with water), seepage force F = γ_w I V (eqs. 7–8, hydro).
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
//! Progress is reported through the settle, once at t = 0 when the rain starts, and
//! after every interval. The progress callback may stop the run (Ctrl-C) at its next
//! call, and the stop flag of [`run_stoppable`] within an interval, between two steps of
//! the water or the relaxation: the record then holds the intervals done, with
//! `stopped_early` set (an interval stopped midway is not recorded).
//!
//! The phases are methods: `Run::new` (the world, θ₀, friction and weight from
//! θ₀), `settle`, `start_rain` (hydro, rain surface, model, first record), then
//! `Rain::interval` per Δt_c (steps 2–4 and the FS probe) and `finish` (the last FS,
//! mass balance, timings).

use crate::body::{body_state, BodyState};
use crate::error::ScenarioError;
use crate::load::{hyetograph, soil_of, LoadedScenario};
use crate::moisture::{initial_theta, place_sensors, read_sensor, sensor_positions, PlacedSensor};
use crate::movement::{BodyNow, Criterion, MovementRecord};
use crate::network::ContactNetwork;
use crate::record::*;
use crate::schema::*;
use crate::stability::{Probe, StateWater};
use crate::water_mechanics::{
    dem_error, free_surface_m2, model_of, surface_traction_n, Interval, SurfaceParticle,
    WaterBalance, WaterMechanics, WetParticles,
};
use crate::world_build::{build, Built};
use dem_core::{
    DVec3, EquilibriumJudge, Fixity, MeanRatio, RelaxOutcome, RelaxPlan, UnbalancedForce, World,
};
use hydro::suction_stress::suction_stresses_pa;
use hydro::{FluxLaw, HydroConfig, HydroModel, Hyetograph, Scheme, VanGenuchten};
use soil_calib::{ClampRecord, FrictionLaw};
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;
use terrain_import::rain_surface::{
    contact_count_surface, exposed_particles_with_tops, rain_catchment, ContactCountParams,
    RainParams,
};

pub use crate::water_mechanics::WATER_DENSITY_KG_PER_M3;

/// The progress callback of a run: [`ControlFlow::Break`] stops it.
type ProgressFn<'p> = dyn FnMut(&Progress) -> ControlFlow<()> + 'p;

/// The phase of a run that a [`Progress`] report comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunPhase {
    /// Settling under gravity (bonding every contact made, when the scenario bonds).
    Settling,
    /// Settling again on the bonds made, bonding off.
    SettlingOnBonds,
    /// Settling again with the suction stress of the initial water on the free surface.
    SettlingWithSuction,
    /// A coupling interval of the rain.
    Interval,
}

impl RunPhase {
    /// The phase's name: "settling", "settling, bonds made", "interval".
    pub fn name(self) -> &'static str {
        match self {
            RunPhase::Settling => "settling",
            RunPhase::SettlingOnBonds => "settling, bonds made",
            RunPhase::SettlingWithSuction => "settling, suction on",
            RunPhase::Interval => "interval",
        }
    }

    /// True while the world settles, before the rain.
    pub fn is_settling(self) -> bool {
        matches!(
            self,
            RunPhase::Settling | RunPhase::SettlingOnBonds | RunPhase::SettlingWithSuction
        )
    }
}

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
    /// The phase.
    pub phase: RunPhase,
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

/// Judges the body as [`Judge`] says, keeping the body state of the last check.
struct Judged {
    judge: Judge,
    bonds: bool,
    state: Option<BodyState>,
}

impl EquilibriumJudge for Judged {
    fn judge(&mut self, world: &World, target: f64) -> (UnbalancedForce, bool) {
        match self.judge {
            Judge::Everything => MeanRatio.judge(world, target),
            Judge::Body => {
                // The body (bonds walked, a union–find) is needed at every check only
                // when it is what is judged; the settle needs it once, for its record.
                let b = body_state(world, self.bonds);
                let r = (b.ratio, b.in_equilibrium(target, world.len()));
                self.state = Some(b);
                r
            }
        }
    }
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
    let plan = RelaxPlan {
        target_ratio: target,
        max_steps,
        check_every: 100,
        hold_steps,
        report_every: 2000,
    };
    let bonds = world.contact_model().bond.any();
    let mut judged = Judged {
        judge,
        bonds,
        state: None,
    };
    let outcome = world.relax(&plan, &mut judged, report)?;
    let state = judged.state.unwrap_or_else(|| body_state(world, bonds));
    Ok(Relaxed { outcome, state })
}

/// The steps a later stage of the settle may take when the earlier ones took `used` of
/// the settle's `budget`: what is left, and at least a quarter of the budget
/// (`numerics.max_settle_steps`).
fn later_stage_budget(budget: u64, used: u64) -> u64 {
    budget.saturating_sub(used).max(budget / 4).max(1)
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
    pub(crate) key: String,
    pub(crate) built: Built,
    pub(crate) settle: Relaxed,
    pub(crate) notes: Vec<String>,
    /// The initial θ, set on the fill's positions (before settling moved them).
    pub(crate) theta0: Vec<f64>,
    /// The stability record after the assessment of the settled state, for the
    /// stability block it was made with (as text): the same for every run that shares
    /// the settle, so a search of minutes is not repeated.
    pub(crate) start_stability: Option<(String, StabilityRecord)>,
}

/// Everything the settled state depends on, as text.
pub(crate) fn settle_key(l: &LoadedScenario) -> String {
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
        "suction_stress": s.physics.suction_stress,
        "equilibrium_ratio": s.numerics.equilibrium_ratio,
        "max_settle_steps": s.numerics.max_settle_steps,
        "equilibrium_hold_steps": s.numerics.equilibrium_hold_steps,
        "cohesion_calibration_particles": s.numerics.cohesion_calibration_particles,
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

/// As [`run_cached`], also stopped within an interval once `stop` is set (between two
/// steps of the water or of the relaxation), as Ctrl-C sets it; the record then holds
/// the intervals done, with `stopped_early` set. `None` is [`run_cached`].
pub fn run_stoppable(
    l: &LoadedScenario,
    cache: &mut Option<SettleCache>,
    sink: &mut dyn FrameSink,
    progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
    stop: Option<Arc<AtomicBool>>,
) -> Result<RunRecord, ScenarioError> {
    run_inner(l, cache, sink, progress, stop)
}

/// Whether `stop` is given and set.
fn stop_set(stop: &Option<Arc<AtomicBool>>) -> bool {
    stop.as_ref().is_some_and(|f| f.load(Ordering::Relaxed))
}

/// As [`run`], starting from the settled state in `cache` when it was made from the
/// same settling inputs, and leaving this run's settled state there otherwise.
pub fn run_cached(
    l: &LoadedScenario,
    cache: &mut Option<SettleCache>,
    sink: &mut dyn FrameSink,
    progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
) -> Result<RunRecord, ScenarioError> {
    run_inner(l, cache, sink, progress, None)
}

fn run_inner(
    l: &LoadedScenario,
    cache: &mut Option<SettleCache>,
    sink: &mut dyn FrameSink,
    progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
    stop: Option<Arc<AtomicBool>>,
) -> Result<RunRecord, ScenarioError> {
    let t_start = Instant::now();
    let law = crate::load::friction_law(l)?;
    let key = settle_key(l);
    let hit = cache.as_ref().filter(|c| c.key == key).cloned();
    let mut run = Run::new(l, hit.as_ref(), law)?;
    run.stop = stop;
    let t_settle = Instant::now();
    let settle = run.settle(hit, key, cache, progress)?;
    let settle_s = t_settle.elapsed().as_secs_f64();
    let mut rain = run.start_rain(&settle, settle_s, cache, sink)?;
    // The rain starts: one report at t = 0 on the settled state.
    rain.run.stopped |= progress(&Progress {
        time_s: 0.0,
        duration_s: l.scenario.duration_s,
        rain_depth_m: 0.0,
        ratio: settle.outcome.ratio.mean_ratio,
        phase: RunPhase::Interval,
        steps: 0,
        particles: rain.run.built.world.len(),
    })
    .is_break();
    while !rain.done() {
        if rain.interval(sink, progress)?.is_break() {
            break;
        }
    }
    rain.finish(t_start)
}

/// Where the rain falls: every rained particle with its plan area (m²), and whether it
/// is part of the body's free surface (open to the air; the suction's traction acts on
/// it), one flag per entry of `surface`.
struct Catchment {
    surface: Vec<(usize, f64)>,
    exposed: Vec<bool>,
    /// The local top of each entry of `surface` (terrain-import's
    /// `exposed_particles_with_tops`), m: where an interior grain's gap opens.
    tops_m: Vec<f64>,
    note: String,
}

impl Catchment {
    /// Removes the particles flagged in `gone` (one flag per particle of the world).
    fn drop_particles(&mut self, gone: &[bool]) {
        let kept: Vec<usize> = (0..self.surface.len())
            .filter(|&k| !gone[self.surface[k].0])
            .collect();
        self.surface = kept.iter().map(|&k| self.surface[k]).collect();
        self.exposed = kept.iter().map(|&k| self.exposed[k]).collect();
        self.tops_m = kept.iter().map(|&k| self.tops_m[k]).collect();
    }

    /// The rained particles that are not the free surface, each with the depth of its
    /// gap below the surface, m: from its centre (`positions_m`, the world's) up to its
    /// local top.
    fn interior_depths(&self, positions_m: &[DVec3]) -> Vec<(usize, f64)> {
        self.surface
            .iter()
            .zip(&self.exposed)
            .zip(&self.tops_m)
            .filter(|((_, &e), _)| !e)
            .map(|((s, _), &top)| (s.0, top - positions_m[s.0].z))
            .collect()
    }

    /// The free-surface particles with their plan areas, in the order of `surface`.
    fn exposed_with_areas(&self) -> Vec<(usize, f64)> {
        self.surface
            .iter()
            .zip(&self.exposed)
            .filter(|(_, &e)| e)
            .map(|(&s, _)| s)
            .collect()
    }
}

/// A run up to the rain: the world, the particles' water, and the record's notes on
/// them. The phases of the loop are its methods and those of [`Rain`].
struct Run<'a, L> {
    l: &'a LoadedScenario,
    built: Built,
    /// What water does to each particle's friction and weight.
    wet: WetParticles<L>,
    /// Initial water content, set on the fill's positions.
    theta0: Vec<f64>,
    /// Water content now.
    theta: Vec<f64>,
    /// The sensors' positions on the ground, m.
    sensor_pos: Vec<DVec3>,
    soil: VanGenuchten,
    /// Clamped evaluations of the friction law.
    clamp: ClampRecord,
    assumptions: Vec<String>,
    /// The progress callback asked to stop.
    stopped: bool,
    /// Set from outside to stop within an interval.
    stop: Option<Arc<AtomicBool>>,
}

impl<'a, L: FrictionLaw> Run<'a, L> {
    /// The world (built, or the settled one of `hit`), the initial θ, and friction and
    /// weight from it: the same for every model, so one settle serves them all.
    fn new(
        l: &'a LoadedScenario,
        hit: Option<&SettleCache>,
        law: L,
    ) -> Result<Self, ScenarioError> {
        let s = &l.scenario;
        let f = l.file.as_str();
        let built = match hit {
            Some(c) => c.built.clone(),
            None => build(l)?,
        };
        let assumptions = built.terrain.notes.clone();
        let centers: Vec<DVec3> = built.world.particles().positions().to_vec();
        let sensor_pos = sensor_positions(f, &s.sensors, &built.terrain.ground)?;
        let theta = match hit {
            Some(c) => c.theta0.clone(),
            None => initial_theta(&s.initial_moisture, &s.sensors, &sensor_pos, &centers),
        };
        let soil = soil_of(s, f)?;
        let wet = WetParticles::new(
            law,
            &built.world,
            built.fill.porosity,
            s.mechanics.density_kg_per_m3,
            s.physics.weight_with_water,
        );
        let mut run = Self {
            l,
            built,
            wet,
            theta0: theta.clone(),
            theta,
            sensor_pos,
            soil,
            clamp: ClampRecord::default(),
            assumptions,
            stopped: false,
            stop: None,
        };
        run.wet
            .set_friction_and_mass(&mut run.built.world, &run.theta, &mut run.clamp, f)?;
        Ok(run)
    }

    fn file(&self) -> &'a str {
        self.l.file.as_str()
    }

    /// Settle: the cached settled state when `hit` has it, else settle under gravity
    /// and leave the result in `cache` under `key` (unless the caller stopped it).
    fn settle(
        &mut self,
        hit: Option<SettleCache>,
        key: String,
        cache: &mut Option<SettleCache>,
        progress: &mut ProgressFn<'_>,
    ) -> Result<Relaxed, ScenarioError> {
        if let Some(c) = hit {
            self.assumptions.extend(c.notes);
            self.assumptions.push(
                "the settled state was reused from an earlier run with the same terrain, particles, \
                 mechanics, soil and initial water (settling is deterministic)"
                    .into(),
            );
            return Ok(c.settle);
        }
        let notes_before = self.assumptions.len();
        let settle = self.settle_fresh(progress)?;
        if self.stopped {
            // A settle cut short by its caller is not the settled state of these
            // inputs: nothing is kept for a later run to start from.
            return Ok(settle);
        }
        *cache = Some(SettleCache {
            key,
            built: self.built.clone(),
            settle: settle.clone(),
            notes: self.assumptions[notes_before..].to_vec(),
            theta0: self.theta.clone(),
            start_stability: None,
        });
        Ok(settle)
    }

    /// Settles the world at its recommended time step: with bonding on when the scenario
    /// bonds, then again on the bonds alone with what is left of the step budget.
    fn settle_fresh(&mut self, progress: &mut ProgressFn<'_>) -> Result<Relaxed, ScenarioError> {
        let l = self.l;
        let s = &l.scenario;
        let f = self.file();
        let nu = &s.numerics;
        let world = &mut self.built.world;
        let dt = world.recommended_time_step();
        world
            .set_time_step(dt)
            .map_err(|e| dem_error(f, "mechanics.time_step_safety", e))?;
        if let Some(b) = &s.mechanics.bond {
            // The body forms in place: every contact made while it settles is bonded.
            world
                .set_bonding(true)
                .map_err(|e| dem_error(f, "mechanics.bond", e))?;
            self.assumptions.push(bond_assumption(b));
        }
        match crate::cohesion_calibration::contact_cohesion(self.l)? {
            Some((c, Some(cal))) => self.assumptions.push(cal.assumption(c.to_walls)),
            Some((c, None)) => self.assumptions.push(cohesion_assumption(&c)),
            None => {}
        }
        let mut settle = self.relax_settle(RunPhase::Settling, 0, nu.max_settle_steps, progress)?;
        if s.mechanics.bond.is_some() {
            // Bonds made; from now on they only break. The body must stand on them
            // alone: relax again with bonding off, on what is left of the budget.
            self.built
                .world
                .set_bonding(false)
                .map_err(|e| dem_error(f, "mechanics.bond", e))?;
            let first = settle.outcome.steps;
            let left = later_stage_budget(nu.max_settle_steps, first);
            settle = self.relax_settle(RunPhase::SettlingOnBonds, first, left, progress)?;
        }
        if s.physics.suction_stress {
            // The body stands with the suction of its initial water: its traction on the
            // settled free surface, relaxed on what is left of the budget.
            let catchment = self.catchment()?;
            let surface = self.free_surface_of(&catchment);
            let field = suction_stresses_pa(&self.soil, &self.theta);
            let traction = surface_traction_n(&surface, &field, None);
            self.built
                .world
                .external_forces_mut()
                .copy_from_slice(&traction);
            self.assumptions.push(
                "the body settled with the suction stress of its initial water on its free surface"
                    .into(),
            );
            let first = settle.outcome.steps;
            let left = later_stage_budget(nu.max_settle_steps, first);
            settle = self.relax_settle(RunPhase::SettlingWithSuction, first, left, progress)?;
        }
        Ok(settle)
    }

    /// One relaxation of the settle, everything judged, reporting as `phase` with its
    /// steps counted from `offset`.
    fn relax_settle(
        &mut self,
        phase: RunPhase,
        offset: u64,
        budget: u64,
        progress: &mut ProgressFn<'_>,
    ) -> Result<Relaxed, ScenarioError> {
        let l = self.l;
        let s = &l.scenario;
        let nu = &s.numerics;
        let n = self.built.world.len();
        let stopped = &mut self.stopped;
        let mut out = relax_reporting(
            &mut self.built.world,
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
                *stopped |= flow.is_break();
                flow
            },
        )
        .map_err(|source| ScenarioError::Unstable {
            file: self.l.file.clone(),
            phase: "settling".into(),
            source,
        })?;
        out.outcome.steps += offset;
        Ok(out)
    }

    /// The start of the rain on the settled world: sensors placed, the hydro model on
    /// the contact network with its rain surface, the model of Table 3, the record with
    /// its first state, and the factor of safety of the settled state.
    fn start_rain(
        mut self,
        settle: &Relaxed,
        settle_s: f64,
        cache: &mut Option<SettleCache>,
        sink: &mut dyn FrameSink,
    ) -> Result<Rain<'a, L>, ScenarioError> {
        let l = self.l;
        let s = &l.scenario;
        let f = self.file();
        self.built.world.reset_counters();
        // Sensors read the settled positions.
        let sensors = place_sensors(
            f,
            &s.sensors,
            &self.sensor_pos,
            self.built.world.particles().positions(),
        )?;
        let rain = hyetograph(self.l)?;
        let mut hydro = self.hydro_model()?;
        let catchment = self.rain_surface()?;
        hydro
            .set_rain(&catchment.surface, rain.clone())
            .map_err(|e| hydro_error(f, "rainfall", e))?;
        hydro
            .close_rain_nodes_below(&self.gap_depths(&catchment))
            .map_err(|e| hydro_error(f, "rainfall", e))?;
        let free = self.free_surface_of(&catchment);
        let model = model_of::<L>(s, &self.soil, &free, rain_end_s(s, &rain));
        self.assumptions.extend(model.assumption());
        let rec = self.new_record(settle, settle_s, &sensors);
        let radii = self.built.world.particles().radii().to_vec();
        let scene_m = scene_box(&self.built.terrain.bed, s.particles.radius_max_m);
        let settled_m = self.built.world.particles().positions().to_vec();
        let balance = WaterBalance {
            hydro: hydro.mass_balance(),
            storage_m3: hydro.storage_m3(),
            storage0_m3: hydro.storage_m3(),
        };
        let mut rain = Rain {
            scheme: match s.numerics.hydro_scheme {
                HydroScheme::Explicit => Scheme::Explicit,
                HydroScheme::Implicit => Scheme::Implicit,
            },
            seepage: vec![DVec3::ZERO; self.built.world.len()],
            fs: FsProbe {
                probe: None,
                record: None,
                soil: self.soil,
                seconds: 0.0,
            },
            run: self,
            model,
            hydro,
            rain,
            sensors,
            rec,
            t: 0.0,
            hydro_s: 0.0,
            mech_s: 0.0,
            balance,
            catchment_from_m: settled_m.clone(),
            settled_m,
            scene_m,
            lost: vec![false; radii.len()],
            catchment_picked_s: Vec::new(),
        };
        let bed = &rain.run.built.terrain.bed;
        sink.scene(&[SceneMesh {
            name: "bed",
            vertices_m: &bed.vertices,
            triangles: &bed.triangles,
            groups: bed.groups.as_deref(),
        }])?;
        rain.record_state(sink)?;
        let l = rain.run.l;
        let probe = Probe::new(l, &rain.run.built.terrain, rain.run.porosity(), &radii)?;
        rain.fs.record = probe.as_ref().map(|p| p.record());
        rain.fs.probe = probe;
        rain.start_stability(cache)?;
        Ok(rain)
    }

    fn porosity(&self) -> f64 {
        self.built.fill.porosity
    }

    /// The hydro model on the settled contact network, initial θ.
    fn hydro_model(&self) -> Result<HydroModel, ScenarioError> {
        let l = self.l;
        let s = &l.scenario;
        let config = HydroConfig {
            flux_law: match s.physics.flux_law {
                FluxLawSpec::Paper => FluxLaw::Paper,
                FluxLawSpec::Richards => FluxLaw::default(),
            },
            ..HydroConfig::default()
        };
        let net = ContactNetwork::new(&self.built.world, self.porosity());
        let mut hydro = HydroModel::new(&net, self.soil, &self.theta, config)
            .map_err(|e| hydro_error(self.file(), "soil", e))?;
        hydro.set_stop_flag(self.stop.clone());
        Ok(hydro)
    }

    /// Whether the stop flag is set.
    fn stop_requested(&self) -> bool {
        stop_set(&self.stop)
    }

    /// The particles the rain falls on, each with its plan area, m² (by vertical rays or
    /// by the paper's contact-count heuristic, `physics.rain_by_rays`), and those of them
    /// that are the body's free surface; the record's note on it is added to the
    /// assumptions.
    fn rain_surface(&mut self) -> Result<Catchment, ScenarioError> {
        let c = self.catchment()?;
        self.assumptions.push(c.note.clone());
        Ok(c)
    }

    /// The rain's particles with their plan areas on the world now, which of them are the
    /// free surface, and the record's note on how they were picked.
    fn catchment(&self) -> Result<Catchment, ScenarioError> {
        let terrain_error = |source| ScenarioError::Terrain {
            file: self.l.file.clone(),
            source: Box::new(source),
        };
        let p = self.built.world.particles();
        let (settled, radii) = (p.positions(), p.radii());
        if self.l.scenario.physics.rain_by_rays {
            let c = rain_catchment(
                settled,
                radii,
                &self.built.terrain.bed,
                &RainParams::default(),
            )
            .map_err(terrain_error)?;
            let rained = c.surface_particles();
            // The free surface: within one largest radius of the local top of the rained
            // particles (two largest radii around in plan), as the contact-count rule's
            // depth clause; the rest are grains a ray reached through a gap.
            let r_max = self.l.scenario.particles.radius_max_m;
            let (exposed, tops_m) =
                exposed_particles_with_tops(settled, radii, &rained, r_max, 2.0 * r_max)
                    .map_err(terrain_error)?;
            let note = format!(
                "rain: vertical rays on {:.3} m cells; {:.1} m² of the rained plan falls on bare bed or \
                 misses and leaves as surface water, not counted as rain on the body; of the {} \
                 particles rained on, {} are the free surface (open to the air, loaded by the \
                 suction on it) and {} lie inside the body, reached through gaps between surface \
                 grains (they take their rain, until the water stands to the surface above \
                 them, but are not open to the air)",
                c.cell_m,
                c.bare_area_m2() + c.missed_area_m2,
                rained.len(),
                exposed.len(),
                rained.len() - exposed.len()
            );
            // `exposed` is the subsequence of `rained` that is the free surface.
            let mut next = exposed.iter().peekable();
            let flags = rained
                .iter()
                .map(|i| next.next_if(|&e| e == i).is_some())
                .collect();
            let surface = rained.iter().map(|&i| (i, c.area_m2[i])).collect();
            Ok(Catchment {
                surface,
                exposed: flags,
                tops_m,
                note,
            })
        } else {
            let flags = contact_count_surface(settled, radii, &ContactCountParams::default())
                .map_err(terrain_error)?;
            let surface: Vec<(usize, f64)> = (0..radii.len())
                .filter(|&i| flags[i])
                .map(|i| (i, std::f64::consts::PI * radii[i] * radii[i]))
                .collect();
            let note =
                "rain: the paper's contact-count heuristic picks the surface particles; each gets \
                 its plan cross-section πr² of rain"
                    .to_string();
            Ok(Catchment {
                exposed: vec![true; surface.len()],
                tops_m: surface
                    .iter()
                    .map(|s| settled[s.0].z + radii[s.0])
                    .collect(),
                surface,
                note,
            })
        }
    }

    /// The closed rain nodes of `c` with the depths of their gaps, m: up to the local
    /// top the free surface was picked by.
    fn gap_depths(&self, c: &Catchment) -> Vec<(usize, f64)> {
        c.interior_depths(self.built.world.particles().positions())
    }

    /// The free surface of a catchment: its exposed particles' free-surface vectors on
    /// the ground mesh over their catchment areas (`water_mechanics::free_surface_m2`).
    fn free_surface_of(&self, c: &Catchment) -> Vec<SurfaceParticle> {
        let p = self.built.world.particles();
        free_surface_m2(
            &c.exposed_with_areas(),
            p.positions(),
            p.radii(),
            &self.built.terrain.ground,
            2.0 * self.l.scenario.particles.radius_max_m,
        )
    }

    /// The record at the start of the rain: the settle, empty series.
    fn new_record(&self, settle: &Relaxed, settle_s: f64, sensors: &[PlacedSensor]) -> RunRecord {
        let l = self.l;
        let s = &l.scenario;
        let built = &self.built;
        RunRecord {
            scenario: s.name.clone(),
            model: s.model,
            assumptions: self.assumptions.clone(),
            particles: built.world.len(),
            porosity: self.porosity(),
            bed_facets: built.terrain.bed.triangles_in_group(0).len(),
            settle: relax_record(settle),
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
            movement: MovementRecord::new(self.failure_criterion()),
            pore_pressure: Vec::new(),
            lost_particles: Vec::new(),
        }
    }

    /// The failure criterion of the scenario's `stability.failure` block, the
    /// displacement defaulting to one mean particle diameter.
    fn failure_criterion(&self) -> Criterion {
        let g = &self.l.scenario.stability.failure;
        let r = self.built.world.particles().radii();
        let mean_diameter_m = 2.0 * r.iter().sum::<f64>() / r.len().max(1) as f64;
        Criterion {
            displacement_m: g.displacement_m.unwrap_or(mean_diameter_m),
            moved_fraction: g.moved_fraction,
        }
    }
}

/// The record's sentence on a contact cohesion stated as the micro-parameter `c`.
fn cohesion_assumption(c: &dem_core::ContactCohesion) -> String {
    format!(
        "cohesion: a contact cohesion of {} kPa on π·min(r)² at every particle contact{} \
         (a pull and a sliding strength of c_c·π r² while the spheres touch, never broken), \
         from the fill on; `raindem check --strength` gives the c′ (kPa) and φ′ it makes of \
         these particles",
        c.stress_pa / 1e3,
        if c.to_walls { " and at the bed" } else { "" }
    )
}

/// The record's sentence on the contact bonds of `b`.
fn bond_assumption(b: &Bond) -> String {
    format!(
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
    )
}

/// The end of the rain, for the saturated model's ramp: the end of the last interval
/// of rain, within the run, and at least one coupling interval, s.
fn rain_end_s(s: &Scenario, rain: &Hyetograph) -> f64 {
    rain.steps()
        .filter(|&(_, i)| i > 0.0)
        .map(|(t, _)| rain.next_change_after(t).unwrap_or(s.duration_s))
        .fold(0.0, f64::max)
        .min(s.duration_s)
        .max(s.numerics.coupling_interval_s.min(s.duration_s))
}

/// A hydro error on a scenario field.
fn hydro_error(file: &str, field: &str, source: hydro::HydroError) -> ScenarioError {
    ScenarioError::Hydro {
        file: file.into(),
        field: field.into(),
        source,
    }
}

/// The factor-of-safety probe of a run (`stability.rs`) and what it has found. It
/// takes tan φ' from the particles' friction law as `infinite_slope.rs` reads it.
struct FsProbe {
    probe: Option<Probe>,
    record: Option<StabilityRecord>,
    soil: VanGenuchten,
    /// Wall-clock time in the searches, s.
    seconds: f64,
}

impl FsProbe {
    /// Assesses the state at `time_s` of particles whose water is `wet`, when the
    /// scenario asks for an FS.
    fn assess<L: FrictionLaw>(
        &mut self,
        world: &World,
        time_s: f64,
        theta: &[f64],
        wet: &WetParticles<L>,
        file: &str,
    ) -> Result<(), ScenarioError> {
        if let (Some(p), Some(r)) = (&self.probe, self.record.as_mut()) {
            let t0 = Instant::now();
            let water = StateWater {
                theta,
                volumes_m3: wet.volumes_m3(),
                retention: &self.soil,
                law: wet.law(),
            };
            let assessed = p.assess(r, world, time_s, &water, file);
            self.seconds += t0.elapsed().as_secs_f64();
            assessed?;
        }
        Ok(())
    }

    /// Whether every recorded state is assessed.
    fn every_interval(&self) -> bool {
        self.probe.as_ref().is_some_and(|p| p.every_interval())
    }

    /// Whether only the settled state and the last recorded state are assessed.
    fn start_and_end(&self) -> bool {
        self.probe.as_ref().is_some_and(|p| !p.every_interval())
    }
}

/// A run during the rain: the hydro model, the model of Table 3, the record so far.
struct Rain<'a, L> {
    run: Run<'a, L>,
    model: Box<dyn WaterMechanics<L>>,
    hydro: HydroModel,
    scheme: Scheme,
    rain: Hyetograph,
    sensors: Vec<PlacedSensor>,
    /// The external force on each particle, N.
    seepage: Vec<DVec3>,
    fs: FsProbe,
    rec: RunRecord,
    /// Time from the start of the rain, s.
    t: f64,
    /// Wall-clock time in hydro and in the mechanics, s.
    hydro_s: f64,
    mech_s: f64,
    /// The water balance as of the last recorded state: a run that fails mid-interval
    /// reports the balance its series end at, not that of the interval it lost.
    balance: WaterBalance,
    /// The settled positions the displacements are measured from, m.
    settled_m: Vec<DVec3>,
    /// The box a particle must stay in to be part of the scene, m ([`scene_box`]).
    scene_m: (DVec3, DVec3),
    /// Whether each particle has left the scene (and is held where it left it).
    lost: Vec<bool>,
    /// Where the particles were when the rain's surface was last picked, m.
    catchment_from_m: Vec<DVec3>,
    /// The times the rain's surface was picked again as the body moved, s.
    catchment_picked_s: Vec<f64>,
}

/// The box of the scene, m: the bed's plan extent widened by one largest radius, from
/// two largest radii below the bed's lowest point up without bound. A particle outside
/// it has gone over a wall or off the bed's edge, where nothing will ever hold it: it
/// would fall for the rest of the run (kilometres over a storm) and stretch the
/// neighbour grid over the whole fall.
fn scene_box(bed: &terrain_import::TriMesh, r_max_m: f64) -> (DVec3, DVec3) {
    let (lo, hi) = bed
        .bounds()
        .unwrap_or((DVec3::splat(f64::NEG_INFINITY), DVec3::splat(f64::INFINITY)));
    (
        DVec3::new(lo.x - r_max_m, lo.y - r_max_m, lo.z - 2.0 * r_max_m),
        DVec3::new(hi.x + r_max_m, hi.y + r_max_m, f64::INFINITY),
    )
}

impl<L: FrictionLaw> Rain<'_, L> {
    /// Whether the run is over: the caller stopped it, or the event is done.
    fn done(&self) -> bool {
        let l = self.run.l;
        let s = &l.scenario;
        self.run.stopped || self.t >= s.duration_s * (1.0 - 1e-12)
    }

    /// The factor of safety of the settled state: from the cache when the same
    /// stability block assessed it, else assessed and left in the cache.
    fn start_stability(&mut self, cache: &mut Option<SettleCache>) -> Result<(), ScenarioError> {
        let stability_key =
            serde_json::to_string(&self.run.l.scenario.stability).unwrap_or_default();
        let cached_start = cache
            .as_ref()
            .and_then(|c| c.start_stability.as_ref())
            .filter(|(k, _)| *k == stability_key)
            .map(|(_, r)| r.clone());
        match (cached_start, self.fs.record.is_some()) {
            (Some(r), true) => self.fs.record = Some(r),
            _ => {
                self.assess()?;
                if let (Some(c), Some(r)) = (cache.as_mut(), &self.fs.record) {
                    c.start_stability = Some((stability_key, r.clone()));
                }
            }
        }
        Ok(())
    }

    /// Assesses the factor of safety of the state now.
    fn assess(&mut self) -> Result<(), ScenarioError> {
        let run = &self.run;
        self.fs
            .assess(&run.built.world, self.t, &run.theta, &run.wet, run.file())
    }

    /// One coupling interval: the water over it, what the water does to each particle,
    /// the relaxation, the record and the factor of safety. Breaks when the relaxation
    /// blew up (the record says why).
    fn interval(
        &mut self,
        sink: &mut dyn FrameSink,
        progress: &mut ProgressFn<'_>,
    ) -> Result<ControlFlow<()>, ScenarioError> {
        let l = self.run.l;
        let s = &l.scenario;
        let f = self.run.file();
        if !self.advance_water()? {
            self.run.stopped = true;
            return Ok(ControlFlow::Break(()));
        }
        let tm = Instant::now();
        let run = &mut self.run;
        let world = &mut run.built.world;
        self.model
            .set_strength_and_weight(&run.wet, world, &run.theta, &mut run.clamp, f)?;
        self.model.set_cohesion(world, &run.theta, f)?;
        world.external_forces_mut().copy_from_slice(&self.seepage);
        let Some(out) = self.relax_interval() else {
            return Ok(ControlFlow::Break(()));
        };
        if self.run.stop_requested() {
            // Stopped midway through the relaxation: that state is not a result.
            self.run.stopped = true;
            return Ok(ControlFlow::Break(()));
        }
        self.hold_lost_particles()?;
        self.mech_s += tm.elapsed().as_secs_f64();
        self.rec.relaxations.push(relax_record(&out));
        self.rec.equilibrium_reached &= out.outcome.reached();
        self.record_state(sink)?;
        if self.fs.every_interval() && !self.run.stop_requested() {
            self.assess()?;
        }
        self.balance.hydro = self.hydro.mass_balance();
        self.balance.storage_m3 = self.hydro.storage_m3();
        if self.model.transfers_water() {
            let net = ContactNetwork::new(&self.run.built.world, self.run.porosity());
            self.hydro
                .set_network(&net)
                .map_err(|e| hydro_error(f, "network", e))?;
        }
        self.follow_the_surface()?;
        self.run.stopped |= progress(&Progress {
            time_s: self.t,
            duration_s: s.duration_s,
            rain_depth_m: self.rain.depth_between_m(0.0, self.t),
            ratio: out.outcome.ratio.mean_ratio,
            phase: RunPhase::Interval,
            steps: out.outcome.steps,
            particles: self.run.built.world.len(),
        })
        .is_break();
        Ok(ControlFlow::Continue(()))
    }

    /// The water over the next interval, as the model moves it, and its external force;
    /// the clock moves to the interval's end. `false` when the stop flag ended it.
    fn advance_water(&mut self) -> Result<bool, ScenarioError> {
        let l = self.run.l;
        let s = &l.scenario;
        let interval = Interval {
            start_s: self.t,
            length_s: s.numerics.coupling_interval_s.min(s.duration_s - self.t),
            scheme: self.scheme,
        };
        let th = Instant::now();
        let run = &mut self.run;
        match self
            .model
            .advance_water(&mut self.hydro, interval, &run.theta0, &mut run.theta)
        {
            Err(hydro::HydroError::Stopped { .. }) => return Ok(false),
            Err(e) => return Err(hydro_error(run.l.file.as_str(), "numerics.hydro_scheme", e)),
            Ok(()) => {}
        }
        if let Some(forces) = self.model.external_forces_n(&self.hydro, &run.theta) {
            self.seepage = forces;
        }
        self.hydro_s += th.elapsed().as_secs_f64();
        self.t += interval.length_s;
        Ok(true)
    }

    /// Picks the rain's surface again once a particle has moved further than the
    /// failure criterion's displacement since it was last picked: the rain then falls
    /// on the body as it lies, the grains it reaches open to the air or closed as they
    /// are now, and the suction's traction follows the new free surface. A body that
    /// stands keeps the surface of its settled state.
    fn follow_the_surface(&mut self) -> Result<(), ScenarioError> {
        let d2 = self.rec.movement.displacement_threshold_m.powi(2);
        let positions = self.run.built.world.particles().positions();
        let moved = positions
            .iter()
            .zip(&self.catchment_from_m)
            .any(|(x, x0)| (*x - *x0).length_squared() > d2);
        if !moved {
            return Ok(());
        }
        self.catchment_from_m = positions.to_vec();
        let f = self.run.file();
        let mut c = self.run.catchment()?;
        // A grain that left the scene takes no part in it, the rain included.
        c.drop_particles(&self.lost);
        self.hydro
            .set_rain(&c.surface, self.rain.clone())
            .map_err(|e| hydro_error(f, "rainfall", e))?;
        self.hydro
            .close_rain_nodes_below(&self.run.gap_depths(&c))
            .map_err(|e| hydro_error(f, "rainfall", e))?;
        let free = self.run.free_surface_of(&c);
        self.model.set_free_surface(free);
        self.catchment_picked_s.push(self.t);
        Ok(())
    }

    /// Holds every particle that has left the scene box where it is, at rest, and
    /// records it: from then on it takes no part in the run but as a fixed grain out
    /// of everyone's way (PFC users delete such balls; LAMMPS counts them lost).
    fn hold_lost_particles(&mut self) -> Result<(), ScenarioError> {
        let (lo, hi) = self.scene_m;
        let world = &mut self.run.built.world;
        let gone: Vec<(usize, DVec3)> = world
            .particles()
            .positions()
            .iter()
            .enumerate()
            .filter(|&(i, x)| !self.lost[i] && (x.cmplt(lo).any() || x.cmpgt(hi).any()))
            .map(|(i, x)| (i, *x))
            .collect();
        let file = &self.run.l.file;
        let held = |e| ScenarioError::Dem {
            file: file.clone(),
            field: "a particle that left the scene".into(),
            source: e,
        };
        for (i, x) in gone {
            world.set_velocity(i, DVec3::ZERO).map_err(held)?;
            world.set_angular_velocity(i, DVec3::ZERO).map_err(held)?;
            world.set_fixity(i, Fixity::FIXED).map_err(held)?;
            self.lost[i] = true;
            self.rec.lost_particles.push(LostParticle {
                index: i,
                time_s: self.t,
                position_m: x.to_array(),
            });
        }
        Ok(())
    }

    /// Relaxes the body; `None` when it blew up, the record then saying why.
    fn relax_interval(&mut self) -> Option<Relaxed> {
        let l = self.run.l;
        let nu = &l.scenario.numerics;
        let stop = self.run.stop.clone();
        match relax_reporting(
            &mut self.run.built.world,
            Judge::Body,
            nu.equilibrium_ratio,
            nu.equilibrium_hold_steps,
            nu.max_relax_steps,
            &mut |_, _| {
                if stop_set(&stop) {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            },
        ) {
            Ok(out) => Some(out),
            Err(source) => {
                // The slope blew up: keep the record so far, and say why it stops.
                let e = ScenarioError::Unstable {
                    file: self.run.l.file.clone(),
                    phase: format!("the interval ending at t = {} s", self.t),
                    source,
                };
                self.rec.failure = Some(e.to_string());
                self.rec.equilibrium_reached = false;
                None
            }
        }
    }

    /// Records the state now: rain, sensors, wall gauge, mean θ, bonds, and a frame.
    fn record_state(&mut self, sink: &mut dyn FrameSink) -> Result<(), ScenarioError> {
        let (run, rec, t) = (&self.run, &mut self.rec, self.t);
        let (world, theta, volume) = (&run.built.world, &run.theta, run.wet.volumes_m3());
        rec.times_s.push(t);
        rec.rain_depth_m.push(self.rain.depth_between_m(0.0, t));
        for (series, placed) in rec.sensors.iter_mut().zip(&self.sensors) {
            series.theta.push(read_sensor(placed, theta, volume));
        }
        if let (Some(w), Some(g)) = (rec.wall.as_mut(), run.built.gauge) {
            let force = world.wall(run.built.bed_wall).group_force(g.group);
            w.force_n.push(force.to_array());
            w.pressure_pa.push(-force.dot(g.normal) / g.area_m2);
        }
        let total_v: f64 = volume.iter().sum();
        rec.mean_theta
            .push(theta.iter().zip(volume).map(|(t, v)| t * v).sum::<f64>() / total_v);
        if run.l.scenario.mechanics.bond.is_some() {
            rec.bonds.push(world.bond_count() + world.wall_bond_count());
        }
        let p = world.particles();
        let soil = &run.soil;
        let head: Vec<f64> = theta.iter().map(|&t| soil.head_m(t)).collect();
        let suction = suction_stresses_pa(soil, theta);
        let displacement: Vec<DVec3> = p
            .positions()
            .iter()
            .zip(&self.settled_m)
            .map(|(x, x0)| *x - *x0)
            .collect();
        let at_rest = rec
            .relaxations
            .last()
            .map_or(rec.settle.reached, |r| r.reached);
        rec.movement.add(
            t,
            &BodyNow {
                positions_m: p.positions(),
                settled_m: &self.settled_m,
                velocities_m_per_s: p.velocities(),
                volumes_m3: volume,
                came_to_rest: at_rest,
            },
        );
        rec.pore_pressure
            .push(PorePressurePoint::of(t, &head, volume, p.positions()));
        sink.frame(&Frame {
            time_s: t,
            positions_m: p.positions(),
            radii_m: p.radii(),
            theta,
            friction: p.frictions(),
            seepage_force_n: &self.seepage,
            velocity_m_per_s: p.velocities(),
            pressure_head_m: &head,
            suction_stress_pa: &suction,
            displacement_m: &displacement,
        })?;
        Ok(())
    }

    /// The end of the run: the factor of safety of the last state (when only the start
    /// and the end are asked for), the friction law's clamps, the water balance and the
    /// timings.
    fn finish(mut self, t_start: Instant) -> Result<RunRecord, ScenarioError> {
        // Not after a failure: the world is then past its last recorded state; not when
        // the caller stopped the run: a search takes minutes.
        if self.fs.start_and_end()
            && self.rec.times_s.len() > 1
            && self.rec.failure.is_none()
            && !self.run.stopped
        {
            self.assess()?;
        }
        if let (Some(first), Some(last)) = (
            self.catchment_picked_s.first(),
            self.catchment_picked_s.last(),
        ) {
            self.rec.assumptions.push(format!(
                "the body moved, and the rain's surface (and the free surface the suction \
                 loads) was picked again on the body as it lay {} times, from t = {:.2} h to \
                 {:.2} h: whenever a particle had moved more than {:.3} m since the last pick",
                self.catchment_picked_s.len(),
                first / 3600.0,
                last / 3600.0,
                self.rec.movement.displacement_threshold_m
            ));
        }
        let run = &self.run;
        let mut rec = self.rec;
        rec.stability = self.fs.record;
        rec.stopped_early = run.stopped;
        let clamp = &run.clamp;
        rec.friction_clamped = (clamp.below_range + clamp.above_range) as usize;
        if clamp.below_range + clamp.above_range > 0 {
            rec.assumptions.push(format!(
                "friction law clamped outside its calibrated range: {} evaluations below, {} above",
                clamp.below_range, clamp.above_range
            ));
        }
        rec.mass_balance =
            self.model
                .mass_balance(&self.balance, &run.wet, &run.theta0, &run.theta);
        let c = run.built.world.counters();
        rec.timings.hydro_s = self.hydro_s;
        rec.timings.mechanics_s = self.mech_s;
        rec.timings.stability_s = self.fs.seconds;
        rec.timings.dem_neighbours_s = c.neighbours.as_secs_f64();
        rec.timings.dem_contacts_s = c.contacts.as_secs_f64();
        rec.timings.dem_forces_s = c.forces.as_secs_f64();
        rec.timings.dem_integration_s = c.integration.as_secs_f64();
        rec.timings.total_s = t_start.elapsed().as_secs_f64();
        Ok(rec)
    }
}

#[cfg(test)]
mod tests {
    use super::later_stage_budget;

    #[test]
    fn a_later_settle_stage_gets_what_is_left_and_at_least_a_quarter() {
        assert_eq!(later_stage_budget(200_000, 15_300), 184_700);
        assert_eq!(later_stage_budget(300_000, 300_000), 75_000);
        assert_eq!(later_stage_budget(300_000, 280_000), 75_000);
        assert_eq!(later_stage_budget(3, 3), 1);
    }
}
