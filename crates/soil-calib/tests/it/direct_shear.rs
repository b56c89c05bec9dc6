//! The virtual direct shear test on dem-core (Gu et al. 2022, sect. 2.2 step 3, sect. 3.3).
//!
//! Small samples (400 spheres, the paper's 0.25–0.40 m particles: a box ≈ 9 diameters
//! long, halves ≈ 2.3 diameters high) keep the suite within its time budget in the dev
//! profile; the benchmark (`examples/direct_shear_bench.rs`) runs the full 3 000. A
//! sample this small has a noisy, boundary-dominated strength, so the checks are
//! physical orderings and bounds that hold regardless of that noise, each with its
//! reason:
//!
//! - φ rises with particle friction: μ = 0.2 against μ = 0.6 at 50/100/200 kPa;
//! - the servo holds σₙ within 2 % in every averaging window of
//!   the shearing phase, after consolidation;
//! - strength generated at a known μ and inverted on a tabulated DEM oracle comes back
//!   within the grid spacing h: if τ_f rises with μ between the grid points around
//!   μ_true (checked: no decreasing segment), the piecewise-linear table is monotone on
//!   that cell and takes the value τ_f(μ_true) inside it, so |μ_inv − μ_true| ≤ h —
//!   a bound from monotonicity alone, not from a fitted tolerance;
//! - a wet sample follows effective stress: with the suction stress σˢ of θ = 0.20 of
//!   Table 1's reading B (Lu & Likos's closed form), the sample at σₙ = 50 kPa shears as the dry one at
//!   σₙ − σˢ, to the bit (a uniform suction in the closed box loads the skeleton
//!   only), and its records report the total σₙ.

use soil_calib::{
    envelope_of, invert_friction, prepare_sample, DirectShearError, DirectShearOracle,
    DirectShearResult, DirectShearSettings, InversionSettings, PeakStatus, ShearStrengthOracle,
    TabulatedOracle,
};
use std::sync::OnceLock;

const STRESSES_PA: [f64; 3] = [50e3, 100e3, 200e3];
const MU_LOW: f64 = 0.2;
const MU_HIGH: f64 = 0.6;

/// 400 spheres; sheared to 10 % of L instead of the default 5 % (either extended to
/// 15 % if still rising): the peak comes at a
/// displacement set by the grain size (0.1–0.7 d̄ in these runs), so a box 8 d̄ long
/// needs a larger fraction of its length than the benchmark's 15 d̄ box.
fn small() -> DirectShearSettings {
    DirectShearSettings {
        particle_count: 400,
        shear_displacement_fraction: 0.1,
        ..DirectShearSettings::default()
    }
}

/// μ = 0.2 and 0.6 at the three stresses, from one prepared sample per stress, run
/// at once by the oracle; shared by the tests below (computed once).
fn runs() -> &'static [DirectShearResult] {
    static RUNS: OnceLock<Vec<DirectShearResult>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let points: Vec<(f64, f64)> = STRESSES_PA
            .iter()
            .flat_map(|&s| [(MU_LOW, s), (MU_HIGH, s)])
            .collect();
        let mut oracle = DirectShearOracle::new(small());
        let out: Vec<DirectShearResult> = oracle
            .run_many(&points)
            .into_iter()
            .map(Result::unwrap)
            .collect();
        assert_eq!(oracle.runs(), &out[..]);
        out
    })
}

fn at(mu: f64) -> Vec<DirectShearResult> {
    runs()
        .iter()
        .filter(|r| r.particle_friction == mu)
        .cloned()
        .collect()
}

#[test]
fn macroscopic_friction_angle_rises_with_particle_friction() {
    let low = envelope_of(&at(MU_LOW)).unwrap();
    let high = envelope_of(&at(MU_HIGH)).unwrap();
    eprintln!(
        "μ = {MU_LOW}: c = {:.2} kPa, φ = {:.2}°, R² = {:.4}; μ = {MU_HIGH}: c = {:.2} kPa, φ = {:.2}°, R² = {:.4}",
        low.c_pa / 1e3,
        low.phi_deg,
        low.r_squared,
        high.c_pa / 1e3,
        high.phi_deg,
        high.r_squared
    );
    assert!(
        high.phi_deg > low.phi_deg,
        "φ {} vs {}",
        high.phi_deg,
        low.phi_deg
    );
    // At every stress on its own, too: the peak rises with μ.
    for (l, h) in at(MU_LOW).iter().zip(at(MU_HIGH).iter()) {
        assert_eq!(l.normal_stress_pa, h.normal_stress_pa);
        assert!(
            h.peak_shear_stress_pa > l.peak_shear_stress_pa,
            "σ = {}: τ {} at μ = {MU_LOW}, {} at μ = {MU_HIGH}",
            l.normal_stress_pa,
            l.peak_shear_stress_pa,
            h.peak_shear_stress_pa
        );
    }
    // A cohesionless assembly: the peak never exceeds what the contact friction and
    // geometry allow, and is never below zero. Stress ratios of dense sphere packings
    // lie between ~0.1 (frictionless) and ~1.2; outside that a wall leaks force.
    for r in runs() {
        assert_eq!(
            r.peak_status,
            PeakStatus::Peaked,
            "μ = {}, σ = {}",
            r.particle_friction,
            r.normal_stress_pa
        );
        let ratio = r.peak_stress_ratio();
        assert!(
            ratio > 0.1 && ratio < 1.5,
            "τ/σ = {ratio} at μ = {}",
            r.particle_friction
        );
        assert!(r.residual_shear_stress_pa <= r.peak_shear_stress_pa);
        assert!(r.inertial_number <= 1e-3 * (1.0 + 1e-12));
    }
}

#[test]
fn servo_holds_the_normal_stress_within_two_percent_while_shearing() {
    for r in runs() {
        eprintln!(
            "μ = {}, σ = {} kPa: max |Δσ|/σ = {:.4}, mean {:.5}, consolidated to {:.1} Pa in {} steps",
            r.particle_friction,
            r.normal_stress_pa / 1e3,
            r.normal_stress_error_max_rel,
            r.normal_stress_error_mean_rel,
            r.consolidation.stress_pa,
            r.consolidation.steps
        );
        // Every averaging window of the shearing phase, recomputed from the curve.
        let worst = r
            .curve
            .iter()
            .map(|c| (c.normal_stress_pa - r.normal_stress_pa).abs() / r.normal_stress_pa)
            .fold(0.0, f64::max);
        assert_eq!(worst, r.normal_stress_error_max_rel);
        assert!(
            worst <= 0.02,
            "σ off by {worst} at μ = {}",
            r.particle_friction
        );
        assert!(r.curve.len() >= small().records);
    }
}

#[test]
fn strengths_at_known_mu_invert_back_within_the_grid_spacing() {
    // The grid stays below μ ≈ 0.5, where these samples' peak strength stops rising
    // with μ (rolling spheres saturate: τ(0.6) and τ(0.7) are equal within the
    // sample's noise), so a strength there does not determine μ at all.
    let sigma = 100e3;
    let grid = [0.05, 0.15, 0.25, 0.35, 0.45];
    let h = 0.1;
    let mut dem = DirectShearOracle::new(small());
    let mut table = TabulatedOracle::sample(&mut dem, &grid, &[sigma]).unwrap();
    assert!(
        table.decreasing_segments().is_empty(),
        "{:?}",
        table.shear_strengths_pa(0)
    );
    let (mu_min, mu_max) = table.bracket();
    let settings = InversionSettings {
        mu_min,
        mu_max,
        ..InversionSettings::default()
    };
    // Known μ off the grid: 0.2 from the shared runs, 0.3 on the oracle's own sample
    // (the same seed and settings, so the same sample).
    let fixture = runs()
        .iter()
        .find(|r| r.normal_stress_pa == sigma && r.particle_friction == MU_LOW)
        .unwrap();
    let known = [
        (MU_LOW, fixture.peak_shear_stress_pa),
        (0.3, dem.run(0.3, sigma).unwrap().peak_shear_stress_pa),
    ];
    for (mu_true, tau) in known {
        let inv = invert_friction(&mut table, sigma, tau, &settings).unwrap();
        let err = inv.mu - mu_true;
        eprintln!(
            "μ_true = {mu_true}, τ = {:.2} kPa → μ = {:.4} (error {err:+.4})",
            tau / 1e3,
            inv.mu
        );
        assert!(err.abs() <= h + 1e-9, "{inv:?}");
    }
    // One prepared sample served the grid and the known run.
    assert_eq!(dem.runs().len(), grid.len() + 1);
}

#[test]
fn a_curve_cut_before_its_peak_is_not_called_a_strength() {
    let s = DirectShearSettings {
        particle_count: 120,
        shear_displacement_fraction: 0.001,
        max_shear_displacement_fraction: 0.002,
        records: 20,
        ..DirectShearSettings::default()
    };
    let mut oracle = DirectShearOracle::new(s);
    let e = oracle.peak_shear_strength_pa(0.5, 100e3).unwrap_err();
    assert!(matches!(e, DirectShearError::NoPeak { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("raise max_shear_displacement_fraction"),
        "{e}"
    );
    assert_eq!(oracle.runs()[0].peak_status, PeakStatus::StillRising);
}

#[test]
fn a_consolidation_out_of_steps_says_so() {
    let s = DirectShearSettings {
        particle_count: 120,
        consolidation_max_steps: 300,
        ..DirectShearSettings::default()
    };
    let e = prepare_sample(&s, 100e3).unwrap_err();
    let DirectShearError::NotConsolidated {
        steps, target_pa, ..
    } = e
    else {
        panic!("{e}")
    };
    assert_eq!((steps, target_pa), (300, 100e3));
    assert!(e.to_string().contains("raise consolidation_max_steps"));
}

#[test]
fn a_rate_too_fast_to_be_quasi_static_is_refused() {
    let s = DirectShearSettings {
        particle_count: 120,
        shear_rate_m_per_s: Some(10.0),
        ..DirectShearSettings::default()
    };
    let sample = prepare_sample(&s, 50e3).unwrap();
    let e = sample.shear(0.5).unwrap_err();
    // I = v/5·√(ρ/σ) = 2·√(1600/5e4) = 0.3578.
    let DirectShearError::NotQuasiStatic {
        inertial_number, ..
    } = e
    else {
        panic!("{e}")
    };
    assert!((inertial_number - 2.0 * (1600.0f64 / 5e4).sqrt()).abs() < 1e-12);
}

#[test]
fn the_two_halves_carry_the_same_shear_force_so_the_test_is_quasi_static() {
    // Newton on the sample: F_lower − F_upper = d(momentum)/dt + the local-damping
    // drag on the particles the moving half carries. A quasi-static test is one where
    // that is a small part of the shear force; 5 % of the peak is half the 10 %
    // scatter usually quoted for repeated lab direct shear tests, so neither inertia
    // nor the drag can show in a calibration. (τ is read on the fixed half, which the
    // drag does not reach.)
    for r in runs() {
        let n = r.curve.len() as f64;
        let mean_gap = r
            .curve
            .iter()
            .map(|c| c.lower_half_shear_stress_pa - c.upper_half_shear_stress_pa)
            .sum::<f64>()
            / n;
        let rel = mean_gap / r.peak_shear_stress_pa;
        eprintln!(
            "μ = {}, σ = {} kPa: mean (τ_lower − τ_upper)/τ_peak = {rel:+.4}",
            r.particle_friction,
            r.normal_stress_pa / 1e3
        );
        assert!(rel.abs() <= 0.05, "{rel}");
    }
}

#[test]
fn tests_run_at_once_are_the_tests_run_one_by_one() {
    let s = DirectShearSettings {
        particle_count: 120,
        shear_displacement_fraction: 0.02,
        max_shear_displacement_fraction: 0.02,
        records: 20,
        ..DirectShearSettings::default()
    };
    // Two stresses, two frictions, and a stress that is refused.
    let points = [(0.3, 50e3), (0.5, 50e3), (0.3, 100e3), (0.5, -1.0)];
    let mut at_once = DirectShearOracle::new(s);
    let batch = at_once.run_many(&points);
    let mut one_by_one = DirectShearOracle::new(s);
    for (&(mu, sigma), b) in points.iter().zip(&batch) {
        match (one_by_one.run(mu, sigma).cloned(), b) {
            (Ok(mut r), Ok(b)) => {
                // Equal but for the wall times.
                r.seconds = b.seconds;
                r.consolidation.seconds = b.consolidation.seconds;
                assert_eq!(&r, b, "μ = {mu}, σ = {sigma}");
            }
            (Err(e), Err(f)) => assert_eq!(&e, f),
            (r, b) => panic!("μ = {mu}, σ = {sigma}: {r:?} one by one, {b:?} at once"),
        }
    }
    assert!(matches!(batch[3], Err(DirectShearError::Invalid { .. })));
    assert_eq!(at_once.runs().len(), 3);
    assert_eq!(one_by_one.runs().len(), 3);
}

/// The magnitude −σˢ of the suction stress at θ of Table 1's reading B (θr 0.008,
/// θs 0.4, α 1.76 /m, m 0.22, n = 1/(1 − m)), Pa: Lu & Likos's closed form for a van
/// Genuchten soil, −σˢ = (γ_w Se/α)(Se^{−1/m} − 1)^{1/n}.
fn suction_stress_reading_b_pa(theta: f64) -> f64 {
    let (m, alpha) = (0.22f64, 1.76);
    let n = 1.0 / (1.0 - m);
    let se: f64 = (theta - 0.008) / (0.4 - 0.008);
    9800.0 * se / alpha * (se.powf(-1.0 / m) - 1.0).powf(1.0 / n)
}

#[test]
fn at_three_water_contents_the_strength_follows_the_dry_envelope_at_the_effective_stress() {
    use rayon::prelude::*;
    // Lu & Likos (2006): τ = c′ + (σₙ − σˢ)·tan φ′, with c′ and φ′ the dry envelope's
    // (50/100/200 kPa) and −σˢ the suction stress of the sample's water content; the
    // apparent cohesion τ − (c′ + σₙ tan φ′) is then −σˢ·tan φ′. At σₙ = 50 kPa the
    // three water contents put the skeleton at 59–123 kPa, inside the dry envelope's
    // range.
    let dry = envelope_of(&at(MU_HIGH)).unwrap();
    let tan_phi = dry.phi_deg.to_radians().tan();
    let sigma_n = STRESSES_PA[0];
    let thetas = [0.15, 0.20, 0.30];
    let suction: Vec<f64> = thetas
        .iter()
        .map(|&t| suction_stress_reading_b_pa(t))
        .collect();
    let tau: Vec<f64> = suction
        .par_iter()
        .map(|&suction_stress_pa| {
            let mut oracle = DirectShearOracle::new(DirectShearSettings {
                suction_stress_pa,
                ..small()
            });
            oracle.run(MU_HIGH, sigma_n).unwrap().peak_shear_stress_pa
        })
        .collect();
    for ((&theta, &s), &t) in thetas.iter().zip(&suction).zip(&tau) {
        let predicted = dry.c_pa + (sigma_n + s) * tan_phi;
        let apparent = t - (dry.c_pa + sigma_n * tan_phi);
        eprintln!(
            "θ = {theta}: −σˢ = {:.2} kPa, τ = {:.3} kPa against c′ + (σₙ − σˢ) tan φ′ = {:.3} \
             kPa ({:+.1} %); apparent cohesion {:.3} kPa against −σˢ tan φ′ = {:.3} kPa \
             ({:+.1} %)",
            s / 1e3,
            t / 1e3,
            predicted / 1e3,
            100.0 * (t - predicted) / predicted,
            apparent / 1e3,
            s * tan_phi / 1e3,
            100.0 * (apparent - s * tan_phi) / (s * tan_phi)
        );
        assert!(
            ((t - predicted) / predicted).abs() < 0.10,
            "θ = {theta}: τ {t} Pa against {predicted} Pa"
        );
    }
    // Drier is stronger: the apparent cohesion rises with the suction.
    assert!(tau[0] > tau[1] && tau[1] > tau[2], "{tau:?}");
}

#[test]
fn a_wet_sample_shears_as_the_dry_one_at_its_effective_stress() {
    use rayon::prelude::*;
    // θ = 0.20 of Table 1's reading B (θr 0.008, θs 0.4, α 1.76 /m, m 0.22,
    // n = 1/(1 − m)), Lu & Likos's closed form for a van Genuchten soil:
    // −σˢ = (γ_w Se/α)(Se^{−1/m} − 1)^{1/n}, about 33 kPa.
    let suction = suction_stress_reading_b_pa(0.20);
    let sigma_n = STRESSES_PA[0];
    let runs: Vec<DirectShearResult> = [(suction, sigma_n), (0.0, sigma_n + suction)]
        .par_iter()
        .map(|&(suction_stress_pa, sn)| {
            let mut oracle = DirectShearOracle::new(DirectShearSettings {
                suction_stress_pa,
                ..small()
            });
            oracle.run(MU_HIGH, sn).unwrap().clone()
        })
        .collect();
    let (wet, dry) = (&runs[0], &runs[1]);
    eprintln!(
        "−σˢ = {:.2} kPa: wet τ = {:.3} kPa at σₙ = {:.1} kPa, dry τ = {:.3} kPa at {:.2} kPa",
        suction / 1e3,
        wet.peak_shear_stress_pa / 1e3,
        wet.normal_stress_pa / 1e3,
        dry.peak_shear_stress_pa / 1e3,
        dry.normal_stress_pa / 1e3
    );
    assert!(suction > 25e3 && suction < 40e3, "{suction}");
    // The same skeleton: the same strength, to the bit.
    assert_eq!(wet.peak_shear_stress_pa, dry.peak_shear_stress_pa);
    assert_eq!(
        wet.consolidation.solid_fraction,
        dry.consolidation.solid_fraction
    );
    // Reported as the total stress σₙ, the servo's error relative to the skeleton's.
    assert_eq!(wet.normal_stress_pa, sigma_n);
    assert!((wet.consolidation.stress_pa - (dry.consolidation.stress_pa - suction)).abs() < 1e-6);
    for (w, d) in wet.curve.iter().zip(&dry.curve) {
        assert!((w.normal_stress_pa - (d.normal_stress_pa - suction)).abs() < 1e-6);
        assert_eq!(w.shear_stress_pa, d.shear_stress_pa);
    }
    assert!((wet.normal_stress_error_max_rel - dry.normal_stress_error_max_rel).abs() < 1e-12);
}

#[test]
fn a_negative_suction_stress_is_refused_naming_the_field() {
    let e = DirectShearSettings {
        suction_stress_pa: -1.0,
        ..small()
    }
    .validate()
    .unwrap_err();
    assert!(e.to_string().contains("suction_stress_pa"), "{e}");
}
