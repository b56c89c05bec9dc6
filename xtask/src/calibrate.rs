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
    calibrate_on_dem, fit_chart_svg, lab_stresses_pa, DirectShearSettings, LabTable,
    DEFAULT_MU_GRID,
};
use std::path::PathBuf;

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
    let grid: Vec<f64> = opts
        .list("grid")?
        .unwrap_or_else(|| DEFAULT_MU_GRID.to_vec());
    let degree: usize = opts.parse("degree", 2)?;

    let table = LabTable::read(std::path::Path::new(lab))?;
    let stresses = lab_stresses_pa(&table);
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
    let dem = calibrate_on_dem(&table, settings, &grid, degree, &mut |r| {
        eprintln!(
            "  [{:>2}/{}] μ = {:<5} σₙ = {:>5.0} kPa: τ_peak = {:>7.2} kPa (τ/σₙ = {:.3}), \
             servo max error {:.2} %, {:.1} s ({:.0} s so far)",
            r.index,
            r.total,
            r.mu,
            r.normal_stress_pa / 1e3,
            r.result.peak_shear_stress_pa / 1e3,
            r.result.peak_shear_stress_pa / r.normal_stress_pa,
            100.0 * r.result.normal_stress_error_max_rel,
            r.result.seconds,
            r.elapsed_s
        );
    })?;
    for (s, a, b) in &dem.decreasing_segments {
        eprintln!(
            "warning: the DEM peak strength at σₙ = {} kPa falls from μ = {a} to μ = {b}; a lab \
             strength in that range may invert to either side",
            s / 1e3
        );
    }
    for e in &dem.dem_envelopes {
        eprintln!("  DEM envelope: {}", serde_json::to_string(e)?);
    }
    let cal = &dem.calibration;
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
    std::fs::write(&json_path, serde_json::to_string_pretty(&dem)?)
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
            "dem_runs": dem.runs.len(),
            "seconds": dem.seconds,
        })
    );
    Ok(())
}
