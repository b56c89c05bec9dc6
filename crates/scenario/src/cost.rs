//! What a scenario will cost, found before any work starts, and the limits that refuse
//! a scenario asking for more than a run can give.
//!
//! - **Particles**: the fill's plan ([`terrain_import::sphere_fill::plan_fill`]),
//!   N = round((1 − n_fill) V / V̄) with V the body volume between bed and ground and V̄
//!   the mean sphere volume of the radius distribution; the fill keeps at most N.
//!   Refused above `numerics.max_particles` (default [`DEFAULT_MAX_PARTICLES`]).
//! - **Memory**: M ≈ [`BASE_BYTES`] + N · [`BYTES_PER_PARTICLE`], an upper estimate
//!   from the peak resident memory of measured runs (fill, world, contact network,
//!   moisture state, record, recordings). Refused when above the memory the machine has
//!   available (`MemAvailable` of `/proc/meminfo`), which no field can raise.
//! - **Steps**: the step budget, an upper bound on the DEM steps of a run: 3/2 of
//!   `numerics.max_settle_steps` (each later stage of the settle gets at least a quarter
//!   of the budget) plus `max_relax_steps` for each coupling interval, plus the
//!   factor-of-safety searches the `stability` block asks for: one per assessed state
//!   (none, the start and the end, or every recorded state), each at most its bracket's
//!   trials (dem-core's `max_trials_near`: the two ends, the halvings and one more for a
//!   search started near the last FS) of `max_steps_per_trial` each. Refused above
//!   `numerics.max_total_steps` (default [`DEFAULT_MAX_TOTAL_STEPS`]). A run that comes
//!   to rest early takes fewer steps; the budget bounds its time, as the cost per step
//!   measured on the built world (`raindem check`) times [`SETTLED_STEP_FACTOR`] turns
//!   it into seconds.

use crate::error::ScenarioError;
use crate::load::LoadedScenario;
use crate::schema::FsSchedule;
use terrain_import::sphere_fill::{plan_fill, FillParams, FillPlan};
use terrain_import::TerrainSource;

/// Default `numerics.max_particles`: ten times the largest scene the project runs (the
/// full Nanping body, 15 897) and more than a 2-core machine steps in a working day.
pub const DEFAULT_MAX_PARTICLES: u64 = 1_000_000;

/// Default `numerics.max_total_steps`: 10⁹ steps of even a thousand particles take days.
pub const DEFAULT_MAX_TOTAL_STEPS: u64 = 1_000_000_000;

/// Resident memory of a run besides its particles, bytes (the binary, the meshes of a
/// small terrain, the thread pool).
pub const BASE_BYTES: u64 = 16 << 20;

/// Resident memory per particle of a run, bytes: the fill (≈ 0.25 kB), the world, its
/// contacts and bonds, the pore network, the moisture state, the record and the
/// recordings' buffers. Measured peak resident memory of `raindem run` grows by about
/// 2–3 kB per particle; this rounds it up.
pub const BYTES_PER_PARTICLE: u64 = 4 << 10;

/// How much dearer a step of the settled body is than one of the fresh fill, whose
/// spheres are still apart: an upper figure. Measured with `raindem check` (50 steps of
/// the fill) against `raindem run` (DEM time over DEM steps) on the same machine: 1.9×
/// for the `raindem init` basin (173 particles), 3.5× for the storm (1 726).
pub const SETTLED_STEP_FACTOR: f64 = 4.0;

/// What a scenario asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    /// The fill's plan: the body's volume and the spheres it starts with (it keeps at
    /// most these).
    pub fill: FillPlan,
    /// Estimated peak resident memory, bytes.
    pub memory_bytes: u64,
    /// Coupling intervals.
    pub intervals: u64,
    /// Upper bound on the DEM steps of the run (settle, every relaxation and every
    /// factor-of-safety search).
    pub step_budget: u64,
    /// The part of [`Cost::step_budget`] in the factor-of-safety searches.
    pub fs_step_budget: u64,
}

impl Cost {
    /// Particles the fill starts with.
    pub fn particles(&self) -> u64 {
        self.fill.sphere_count as u64
    }
}

/// The fill parameters of a scenario's particles: the radii, the porosity and the seed
/// it states, a clearance of at most a tenth of the smallest radius, and its particle limit.
pub fn fill_params(l: &LoadedScenario) -> FillParams {
    let p = &l.scenario.particles;
    let defaults = FillParams::default();
    FillParams {
        radius_min_m: p.radius_min_m,
        radius_max_m: p.radius_max_m,
        target_porosity: p.fill_porosity,
        seed: p.seed,
        gap_m: defaults.gap_m.min(0.1 * p.radius_min_m),
        max_spheres: usize::try_from(l.scenario.numerics.max_particles).unwrap_or(usize::MAX),
        ..defaults
    }
}

/// The step budget of a scenario: 3/2 of the settle's (its later stages), one
/// relaxation budget per coupling interval and [`fs_step_budget`], saturating; with
/// the coupling intervals.
pub fn step_budget(l: &LoadedScenario) -> (u64, u64) {
    let s = &l.scenario;
    let nu = &s.numerics;
    let intervals = (s.duration_s / nu.coupling_interval_s - 1e-9)
        .ceil()
        .max(1.0) as u64;
    let settle = nu.max_settle_steps.saturating_add(nu.max_settle_steps / 2);
    (
        intervals,
        settle
            .saturating_add(intervals.saturating_mul(nu.max_relax_steps))
            .saturating_add(fs_step_budget(l, intervals)),
    )
}

/// The most DEM steps the factor-of-safety searches of a run with `intervals` coupling
/// intervals can take: searches × trials per search × steps per trial, saturating.
pub fn fs_step_budget(l: &LoadedScenario, intervals: u64) -> u64 {
    let st = &l.scenario.stability;
    let searches = match st.factor_of_safety {
        FsSchedule::Never => 0,
        FsSchedule::StartAndEnd => 2,
        FsSchedule::EveryInterval => intervals.saturating_add(1),
    };
    let settings = crate::stability::settings(st, l.scenario.numerics.equilibrium_ratio);
    searches
        .saturating_mul(settings.max_trials_near() as u64)
        .saturating_mul(settings.max_steps_per_trial)
}

/// The cost of a scenario on the slope `source`, without building anything. Refuses
/// (as [`ScenarioError::Terrain`]) a fill the meshes cannot hold.
pub fn plan(l: &LoadedScenario, source: &dyn TerrainSource) -> Result<Cost, ScenarioError> {
    let params = FillParams {
        max_spheres: usize::MAX,
        ..fill_params(l)
    };
    let fill =
        plan_fill(source.bed(), source.ground(), &params).map_err(|e| ScenarioError::Terrain {
            file: l.file.clone(),
            source: Box::new(e),
        })?;
    let (intervals, step_budget) = step_budget(l);
    Ok(Cost {
        fill,
        memory_bytes: BASE_BYTES.saturating_add(particle_bytes(fill.sphere_count as u64)),
        intervals,
        step_budget,
        fs_step_budget: fs_step_budget(l, intervals),
    })
}

/// Refuses a cost beyond the scenario's limits or `available_memory_bytes` (`None`:
/// unknown, not checked), naming the number it would need and the field to change.
pub fn enforce(
    l: &LoadedScenario,
    cost: &Cost,
    available_memory_bytes: Option<u64>,
) -> Result<(), ScenarioError> {
    let s = &l.scenario;
    let nu = &s.numerics;
    let p = &s.particles;
    let particles = cost.particles();
    if particles > nu.max_particles {
        return Err(ScenarioError::invalid(
            &l.file,
            "numerics.max_particles",
            nu.max_particles,
            format!(
                "the body of {:.4e} m³ takes {} particles of radius {} .. {} m (about {} of \
                 memory); use larger radii, or raise numerics.max_particles (raindem: \
                 --max-particles {}) if you mean it",
                cost.fill.body_volume_m3,
                particles,
                p.radius_min_m,
                p.radius_max_m,
                human_bytes(cost.memory_bytes),
                particles
            ),
        ));
    }
    if let Some(avail) = available_memory_bytes {
        if cost.memory_bytes > avail {
            return Err(ScenarioError::invalid(
                &l.file,
                "particles",
                format!("radius {} .. {} m", p.radius_min_m, p.radius_max_m),
                format!(
                    "{} particles need about {} of memory and this machine has {} available; \
                     use larger radii or a machine with more memory",
                    particles,
                    human_bytes(cost.memory_bytes),
                    human_bytes(avail)
                ),
            ));
        }
    }
    if cost.step_budget > nu.max_total_steps {
        return Err(ScenarioError::invalid(
            &l.file,
            "numerics.max_total_steps",
            nu.max_total_steps,
            format!(
                "the step budgets allow {} DEM steps (3/2 × numerics.max_settle_steps = {} + \
                 {} intervals × numerics.max_relax_steps = {} + {} in the factor-of-safety \
                 searches of stability.factor_of_safety); lower the budgets, lengthen \
                 numerics.coupling_interval_s, assess fewer states, or raise \
                 numerics.max_total_steps if you mean it",
                cost.step_budget,
                nu.max_settle_steps,
                cost.intervals,
                nu.max_relax_steps,
                cost.fs_step_budget
            ),
        ));
    }
    Ok(())
}

/// The resident memory `particles` particles take, bytes, at [`BYTES_PER_PARTICLE`]
/// (saturating).
pub fn particle_bytes(particles: u64) -> u64 {
    particles.saturating_mul(BYTES_PER_PARTICLE)
}

/// The memory this machine has available for a new process, bytes: `MemAvailable` of
/// `/proc/meminfo`; `None` where there is no such file.
pub fn available_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    parse_mem_available(&text)
}

fn parse_mem_available(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line
        .trim_start_matches("MemAvailable:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    kib.checked_mul(1024)
}

/// Bytes as `12.3 MiB`, `4.56 GiB`.
pub fn human_bytes(b: u64) -> String {
    let b = b as f64;
    if b >= (1u64 << 30) as f64 {
        format!("{:.2} GiB", b / (1u64 << 30) as f64)
    } else {
        format!("{:.1} MiB", b / (1u64 << 20) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mem_available_is_read_in_kib() {
        let text = "MemTotal:       24576000 kB\nMemFree:  100 kB\nMemAvailable:   20000000 kB\n";
        assert_eq!(parse_mem_available(text), Some(20_000_000 * 1024));
        assert_eq!(parse_mem_available("MemTotal: 5 kB\n"), None);
        assert_eq!(parse_mem_available("MemAvailable: lots kB\n"), None);
    }

    #[test]
    fn bytes_are_shown_in_binary_units() {
        assert_eq!(human_bytes(16 << 20), "16.0 MiB");
        assert_eq!(human_bytes(3 << 30), "3.00 GiB");
    }
}
