//! Strength reduction against the sliding condition of a block on a plane.
//!
//! A layer of spheres with rotation locked rests on a plane of angle β (gravity
//! tilted, the floor flat: the same thing). The spheres are apart, so each is a block
//! held by its wall contact alone, with μ = min(μ_sphere, μ_wall) = μ_wall. Divided by
//! F, it slides iff μ_wall/F < tan β: the analytic factor of safety is
//!
//! ```text
//! F_c = μ_wall / tan β
//! ```
//!
//! **Tolerance, derived, not tuned.** A trial below F_c cannot fail (nothing slips), so
//! the smallest failing factor found is above F_c. A trial above F_c is judged to hold
//! while its unbalanced-force ratio is below the target r_t: at the sliding limit the
//! contact force of a sphere of weight W is W·cos β·√(1 + (μ/F)²) ≤ W and its
//! unbalanced force W·(sin β − (μ/F) cos β) = W·sin β·(1 − F_c/F), so a holding F
//! satisfies F ≤ F_c / (1 − r_t/sin β). Bisection stops at a bracket of width `tol`;
//! so |FS − F_c| ≤ tol/2 + F_c·r_t/(sin β − r_t).

use crate::common::*;
use dem_core::{
    factor_of_safety, factor_of_safety_near, Bracket, DVec3, Fixity, IntegrationParameters,
    StrengthReductionSettings, TrialVerdict, World,
};

const G: f64 = 9.81;

/// An `n`×`n` layer of spheres of radius about `r` at `spacing`, rotation locked, on a
/// floor of friction `mu_wall` under gravity tilted by `beta_deg`, relaxed to a ratio
/// of `ratio`.
fn layer(n: usize, spacing: f64, jitter: f64, beta_deg: f64, mu_wall: f64, ratio: f64) -> World {
    let b = beta_deg.to_radians();
    let params = IntegrationParameters {
        gravity_m_per_s2: DVec3::new(G * b.sin(), 0.0, -G * b.cos()),
        ..IntegrationParameters::default() // local damping 0.7
    };
    let mut w = World::new(dem_core::ContactModel::linear(K, K), params).unwrap();
    let half = 0.5 * spacing * n as f64 + 5.0;
    w.add_wall(floor(half, material(mu_wall, 0.0))).unwrap();
    let mut k = 7u32;
    for iy in 0..n {
        for ix in 0..n {
            k = k.wrapping_mul(1664525).wrapping_add(1013904223);
            let u = (k >> 8) as f64 / (1u32 << 24) as f64 - 0.5;
            let r = 0.1 * (1.0 + jitter * u);
            let x = DVec3::new(
                spacing * (ix as f64 - 0.5 * n as f64),
                spacing * (iy as f64 - 0.5 * n as f64),
                r,
            );
            let i = w.add_particle(sphere(x, r, 1.0)).unwrap();
            let m = w.particles().masses()[i];
            // Start at the static overlap so the normal spring does not ring.
            w.set_position(i, x - DVec3::Z * (m * G * b.cos() / K))
                .unwrap();
            w.set_fixity(i, Fixity::NO_ROTATION).unwrap();
        }
    }
    let dt = w.recommended_time_step();
    w.set_time_step(dt).unwrap();
    let out = w.relax_to_equilibrium(ratio, 50_000, 100).unwrap();
    assert!(out.reached(), "the layer did not settle: {out:?}");
    w
}

/// The search of the incline tests: [1, 3] to `tolerance`.
fn incline_search(tolerance: f64) -> StrengthReductionSettings {
    StrengthReductionSettings {
        f_min: 1.0,
        f_max: 3.0,
        tolerance,
        ..StrengthReductionSettings::default()
    }
}

/// The bound on |FS − F_c| of the module doc: half the tolerance plus the holding
/// factors' reach above F_c on a plane of angle `beta` (rad).
fn fs_bound(s: &StrengthReductionSettings, f_c: f64, beta: f64) -> f64 {
    0.5 * s.tolerance + f_c * s.ratio_target / (beta.sin() - s.ratio_target)
}

#[test]
fn a_layer_on_a_plane_fails_at_mu_wall_over_tan_beta() {
    for (beta_deg, mu_wall) in [(20.0f64, 0.5), (30.0, 0.8)] {
        let w = layer(5, 0.25, 0.4, beta_deg, mu_wall, 1e-6);
        let b = beta_deg.to_radians();
        let f_c = mu_wall / b.tan();
        let s = incline_search(0.005);
        let out = factor_of_safety(&w, None, &s).unwrap();
        assert_eq!(out.bracket, Bracket::Held, "{out:#?}");
        let (hold, fail) = (out.highest_holding.unwrap(), out.lowest_failing.unwrap());
        let r_t = s.ratio_target;
        let upper = f_c / (1.0 - r_t / b.sin());
        assert!(
            fail > f_c,
            "β={beta_deg}: failed at {fail} below F_c = {f_c}"
        );
        assert!(
            hold <= upper,
            "β={beta_deg}: held at {hold}, above F_c/(1 − r_t/sin β) = {upper}"
        );
        assert!(fail - hold <= s.tolerance);
        let fs = out.factor_of_safety.unwrap();
        let bound = fs_bound(&s, f_c, b);
        eprintln!(
            "β = {beta_deg}°, μ_wall = {mu_wall}: FS = {fs:.5} (bracket {hold:.5}..{fail:.5}), \
             F_c = {f_c:.5}, bound ±{bound:.5}, {} trials",
            out.trials.len()
        );
        assert!(
            (fs - f_c).abs() <= bound,
            "β={beta_deg}: FS {fs} vs {f_c} ± {bound}"
        );
        assert!(out.trials.len() <= s.max_trials());
        // Every failing trial is above F_c and every holding one below the bound.
        for t in &out.trials {
            if t.verdict.failed() {
                assert!(t.factor > f_c, "{t:?}");
            } else {
                assert!(t.factor <= upper, "{t:?}");
                assert!(t.max_displacement_m < out.displacement_threshold_m, "{t:?}");
            }
        }
    }
}

#[test]
fn the_bracket_that_does_not_hold_fs_is_flagged() {
    // F_c = 0.5 / tan 20° = 1.374.
    let w = layer(3, 0.25, 0.0, 20.0, 0.5, 1e-6);
    let base = StrengthReductionSettings::default();
    let low = factor_of_safety(
        &w,
        None,
        &StrengthReductionSettings {
            f_min: 1.0,
            f_max: 1.2,
            ..base
        },
    )
    .unwrap();
    assert_eq!(low.bracket, Bracket::HoldsAtHighest);
    assert_eq!(low.factor_of_safety, None);
    assert_eq!(low.trials.len(), 2);
    let high = factor_of_safety(
        &w,
        None,
        &StrengthReductionSettings {
            f_min: 1.5,
            f_max: 3.0,
            ..base
        },
    )
    .unwrap();
    assert_eq!(high.bracket, Bracket::FailsAtLowest);
    assert_eq!(high.factor_of_safety, None);
    assert_eq!(high.trials.len(), 1);
    assert!(high.trials[0].verdict.failed());
    // The world given is not changed by the search.
    assert_eq!(w.strength_factor(), 1.0);
}

#[test]
fn the_failure_criteria_each_fire() {
    // F = 1.6 on a 20° plane with μ_wall 0.5: a net force of W(sin β − μ/F cos β)
    // accelerates every sphere from rest, so its kinetic energy grows each window, and
    // after the 10 windows of 200 steps (0.52 s) it has moved
    // ½·(1 − α)·g(sin β − μ/F cos β)·t² = 0.019 m, below the 0.05 m threshold.
    let w = layer(3, 0.25, 0.0, 20.0, 0.5, 1e-6);
    let s = StrengthReductionSettings {
        f_min: 1.6,
        f_max: 4.0,
        ..StrengthReductionSettings::default()
    };
    let out = factor_of_safety(&w, None, &s).unwrap();
    assert_eq!(out.trials[0].verdict, TrialVerdict::KineticEnergyGrowing);
    assert!(out.trials[0].kinetic_last_j > out.trials[0].kinetic_first_j);
    // Without the energy test (a window count above the budget), the displacement test
    // stops it: a = (1 − α)·g(sin β − μ/F cos β) moves 0.05 m in well under the budget.
    let s = StrengthReductionSettings {
        ke_growth_windows: 1_000_000,
        max_steps_per_trial: 200_000,
        ..s
    };
    let out = factor_of_safety(&w, None, &s).unwrap();
    assert_eq!(out.trials[0].verdict, TrialVerdict::Displaced);
    assert!(out.trials[0].max_displacement_m > out.displacement_threshold_m);
    // With neither, the budget ends it without equilibrium.
    let s = StrengthReductionSettings {
        max_steps_per_trial: 400,
        displacement_threshold_fraction_of_mean_radius: 1e6,
        ..s
    };
    let out = factor_of_safety(&w, None, &s).unwrap();
    assert_eq!(out.trials[0].verdict, TrialVerdict::NoEquilibrium);
    assert_eq!(out.trials[0].steps, 400);
}

#[test]
fn a_state_out_of_equilibrium_is_refused() {
    let mut w = layer(3, 0.25, 0.0, 20.0, 0.5, 1e-6);
    w.set_strength_factor(3.0).unwrap();
    w.run(50).unwrap();
    w.set_strength_factor(1.0).unwrap();
    let e = factor_of_safety(&w, None, &StrengthReductionSettings::default()).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("the saved state is not in equilibrium"),
        "{e}"
    );
    let e = factor_of_safety(&w, Some(&[99]), &StrengthReductionSettings::default());
    assert!(e.is_err());
}

#[test]
fn the_same_state_gives_the_same_fs_on_one_and_two_threads() {
    // 48 × 48 = 2304 spheres: two chunks of the force loop (one per 1024 particles),
    // with radii jittered ±5 % at a spacing of 2r so that neighbours touch. The
    // sliding condition μ/F = tan β puts FS near 1.37, inside [1, 1.5]; a tolerance of
    // the bracket's width keeps the search to its two ends, one trial that holds and
    // one that fails, each compared across thread counts.
    let w = layer(48, 0.2, 0.1, 20.0, 0.5, 3e-4);
    assert!(w.contact_count() > 100, "{}", w.contact_count());
    let s = StrengthReductionSettings {
        f_min: 1.0,
        f_max: 1.5,
        tolerance: 0.5,
        ..StrengthReductionSettings::default()
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| factor_of_safety(&w, None, &s)).unwrap()
    };
    let a = run(1);
    let b = run(2);
    assert_eq!(a.bracket, Bracket::Held);
    assert_eq!(a.trials.len(), 2, "{:?}", a.trials);
    assert_eq!(a, b);
}

#[test]
fn a_guess_narrows_the_search_and_a_wrong_one_still_finds_fs() {
    // F_c = 0.5 / tan 20° = 1.3737. The bound is the first test's.
    let (beta_deg, mu_wall) = (20.0f64, 0.5);
    let w = layer(3, 0.25, 0.0, beta_deg, mu_wall, 1e-6);
    let b = beta_deg.to_radians();
    let f_c = mu_wall / b.tan();
    let s = incline_search(0.005);
    let bound = fs_bound(&s, f_c, b);
    let cold = factor_of_safety(&w, None, &s).unwrap();
    for guess in [f_c + 0.004, f_c + 0.5, f_c - 0.2, 0.5, 2.99] {
        let out = factor_of_safety_near(&w, None, &s, Some(guess)).unwrap();
        let fs = out.factor_of_safety.unwrap();
        eprintln!(
            "guess {guess:.4}: FS = {fs:.5} in {} trials (cold: {} trials), F_c = {f_c:.5}",
            out.trials.len(),
            cold.trials.len()
        );
        assert!(
            (fs - f_c).abs() <= bound,
            "guess {guess}: FS {fs} vs {f_c} ± {bound}"
        );
        assert!(out.trials.len() <= s.max_trials_near(), "{:?}", out.trials);
        if (guess - f_c).abs() < 2.0 * s.tolerance {
            // f_min, both ends of [g − w, g + w], and the halvings of its width 4·tol.
            assert_eq!(out.trials.len(), 3 + 2, "{:?}", out.trials);
            assert!(out.trials.len() < cold.trials.len());
        }
    }
    // A guess outside (f_min, f_max) is no guess.
    let out = factor_of_safety_near(&w, None, &s, Some(f64::NAN)).unwrap();
    assert_eq!(out, cold);
}

#[test]
fn warm_trials_start_from_the_highest_factor_that_held_and_cold_ones_do_not() {
    let (beta_deg, mu_wall) = (20.0f64, 0.5);
    let w = layer(3, 0.25, 0.0, beta_deg, mu_wall, 1e-6);
    let f_c = mu_wall / beta_deg.to_radians().tan();
    let base = incline_search(0.01);
    let warm = factor_of_safety(&w, None, &base).unwrap();
    let mut highest_hold = None::<f64>;
    for t in &warm.trials {
        assert_eq!(t.started_from, highest_hold, "{t:?}");
        if let Some(g) = t.started_from {
            assert!(g < t.factor);
        }
        if !t.verdict.failed() {
            highest_hold = Some(highest_hold.map_or(t.factor, |h| h.max(t.factor)));
        }
    }
    let cold = factor_of_safety(
        &w,
        None,
        &StrengthReductionSettings {
            warm_start: false,
            ..base
        },
    )
    .unwrap();
    assert!(cold.trials.iter().all(|t| t.started_from.is_none()));
    // A block that held does not move, so both searches see the same verdicts.
    for (a, b) in warm.trials.iter().zip(&cold.trials) {
        assert_eq!((a.factor, a.verdict), (b.factor, b.verdict));
    }
    assert!((warm.factor_of_safety.unwrap() - f_c).abs() < 0.02);
}
