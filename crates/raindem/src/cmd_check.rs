//! `raindem check SCENARIO.ron`: everything `run` would refuse, found without running,
//! and what it would build.
//!
//! 1. Load: RON syntax (file:line:column), unknown fields, every value (soil, friction
//!    law, rain, sensors, numerics), the terrain files exist.
//! 2. Terrain: the meshes import (facet counts, bounds).
//! 3. Fill: the world is built (`world_build::build`) — the particle count, porosity
//!    and time step are the ones the run will use; the wall gauge's group exists.
//! 4. Sensors: each is placed on the fill and must read at least one particle. The run
//!    places them again on the settled body, which sits a little lower.
//! 5. Rain: depth over the duration (mm) and volume over the ground's plan area (m³,
//!    an upper bound: rain on bare bed is not rain on the body).
//! 6. Cost: the particles, the memory and the step budget ([`scenario::cost`]), refused
//!    beyond their limits before the fill; the time the budget bounds, at the cost of a
//!    step measured on a copy of the built world; and whether an earlier run kept
//!    this slope's settled state (`raindem run` then skips the settle).
//!
//! 7. With `--strength`: the Mohr–Coulomb c′ (kPa) and φ′ that the micro-parameters
//!    give, by soil-calib's virtual direct shear (`StrengthSamples`) of the scenario's
//!    particles on three packings, μ from its friction law at the initial water
//!    content, bonded as `mechanics.bond` says and with its `mechanics.cohesion`.
//!
//! Values that are legal but almost certainly a slip of units are warned about on
//! stderr ([`scenario::plausibility`]); `run` warns the same.

use crate::failure::Failure;
use crate::progress::human_duration;
use crate::shown;
use scenario::schema::{HydroScheme, InitialMoisture, Terrain};
use std::path::PathBuf;
use terrain_import::TriMesh;

/// Examples and exit codes for `raindem check --help`.
pub const AFTER_HELP: &str = concat!(
    "Examples:
  raindem check my-slope/scenario.ron
  raindem check april27.ron && raindem run april27.ron
  raindem check my-slope/scenario.ron --strength
      also measures the c′ (kPa) and φ′ its micro-parameters give (about a minute)

Checks the RON syntax (errors give line:column), unknown fields, missing files, soil
and friction-law parameters, the rain, and that every sensor lies in the body (this
builds the particle fill, which takes seconds for a large slope). Prints the particle
count, mesh facets, rain total and the coupling intervals.

",
    exit_codes!()
);

/// Arguments of `raindem check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The scenario file (RON).
    pub scenario: PathBuf,
    /// Most particles the body may take [default: the scenario's
    /// numerics.max_particles, 1 000 000].
    #[arg(long, value_name = "N")]
    pub max_particles: Option<u64>,
    /// Also measure the Mohr–Coulomb strength (c′ in kPa, φ′) that the scenario's
    /// micro-parameters give, by the virtual direct shear: its particle sizes and
    /// stiffnesses, μ of its friction law at the initial water content and its contact
    /// bonds, on three packings. Takes about a minute.
    #[arg(long)]
    pub strength: bool,
    /// Spheres in each shear box of --strength (≥ 20).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub strength_particles: usize,
    /// Normal stresses of --strength, kPa, comma-separated (two or more; the default
    /// spans the overburden of a body 0.6–3 m deep).
    #[arg(long, value_name = "KPA,KPA,…", value_delimiter = ',', default_values_t = [10.0, 25.0, 50.0])]
    pub strength_stresses_kpa: Vec<f64>,
}

/// DEM steps `check` takes on a copy of the built world to measure a step's cost.
pub const TIMED_STEPS: u64 = 50;

/// Plan area of a mesh: the sum of its triangles' horizontal projections, m².
pub fn plan_area_m2(mesh: &TriMesh) -> f64 {
    (0..mesh.triangles.len())
        .map(|t| 0.5 * mesh.area_normal(t).z.abs())
        .sum()
}

/// Runs `raindem check`.
pub fn check(a: &CheckArgs) -> Result<(), Failure> {
    let l = crate::load_with_limit(&a.scenario, a.max_particles)?;
    let strength = if a.strength {
        Some(strength_test(&l, a)?)
    } else {
        None
    };
    crate::print_warnings(&l)?;
    let s = &l.scenario;
    let built = scenario::world_build::build(&l)?;
    if let Some((c, Some(cal))) = scenario::cohesion_calibration::contact_cohesion(&l)? {
        println!(
            "cohesion: c′ = {:.2} kPa stated; the contact cohesion c_c = {:.2} kPa gives c′ = \
             {:.2} kPa (packings {:.2} … {:.2}) and φ′ = {:.2}° at μ = {:.4} in the direct shear \
             of these particles ({} envelopes, {})",
            cal.target_pa / 1e3,
            c.stress_pa / 1e3,
            cal.c_prime_pa / 1e3,
            cal.c_prime_range_pa.0 / 1e3,
            cal.c_prime_range_pa.1 / 1e3,
            cal.phi_deg,
            cal.particle_friction,
            cal.envelopes,
            human_duration(cal.seconds)
        );
    }
    let t = &built.terrain;
    let positions = scenario::moisture::sensor_positions(&l.file, &s.sensors, &t.ground)?;
    let centres = built.world.particles().positions();
    let placed = scenario::moisture::place_sensors(&l.file, &s.sensors, &positions, centres)?;
    let rain = scenario::load::hyetograph(&l)?;

    println!("{}: `{}` is valid", shown(&a.scenario), s.name);
    let terrain = match &s.terrain {
        Terrain::Nanping { quick } => format!(
            "the generated Nanping slope ({})",
            if *quick { "quick" } else { "full" }
        ),
        Terrain::Files { bed, ground, .. } => {
            format!("bed {}, ground {}", bed.display(), ground.display())
        }
    };
    println!("terrain: {terrain}");
    let bed_groups = {
        let mut g: Vec<u32> = (0..t.bed.triangles.len()).map(|k| t.bed.group(k)).collect();
        g.sort_unstable();
        g.dedup();
        g
    };
    println!(
        "  bed: {} facets in groups {:?}; ground: {} facets",
        t.bed.triangles.len(),
        bed_groups,
        t.ground.triangles.len()
    );
    if let Some((lo, hi)) = t.ground.bounds() {
        let d = hi - lo;
        println!(
            "  ground: {:.2} × {:.2} m in plan, z {:.2} .. {:.2} m",
            d.x, d.y, lo.z, hi.z
        );
    }
    for n in &t.notes {
        println!("  note: {n}");
    }
    let p = &s.particles;
    println!(
        "particles: {} (radius {} .. {} m, seed {}), fill porosity {:.3}, time step {:.3e} s",
        built.world.len(),
        p.radius_min_m,
        p.radius_max_m,
        p.seed,
        built.fill.porosity,
        built.world.time_step()
    );
    if let Some(g) = &built.gauge {
        println!(
            "wall gauge: facet group {} of the bed, {:.2} m²",
            g.group, g.area_m2
        );
    }
    let initial = match &s.initial_moisture {
        InitialMoisture::Zones => "zones around the sensors".to_string(),
        InitialMoisture::Interpolated { power } => format!("interpolated (IDW power {power})"),
        InitialMoisture::Uniform { theta } => format!("uniform θ = {theta}"),
    };
    println!("initial moisture: {initial}");
    for (sensor, pl) in s.sensors.iter().zip(&placed) {
        println!(
            "  sensor {:>8} at ({:.2}, {:.2}, {:.2}) m, radius {} m: reads {} particles of the \
             fill, initial θ {}",
            sensor.name,
            pl.position_m.x,
            pl.position_m.y,
            pl.position_m.z,
            pl.radius_m,
            pl.particles.len(),
            sensor.initial_theta
        );
    }
    let depth_m = rain.depth_between_m(0.0, s.duration_s);
    let peak = rain.steps().map(|(_, i)| i).fold(0.0, f64::max);
    let plan = plan_area_m2(&t.ground);
    println!(
        "rain: {:.2} mm over {}, peak {:.2} mm/h; {:.3} m³ over the ground's plan area of {:.1} m²",
        depth_m * 1e3,
        human_duration(s.duration_s),
        peak * 3.6e6,
        depth_m * plan,
        plan
    );
    let nu = &s.numerics;
    let intervals = (s.duration_s / nu.coupling_interval_s - 1e-9)
        .ceil()
        .max(1.0) as u64;
    println!(
        "coupling: {intervals} intervals of {} s ({}), {} hydro, equilibrium ratio {:.0e}, step \
         budgets {} (settling) / {} (each interval)",
        nu.coupling_interval_s,
        human_duration(nu.coupling_interval_s),
        match nu.hydro_scheme {
            HydroScheme::Explicit => "explicit",
            HydroScheme::Implicit => "implicit",
        },
        nu.equilibrium_ratio,
        nu.max_settle_steps,
        nu.max_relax_steps
    );
    println!("model: {}", s.model.record_name());
    print_cost(&built);
    let kept = crate::cmd_run::settle_cache_path(&l, &a.scenario);
    if kept.is_file() {
        println!(
            "settle: an earlier run kept this slope's settled state in {}; `raindem run` \
             starts from it (--fresh settles again)",
            shown(&kept)
        );
    }
    if let Some(t) = &strength {
        print_strength(t)?;
    }
    let p = &s.physics;
    println!(
        "water on the soil: {}; {}",
        if p.suction_stress {
            "suction stress (Bishop's effective stress, χ = Se)"
        } else {
            "no suction stress (the paper's: μ(θ), weight and seepage force)"
        },
        match p.specific_storage_per_m {
            Some(ss) => format!("positive pore pressure with specific storage {ss:e} /m"),
            None => "no positive pore pressure (θ ≤ θs, the excess runs off)".to_string(),
        }
    );
    let o = s.outputs;
    let recordings: Vec<&str> = [(o.mcap, "MCAP recording"), (o.vtk, "VTK series")]
        .into_iter()
        .filter_map(|(on, name)| on.then_some(name))
        .collect();
    println!(
        "outputs: summary.json, sensors.csv{}, charts{}",
        if s.wall_gauge.is_some() {
            ", wall.csv"
        } else {
            ""
        },
        recordings
            .iter()
            .map(|r| format!(", {r}"))
            .collect::<String>()
    );
    Ok(())
}

/// Prints the cost: the particles, the memory estimate and the step budget, with the
/// time it bounds at the cost per step measured on a copy of the built world.
fn print_cost(built: &scenario::world_build::Built) {
    let (world, cost) = (&built.world, &built.cost);
    use scenario::cost::human_bytes;
    let mut timed = world.clone();
    let t0 = std::time::Instant::now();
    let per_step_s = match timed.run(TIMED_STEPS) {
        Ok(()) => Some(t0.elapsed().as_secs_f64() / TIMED_STEPS as f64),
        Err(_) => None,
    };
    println!(
        "cost: {} particles (the fill's plan: at most {}), about {} of memory{}",
        world.len(),
        cost.particles(),
        human_bytes(cost.memory_bytes),
        match scenario::cost::available_memory_bytes() {
            Some(m) => format!(" ({} available)", human_bytes(m)),
            None => String::new(),
        }
    );
    let of_which = if cost.fs_step_budget > 0 {
        format!(
            ", {} of them in the factor-of-safety searches",
            cost.fs_step_budget
        )
    } else {
        String::new()
    };
    match per_step_s {
        Some(dt) => println!(
            "  at most {} DEM steps (every step budget used{of_which}): at most {} (a step of \
             the fill takes {:.3} ms here, {TIMED_STEPS} measured; one of the settled body up \
             to {}× that); a run that comes to rest early takes less",
            cost.step_budget,
            human_duration(dt * scenario::cost::SETTLED_STEP_FACTOR * cost.step_budget as f64),
            dt * 1e3,
            scenario::cost::SETTLED_STEP_FACTOR
        ),
        None => println!(
            "  at most {} DEM steps (every step budget used{of_which}); the fill's first steps \
             were unstable, so no time is estimated",
            cost.step_budget
        ),
    }
}

/// The virtual direct shear of `check --strength`, checked before any work.
struct StrengthTest {
    settings: soil_calib::DirectShearSettings,
    stresses_kpa: Vec<f64>,
    micro: soil_calib::MicroParameters,
    theta0: f64,
    bond_note: String,
}

/// The shear test of the scenario's micro-parameters: soil-calib's virtual direct
/// shear of its particles (sizes, density, stiffnesses, rolling resistance), bonded as
/// its `mechanics.bond` says and with its `mechanics.cohesion`, at μ of its friction law at the mean initial water
/// content. Bad `--strength-*` options are bad input, found here.
fn strength_test(l: &scenario::LoadedScenario, a: &CheckArgs) -> Result<StrengthTest, Failure> {
    use scenario::cohesion_calibration::{contact_cohesion, initial_friction, shear_settings};
    use soil_calib::MicroParameters;
    let m = &l.scenario.mechanics;
    let (theta0, mu) = initial_friction(l)?;
    let (bond_pa, bond_note) = match &m.bond {
        None => (0.0, "no bonds".to_string()),
        Some(b) => (
            b.shear_strength_pa,
            format!(
                "bonds of {} kPa (the box bonds with tensile = shear strength)",
                b.shear_strength_pa / 1e3
            ),
        ),
    };
    let settings = shear_settings(l, a.strength_particles);
    settings.validate().map_err(|e| {
        Failure::bad(format!(
            "--strength-particles {}: {e}",
            a.strength_particles
        ))
    })?;
    let k = &a.strength_stresses_kpa;
    let mut distinct = k.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    if distinct.len() < 2
        || distinct.len() != k.len()
        || !k.iter().all(|v| v.is_finite() && *v > 0.0)
    {
        return Err(Failure::bad(format!(
            "--strength-stresses-kpa {k:?}: give two or more distinct normal stresses > 0 in \
             kPa, e.g. 10,25,50"
        )));
    }
    // Last: a stated c′ is calibrated here (once per process), after the options.
    let (cohesion_pa, bond_note) = match contact_cohesion(l)? {
        None => (0.0, bond_note),
        Some((c, cal)) => (
            c.stress_pa,
            format!(
                "{bond_note}, a contact cohesion of {} kPa{}",
                c.stress_pa / 1e3,
                if cal.is_some() {
                    " (calibrated to the stated c′)"
                } else {
                    ""
                }
            ),
        ),
    };
    Ok(StrengthTest {
        settings,
        stresses_kpa: k.clone(),
        micro: MicroParameters {
            particle_friction: mu,
            bond_strength_pa: bond_pa,
            contact_cohesion_pa: cohesion_pa,
        },
        theta0,
        bond_note,
    })
}

/// Runs the shear test on three packings and prints the c′ (kPa) and φ′ it measures,
/// with each packing's range.
fn print_strength(t: &StrengthTest) -> Result<(), Failure> {
    let seeds = [1, 2, 3];
    let stresses: Vec<f64> = t.stresses_kpa.iter().map(|k| k * 1e3).collect();
    let failed = |e: soil_calib::DirectShearError| {
        Failure::failed(format!("--strength: the shear test failed: {e}"))
    };
    let t0 = std::time::Instant::now();
    let samples =
        soil_calib::StrengthSamples::prepare(&t.settings, &stresses, &seeds).map_err(failed)?;
    let env = samples.envelope(t.micro).map_err(failed)?;
    let st = &t.settings;
    println!(
        "strength of the micro-parameters (virtual direct shear, {} particles of {} .. {} m, \
         packings {:?}, σn = {:?} kPa; μ = {:.4} at θ₀ = {}, {}, no suction):",
        st.particle_count,
        st.radius_min_m,
        st.radius_max_m,
        seeds,
        t.stresses_kpa,
        t.micro.particle_friction,
        t.theta0,
        t.bond_note
    );
    println!(
        "  {}; {}",
        env.summary(),
        human_duration(t0.elapsed().as_secs_f64())
    );
    Ok(())
}
