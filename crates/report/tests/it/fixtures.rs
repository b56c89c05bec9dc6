//! Hand-built records and the paper's tables, shared by the tests.

use std::path::{Path, PathBuf};

use report::PaperData;
use scenario::record::{RunRecord, SensorSeries, WallSeries};
use scenario::schema::ModelVariant;

/// The repository's `data/nanping`.
pub fn nanping_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/nanping")
}

/// The committed paper tables.
pub fn paper() -> PaperData {
    PaperData::load(&nanping_dir()).expect("data/nanping tables parse")
}

/// A fresh, empty directory for one test's files.
pub fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("report-it")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("create test dir");
    d
}

/// A record with no sensors and no wall, four record times 0, 1, 2, 3 h.
///
/// Built from JSON so that fields the record gains later (with serde defaults) do not
/// break the fixtures.
pub fn bare(model: ModelVariant) -> RunRecord {
    let relax =
        serde_json::json!({"reached": true, "steps": 100, "mean_ratio": 1e-4, "max_ratio": 1e-3});
    let v = serde_json::json!({
        "scenario": format!("test {model}"),
        "model": model.record_name(),
        "assumptions": [format!("{model}: assumed for the test")],
        "particles": 1234,
        "porosity": 0.4,
        "bed_facets": 10,
        "settle": relax,
        "times_s": [0.0, 3600.0, 7200.0, 10800.0],
        "rain_depth_m": [0.0, 0.007, 0.014, 0.021],
        "sensors": [],
        "wall": null,
        "relaxations": [relax, relax, relax],
        "equilibrium_reached": true,
        "mean_theta": [0.2, 0.2, 0.2, 0.2],
        "friction_clamped": 0,
        "mass_balance": {"rain_in_m3": 10.0, "storage_change_m3": 9.0, "runoff_m3": 0.5,
                         "boundary_out_m3": 0.5, "closure_relative": 0.0},
        "timings": {"build_s": 1.0, "settle_s": 2.0, "hydro_s": 3.0, "mechanics_s": 4.0,
                    "dem_neighbours_s": 0.5, "dem_contacts_s": 0.25, "dem_forces_s": 2.0,
                    "dem_integration_s": 1.25, "total_s": 10.0},
    });
    serde_json::from_value(v).expect("the fixture matches RunRecord")
}

/// Final θ of sensors 1–7 in the April fixture.
pub const APRIL_FINAL_THETA: [f64; 7] = [0.25, 0.364, 0.2550, 0.178, 0.212, 0.02, 0.203];

/// The April run: sensors "1".."7" starting at the paper's initial values and ending at
/// [`APRIL_FINAL_THETA`].
pub fn april() -> RunRecord {
    let mut r = bare(ModelVariant::Proposed);
    r.scenario = "nanping 2022-04-27".into();
    let initial = [0.2404, 0.3499, 0.2402, 0.1478, 0.2120, 0.0198, 0.1677];
    r.sensors = (0..7)
        .map(|i| {
            let a = initial[i];
            let b = APRIL_FINAL_THETA[i];
            SensorSeries {
                name: format!("{}", i + 1),
                position_m: [i as f64, 0.0, 0.0],
                radius_m: 1.0,
                particles: 8,
                theta: vec![a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b],
            }
        })
        .collect();
    r
}

/// A May run of `model` whose wall reads `pressure_pa` at 0, 1, 2, 3 h.
pub fn may(model: ModelVariant, pressure_pa: [f64; 4]) -> RunRecord {
    let mut r = bare(model);
    r.scenario = "nanping 2022-05-12".into();
    r.wall = Some(WallSeries {
        name: "retaining wall".into(),
        area_m2: 200.0,
        normal: [0.0, 1.0, 0.0],
        force_n: pressure_pa.iter().map(|p| [0.0, -p * 200.0, 0.0]).collect(),
        pressure_pa: pressure_pa.to_vec(),
    });
    r
}

/// The three May runs: proposed rises 1 % (peak mid-run), saturated 0.5 %, seepage
/// force not at all.
pub fn may_runs() -> Vec<RunRecord> {
    vec![
        may(ModelVariant::Proposed, [1000.0, 1005.0, 1010.0, 1008.0]),
        may(
            ModelVariant::SaturatedWaterContent,
            [2000.0, 2010.0, 2005.0, 2004.0],
        ),
        may(ModelVariant::SeepageForce, [1000.0, 999.0, 998.0, 1000.0]),
    ]
}

/// The arrays of a three-particle frame (owned; borrow with [`Particles::frame`]).
pub struct Particles {
    pub positions_m: Vec<glam::DVec3>,
    pub radii_m: Vec<f64>,
    pub theta: Vec<f64>,
    pub friction: Vec<f64>,
    pub seepage_force_n: Vec<glam::DVec3>,
    pub velocity_m_per_s: Vec<glam::DVec3>,
    pub pressure_head_m: Vec<f64>,
    pub suction_stress_pa: Vec<f64>,
    pub displacement_m: Vec<glam::DVec3>,
}

/// Three particles; particle 1 is at (24.5, 45.25, 30.125) m with θ = 0.3.
pub fn particles() -> Particles {
    use glam::DVec3;
    Particles {
        positions_m: vec![
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(24.5, 45.25, 30.125),
            DVec3::new(-0.1, 0.2, 1e-7),
        ],
        radii_m: vec![0.25, 0.3, 0.4],
        theta: vec![0.0, 0.3, 0.4],
        friction: vec![0.5, 0.45, 0.4],
        seepage_force_n: vec![DVec3::ZERO, DVec3::new(0.1, -2.5, 3.0), DVec3::X],
        velocity_m_per_s: vec![DVec3::Z, DVec3::new(1e-3, 0.0, -1e-3), DVec3::ZERO],
        pressure_head_m: vec![-12.5, -0.75, 0.25],
        suction_stress_pa: vec![-1250.0, -3000.5, 0.0],
        displacement_m: vec![DVec3::ZERO, DVec3::new(0.5, 0.0, -0.25), DVec3::X],
    }
}

impl Particles {
    /// A frame at `time_s` borrowing these arrays.
    pub fn frame(&self, time_s: f64) -> scenario::record::Frame<'_> {
        scenario::record::Frame {
            time_s,
            positions_m: &self.positions_m,
            radii_m: &self.radii_m,
            theta: &self.theta,
            friction: &self.friction,
            seepage_force_n: &self.seepage_force_n,
            velocity_m_per_s: &self.velocity_m_per_s,
            pressure_head_m: &self.pressure_head_m,
            suction_stress_pa: &self.suction_stress_pa,
            displacement_m: &self.displacement_m,
        }
    }
}
