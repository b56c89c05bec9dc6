//! The RON scenario format: everything a run needs, in SI units, with defaults where
//! a user of PFC or Yade would expect one. Unknown fields are errors (a typo must not
//! be silently ignored). A commented example is `data/nanping/april27.ron`.
//!
//! ```ron
//! (
//!     name: "my slope",
//!     terrain: Files(bed: "bed.stl", ground: "ground.asc", stl_groups: true),
//!     particles: (radius_min_m: 0.25, radius_max_m: 0.40, seed: 1),
//!     mechanics: (density_kg_per_m3: 1600.0, kn_n_per_m: 5e7, ks_n_per_m: 5e7),
//!     soil: Table1(A),
//!     friction_law: Gu2022Eq10,
//!     initial_moisture: Zones,
//!     rainfall: Inline(steps: [(0.0, 1.458e-6), (14400.0, 0.0)]),
//!     duration_s: 14400.0,
//!     sensors: [(name: "1", position_m: (20.0, 30.0, 25.0), radius_m: 1.0, initial_theta: 0.24)],
//! )
//! ```

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name used in records and reports.
    pub name: String,
    /// The slope geometry.
    pub terrain: Terrain,
    /// Particle size distribution and packing.
    #[serde(default)]
    pub particles: Particles,
    /// Mechanical parameters.
    #[serde(default)]
    pub mechanics: Mechanics,
    /// Soil water parameters (van Genuchten–Mualem).
    pub soil: Soil,
    /// Friction as a function of water content (soil-calib's law data).
    pub friction_law: soil_calib::FrictionLawSpec,
    /// How the initial water content is set.
    pub initial_moisture: InitialMoisture,
    /// The rainfall hyetograph.
    pub rainfall: Rainfall,
    /// Simulated time from the start of the rain, s.
    pub duration_s: f64,
    /// Moisture sensors.
    #[serde(default)]
    pub sensors: Vec<Sensor>,
    /// The retaining wall's pressure gauge.
    #[serde(default)]
    pub wall_gauge: Option<WallGauge>,
    /// Which of the paper's models to run.
    #[serde(default)]
    pub model: ModelVariant,
    /// Physics switches.
    #[serde(default)]
    pub physics: Physics,
    /// Numerical settings.
    #[serde(default)]
    pub numerics: Numerics,
    /// What to write.
    #[serde(default)]
    pub outputs: Outputs,
    /// Factor of safety through the storm (strength reduction and the infinite-slope
    /// cross-check). Default: never computed.
    #[serde(default)]
    pub stability: Stability,
}

impl Scenario {
    /// The quick variant of a Nanping scenario, for CI: the coarse terrain, larger
    /// particles (r = 0.40–0.55 m, so about a fifth as many), a 30 min coupling
    /// interval, at most 150 000 steps to settle (its cohesive body settles in about
    /// 96 000; a settle stops when it has), and no factor of safety (a search costs about
    /// as much as the run; ask for it afterwards to have one). Its relaxations keep the
    /// scenario's step budget: with a fifth of it (4 000) the proposed model's fifth
    /// interval of 27 April ended at a ratio of 3.4e-4 before it had held for its hold
    /// window, which is a budget too short, not a slope that moves.
    pub fn make_quick(&mut self) {
        self.stability.factor_of_safety = FsSchedule::Never;
        self.terrain = Terrain::Nanping { quick: true };
        self.particles.radius_min_m = 0.40;
        self.particles.radius_max_m = 0.55;
        self.numerics.coupling_interval_s = 1800.0;
        self.numerics.max_settle_steps = self.numerics.max_settle_steps.min(150_000);
        if let Some(b) = &mut self.mechanics.bond {
            if let Some(q) = b.quick_strength_pa {
                b.tensile_strength_pa = q;
                b.shear_strength_pa = q;
            }
        }
        if let Some(Cohesion::Contact {
            contact_pa,
            quick_contact_pa: Some(q),
            ..
        }) = &mut self.mechanics.cohesion
        {
            *contact_pa = *q;
        }
        self.name.push_str(" (quick)");
    }
}

/// The slope geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Terrain {
    /// Mesh files, read through terrain-import (paths relative to the scenario file).
    Files {
        /// The sliding bed (and wall, road): STL, OBJ, PLY or ESRI grid.
        bed: PathBuf,
        /// The ground surface (top of the sliding body): any of the same formats.
        ground: PathBuf,
        /// Metres per file unit. Default 1.
        #[serde(default = "one")]
        unit_scale_m: f64,
        /// True when the file's up axis is Y (it is rotated to Z). Default false.
        #[serde(default)]
        y_up: bool,
        /// Binary STL: read the attribute word as the facet group. Default false.
        #[serde(default)]
        stl_groups: bool,
    },
    /// The reconstructed Nanping slope, generated (terrain-import `nanping.rs`).
    Nanping {
        /// The coarse variant (fewer bed facets) for quick runs. Default false.
        #[serde(default)]
        quick: bool,
    },
}

fn one() -> f64 {
    1.0
}

/// Particle sizes and the packing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Particles {
    /// Smallest radius, m. Default 0.25 (the paper).
    pub radius_min_m: f64,
    /// Largest radius, m (uniform between). Default 0.40.
    pub radius_max_m: f64,
    /// Seed of the packing. Default 1.
    pub seed: u64,
    /// Porosity the fill aims for. Default 0.5 (see terrain-import `sphere_fill.rs`).
    pub fill_porosity: f64,
}

impl Default for Particles {
    fn default() -> Self {
        Self {
            radius_min_m: 0.25,
            radius_max_m: 0.40,
            seed: 1,
            fill_porosity: 0.5,
        }
    }
}

/// Mechanical parameters (Table 1 of the paper for the defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Mechanics {
    /// Dry density of the particles, kg/m³. Default 1600.
    pub density_kg_per_m3: f64,
    /// The contact law. Default `Linear`: springs `kn_n_per_m` and `ks_n_per_m`
    /// (PFC's linear model, the paper's). `HertzMindlin(...)`: LIGGGHTS' and EDEM's
    /// default, with the bed rigid; `kn_n_per_m` and `ks_n_per_m` are then not used
    /// and contact bonds are refused (they belong to the linear law).
    pub contact_law: ContactLawSpec,
    /// Normal contact stiffness of the linear law, N/m. Default 5e7.
    pub kn_n_per_m: f64,
    /// Shear contact stiffness of the linear law, N/m. Default 5e7.
    pub ks_n_per_m: f64,
    /// Friction of the bed and walls. Default 0.5.
    pub wall_friction: f64,
    /// Rolling resistance coefficient μ_r (dem-core's `rrlinear`). Default 0 (the
    /// paper names none); spheres without it roll down any slope.
    pub rolling_resistance: f64,
    /// Contact bonds (brittle cohesion), made while the body settles. Default: none.
    pub bond: Option<Bond>,
    /// Contact cohesion (ductile: it never breaks), at every contact from the start.
    /// Default: none.
    pub cohesion: Option<Cohesion>,
    /// Local damping α. Default 0.7.
    pub local_damping: f64,
    /// Time step as a fraction of the critical step. Default 0.2.
    pub time_step_safety: f64,
}

impl Default for Mechanics {
    fn default() -> Self {
        Self {
            density_kg_per_m3: 1600.0,
            contact_law: ContactLawSpec::Linear,
            kn_n_per_m: 5e7,
            ks_n_per_m: 5e7,
            wall_friction: 0.5,
            rolling_resistance: 0.0,
            bond: None,
            cohesion: None,
            local_damping: 0.7,
            time_step_safety: 0.2,
        }
    }
}

/// The contact law of a scenario (dem-core's `ElasticLaw`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum ContactLawSpec {
    /// Linear springs `mechanics.kn_n_per_m`, `mechanics.ks_n_per_m`.
    #[default]
    Linear,
    /// Hertz–Mindlin (no slip) with a rigid bed.
    HertzMindlin {
        /// Young's modulus of the particles, Pa.
        youngs_modulus_pa: f64,
        /// Poisson's ratio of the particles, in [0, 0.5).
        poisson_ratio: f64,
        /// Coefficient of restitution of a collision, in (0, 1].
        restitution: f64,
    },
}

/// Contact bonds: PFC's linear contact bond (dem-core `params.rs`), with strengths as
/// stresses on the bond area π·min(rᵢ, rⱼ)². Every contact that touches while the
/// body settles is bonded; after settling no new bond forms, and bonds only break.
/// They stand for the apparent cohesion (suction, roots, cementation) that lets a
/// real slope stand steeper than its friction angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bond {
    /// Tensile strength of a bond, Pa.
    pub tensile_strength_pa: f64,
    /// Shear strength of a bond, Pa.
    pub shear_strength_pa: f64,
    /// Whether the particles also bond to the bed (in shear only).
    pub to_bed: bool,
    /// Tensile and shear strength, Pa, used instead of the two above when the scene
    /// is made quick ([`Scenario::make_quick`]): its coarser particles are calibrated
    /// on their own. Default: the same strengths as the full scene.
    #[serde(default)]
    pub quick_strength_pa: Option<f64>,
}

/// Contact cohesion (dem-core's `ContactCohesion`): every touching contact is pulled
/// together by c_c·π·min(rᵢ, rⱼ)² and has as much sliding strength besides μ·F_n; it
/// never breaks and acts again at every new contact, so the soil keeps its cohesion
/// after it has sheared, as a cohesive soil's residual strength does. Either contact
/// law. Stated as the micro-parameter c_c, or as the soil's c′ in kPa, from which c_c
/// is calibrated on the virtual direct shear of the scenario's particles
/// (`cohesion_calibration.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Cohesion {
    /// The micro-parameter: `raindem check --strength` gives the c′ (kPa) and φ′ it
    /// makes of these particles.
    Contact {
        /// Cohesive stress c_c on a contact's area π·min(rᵢ, rⱼ)², Pa (> 0).
        contact_pa: f64,
        /// Whether the particle–bed and particle–wall contacts have it too.
        to_bed: bool,
        /// c_c, Pa, used instead of `contact_pa` when the scene is made quick
        /// ([`Scenario::make_quick`]): its coarser particles are calibrated on their own
        /// by the same rule (data/nanping/cohesion.md). Default: the full scene's.
        #[serde(default)]
        quick_contact_pa: Option<f64>,
    },
    /// The soil's effective cohesion c′: c_c is calibrated to it at the start of a run
    /// (direct shear at 10/25/50 kPa, μ of the friction law at the initial water), and
    /// the record states the c_c found; the quick scene calibrates its own particles.
    Soil {
        /// c′, kPa (> 0).
        c_prime_kpa: f64,
        /// Whether the particle–bed and particle–wall contacts have the calibrated c_c.
        to_bed: bool,
    },
}

/// Which consistent reading of the paper's Table 1 triple "α, m, n = 1.76, 4.53, 0.22".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Reading {
    /// n = 4.53, m = 1 − 1/n = 0.779 (sand-like).
    A,
    /// m = 0.22, n = 1/(1 − m) = 1.282 (clay-like).
    B,
}

/// Soil water parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Soil {
    /// The paper's Table 1 in one of its two readings.
    Table1(Reading),
    /// Any van Genuchten–Mualem soil.
    Custom(hydro::VanGenuchtenParams),
}

/// How the initial water content is set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum InitialMoisture {
    /// The paper's zones: each particle takes the initial θ of the nearest sensor in
    /// plan (a Voronoi partition of the body around the sensors).
    Zones,
    /// Inverse-distance weighting between the sensors' initial θ (in plan), with the
    /// given power (2 is usual).
    Interpolated {
        /// The IDW power.
        power: f64,
    },
    /// One θ everywhere.
    Uniform {
        /// The water content.
        theta: f64,
    },
}

/// The rainfall hyetograph: piecewise-constant intensity from each start time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Rainfall {
    /// Steps `(start_s, intensity_m_per_s)`.
    Inline {
        /// The steps, sorted by start time.
        steps: Vec<(f64, f64)>,
    },
    /// A CSV file `time_s,intensity_m_per_s` (relative to the scenario file).
    Csv(PathBuf),
}

/// A moisture sensor: it reads the volume-weighted mean θ of the particles whose
/// centres lie within `radius_m` of its position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensor {
    /// Name.
    pub name: String,
    /// Position, m. With `depth_below_surface_m` set, only x and y are used and z is
    /// placed that far below the body's top surface there.
    pub position_m: (f64, f64, f64),
    /// Depth below the top surface, m (optional, see `position_m`).
    #[serde(default)]
    pub depth_below_surface_m: Option<f64>,
    /// Reading radius, m.
    pub radius_m: f64,
    /// The θ it read when the run starts (used by the initial moisture).
    pub initial_theta: f64,
}

/// The retaining wall's earth-pressure gauge: a facet group of the bed mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallGauge {
    /// Name.
    pub name: String,
    /// The facet group read (Nanping: 1, the soil side of the wall).
    pub group: u32,
}

/// The models of the paper's Table 3 (DESIGN.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ModelVariant {
    /// Moisture transfer + friction from water content + seepage force.
    #[default]
    Proposed,
    /// θ ramps to θs throughout the body over the rain; friction and weight from θ;
    /// no transfer, no seepage.
    SaturatedWaterContent,
    /// Seepage force from the transferred moisture; friction and weight unchanged.
    SeepageForce,
}

impl ModelVariant {
    /// The three models in the order of the paper's Table 3.
    pub const ALL: [ModelVariant; 3] = [
        ModelVariant::Proposed,
        ModelVariant::SaturatedWaterContent,
        ModelVariant::SeepageForce,
    ];

    /// The name used in records (`proposed`, `saturated_water_content`, `seepage_force`).
    pub fn record_name(self) -> &'static str {
        match self {
            ModelVariant::Proposed => "proposed",
            ModelVariant::SaturatedWaterContent => "saturated_water_content",
            ModelVariant::SeepageForce => "seepage_force",
        }
    }

    /// The model whose [`ModelVariant::record_name`] is `name`.
    pub fn from_record_name(name: &str) -> Option<ModelVariant> {
        ModelVariant::ALL
            .into_iter()
            .find(|m| m.record_name() == name)
    }
}

/// The record name.
impl std::fmt::Display for ModelVariant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.record_name())
    }
}

/// Serde of a [`ModelVariant`] as its record name (`"proposed"`, …), the form of run
/// records and of everything made from them (a scenario's RON names the variant
/// `Proposed`, …): `#[serde(with = "scenario::schema::model_record_name")]`.
pub mod model_record_name {
    use super::ModelVariant;
    use serde::de::Error as _;
    use serde::{Deserialize, Deserializer, Serializer};

    /// Writes the record name.
    pub fn serialize<S: Serializer>(model: &ModelVariant, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(model.record_name())
    }

    /// Reads a record name; any other string is refused with the accepted names.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<ModelVariant, D::Error> {
        let name = String::deserialize(d)?;
        ModelVariant::from_record_name(&name).ok_or_else(|| {
            D::Error::unknown_variant(
                &name,
                &["proposed", "saturated_water_content", "seepage_force"],
            )
        })
    }
}

/// Direction of seepage forces.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum SeepageDirectionSpec {
    /// Along −∇H (the physical direction).
    AlongGradient,
    /// A fixed direction, e.g. the paper's "toward the toe".
    Fixed((f64, f64, f64)),
}

/// Which force the pore water exerts on a particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SeepageForm {
    /// −γw ∇(Se·h) V: the pore-pressure force, consistent with particles whose weight
    /// includes their water (hydro `pore_pressure_forces_n`); zero under unit-gradient
    /// drainage. The default; it ignores `seepage_direction`.
    PorePressure,
    /// Eq. 7 as printed: γw·I·V with I the total-head gradient, along −∇H or a fixed
    /// direction (`seepage_direction`). With wet weights it counts the draining water's
    /// weight a second time.
    TotalHead,
}

/// The flux law of the moisture transfer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FluxLawSpec {
    /// The paper's eqs. 4–6 (pure diffusion).
    Paper,
    /// Richards with gravity (arithmetic interface conductivity).
    Richards,
}

/// Physics switches.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Physics {
    /// Flux law. Default `Richards`.
    pub flux_law: FluxLawSpec,
    /// Seepage direction (for `seepage_form: TotalHead`). Default along −∇H.
    pub seepage_direction: SeepageDirectionSpec,
    /// Which force the water exerts. Default `PorePressure`.
    pub seepage_form: SeepageForm,
    /// Whether a wetter particle is heavier (m = ρ_dry V_s + ρ_w θ V). Default true.
    pub weight_with_water: bool,
    /// Whether seepage forces act (switched off by the saturated model). Default true.
    pub seepage_force: bool,
    /// Rain surface: `true` casts rays (raindem), `false` the paper's contact-count
    /// heuristic. Default true.
    pub rain_by_rays: bool,
    /// Suction stress: Bishop's effective stress with χ = Se (Lu & Likos 2006; hydro
    /// `suction_stress.rs`, scenario `water_mechanics.rs`). Each interval the water
    /// loads the particles as χu_w = γ_w·Se·h loads the skeleton: the pore-water force
    /// −γ_w∇(Se·h)·V inside and the traction −χu_w pressing the free surface (the rain's
    /// catchment particles) in, so drying confines the skeleton and strengthens it,
    /// wetting weakens it, and a water table lifts it. The body settles with the
    /// suction of its initial water too. Needs `seepage_force: true` and
    /// `seepage_form: PorePressure` (the pore-water force is half of it). Default
    /// false: the paper's model, where water acts through μ(θ), the weight and the
    /// seepage force only.
    pub suction_stress: bool,
    /// Specific storage Ss of the soil, 1/m (> 0; hydro's
    /// `VanGenuchten::with_specific_storage`): a saturated particle holds water above
    /// θs under positive pressure h = (θ − θs)/Ss, so water reaching the impermeable
    /// bed builds a perched water table that flows downslope along it and leaves where
    /// it reaches the ground (rain particles are open to the air: a seepage face). A
    /// typical value for soil is 1e-4 to 1e-3. Needs the Richards flux law and the
    /// implicit scheme (saturated storage is stiff). Default `None`: θ ≤ θs, and water
    /// a saturated particle cannot take runs off (the paper's).
    pub specific_storage_per_m: Option<f64>,
}

impl Default for Physics {
    fn default() -> Self {
        Self {
            flux_law: FluxLawSpec::Richards,
            seepage_direction: SeepageDirectionSpec::AlongGradient,
            seepage_form: SeepageForm::PorePressure,
            weight_with_water: true,
            seepage_force: true,
            rain_by_rays: true,
            suction_stress: false,
            specific_storage_per_m: None,
        }
    }
}

/// The hydro scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum HydroScheme {
    /// Forward Euler at the automatic stable step.
    Explicit,
    /// Backward Euler (mass-conservative Picard).
    Implicit,
}

/// Numerical settings: each trades speed against accuracy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Coupling interval, s. Default 600.
    pub coupling_interval_s: f64,
    /// Target mean unbalanced-force ratio. Default 1e-3.
    pub equilibrium_ratio: f64,
    /// Equilibrium is reached when the ratio stays at or below the target at every
    /// check (one per 100 steps) over this many steps, so a creeping body cannot pass
    /// on a transient dip. Default 1 000.
    pub equilibrium_hold_steps: u64,
    /// Step budget of each relaxation after an interval. Default 20 000.
    pub max_relax_steps: u64,
    /// Step budget of the settle, shared by its stages (under gravity; on the bonds
    /// made, bonding off; with the suction of the initial water): each later stage gets
    /// what the earlier ones left, and at least a quarter of it, so a body that creeps
    /// through the first stage is still given room to come to rest in its own last one.
    /// Default 200 000.
    pub max_settle_steps: u64,
    /// Hydro scheme. Default implicit.
    pub hydro_scheme: HydroScheme,
    /// Most particles the body may take; a scenario whose fill would place more is
    /// refused before anything is built (`raindem run --max-particles` raises it for one
    /// run). Default 1 000 000.
    pub max_particles: u64,
    /// Most DEM steps the step budgets may allow in all (3/2 of the settle's plus one
    /// relaxation budget per interval); more is refused before anything is built.
    /// Default 10⁹.
    pub max_total_steps: u64,
    /// Particles in the shear box that calibrates a stated c′
    /// (`mechanics.cohesion: Some(Soil(..))`, `cohesion_calibration.rs`). Default 400.
    pub cohesion_calibration_particles: usize,
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            coupling_interval_s: 600.0,
            equilibrium_ratio: 1e-3,
            equilibrium_hold_steps: 1_000,
            max_relax_steps: 20_000,
            max_settle_steps: 200_000,
            hydro_scheme: HydroScheme::Implicit,
            max_particles: crate::cost::DEFAULT_MAX_PARTICLES,
            max_total_steps: crate::cost::DEFAULT_MAX_TOTAL_STEPS,
            cohesion_calibration_particles: crate::cohesion_calibration::SHEAR_PARTICLES,
        }
    }
}

/// What to write (the callers write; the scenario only says what is wanted).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Outputs {
    /// An MCAP recording. Default true.
    pub mcap: bool,
    /// VTK files with a `.pvd` series. Default true.
    pub vtk: bool,
}

impl Default for Outputs {
    fn default() -> Self {
        Self {
            mcap: true,
            vtk: true,
        }
    }
}

/// When the factor of safety is computed on the recorded states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum FsSchedule {
    /// Never (the default: a strength-reduction search costs many relaxations).
    #[default]
    Never,
    /// On the settled state before the rain and on the last recorded state.
    StartAndEnd,
    /// On every recorded state (the start and after each coupling interval).
    EveryInterval,
}

impl FsSchedule {
    /// The name used in records (`never`, `start_and_end`, `every_interval`).
    pub fn record_name(self) -> &'static str {
        match self {
            FsSchedule::Never => "never",
            FsSchedule::StartAndEnd => "start_and_end",
            FsSchedule::EveryInterval => "every_interval",
        }
    }
}

/// The strength-reduction search (dem-core `strength_reduction.rs`); its ratio target
/// is `numerics.equilibrium_ratio`, the one the recorded states were relaxed to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StrengthReductionSpec {
    /// Lowest factor tried. Default 1.0.
    pub f_min: f64,
    /// Highest factor tried. Default 4.0.
    pub f_max: f64,
    /// Bisection tolerance on F. Default 0.02.
    pub tolerance: f64,
    /// Step budget of one trial. Default 20 000.
    pub max_steps_per_trial: u64,
    /// Displacement counted as failure, as a fraction of the mean particle radius.
    /// Default 0.5.
    pub displacement_fraction_of_mean_radius: f64,
    /// Windows of 200 steps of growing kinetic energy in a row counted as failure.
    /// Default 10.
    pub ke_growth_windows: u32,
    /// Fraction of the body's particles that must move beyond the displacement for
    /// the body to have failed. Default 0.01.
    pub displaced_fraction: f64,
    /// Each trial starts from the end state of the highest factor that held before it
    /// (as PFC users reduce strength step by step), not from the recorded state.
    /// Default true.
    pub warm_start: bool,
    /// A later state's search starts from the narrow bracket around the last FS found
    /// (± 2 tolerances, widened where it was wrong). Default true.
    pub guess_from_previous: bool,
}

impl Default for StrengthReductionSpec {
    fn default() -> Self {
        let d = dem_core::StrengthReductionSettings::default();
        Self {
            f_min: d.f_min,
            f_max: d.f_max,
            tolerance: d.tolerance,
            max_steps_per_trial: d.max_steps_per_trial,
            displacement_fraction_of_mean_radius: d.displacement_threshold_fraction_of_mean_radius,
            ke_growth_windows: d.ke_growth_windows,
            displaced_fraction: d.displaced_fraction,
            warm_start: d.warm_start,
            guess_from_previous: true,
        }
    }
}

/// The infinite-slope cross-check (`infinite_slope.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InfiniteSlopeSpec {
    /// Effective cohesion c', Pa. Default 1000 (the paper's calibration: c = 1 kPa).
    pub cohesion_pa: f64,
    /// Effective friction angle φ', degrees; `None` (the default) takes tan φ' = μ(θ)
    /// of the friction law at each column's base.
    pub phi_deg: Option<f64>,
    /// Side of the plan cells, m. Default 2.0.
    pub cell_m: f64,
}

impl Default for InfiniteSlopeSpec {
    fn default() -> Self {
        Self {
            cohesion_pa: 1000.0,
            phi_deg: None,
            cell_m: 2.0,
        }
    }
}

/// Factor of safety through the storm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Stability {
    /// When to compute it. Default `Never`.
    pub factor_of_safety: FsSchedule,
    /// The strength-reduction search.
    pub strength_reduction: StrengthReductionSpec,
    /// The infinite-slope cross-check.
    pub infinite_slope: InfiniteSlopeSpec,
    /// When the slope counts as failed (`movement.rs`); judged at every recorded
    /// state, whatever the factor-of-safety schedule.
    pub failure: FailureSpec,
}

/// The failure criterion on the moved mass (`movement.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FailureSpec {
    /// Displacement from the settled state beyond which a particle has moved, m.
    /// Default `None`: one mean particle diameter.
    pub displacement_m: Option<f64>,
    /// Share of the body's soil volume that must have moved for the slope to have
    /// failed, in (0, 1]. Default 0.05.
    pub moved_fraction: f64,
}

impl Default for FailureSpec {
    fn default() -> Self {
        Self {
            displacement_m: None,
            moved_fraction: 0.05,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Named {
        #[serde(with = "model_record_name")]
        model: ModelVariant,
    }

    #[test]
    fn a_model_is_written_by_its_record_name_and_read_back() {
        for (model, name) in [
            (ModelVariant::Proposed, "proposed"),
            (
                ModelVariant::SaturatedWaterContent,
                "saturated_water_content",
            ),
            (ModelVariant::SeepageForce, "seepage_force"),
        ] {
            let json = format!(r#"{{"model":"{name}"}}"#);
            assert_eq!(serde_json::to_string(&Named { model }).unwrap(), json);
            assert_eq!(
                serde_json::from_str::<Named>(&json).unwrap(),
                Named { model }
            );
            assert_eq!(model.to_string(), name);
            // Padded like the name itself, for tables.
            assert_eq!(format!("{model:<25}|"), format!("{name:<25}|"));
            assert_eq!(ModelVariant::from_record_name(name), Some(model));
        }
        let e = serde_json::from_str::<Named>(r#"{"model":"Proposed"}"#).unwrap_err();
        assert!(
            e.to_string().starts_with(
                "unknown variant `Proposed`, expected one of `proposed`, \
                 `saturated_water_content`, `seepage_force` at line 1"
            ),
            "{e}"
        );
    }

    #[test]
    fn a_scenario_names_the_model_by_its_variant() {
        assert_eq!(
            ron::to_string(&ModelVariant::SeepageForce).unwrap(),
            "SeepageForce"
        );
        assert_eq!(
            ron::from_str::<ModelVariant>("SaturatedWaterContent").unwrap(),
            ModelVariant::SaturatedWaterContent
        );
    }
}
