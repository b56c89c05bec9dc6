//! Reading a scenario: RON text → [`Scenario`], then every value checked before any
//! work is done. Syntax errors carry file:line:column (ron's spans); value errors
//! name the field and say what to do; files named by the scenario are resolved
//! relative to the scenario file's folder.

use crate::error::ScenarioError;
use crate::schema::*;
use std::path::{Path, PathBuf};
use terrain_import::nanping::{NanpingResolution, NanpingSlope};
use terrain_import::{ImportOptions, TerrainFiles, TerrainSource, UpAxis};

/// A scenario with where it came from.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// The file's name as given (for messages).
    pub file: String,
    /// The folder relative paths are resolved against.
    pub base_dir: PathBuf,
}

impl LoadedScenario {
    /// A path named by the scenario, resolved against its folder.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base_dir.join(p)
        }
    }
}

/// Parses RON text; `file` names it in messages and `base_dir` resolves its paths.
pub fn parse_str(text: &str, file: &str, base_dir: &Path) -> Result<LoadedScenario, ScenarioError> {
    // A UTF-8 byte-order mark (some Windows editors write one) is not RON.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let scenario: Scenario = ron::from_str(text).map_err(|e| ScenarioError::Syntax {
        file: file.to_string(),
        line: e.span.start.line,
        column: e.span.start.col,
        message: e.code.to_string(),
    })?;
    let loaded = LoadedScenario {
        scenario,
        file: file.to_string(),
        base_dir: base_dir.to_path_buf(),
    };
    validate(&loaded)?;
    Ok(loaded)
}

/// Reads and checks a scenario file.
pub fn load(path: &Path) -> Result<LoadedScenario, ScenarioError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
        file: file.clone(),
        field: "scenario".into(),
        path: path.to_path_buf(),
        source,
    })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse_str(&text, &file, &base)
}

/// The most coupling intervals a scenario may ask for (duration over interval): a
/// week of rain at one-minute intervals is about 10⁴; beyond 10⁶ the request is a unit
/// slip, and simulated time would stop advancing once t + Δt_c rounds to t.
pub const MAX_INTERVALS: u64 = 1_000_000;

fn positive(file: &str, field: &str, v: f64) -> Result<(), ScenarioError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::invalid(
            file,
            field,
            v,
            "must be a finite number > 0",
        ))
    }
}

fn fraction(file: &str, field: &str, v: f64, lo_open: bool) -> Result<(), ScenarioError> {
    let ok = v.is_finite() && v < 1.0 && if lo_open { v > 0.0 } else { v >= 0.0 };
    if ok {
        Ok(())
    } else {
        let range = if lo_open { "(0, 1)" } else { "[0, 1)" };
        Err(ScenarioError::invalid(
            file,
            field,
            v,
            format!("must lie in {range}"),
        ))
    }
}

/// The soil the scenario names, validated by hydro.
pub fn soil_params(s: &Scenario) -> hydro::VanGenuchtenParams {
    match s.soil {
        Soil::Table1(Reading::A) => hydro::VanGenuchtenParams::table1(hydro::Table1Reading::A),
        Soil::Table1(Reading::B) => hydro::VanGenuchtenParams::table1(hydro::Table1Reading::B),
        Soil::Custom(p) => p,
    }
}

/// The scenario's soil: its van Genuchten–Mualem law with the specific storage of
/// `physics.specific_storage_per_m` when it gives one; the error names the field.
pub fn soil_of(s: &Scenario, file: &str) -> Result<hydro::VanGenuchten, ScenarioError> {
    let hydro_error = |field: &str, source| ScenarioError::Hydro {
        file: file.to_string(),
        field: field.into(),
        source,
    };
    let soil = soil_params(s).build().map_err(|e| hydro_error("soil", e))?;
    match s.physics.specific_storage_per_m {
        Some(ss) => soil
            .with_specific_storage(ss)
            .map_err(|e| hydro_error("physics.specific_storage_per_m", e)),
        None => Ok(soil),
    }
}

/// The hyetograph the scenario names.
pub fn hyetograph(l: &LoadedScenario) -> Result<hydro::Hyetograph, ScenarioError> {
    let hydro_err = |source| ScenarioError::Hydro {
        file: l.file.clone(),
        field: "rainfall".into(),
        source,
    };
    match &l.scenario.rainfall {
        Rainfall::Inline { steps } => hydro::Hyetograph::from_steps(steps).map_err(hydro_err),
        Rainfall::Csv(p) => {
            let path = l.resolve(p);
            let text = std::fs::read_to_string(&path).map_err(|source| ScenarioError::Io {
                file: l.file.clone(),
                field: "rainfall".into(),
                path: path.clone(),
                source,
            })?;
            hydro::Hyetograph::from_csv_str(&text, &path.display().to_string()).map_err(hydro_err)
        }
    }
}

/// The slope the scenario's `terrain` section names: its two files read and checked
/// (paths relative to the scenario file), or the Nanping slope generated.
pub fn terrain_source(l: &LoadedScenario) -> Result<Box<dyn TerrainSource>, ScenarioError> {
    match &l.scenario.terrain {
        Terrain::Nanping { quick } => {
            let res = if *quick {
                NanpingResolution::quick()
            } else {
                NanpingResolution::full()
            };
            Ok(Box::new(NanpingSlope::generate(res)))
        }
        Terrain::Files {
            bed,
            ground,
            unit_scale_m,
            y_up,
            stl_groups,
        } => {
            let opts = ImportOptions {
                unit_scale_m: *unit_scale_m,
                up_axis: if *y_up { UpAxis::Y } else { UpAxis::Z },
                stl_attribute_is_group: *stl_groups,
            };
            let files = TerrainFiles::load(&l.resolve(bed), &l.resolve(ground), &opts).map_err(
                |source| ScenarioError::Terrain {
                    file: l.file.clone(),
                    source: Box::new(source),
                },
            )?;
            Ok(Box::new(files))
        }
    }
}

/// Checks every value of a parsed scenario.
pub fn validate(l: &LoadedScenario) -> Result<(), ScenarioError> {
    let f = l.file.as_str();
    let s = &l.scenario;
    let p = &s.particles;
    positive(f, "particles.radius_min_m", p.radius_min_m)?;
    positive(f, "particles.radius_max_m", p.radius_max_m)?;
    if p.radius_max_m < p.radius_min_m {
        return Err(ScenarioError::invalid(
            f,
            "particles.radius_max_m",
            p.radius_max_m,
            format!("is below radius_min_m = {}; swap them", p.radius_min_m),
        ));
    }
    fraction(f, "particles.fill_porosity", p.fill_porosity, true)?;
    let m = &s.mechanics;
    positive(f, "mechanics.density_kg_per_m3", m.density_kg_per_m3)?;
    positive(f, "mechanics.kn_n_per_m", m.kn_n_per_m)?;
    positive(f, "mechanics.ks_n_per_m", m.ks_n_per_m)?;
    if !(m.wall_friction.is_finite() && m.wall_friction >= 0.0) {
        return Err(ScenarioError::invalid(
            f,
            "mechanics.wall_friction",
            m.wall_friction,
            "must be a finite number >= 0",
        ));
    }
    if !(m.rolling_resistance.is_finite() && m.rolling_resistance >= 0.0) {
        return Err(ScenarioError::invalid(
            f,
            "mechanics.rolling_resistance",
            m.rolling_resistance,
            "must be a finite number >= 0 (0 switches it off)",
        ));
    }
    if let ContactLawSpec::HertzMindlin {
        youngs_modulus_pa,
        poisson_ratio,
        restitution,
    } = m.contact_law
    {
        positive(
            f,
            "mechanics.contact_law.youngs_modulus_pa",
            youngs_modulus_pa,
        )?;
        if !(poisson_ratio.is_finite() && (0.0..0.5).contains(&poisson_ratio)) {
            return Err(ScenarioError::invalid(
                f,
                "mechanics.contact_law.poisson_ratio",
                poisson_ratio,
                "must lie in [0, 0.5) (soils and rocks: 0.2-0.4)",
            ));
        }
        if !(restitution.is_finite() && restitution > 0.0 && restitution <= 1.0) {
            return Err(ScenarioError::invalid(
                f,
                "mechanics.contact_law.restitution",
                restitution,
                "must lie in (0, 1] (1: elastic collisions)",
            ));
        }
        if m.bond.is_some() {
            return Err(ScenarioError::invalid(
                f,
                "mechanics.bond",
                "Some(..)",
                "contact bonds belong to the linear law: write `contact_law: Linear` or `bond: None`",
            ));
        }
    }
    if let Some(b) = &m.bond {
        for (field, v) in [
            ("mechanics.bond.tensile_strength_pa", b.tensile_strength_pa),
            ("mechanics.bond.shear_strength_pa", b.shear_strength_pa),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ScenarioError::invalid(
                    f,
                    field,
                    v,
                    "must be a finite stress >= 0 (Pa)",
                ));
            }
        }
        if let Some(q) = b.quick_strength_pa {
            if !(q.is_finite() && q > 0.0) {
                return Err(ScenarioError::invalid(
                    f,
                    "mechanics.bond.quick_strength_pa",
                    q,
                    "must be a finite stress > 0 (Pa), or left out to use the full scene's",
                ));
            }
        }
        if b.tensile_strength_pa == 0.0 && b.shear_strength_pa == 0.0 {
            return Err(ScenarioError::invalid(
                f,
                "mechanics.bond",
                0.0,
                "has both strengths 0; give a strength or write `bond: None`",
            ));
        }
    }
    match m.cohesion {
        None => {}
        Some(Cohesion::Contact {
            contact_pa,
            quick_contact_pa,
            ..
        }) => {
            if !(contact_pa.is_finite() && contact_pa > 0.0) {
                return Err(ScenarioError::invalid(
                    f,
                    "mechanics.cohesion.contact_pa",
                    contact_pa,
                    "must be a finite stress > 0 (Pa), or write `cohesion: None`",
                ));
            }
            if let Some(q) = quick_contact_pa {
                if !(q.is_finite() && q > 0.0) {
                    return Err(ScenarioError::invalid(
                        f,
                        "mechanics.cohesion.quick_contact_pa",
                        q,
                        "must be a finite stress > 0 (Pa), or left out to use the full scene's",
                    ));
                }
            }
        }
        Some(Cohesion::Soil { c_prime_kpa, .. })
            if !(c_prime_kpa.is_finite() && c_prime_kpa > 0.0) =>
        {
            return Err(ScenarioError::invalid(
                f,
                "mechanics.cohesion.c_prime_kpa",
                c_prime_kpa,
                "c′ must be a finite stress > 0 (kPa), or write `cohesion: None`",
            ));
        }
        Some(Cohesion::Soil { .. }) => {}
    }
    fraction(f, "mechanics.local_damping", m.local_damping, false)?;
    if !(m.time_step_safety > 0.0 && m.time_step_safety <= 1.0) {
        return Err(ScenarioError::invalid(
            f,
            "mechanics.time_step_safety",
            m.time_step_safety,
            "must lie in (0, 1]: a step above the critical step is unstable",
        ));
    }
    let soil = soil_of(s, f)?;
    if s.physics.specific_storage_per_m.is_some()
        && (s.physics.flux_law != FluxLawSpec::Richards
            || s.numerics.hydro_scheme != HydroScheme::Implicit)
    {
        return Err(ScenarioError::invalid(
            f,
            "physics.specific_storage_per_m",
            s.physics.specific_storage_per_m.unwrap_or_default(),
            "positive pore pressure needs `flux_law: Richards` and `hydro_scheme: Implicit` \
             (the explicit step under saturated storage is too small to run)",
        ));
    }
    s.friction_law.validate().map_err(|e| {
        ScenarioError::invalid(f, format!("friction_law.{}", e.field), "", e.to_string())
    })?;
    match s.initial_moisture {
        InitialMoisture::Zones | InitialMoisture::Interpolated { .. } if s.sensors.is_empty() => {
            return Err(ScenarioError::invalid(
                f,
                "initial_moisture",
                "zones/interpolated",
                "needs at least one sensor with an initial_theta; add sensors or use Uniform(theta: …)",
            ));
        }
        InitialMoisture::Interpolated { power } if !(power.is_finite() && power > 0.0) => {
            return Err(ScenarioError::invalid(
                f,
                "initial_moisture.power",
                power,
                "must be > 0 (2 is usual)",
            ));
        }
        InitialMoisture::Uniform { theta } => {
            check_theta(f, "initial_moisture.theta", theta, &soil)?
        }
        _ => {}
    }
    hyetograph(l)?;
    positive(f, "duration_s", s.duration_s)?;
    for (k, sensor) in s.sensors.iter().enumerate() {
        let field = |x: &str| format!("sensors[{k}].{x}");
        if let Some(j) = s.sensors[..k].iter().position(|o| o.name == sensor.name) {
            return Err(ScenarioError::invalid(
                f,
                field("name"),
                &sensor.name,
                format!(
                    "is sensors[{j}]'s name too; give each sensor its own (it names a column \
                     of sensors.csv and a series of the report)"
                ),
            ));
        }
        positive(f, &field("radius_m"), sensor.radius_m)?;
        check_theta(f, &field("initial_theta"), sensor.initial_theta, &soil)?;
        let (x, y, z) = sensor.position_m;
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(ScenarioError::invalid(
                f,
                field("position_m"),
                format!("{:?}", sensor.position_m),
                "must be finite",
            ));
        }
        if let Some(d) = sensor.depth_below_surface_m {
            if !(d.is_finite() && d >= 0.0) {
                return Err(ScenarioError::invalid(
                    f,
                    field("depth_below_surface_m"),
                    d,
                    "must be >= 0",
                ));
            }
        }
    }
    let n = &s.numerics;
    positive(f, "numerics.coupling_interval_s", n.coupling_interval_s)?;
    let intervals = (s.duration_s / n.coupling_interval_s).ceil();
    if intervals > MAX_INTERVALS as f64 {
        return Err(ScenarioError::invalid(
            f,
            "duration_s",
            s.duration_s,
            format!(
                "asks for {intervals:.3e} coupling intervals of numerics.coupling_interval_s = {} s; \
                 at most {MAX_INTERVALS}: shorten duration_s or lengthen the interval",
                n.coupling_interval_s
            ),
        ));
    }
    positive(f, "numerics.equilibrium_ratio", n.equilibrium_ratio)?;
    if n.equilibrium_hold_steps == 0 {
        return Err(ScenarioError::invalid(
            f,
            "numerics.equilibrium_hold_steps",
            0,
            "must be > 0 (steps over which the ratio must stay at or below the target)",
        ));
    }
    for (field, v) in [
        ("numerics.max_particles", n.max_particles),
        ("numerics.max_total_steps", n.max_total_steps),
    ] {
        if v == 0 {
            return Err(ScenarioError::invalid(f, field, 0, "a limit must be > 0"));
        }
    }
    if n.cohesion_calibration_particles < 20 {
        return Err(ScenarioError::invalid(
            f,
            "numerics.cohesion_calibration_particles",
            n.cohesion_calibration_particles,
            "a shear box needs 20 particles or more (400 by default)",
        ));
    }
    if n.max_relax_steps == 0 || n.max_settle_steps == 0 {
        return Err(ScenarioError::invalid(
            f,
            "numerics.max_relax_steps",
            0,
            "step budgets must be > 0",
        ));
    }
    if let Physics {
        seepage_direction: SeepageDirectionSpec::Fixed((x, y, z)),
        ..
    } = s.physics
    {
        let len = (x * x + y * y + z * z).sqrt();
        if !(len.is_finite() && len > 0.0) {
            return Err(ScenarioError::invalid(
                f,
                "physics.seepage_direction",
                format!("({x}, {y}, {z})"),
                "a fixed direction must be a non-zero finite vector",
            ));
        }
    }
    if s.physics.suction_stress
        && (s.physics.seepage_form == SeepageForm::TotalHead || !s.physics.seepage_force)
    {
        return Err(ScenarioError::invalid(
            f,
            "physics.suction_stress",
            true,
            "suction stress is the pore-water force inside and a traction on the free surface \
             of one field: it needs `seepage_force: true` and `seepage_form: PorePressure` \
             (eq. 7's total-head force would add the water's weight a second time)",
        ));
    }
    crate::stability::validate_spec(f, &s.stability, n.equilibrium_ratio)?;
    if let Terrain::Files {
        bed,
        ground,
        unit_scale_m,
        ..
    } = &s.terrain
    {
        positive(f, "terrain.unit_scale_m", *unit_scale_m)?;
        for (field, path) in [("terrain.bed", bed), ("terrain.ground", ground)] {
            let full = l.resolve(path);
            if let Some(problem) = terrain_import::FileProblem::of(&full) {
                return Err(ScenarioError::invalid(
                    f,
                    field,
                    path.display(),
                    format!(
                        "{problem} (looked for {}); paths are relative to the scenario file",
                        full.display()
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn check_theta(
    f: &str,
    field: &str,
    theta: f64,
    soil: &hydro::VanGenuchten,
) -> Result<(), ScenarioError> {
    let (lo, hi) = (soil.theta_r(), soil.theta_s());
    if theta.is_finite() && theta >= lo && theta <= hi {
        Ok(())
    } else {
        Err(ScenarioError::invalid(
            f,
            field,
            theta,
            format!(
                "must lie in [θr, θs] = [{lo}, {hi}] of the soil (θ is volumetric, 0..1, not %)"
            ),
        ))
    }
}

/// The scenario's friction law, checked; a bad one names its field.
pub fn friction_law(l: &LoadedScenario) -> Result<soil_calib::AnyFrictionLaw, ScenarioError> {
    l.scenario.friction_law.validate().map_err(|e| {
        ScenarioError::invalid(
            &l.file,
            format!("friction_law.{}", e.field),
            "",
            e.to_string(),
        )
    })
}
