//! Benchmark: one full-size virtual direct shear test (Gu et al. 2022, sect. 3.3).
//!
//! `cargo run --release -p soil-calib --example direct_shear_bench [-- --particles N]
//! [--mu 0.5] [--sigma-kpa 100] [--inertial I] [--seed S] [--shear-fraction F]
//! [--rolling μ_r] [--curve]` prepares a sample of N spheres (default 2 000, the
//! paper's 0.25–0.40 m particles) at σₙ, shears it at particle friction μ,
//! and prints one JSON line: particles, steps, seconds (preparation, shearing, total),
//! peak and residual shear stress, and the servo's normal stress error over the
//! shearing phase. `--curve` adds the τ–u records.
//!
//! Measured (2 cores shared with other engineers' builds, load average 4.6–5.6):
//! 2 000 particles, μ = 0.5, σₙ = 100 kPa, 34 400 consolidation +
//! 27 384 shearing steps of 4.58·10⁻⁴ s; 22.0, 16.9 and 19.7 s (median 19.7 s), about
//! half of it the consolidation. Every run gave the same numbers (τ_peak = 88.94 kPa
//! at u = 0.279 m, τ_peak/σₙ = 0.889, post-peak 70.9 kPa, servo within 0.46 % in every
//! window, solid fraction 0.600): dem-core is deterministic.

use soil_calib::{prepare_sample, DirectShearSettings};
use std::time::Instant;

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let settings = DirectShearSettings {
        particle_count: arg(
            &args,
            "--particles",
            DirectShearSettings::default().particle_count,
        ),
        inertial_number: arg(
            &args,
            "--inertial",
            DirectShearSettings::default().inertial_number,
        ),
        seed: arg(&args, "--seed", 1),
        shear_displacement_fraction: arg(
            &args,
            "--shear-fraction",
            DirectShearSettings::default().shear_displacement_fraction,
        ),
        rolling_resistance: arg(&args, "--rolling", 0.0),
        local_damping: arg(
            &args,
            "--alpha",
            DirectShearSettings::default().local_damping,
        ),
        contact_damping_ratio: arg(
            &args,
            "--zeta",
            DirectShearSettings::default().contact_damping_ratio,
        ),
        ..DirectShearSettings::default()
    };
    let mu: f64 = arg(&args, "--mu", 0.5);
    let sigma_pa = arg(&args, "--sigma-kpa", 100.0) * 1e3;
    let t0 = Instant::now();
    let sample = prepare_sample(&settings, sigma_pa)?;
    let t1 = Instant::now();
    let r = sample.shear(mu)?;
    let t2 = Instant::now();
    let mut out = serde_json::json!({
        "bench": "direct_shear",
        "particles": r.particle_count,
        "threads": rayon::current_num_threads(),
        "mu": mu,
        "normal_stress_kpa": sigma_pa / 1e3,
        "box_length_m": r.box_length_m,
        "sample_height_m": r.consolidation.sample_height_m,
        "solid_fraction": r.consolidation.solid_fraction,
        "time_step_s": r.time_step_s,
        "consolidation_steps": r.consolidation.steps,
        "shear_steps": r.shear_steps,
        "steps": r.consolidation.steps + r.shear_steps,
        "shear_rate_m_per_s": r.shear_rate_m_per_s,
        "inertial_number": r.inertial_number,
        "seconds_prepare": (t1 - t0).as_secs_f64(),
        "seconds_shear": (t2 - t1).as_secs_f64(),
        "seconds": (t2 - t0).as_secs_f64(),
        "peak_shear_stress_kpa": r.peak_shear_stress_pa / 1e3,
        "peak_displacement_m": r.peak_displacement_m,
        "peak_stress_ratio": r.peak_stress_ratio(),
        "residual_shear_stress_kpa": r.residual_shear_stress_pa / 1e3,
        "peak_status": format!("{:?}", r.peak_status),
        "normal_stress_error_max_rel": r.normal_stress_error_max_rel,
        "normal_stress_error_mean_rel": r.normal_stress_error_mean_rel,
    });
    if args.iter().any(|a| a == "--curve") {
        out["curve"] = serde_json::to_value(&r.curve)?;
    }
    println!("{out}");
    Ok(())
}
