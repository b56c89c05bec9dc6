//! `cargo xtask calibrate --lab FILE.csv [--out DIR] [--particles N] [--grid μ,μ,…]
//! [--degree 2] [--seed 1] [--rolling-resistance 0]`: the calibration of Gu et al. (2022), sect. 2.2 steps 3–5,
//! on the DEM.
//!
//! 1. Read the lab table (`water_content_pct,normal_stress_kpa,shear_strength_kpa`).
//! 2. Run the virtual direct shear test (soil-calib `direct_shear`) at every μ of the
//!    grid and every normal stress of the table, one prepared sample per stress:
//!    τ_f(μ_j, σ_i) tabulated ([`soil_calib::TabulatedOracle`]). Water content does
//!    not enter the DEM, so one table serves every group.
//! 3. Invert every lab test on the table for μ, average per group, fit μ(w).
//! 4. Write `DIR/friction_law.ron` (the fitted law), `DIR/friction_fit.svg` (the chart)
//!    and `DIR/calibration.json` (the DEM table, the DEM's Mohr–Coulomb c and φ at each
//!    grid μ, every inversion, every shear run's summary).

use crate::Opts;
use anyhow::Context;
use soil_calib::{
    calibrate, envelope_of, fit_chart_svg, CalibrationSettings, DirectShearOracle,
    DirectShearSettings, InversionSettings, LabTable, ShearStrengthOracle, TabulatedOracle,
};
use std::path::PathBuf;
use std::time::Instant;

/// Default μ grid: dense where the lab strengths of a soil like the paper's land
/// (τ/σₙ ≈ 0.5–0.65 needs μ ≈ 0.1–0.25 in these dense samples), up to 0.4, above which
/// the peak strength of rolling spheres hardly rises with μ.
const DEFAULT_GRID: [f64; 8] = [0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4];

/// Prints one line per DEM run to stderr.
struct Progress<'a> {
    dem: &'a mut DirectShearOracle,
    runs: usize,
    total: usize,
    started: Instant,
}

impl ShearStrengthOracle for Progress<'_> {
    type Error = soil_calib::DirectShearError;

    fn peak_shear_strength_pa(&mut self, mu: f64, sigma_pa: f64) -> Result<f64, Self::Error> {
        let tau = self.dem.peak_shear_strength_pa(mu, sigma_pa)?;
        self.runs += 1;
        let r = self.dem.runs().last().expect("a run was made");
        eprintln!(
            "  [{:>2}/{}] μ = {mu:<5} σₙ = {:>5.0} kPa: τ_peak = {:>7.2} kPa (τ/σₙ = {:.3}), \
             servo max error {:.2} %, {:.1} s ({:.0} s so far)",
            self.runs,
            self.total,
            sigma_pa / 1e3,
            tau / 1e3,
            tau / sigma_pa,
            100.0 * r.normal_stress_error_max_rel,
            r.seconds,
            self.started.elapsed().as_secs_f64()
        );
        Ok(tau)
    }
}

pub(crate) fn run(args: &[String]) -> anyhow::Result<()> {
    let opts = Opts::new(args)?;
    let lab = opts
        .get("lab")
        .ok_or_else(|| anyhow::anyhow!("--lab FILE.csv is required (see data/lab/)"))?;
    let out = PathBuf::from(opts.get("out").unwrap_or("target/calibrate"));
    let defaults = DirectShearSettings::default();
    let settings = DirectShearSettings {
        particle_count: opts.parse("particles", defaults.particle_count)?,
        seed: opts.parse("seed", defaults.seed)?,
        // Give the slope model's μ_r: at μ = 0.2, 100 kPa, 2 000 particles, τ/σₙ is
        // 0.600 without rolling resistance and 0.773 with μ_r = 0.05.
        rolling_resistance: opts.parse("rolling-resistance", defaults.rolling_resistance)?,
        ..defaults
    };
    settings.validate()?;
    let grid: Vec<f64> = match opts.get("grid") {
        None => DEFAULT_GRID.to_vec(),
        Some(s) => s
            .split(',')
            .map(|t| {
                t.trim()
                    .parse::<f64>()
                    .map_err(|e| anyhow::anyhow!("--grid `{t}`: {e}"))
            })
            .collect::<anyhow::Result<_>>()?,
    };
    let degree: usize = opts.parse("degree", 2)?;

    let table = LabTable::read(std::path::Path::new(lab))?;
    let mut stresses: Vec<f64> = table.tests.iter().map(|t| t.normal_stress_pa).collect();
    stresses.sort_by(f64::total_cmp);
    stresses.dedup();
    eprintln!(
        "calibrate: {} lab tests, {} water contents, σₙ = {:?} kPa; DEM: {} particles, μ grid {:?} \
         ({} runs)",
        table.tests.len(),
        table.groups().len(),
        stresses.iter().map(|s| s / 1e3).collect::<Vec<_>>(),
        settings.particle_count,
        grid,
        grid.len() * stresses.len()
    );
    let started = Instant::now();
    let mut dem = DirectShearOracle::new(settings);
    let mut progress = Progress {
        dem: &mut dem,
        runs: 0,
        total: grid.len() * stresses.len(),
        started,
    };
    let mut tab = TabulatedOracle::sample(&mut progress, &grid, &stresses)?;
    let decreasing = tab.decreasing_segments();
    for (s, a, b) in &decreasing {
        eprintln!(
            "warning: the DEM peak strength at σₙ = {} kPa falls from μ = {a} to μ = {b}; a lab \
             strength in that range may invert to either side",
            s / 1e3
        );
    }
    // The DEM's own Mohr–Coulomb envelope at each grid μ.
    let envelopes: Vec<serde_json::Value> = grid
        .iter()
        .map(|&mu| {
            let runs: Vec<_> = dem
                .runs()
                .iter()
                .filter(|r| r.particle_friction == mu)
                .cloned()
                .collect();
            match envelope_of(&runs) {
                Ok(f) => serde_json::json!({
                    "mu": mu, "c_kpa": f.c_pa / 1e3, "phi_deg": f.phi_deg, "r_squared": f.r_squared
                }),
                Err(e) => serde_json::json!({ "mu": mu, "error": e.to_string() }),
            }
        })
        .collect();
    for e in &envelopes {
        eprintln!("  DEM envelope: {e}");
    }
    let (mu_min, mu_max) = tab.bracket();
    let cal_settings = CalibrationSettings {
        inversion: InversionSettings {
            mu_min,
            mu_max,
            ..InversionSettings::default()
        },
        degree,
        ..CalibrationSettings::default()
    };
    let cal = calibrate(&table, &mut tab, &cal_settings)?;

    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let ron_path = out.join("friction_law.ron");
    std::fs::write(&ron_path, cal.law_ron_string(&table.source_name)?)
        .with_context(|| format!("writing {}", ron_path.display()))?;
    let svg_path = out.join("friction_fit.svg");
    let title = format!(
        "μ(w) calibrated on the DEM direct shear test: {}",
        table.source_name
    );
    std::fs::write(&svg_path, fit_chart_svg(&cal.chart, &title))
        .with_context(|| format!("writing {}", svg_path.display()))?;
    let json_path = out.join("calibration.json");
    let runs: Vec<serde_json::Value> = dem
        .runs()
        .iter()
        .map(|r| {
            serde_json::json!({
                "mu": r.particle_friction,
                "normal_stress_kpa": r.normal_stress_pa / 1e3,
                "peak_shear_stress_kpa": r.peak_shear_stress_pa / 1e3,
                "peak_displacement_m": r.peak_displacement_m,
                "residual_shear_stress_kpa": r.residual_shear_stress_pa / 1e3,
                "normal_stress_error_max_rel": r.normal_stress_error_max_rel,
                "inertial_number": r.inertial_number,
                "solid_fraction": r.consolidation.solid_fraction,
                "shear_steps": r.shear_steps,
                "seconds": r.seconds,
            })
        })
        .collect();
    let report = serde_json::json!({
        "lab": table.source_name,
        "settings": settings,
        "dem_table": tab,
        "dem_envelopes": envelopes,
        "decreasing_segments": decreasing,
        "calibration": cal,
        "runs": runs,
        "seconds": started.elapsed().as_secs_f64(),
    });
    std::fs::write(&json_path, serde_json::to_string_pretty(&report)?)
        .with_context(|| format!("writing {}", json_path.display()))?;

    println!(
        "{}",
        serde_json::json!({
            "task": "calibrate",
            "lab": table.source_name,
            "coefficients": cal.fit.coefficients,
            "r_squared": cal.fit.r_squared,
            "groups": cal.groups.iter().map(|g| serde_json::json!({
                "w_pct": g.water_content_pct, "mu": g.mu, "mu_spread": g.mu_spread
            })).collect::<Vec<_>>(),
            "law": ron_path,
            "chart": svg_path,
            "report": json_path,
            "dem_runs": dem.runs().len(),
            "seconds": started.elapsed().as_secs_f64(),
        })
    );
    Ok(())
}
