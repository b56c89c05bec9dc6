//! `strength [--particles N] [--radii MIN,MAX] [--stresses KPA,KPA,…] [--seeds S,S,…]
//! [--rolling-resistance R] [--mu M [--bond-kpa B] [--cohesion-kpa C] | --target-c-kpa C
//! --target-phi-deg P [--by bonds|contact]] [--out FILE.json]`: the c′ (kPa) and φ′ of a
//! DEM soil's micro-parameters by the virtual direct shear, or the micro-parameters of a
//! stated c′ and φ′ (soil-calib `strength_envelope.rs`).
//!
//! With `--mu` (and optionally `--bond-kpa` and `--cohesion-kpa`, the contact bonds'
//! strength and the contact cohesion, default 0) it measures that envelope on every seed
//! at every stress; with `--target-c-kpa` and `--target-phi-deg` it calibrates μ and the
//! bond strength (`--by bonds`, the default) or the contact cohesion (`--by contact`). Prints one JSON object (and writes it to `--out` when given).

use crate::Opts;
use soil_calib::{
    calibrate_strength, DirectShearSettings, MicroParameters, StrengthCalibrationSettings,
    StrengthSamples, StrengthTarget,
};

pub(crate) fn run(args: &[String]) -> anyhow::Result<()> {
    let o = Opts::new(args)?;
    let d = DirectShearSettings::default();
    let radii: Vec<f64> = o.list("radii")?.unwrap_or_else(|| vec![0.25, 0.40]);
    anyhow::ensure!(radii.len() == 2, "--radii takes MIN,MAX in m");
    let settings = DirectShearSettings {
        particle_count: o.parse("particles", 400)?,
        radius_min_m: radii[0],
        radius_max_m: radii[1],
        rolling_resistance: o.parse("rolling-resistance", d.rolling_resistance)?,
        ..d
    };
    settings.validate()?;
    let stresses: Vec<f64> = o
        .list::<f64>("stresses")?
        .unwrap_or_else(|| vec![50.0, 100.0, 200.0])
        .into_iter()
        .map(|s| s * 1e3)
        .collect();
    let seeds: Vec<u64> = o.list("seeds")?.unwrap_or_else(|| vec![1, 2, 3]);
    let t0 = std::time::Instant::now();
    let samples = StrengthSamples::prepare(&settings, &stresses, &seeds)?;
    let prepared_s = t0.elapsed().as_secs_f64();
    eprintln!(
        "strength: {} samples of {} particles prepared in {prepared_s:.1} s",
        stresses.len() * seeds.len(),
        settings.particle_count
    );
    let report = |e: &soil_calib::StrengthEnvelope| {
        eprintln!(
            "  μ = {:.4}, σ_b = {:.2} kPa, c_c = {:.2} kPa: {} ({:.0} s so far)",
            e.micro.particle_friction,
            e.micro.bond_strength_pa / 1e3,
            e.micro.contact_cohesion_pa / 1e3,
            e.summary(),
            t0.elapsed().as_secs_f64()
        )
    };
    let out = if let Some(c) = o.get("target-c-kpa") {
        let target = StrengthTarget {
            cohesion_pa: c
                .parse::<f64>()
                .map_err(|e| anyhow::anyhow!("--target-c-kpa `{c}`: {e}"))?
                * 1e3,
            friction_angle_deg: o.parse("target-phi-deg", 20.0)?,
        };
        let cohesion_by = match o.get("by").unwrap_or("bonds") {
            "bonds" => soil_calib::CohesionBy::Bonds,
            "contact" => soil_calib::CohesionBy::ContactCohesion,
            other => anyhow::bail!("--by `{other}`: write `bonds` or `contact`"),
        };
        let cal = calibrate_strength(
            &samples,
            target,
            &StrengthCalibrationSettings {
                cohesion_by,
                ..StrengthCalibrationSettings::default()
            },
            &mut |e| report(e),
        )?;
        serde_json::json!({"task": "strength", "settings": settings, "calibration": cal,
                           "seconds": t0.elapsed().as_secs_f64()})
    } else {
        let micro = MicroParameters {
            particle_friction: o.parse("mu", 0.5)?,
            bond_strength_pa: o.parse("bond-kpa", 0.0)? * 1e3,
            contact_cohesion_pa: o.parse("cohesion-kpa", 0.0)? * 1e3,
        };
        let e = samples.envelope(micro)?;
        report(&e);
        serde_json::json!({"task": "strength", "settings": settings, "envelope": e,
                           "seconds": t0.elapsed().as_secs_f64()})
    };
    let text = serde_json::to_string_pretty(&out)?;
    if let Some(p) = o.get("out") {
        std::fs::write(p, &text)?;
    }
    println!("{}", serde_json::to_string(&out)?);
    Ok(())
}
