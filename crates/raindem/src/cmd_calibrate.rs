//! `raindem calibrate LAB.csv [--out DIR]`: the calibration of Gu et al. (2022),
//! sect. 2.2 steps 3–5, on the DEM, through soil-calib:
//!
//! 1. read the lab table (`water_content_pct,normal_stress_kpa,shear_strength_kpa`,
//!    [`LabTable::read`]);
//! 2. run the virtual direct shear test at every μ of the grid and every normal stress
//!    of the table, invert every lab test for μ and fit μ(w) — all of it
//!    [`soil_calib::calibrate_on_dem`], which `cargo xtask calibrate` calls too;
//! 3. print the lab's own c′ (kPa) and φ′ at each water content (Mohr–Coulomb through
//!    its tests);
//! 4. write `friction_law.ron` (paste it into a scenario's `friction_law:`),
//!    `friction_fit.svg` (the chart) and `calibration.json` (the DEM table, every
//!    inversion and every shear run).
//!

use crate::failure::Failure;
use crate::progress::human_duration;
use crate::shown;
use soil_calib::{
    calibrate_on_dem, fit_chart_svg, lab_stresses_pa, CalibrationError, DemCalibrationError,
    DirectShearSettings, LabTable, DEFAULT_MU_GRID,
};
use std::path::{Path, PathBuf};

/// Examples and exit codes for `raindem calibrate --help`.
pub const AFTER_HELP: &str = concat!(
    "Examples:
  raindem calibrate my-slope/lab.csv
      writes my-slope/lab-calibration/{friction_law.ron,friction_fit.svg,calibration.json}
  raindem calibrate lab.csv --out calib --particles 1000 --grid 0.05,0.1,0.2,0.3
  raindem calibrate lab.csv --rolling-resistance 0.05
      for a scenario with mechanics: (rolling_resistance: 0.05, …)

The lab table is CSV with the header
  water_content_pct,normal_stress_kpa,shear_strength_kpa
one test per line (lines starting with # are comments), at two or more water contents.
Each DEM direct shear run takes seconds to minutes (grid size × normal stresses runs);
fewer --particles is faster and rougher.

",
    exit_codes!()
);

/// Arguments of `raindem calibrate`.
#[derive(Debug, clap::Args)]
pub struct CalibrateArgs {
    /// The lab table (CSV).
    pub lab: PathBuf,
    /// Folder for the results [default: LAB's folder/<LAB name>-calibration].
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Spheres in the DEM shear box (≥ 20).
    #[arg(long, value_name = "N", default_value_t = DirectShearSettings::default().particle_count)]
    pub particles: usize,
    /// Particle friction coefficients μ at which the DEM is run, comma-separated,
    /// increasing [default: 0.02,0.05,0.1,0.15,0.2,0.25,0.3,0.4].
    #[arg(long, value_name = "MU,MU,…", value_delimiter = ',')]
    pub grid: Option<Vec<f64>>,
    /// Degree of the fitted polynomial μ(w) (eq. 10 is 2).
    #[arg(long, value_name = "D", default_value_t = 2)]
    pub degree: usize,
    /// Rolling resistance coefficient μ_r of the shear box's particles: use the
    /// scenario's `mechanics.rolling_resistance`, since a μ calibrated without it does
    /// not belong to a slope simulated with it.
    #[arg(long, value_name = "MU_R", default_value_t = DirectShearSettings::default().rolling_resistance)]
    pub rolling_resistance: f64,
    /// Seed of the shear box's packing.
    #[arg(long, value_name = "S", default_value_t = DirectShearSettings::default().seed)]
    pub seed: u64,
    /// Most particles a shear box may take: a larger --particles is refused before any
    /// run unless this is raised too.
    #[arg(long, value_name = "N", default_value_t = MAX_BOX_PARTICLES)]
    pub max_particles: usize,
}

/// Default `--max-particles`: fifty times the default box; one shear run of this many
/// particles takes hours on two cores.
pub const MAX_BOX_PARTICLES: usize = 100_000;

fn default_out(lab: &Path) -> PathBuf {
    let stem = lab
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "lab".into());
    lab.parent()
        .unwrap_or(Path::new(""))
        .join(format!("{stem}-calibration"))
}

/// Runs `raindem calibrate`.
pub fn calibrate(a: &CalibrateArgs) -> Result<(), Failure> {
    use scenario::cost::{available_memory_bytes, human_bytes, particle_bytes};
    let need = particle_bytes(a.particles as u64);
    if a.particles > a.max_particles {
        return Err(Failure::bad(format!(
            "--particles {}: more than --max-particles {} (a box of {} particles takes about {} \
             of memory and each of its shear runs takes hours); use fewer, or raise \
             --max-particles if you mean it",
            a.particles,
            a.max_particles,
            a.particles,
            human_bytes(need)
        )));
    }
    if let Some(avail) = available_memory_bytes().filter(|&avail| need > avail) {
        return Err(Failure::bad(format!(
            "--particles {}: a box of this many particles needs about {} of memory and this \
             machine has {} available; use fewer",
            a.particles,
            human_bytes(need),
            human_bytes(avail)
        )));
    }
    let table = LabTable::read(&a.lab).map_err(|e| Failure::bad(e.to_string()))?;
    let settings = DirectShearSettings {
        particle_count: a.particles,
        seed: a.seed,
        rolling_resistance: a.rolling_resistance,
        ..DirectShearSettings::default()
    };
    settings
        .validate()
        .map_err(|e| Failure::bad(format!("--particles/--seed/--rolling-resistance: {e}")))?;
    let grid = a.grid.clone().unwrap_or_else(|| DEFAULT_MU_GRID.to_vec());
    let increasing = grid.windows(2).all(|w| w[0] < w[1]);
    let positive = grid.iter().all(|m| m.is_finite() && *m > 0.0);
    if grid.len() < 2 || !increasing || !positive {
        return Err(Failure::bad(format!(
            "--grid {grid:?}: give two or more friction coefficients > 0 in increasing order, \
             e.g. --grid 0.05,0.1,0.2,0.4"
        )));
    }
    if a.degree == 0 {
        return Err(Failure::bad(
            "--degree 0: fit at least a straight line (--degree 1); eq. 10 is --degree 2",
        ));
    }
    let groups = table.groups();
    if groups.len() < 2 {
        return Err(Failure::bad(format!(
            "{}: tests at {} water content(s): fitting μ(w) needs two or more; add tests at \
             another water content",
            shown(&a.lab),
            groups.len()
        )));
    }
    if groups.len() <= a.degree {
        return Err(Failure::bad(format!(
            "{}: tests at {} water contents cannot fix a polynomial μ(w) of --degree {} (it \
             needs {}); use --degree {}, or add tests at another water content",
            shown(&a.lab),
            groups.len(),
            a.degree,
            a.degree + 1,
            groups.len() - 1
        )));
    }
    let out = a.out.clone().unwrap_or_else(|| default_out(&a.lab));
    crate::create_out_dir(&out)?;
    // The lab's own Mohr–Coulomb strength per water content, c′ in kPa, as a report
    // states it; the DEM's is in calibration.json (`dem_envelopes`).
    for g in &groups {
        match g.mohr_coulomb() {
            Ok(f) => println!(
                "lab, w = {:>5} %: c′ = {:.2} kPa, φ′ = {:.2}° (R² = {:.4}, {} tests)",
                g.water_content_pct,
                f.c_pa / 1e3,
                f.phi_deg,
                f.r_squared,
                g.tests.len()
            ),
            Err(e) => println!("lab, w = {:>5} %: no envelope ({e})", g.water_content_pct),
        }
    }
    println!(
        "a scenario takes a lab c′ as `mechanics.cohesion: Some(Soil(c_prime_kpa: …, to_bed: \
         true))`: the run calibrates the contact cohesion that gives it on the direct shear of \
         its own particles"
    );

    let stresses = lab_stresses_pa(&table);
    let total = grid.len() * stresses.len();
    eprintln!(
        "raindem calibrate: {} lab tests at {} water contents, σₙ = {:?} kPa; DEM shear box of {} \
         particles at μ = {:?}: {total} runs",
        table.tests.len(),
        groups.len(),
        stresses.iter().map(|s| s / 1e3).collect::<Vec<_>>(),
        settings.particle_count,
        grid
    );
    let dem = calibrate_on_dem(&table, settings, &grid, a.degree, &mut |r| {
        eprintln!(
            "  [{:>2}/{}] μ = {:<5} σₙ = {:>5.0} kPa: τ_peak = {:>7.2} kPa (τ/σₙ = {:.3}), {} so far",
            r.index,
            r.total,
            r.mu,
            r.normal_stress_pa / 1e3,
            r.result.peak_shear_stress_pa / 1e3,
            r.result.peak_shear_stress_pa / r.normal_stress_pa,
            human_duration(r.elapsed_s)
        );
    })
    .map_err(|e| {
        let m = e.to_string();
        match e {
            DemCalibrationError::Calibration(CalibrationError::TooFewGroups { .. }) => Failure::bad(m),
            DemCalibrationError::Sampling(_) => Failure::failed(m),
            DemCalibrationError::Calibration(_) => Failure::failed(format!(
                "the calibration failed: {m}. If a lab strength lies outside what the DEM \
                 reaches on the μ grid, widen --grid."
            )),
        }
    })?;
    for (s, lo, hi) in &dem.decreasing_segments {
        eprintln!(
            "warning: the DEM peak strength at σₙ = {} kPa falls from μ = {lo} to μ = {hi}; a lab \
             strength in that range may invert to either side (a denser --grid or more \
             --particles may help)",
            s / 1e3
        );
    }
    let cal = &dem.calibration;

    let law_path = out.join("friction_law.ron");
    let ron = cal
        .law_ron_string(&table.source_name)
        .map_err(|e| Failure::failed(format!("writing the fitted law: {e}")))?;
    crate::outputs::write_atomically(&law_path, &ron)?;
    let svg_path = out.join("friction_fit.svg");
    let title = format!(
        "μ(w) calibrated on the DEM direct shear test: {}",
        table.source_name
    );
    crate::outputs::write_atomically(&svg_path, &fit_chart_svg(&cal.chart, &title))?;
    let json_path = out.join("calibration.json");
    let json = serde_json::to_string_pretty(&dem)
        .map_err(|e| Failure::failed(format!("serialising the calibration: {e}")))?;
    crate::outputs::write_atomically(&json_path, &json)?;

    println!(
        "fitted μ(w), w in %: coefficients {:?} (lowest degree first), R² = {:.4}",
        cal.fit.coefficients, cal.fit.r_squared
    );
    for g in &cal.groups {
        println!(
            "  w = {:>5} %: μ = {:.4} (spread {:.4})",
            g.water_content_pct, g.mu, g.mu_spread
        );
    }
    println!(
        "{} DEM runs in {}",
        dem.runs.len(),
        human_duration(dem.seconds)
    );
    for p in [&law_path, &svg_path, &json_path] {
        println!("wrote {}", p.display());
    }
    println!(
        "use it: paste the law of {} as `friction_law:` in a scenario",
        law_path.display()
    );
    Ok(())
}
