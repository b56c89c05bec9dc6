//! Where each time-stepping method fails, and that the implicit one does not.

use hydro::{
    AdvanceReport, BoundaryKind, BoundaryLink, FluxLaw, HydroConfig, HydroError, HydroModel,
    Hyetograph, MassBalance, OwnedNetwork, Scheme, Table1Reading, VanGenuchtenParams,
};

use crate::common::{celia_soil, erfc};

/// Total variation Σ|θ_{k+1} − θ_k| of a column profile.
fn tv(theta: &[f64]) -> f64 {
    theta.windows(2).map(|w| (w[1] - w[0]).abs()).sum()
}

fn step_column(d: f64) -> (HydroModel, f64) {
    let n = 40;
    let net = OwnedNetwork::column(n, 0.01, 1.0);
    let theta0: Vec<f64> = (0..n)
        .map(|k| if k < n / 2 { 0.30 } else { 0.15 })
        .collect();
    let cfg = HydroConfig {
        flux_law: FluxLaw::ConstantDiffusivity { d_m2_per_s: d },
        ..Default::default()
    };
    (
        HydroModel::new(&net, celia_soil(), &theta0, cfg).unwrap(),
        0.15,
    )
}

#[test]
fn a_forced_step_above_the_limit_is_refused_and_leaves_the_state() {
    let net = OwnedNetwork::column(20, 0.05, 1.0);
    let s = celia_soil();
    let theta0: Vec<f64> = (0..20).map(|k| 0.12 + 0.01 * k as f64).collect();
    let mut m = HydroModel::new(&net, s, &theta0, HydroConfig::default()).unwrap();
    let lim = m.step_limit();
    let before = m.theta().to_vec();
    match m.step_explicit(1.5 * lim.stability_s) {
        Err(HydroError::UnstableStep {
            requested_s,
            limit_s,
            node,
        }) => {
            assert_eq!(requested_s, 1.5 * lim.stability_s);
            assert_eq!((limit_s, node), (lim.stability_s, lim.stability_node));
        }
        other => panic!("expected UnstableStep, got {other:?}"),
    }
    assert_eq!(m.theta(), &before[..]);
    assert_eq!(m.time_s(), 0.0);
    let msg = m
        .step_explicit(2.0 * lim.stability_s)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("exceeds the stability limit") && msg.contains("implicit"),
        "{msg}"
    );
    m.step_explicit(0.99 * lim.stability_s).unwrap();
}

#[test]
fn explicit_above_the_limit_oscillates_implicit_at_the_same_step_does_not() {
    let d = 1e-6;
    let (mut unchecked, dth) = step_column(d);
    let limit = unchecked.step_limit().stability_s;
    // Column with walls counted: V/Σc = a²/(2D) = 50 s.
    assert!((limit - 50.0).abs() < 1e-9, "limit {limit}");
    let dt = 1.5 * limit;
    for _ in 0..30 {
        unchecked.step_explicit_unchecked(dt);
    }
    let (mut implicit, _) = step_column(d);
    for _ in 0..30 {
        implicit.step_implicit(dt).unwrap();
    }
    let (mut explicit, _) = step_column(d);
    explicit.advance(30.0 * dt, Scheme::Explicit).unwrap();
    // A monotone step has total variation Δθ; a stable monotone scheme keeps it.
    let (tv_u, tv_i, tv_e) = (
        tv(unchecked.theta()),
        tv(implicit.theta()),
        tv(explicit.theta()),
    );
    println!("TV after 30 steps at 1.5x the limit: unchecked explicit {tv_u:.3}, implicit {tv_i:.6}; auto explicit {tv_e:.6} (initial {dth})");
    assert!(
        tv_u > 10.0 * dth,
        "unchecked explicit should oscillate, TV {tv_u}"
    );
    assert!(tv_i <= dth * (1.0 + 1e-9) && tv_e <= dth * (1.0 + 1e-9));
    // Both stable methods agree with each other and with erfc (time 2250 s: 2√(Dt) = 9.5 a).
    // Backward Euler at D·Δt/a² = 0.75 adds a time error ~ (DΔt/2)·|θ''''|·t ≈ 1e-2·Δθ, so
    // the implicit result is held to 2e-2·Δθ, the explicit one (Δt ≤ 0.8 limit) to 4e-3·Δθ.
    let t = 30.0 * dt;
    let mut worst = (0.0f64, 0.0f64);
    for k in 0..40 {
        let z = (k as f64 + 0.5) * 0.01;
        let exact = 0.15 + 0.5 * 0.15 * erfc((z - 0.2) / (2.0 * (d * t).sqrt()));
        worst.0 = worst.0.max((explicit.theta()[k] - exact).abs());
        worst.1 = worst.1.max((implicit.theta()[k] - exact).abs());
    }
    println!(
        "vs erfc: explicit {:.2e}, implicit {:.2e}",
        worst.0, worst.1
    );
    assert!(worst.0 < 4e-3 * dth && worst.1 < 2e-2 * dth, "{worst:?}");
}

fn near_saturated_column(rain_per_ks: f64, drained: bool, deficit: f64) -> HydroModel {
    // Reading A (sand-like, n = 4.53): near saturation D(θ) is huge. A nearly saturated 1 m
    // column with 5 cm nodes under rain.
    let s = VanGenuchtenParams::table1(Table1Reading::A)
        .build()
        .unwrap();
    let n = 20;
    let net = OwnedNetwork::column(n, 0.05, 1.0);
    let theta0: Vec<f64> = (0..n)
        .map(|k| s.theta_s() - deficit * (1.0 + 0.1 * k as f64))
        .collect();
    let mut cfg = HydroConfig::default();
    cfg.explicit.max_substeps = 1000;
    let mut m = HydroModel::new(&net, s, &theta0, cfg).unwrap();
    m.set_rain(
        &[(n - 1, 1.0)],
        Hyetograph::constant(rain_per_ks * s.ks_m_per_s()).unwrap(),
    )
    .unwrap();
    if drained {
        m.add_boundary(BoundaryLink {
            node: 0,
            kind: BoundaryKind::FreeDrainage,
            area_m2: 1.0,
            distance_m: 0.025,
            face_height_m: 0.0,
        })
        .unwrap();
    }
    m
}

fn run_implicit(
    rain_per_ks: f64,
    drained: bool,
    deficit: f64,
    max_dt: f64,
    hours: f64,
) -> (Vec<f64>, AdvanceReport, MassBalance) {
    let mut m = near_saturated_column(rain_per_ks, drained, deficit);
    m.config_mut().implicit.max_dt_s = max_dt;
    m.config_mut().implicit.initial_dt_s = max_dt;
    let rep = m.advance(hours * 3600.0, Scheme::Implicit).unwrap();
    let mb = m.mass_balance();
    assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
    for (i, &t) in m.theta().iter().enumerate() {
        assert!(t >= m.soil(i).theta_r() && t <= m.soil(i).theta_s());
    }
    (m.theta().to_vec(), rep, mb)
}

#[test]
fn near_saturation_explicit_runs_out_of_steps_implicit_takes_large_steps() {
    // Rain at Ks through a nearly saturated, freely draining column: it saturates.
    let mut ex = near_saturated_column(1.0, true, 1e-4);
    let explicit_limit = ex.step_limit().stability_s;
    match ex.advance(3600.0, Scheme::Explicit) {
        Err(HydroError::TooManySubsteps { limit_s, .. }) => println!(
            "explicit near saturation: limit {limit_s:.3e} s, 1000 steps do not cover an hour"
        ),
        other => panic!("expected TooManySubsteps, got {other:?}"),
    }
    let (coarse, rep, mb) = run_implicit(1.0, true, 1e-4, 600.0, 6.0);
    println!(
        "implicit 600 s: {} steps, {} iterations, {} rejected, largest {:.0} s; {mb}",
        rep.steps, rep.iterations, rep.rejected_steps, rep.max_dt_s
    );
    assert!(
        rep.max_dt_s > 100.0 * explicit_limit,
        "did not take large steps: {rep:?} (explicit limit {explicit_limit})"
    );
    // Backward Euler is first order in Δt: against 6 s steps, 60 s steps must be markedly
    // closer than 600 s steps (a factor 2 where first order predicts ~10).
    let (mid, ..) = run_implicit(1.0, true, 1e-4, 60.0, 6.0);
    let (fine, ..) = run_implicit(1.0, true, 1e-4, 6.0, 6.0);
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let (e_coarse, e_mid) = (diff(&coarse, &fine), diff(&mid, &fine));
    println!("implicit vs 6 s steps: 600 s {e_coarse:.3e}, 60 s {e_mid:.3e}");
    assert!(e_mid < 0.5 * e_coarse || e_coarse < 1e-9);
}

#[test]
fn a_saturating_column_takes_large_implicit_steps_too() {
    // Rain at 4 Ks on an impermeable column 0.02-0.04 below θs: the column fills from the
    // bottom, saturates and overflows. The active set (saturated nodes that want more water
    // held at θs in the linear solve) keeps the Picard iteration converging, so the steps
    // stay large, while the explicit stable step collapses as nodes approach θs.
    let (theta, rep, mb) = run_implicit(4.0, false, 0.02, 600.0, 6.0);
    println!(
        "saturating column, implicit: {} steps, {} iterations, {} rejected, largest {:.0} s; {mb}",
        rep.steps, rep.iterations, rep.rejected_steps, rep.max_dt_s
    );
    assert!(mb.runoff_m3 > 0.0);
    let s = VanGenuchtenParams::table1(Table1Reading::A)
        .build()
        .unwrap();
    assert!(
        theta.iter().all(|&t| t > s.theta_s() - 1e-6),
        "not saturated: {theta:?}"
    );
    // 6 h in fewer than 200 steps (600 s steps would be 36).
    assert!(rep.steps < 200, "{rep:?}");
}

/// A 0.4 m column of the Table 1 soil made fine-textured (n = 1.1) from θ = 0.2 under
/// rain ten times its Ks, draining freely, at `spacing_m`, run to `until_s`.
fn fine_column(spacing_m: f64, until_s: f64) -> hydro::column::ColumnOutput {
    fine_column_with(spacing_m, until_s, "")
}

/// [`fine_column`] with `extra` appended to the soil's fields.
fn fine_column_with(spacing_m: f64, until_s: f64, extra: &str) -> hydro::column::ColumnOutput {
    try_fine_column(spacing_m, until_s, extra).unwrap()
}

fn try_fine_column(
    spacing_m: f64,
    until_s: f64,
    extra: &str,
) -> Result<hydro::column::ColumnOutput, hydro::HydroError> {
    let text = format!(
        "(soil: (theta_r: 0.008, theta_s: 0.4, alpha_per_m: 1.76, n: 1.1, m: None, \
         ks_m_per_s: 2.46e-6{extra}), length_m: 0.4, spacing_m: {spacing_m}, \
         initial: Theta(0.2), top: Flux([(0.0, 2.46e-5)]), bottom: FreeDrainage, \
         output_times_s: [{until_s}])"
    );
    hydro::column::ColumnConfig::parse(&text, "fine.ron")
        .unwrap()
        .run()
}

#[test]
fn the_implicit_scheme_converges_through_the_onset_of_ponding_on_a_fine_soil() {
    // At 2 cm ponding starts at about 330 s, where the wetting front sits between the
    // top node (almost saturated) and the one below it (h ≈ −0.9 m). There the
    // frozen-conductivity Picard iteration overshoots at full step and converges at half
    // of it; a relaxation that went back to the full step after every decrease cycled
    // between the two until the step could not be halved any more (it stopped at
    // t = 323 s).
    let out = fine_column(0.02, 400.0);
    let mb = out.mass_balance;
    let ponding = out.first_runoff_s.expect("the rain ponds");
    assert!(ponding > 300.0 && ponding < 400.0, "{ponding}");
    assert!(mb.runoff_m3 > 0.0);
    assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
}

#[test]
fn the_implicit_scheme_converges_on_the_fine_soil_at_the_finer_spacing() {
    // At 1 cm ponding starts at about 184 s, where the node below the saturating top
    // one sits at Se ≈ 0.95 and the frozen-conductivity iteration overshoots back and
    // forth (increments alternating with a factor ≈ −0.94). With a relaxation capped at
    // the smallest fraction that had once helped (1/8) it converged by 7/8 per
    // iteration, too slowly for the 40 allowed, and the run stopped at t = 184.03 s with
    // the minimum step; Aitken's factor (≈ ½ here) converges it.
    let out = fine_column(0.01, 600.0);
    let mb = out.mass_balance;
    let ponding = out.first_runoff_s.expect("the rain ponds");
    assert!(ponding > 150.0 && ponding < 250.0, "{ponding}");
    assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
}

#[test]
fn with_an_air_entry_head_the_fine_soil_converges_with_the_grid_and_runs_for_days() {
    // The plain Mualem K of n = 1.1 has an infinite slope at saturation (0.42 Ks a
    // millionth of Se below it), so the top node's thickness decides when it saturates:
    // the infiltrated depth at 1 h was 13.3 mm at 1 cm and 10.8 mm at 0.5 cm, and the
    // 0.25 cm column did not converge. With HYDRUS's air-entry head of −2 cm (Vogel et
    // al. 2001) the infiltrated depth I = rain − runoff − drainage converges as the grid
    // is halved from 2 cm to 0.25 cm, at first order (the rain enters the top node over
    // its whole thickness): each halving halves the change, so the finest grid is a
    // reference for the coarser ones, the Richardson limit 2·I(h/2) − I(h) as well.
    let infiltrated: Vec<f64> = [0.02, 0.01, 0.005, 0.0025]
        .iter()
        .map(|&dz| {
            let out = fine_column_with(dz, 3600.0, ", air_entry_m: Some(-0.02)");
            let mb = out.mass_balance;
            assert!(mb.relative_residual().abs() < 1e-12, "{dz}: {mb}");
            mb.rain_in_m3 - mb.runoff_m3 - mb.boundary_out_m3
        })
        .collect();
    let d: Vec<f64> = infiltrated.windows(2).map(|w| w[0] - w[1]).collect();
    for k in 0..2 {
        let order = (d[k] / d[k + 1]).log2();
        assert!(
            (0.8..=1.2).contains(&order),
            "observed order {order} between spacings {k} and {}: I = {infiltrated:?} m",
            k + 1
        );
    }
    let limit = 2.0 * infiltrated[3] - infiltrated[2];
    let err_1cm = (infiltrated[1] - limit) / limit;
    assert!(
        err_1cm.abs() < 0.15,
        "1 cm: {err_1cm} against the limit {limit} m"
    );
    // Three days of the same rain at 1 cm: the steps grow once the column is wet through.
    let days = fine_column_with(0.01, 259200.0, ", air_entry_m: Some(-0.02)");
    assert!(days.mass_balance.relative_residual().abs() < 1e-12);
    assert!(days.steps < 5000, "{} steps for 3 days", days.steps);
}

#[test]
fn a_solve_that_cannot_converge_names_the_time_the_node_and_the_remedy() {
    // The plain n = 1.1 soil at 0.25 cm: its K is steeper at saturation than the
    // iteration can follow in the minimum step (it stops at t ≈ 61 s under the top).
    let e = try_fine_column(0.0025, 120.0, "").unwrap_err().to_string();
    assert!(
        e.starts_with("implicit solve did not converge at t = "),
        "{e}"
    );
    assert!(e.contains(", at node ") && e.contains("with θ = "), "{e}");
    assert!(e.contains("air_entry_m: Some(-0.02)"), "{e}");
}

/// A soil on which the implicit solve crawls stops at its step budget with the budget,
/// the time reached and the remedy, and leaves a whole state at that time.
#[test]
fn an_implicit_advance_past_its_step_budget_says_how_far_it_got() {
    let mut m = near_saturated_column(1.0, true, 1e-4);
    m.config_mut().implicit.max_steps = 5;
    m.config_mut().implicit.initial_dt_s = 1.0;
    m.config_mut().implicit.max_dt_s = 1.0;
    let e = m.advance(600.0, Scheme::Implicit).unwrap_err();
    let HydroError::ImplicitTooManySteps {
        max_steps, time_s, ..
    } = e
    else {
        panic!("{e}");
    };
    assert_eq!(max_steps, 5);
    // Five accepted steps of 1 s (none is rejected on this soil at 1 s).
    assert_eq!(time_s, 5.0);
    assert_eq!(m.time_s(), 5.0);
    let msg = e.to_string();
    assert!(
        msg.starts_with(
            "implicit solve took 5 steps within one interval of 600 s and reached only t = 5 s"
        ),
        "{msg}"
    );
    assert!(msg.contains("give n ≥ 1.05, or an air-entry head"), "{msg}");
    assert!(m.mass_balance().relative_residual().abs() < 1e-12);
    let mut bad = HydroConfig::default();
    bad.implicit.max_steps = 0;
    let net = OwnedNetwork::column(4, 0.05, 1.0);
    let s = VanGenuchtenParams::table1(Table1Reading::A)
        .build()
        .unwrap();
    let e = HydroModel::new(&net, s, &[0.2; 4], bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("implicit.max_steps"), "{e}");
}

/// A stop flag set from outside ends an advance between two steps, with the time reached
/// and the state whole there, in both schemes; cleared, the advance goes on.
#[test]
fn a_stop_flag_ends_an_advance_between_two_steps() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    for scheme in [Scheme::Implicit, Scheme::Explicit] {
        let mut m = near_saturated_column(0.5, true, 1e-2);
        let flag = Arc::new(AtomicBool::new(true));
        m.set_stop_flag(Some(flag.clone()));
        let before = m.theta().to_vec();
        let e = m.advance(600.0, scheme).unwrap_err();
        assert!(
            matches!(e, HydroError::Stopped { time_s } if time_s == 0.0),
            "{scheme:?}: {e}"
        );
        assert_eq!(e.to_string(), "stopped at t = 0 s (the stop flag was set)");
        assert_eq!(m.theta(), &before[..]);
        flag.store(false, Ordering::Relaxed);
        m.advance(600.0, scheme).unwrap();
        assert!((m.time_s() - 600.0).abs() < 1e-9, "{}", m.time_s());
    }
}
