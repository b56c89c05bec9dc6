//! What a run leaves behind: the run record (time series, equilibrium, mass balance,
//! timings, assumptions) and a stream of particle frames for recordings.
//!
//! The record is plain data (serde), written as JSON by the callers and read by the
//! `report` crate. Frames are not kept: a [`FrameSink`] receives each one as it is
//! made (one per coupling interval), so a recording of 22 000 particles does not sit in
//! memory.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::movement::MovementRecord;
use crate::schema::ModelVariant;

/// Outcome of one relaxation to equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RelaxRecord {
    /// True when the ratio target was reached within the step budget.
    pub reached: bool,
    /// Steps taken.
    pub steps: u64,
    /// Mean unbalanced-force ratio at the end, of what was judged: every particle for
    /// the settle, the body (`body.rs`) for the relaxations during the rain.
    pub mean_ratio: f64,
    /// Largest unbalanced-force ratio at the end, of what was judged.
    pub max_ratio: f64,
    /// Mean unbalanced-force ratio of every particle at the end.
    #[serde(default)]
    pub mean_ratio_all: f64,
    /// Particles still moving faster than [`MOVING_SPEED_M_PER_S`] at the end.
    #[serde(default)]
    pub moving_particles: usize,
    /// Loose grains at the end: particles of a bonded scenario not joined to the bed
    /// by a chain of intact bonds (`body.rs`).
    #[serde(default)]
    pub loose_particles: usize,
    /// Of those, how many were still moving faster than [`MOVING_SPEED_M_PER_S`]: a
    /// few grains ravelling down the face hold the whole set's ratio above its target
    /// as surely as a creeping body does, and these counts tell the two apart.
    #[serde(default)]
    pub loose_moving: usize,
}

/// The speed above which a particle counts as still moving at the end of a
/// relaxation, m/s.
pub const MOVING_SPEED_M_PER_S: f64 = 0.01;

/// The perched water at one recorded state: the particles whose pore water is under
/// positive pressure (h > 0, below a water table that the impermeable bed holds up).
/// With no specific storage in the soil no node holds h > 0, and every point is empty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PorePressurePoint {
    /// Record time, s from the start of the rain.
    pub time_s: f64,
    /// Particles with h > 0.
    pub particles: usize,
    /// Their soil volume (the equivalent volumes of the water model), m³.
    pub volume_m3: f64,
    /// The largest pressure head, m (0 when no particle is under pressure).
    pub max_head_m: f64,
    /// Where it is: the centre of that particle, m.
    pub max_head_at_m: [f64; 3],
}

impl PorePressurePoint {
    /// The point of one state from each particle's pressure head (m), soil volume (m³)
    /// and centre (m).
    pub fn of(time_s: f64, heads_m: &[f64], volumes_m3: &[f64], positions_m: &[DVec3]) -> Self {
        let mut point = Self {
            time_s,
            particles: 0,
            volume_m3: 0.0,
            max_head_m: 0.0,
            max_head_at_m: [0.0; 3],
        };
        for ((&h, &v), x) in heads_m.iter().zip(volumes_m3).zip(positions_m) {
            if h > 0.0 {
                point.particles += 1;
                point.volume_m3 += v;
                if h > point.max_head_m {
                    point.max_head_m = h;
                    point.max_head_at_m = x.to_array();
                }
            }
        }
        point
    }
}

/// One sensor's water content through the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensorSeries {
    /// The sensor's name.
    pub name: String,
    /// Its position, m.
    pub position_m: [f64; 3],
    /// The reading radius, m.
    pub radius_m: f64,
    /// Particles read (centres within the radius).
    pub particles: usize,
    /// Volume-weighted mean θ of those particles at each record time.
    pub theta: Vec<f64>,
}

/// The retaining-wall gauge through the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WallSeries {
    /// The gauge's name.
    pub name: String,
    /// Area of the facet group read, m².
    pub area_m2: f64,
    /// Unit normal of the gauge face, pointing into the soil.
    pub normal: [f64; 3],
    /// Force of the soil on the facet group at each record time, N.
    pub force_n: Vec<[f64; 3]>,
    /// Earth pressure: the force's component against the normal over the area, Pa.
    pub pressure_pa: Vec<f64>,
}

/// The water balance of the run, m³.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct MassBalanceRecord {
    /// Rain that fell on the body, m³.
    pub rain_in_m3: f64,
    /// Change of the water stored in the body, m³.
    pub storage_change_m3: f64,
    /// Rain that could not infiltrate, m³.
    pub runoff_m3: f64,
    /// Water out through boundary nodes, m³.
    pub boundary_out_m3: f64,
    /// |rain − storage change − runoff − boundary out| / max(rain, storage), 0 when all
    /// are zero.
    pub closure_relative: f64,
}

/// Wall-clock time spent, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Timings {
    /// Building the terrain and filling the body.
    pub build_s: f64,
    /// Settling the body to the first equilibrium.
    pub settle_s: f64,
    /// Moisture transfer.
    pub hydro_s: f64,
    /// Mechanics relaxations after each interval.
    pub mechanics_s: f64,
    /// Factor-of-safety searches (strength reduction and the infinite-slope map), s.
    #[serde(default)]
    pub stability_s: f64,
    /// dem-core stage: neighbour lists.
    pub dem_neighbours_s: f64,
    /// dem-core stage: sphere–wall contact detection.
    pub dem_contacts_s: f64,
    /// dem-core stage: forces.
    pub dem_forces_s: f64,
    /// dem-core stage: integration.
    pub dem_integration_s: f64,
    /// The whole run.
    pub total_s: f64,
}

/// The record of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The scenario's name.
    pub scenario: String,
    /// The model variant, written as its record name (`proposed`,
    /// `saturated_water_content`, `seepage_force`).
    #[serde(with = "crate::schema::model_record_name")]
    pub model: ModelVariant,
    /// Everything the run assumed that the data did not give, in words.
    pub assumptions: Vec<String>,
    /// Number of particles.
    pub particles: usize,
    /// Porosity of the packing used for the equivalent volumes.
    pub porosity: f64,
    /// Facets of the bed.
    pub bed_facets: usize,
    /// The first equilibrium, before any rain.
    pub settle: RelaxRecord,
    /// Record times, s from the start of the rain (the first is 0, before any rain).
    pub times_s: Vec<f64>,
    /// Cumulative rain depth at each record time, m.
    pub rain_depth_m: Vec<f64>,
    /// Sensors.
    pub sensors: Vec<SensorSeries>,
    /// The wall gauge, if the scenario has one.
    pub wall: Option<WallSeries>,
    /// The relaxation after each interval (one per record time after the first).
    pub relaxations: Vec<RelaxRecord>,
    /// True when the settle and every relaxation reached the ratio target.
    pub equilibrium_reached: bool,
    /// Mean θ of the whole body at each record time.
    pub mean_theta: Vec<f64>,
    /// Intact bonds (sphere–sphere plus sphere–bed) at each record time; empty when
    /// the scenario has no bonds.
    #[serde(default)]
    pub bonds: Vec<usize>,
    /// Particles whose friction law was clamped (outside its calibrated range) at
    /// the last update.
    pub friction_clamped: usize,
    /// True when the caller stopped the run before its end (the series stop there).
    #[serde(default)]
    pub stopped_early: bool,
    /// Why the run ended before its duration, when the mechanics became unstable (the
    /// series stop at the last good state).
    #[serde(default)]
    pub failure: Option<String>,
    /// The water balance.
    pub mass_balance: MassBalanceRecord,
    /// Wall-clock times.
    pub timings: Timings,
    /// The factor of safety on the recorded states, when the scenario asks for it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stability: Option<StabilityRecord>,
    /// The mass moved since the rain began at each recorded state, and the slope's
    /// failure when it failed (`movement.rs`).
    #[serde(default)]
    pub movement: MovementRecord,
    /// The water under positive pressure at each recorded state.
    #[serde(default)]
    pub pore_pressure: Vec<PorePressurePoint>,
    /// The particles that left the scene (over a wall or off the bed's edge) and were
    /// held where they left it, in the order they left.
    #[serde(default)]
    pub lost_particles: Vec<LostParticle>,
}

/// A particle that left the scene's box during the rain: held at rest where it was
/// found outside, it takes no further part in the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LostParticle {
    /// Its index.
    pub index: usize,
    /// The end of the interval in which it left, s from the start of the rain.
    pub time_s: f64,
    /// Where it was held, m.
    pub position_m: [f64; 3],
}

/// One strength-reduction trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// The factor F.
    pub factor: f64,
    /// `holds`, `displaced`, `kinetic_energy_growing` or `no_equilibrium`.
    pub verdict: String,
    /// Steps taken.
    pub steps: u64,
    /// Largest displacement of a particle from the saved state, m.
    pub max_displacement_m: f64,
    /// Mean unbalanced-force ratio at the end.
    pub final_ratio: f64,
    /// Kinetic energy at the first and the last check, J.
    pub kinetic_first_j: f64,
    /// Kinetic energy at the last check, J.
    pub kinetic_last_j: f64,
    /// The factor of the holding trial whose end state this trial started from (the
    /// warm start), or `None` for the recorded state.
    #[serde(default)]
    pub started_from: Option<f64>,
}

/// The factor of safety of one recorded state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FsPoint {
    /// Record time, s from the start of the rain.
    pub time_s: f64,
    /// The strength-reduction FS, when the bracket held it.
    pub factor_of_safety: Option<f64>,
    /// `held`, `fails_at_lowest` (FS ≤ f_min), `holds_at_highest` (FS > f_max),
    /// `not_in_equilibrium` (no FS from a state that is not) or `unstable`.
    pub bracket: String,
    /// The largest factor seen to hold.
    pub highest_holding: Option<f64>,
    /// The smallest factor seen to fail.
    pub lowest_failing: Option<f64>,
    /// Every trial, in order.
    pub trials: Vec<TrialRecord>,
    /// Wall-clock time of the search, s.
    pub wall_s: f64,
    /// Why there is no FS, in words, when there is none.
    pub note: Option<String>,
    /// The smallest infinite-slope FS over the columns.
    pub infinite_slope_min: Option<f64>,
    /// Plan centre of that column, m.
    pub infinite_slope_min_at_m: Option<[f64; 2]>,
}

/// The infinite-slope FS map of one recorded state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FsMapRecord {
    /// Record time, s.
    pub time_s: f64,
    /// Plan position of the south-west corner of cell (0, 0), m.
    pub origin_m: [f64; 2],
    /// Cell side, m.
    pub cell_m: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// FS per cell, row-major from the south (`[j * nx + i]`); `null` where there is no
    /// column.
    pub fs: Vec<Option<f64>>,
}

/// The factor of safety through the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilityRecord {
    /// `start_and_end` or `every_interval`.
    pub schedule: String,
    /// The failure criteria, in words.
    pub criteria: String,
    /// One point per assessed state, in time order.
    pub points: Vec<FsPoint>,
    /// The infinite-slope maps of the first and the last assessed state.
    pub maps: Vec<FsMapRecord>,
}

/// One frame of particle state, borrowed from the run.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Time from the start of the rain, s.
    pub time_s: f64,
    /// Centres, m.
    pub positions_m: &'a [DVec3],
    /// Radii, m.
    pub radii_m: &'a [f64],
    /// Water content θ.
    pub theta: &'a [f64],
    /// Friction coefficient μ.
    pub friction: &'a [f64],
    /// Seepage force, N.
    pub seepage_force_n: &'a [DVec3],
    /// Velocity, m/s.
    pub velocity_m_per_s: &'a [DVec3],
    /// Pressure head h(θ), m: negative in suction, positive under a water table.
    pub pressure_head_m: &'a [f64],
    /// Suction stress σˢ = γ_w·Se·h where h < 0, Pa (≤ 0; hydro `suction_stress.rs`).
    pub suction_stress_pa: &'a [f64],
    /// Displacement since the start of the rain (the settled state), m.
    pub displacement_m: &'a [DVec3],
}

/// A fixed triangle mesh of the scene (the bed with its wall and road groups), m.
#[derive(Debug, Clone, Copy)]
pub struct SceneMesh<'a> {
    /// What it is (`bed`).
    pub name: &'a str,
    /// Vertices, m.
    pub vertices_m: &'a [DVec3],
    /// Triangles as indices into `vertices_m`.
    pub triangles: &'a [[u32; 3]],
    /// Facet group per triangle (0 bare bed, then the wall and road groups), when the
    /// mesh has groups.
    pub groups: Option<&'a [u32]>,
}

/// Receives frames as the run makes them (a recording writer, or nothing).
pub trait FrameSink {
    /// Called once, before the first frame, with the fixed meshes the particles move
    /// against. Default: nothing.
    fn scene(&mut self, _meshes: &[SceneMesh<'_>]) -> std::io::Result<()> {
        Ok(())
    }

    /// Called once per record time.
    fn frame(&mut self, frame: &Frame<'_>) -> std::io::Result<()>;
}

/// A sink that keeps nothing.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoFrames;

impl FrameSink for NoFrames {
    fn frame(&mut self, _frame: &Frame<'_>) -> std::io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pore_pressure_point_counts_only_the_water_under_positive_pressure() {
        let heads = [-0.4, 0.0, 0.25, 0.6];
        let volumes = [1.0, 2.0, 3.0, 4.0];
        let x: Vec<DVec3> = (0..4).map(|k| DVec3::new(k as f64, 0.0, 1.0)).collect();
        let p = PorePressurePoint::of(60.0, &heads, &volumes, &x);
        assert_eq!((p.time_s, p.particles, p.volume_m3), (60.0, 2, 7.0));
        assert_eq!((p.max_head_m, p.max_head_at_m), (0.6, [3.0, 0.0, 1.0]));
        let dry = PorePressurePoint::of(0.0, &heads[..2], &volumes[..2], &x[..2]);
        assert_eq!(
            (dry.particles, dry.volume_m3, dry.max_head_m),
            (0, 0.0, 0.0)
        );
    }
}
