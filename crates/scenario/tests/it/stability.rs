//! The factor of safety: strength reduction under eq. 10 against the sliding condition,
//! and the stability block of a scenario end to end.

use crate::fixture;
use dem_core::{
    factor_of_safety, Bracket, ContactModel, DVec3, Fixity, IntegrationParameters, ParticleSpec,
    StrengthReductionSettings, TriMeshWall, WallMaterial, World,
};
use scenario::{load, parse_str, run, NoFrames};

const G: f64 = 9.81;
const K: f64 = 1e6;

/// A 4 × 4 layer of spheres apart, rotation locked, friction `mu`, on a floor of
/// friction 2 (so the contact's μ = min(μ, 2) = μ) under gravity tilted by β, relaxed.
/// Each sphere is a block held by its wall contact: it slides iff μ/F < tan β.
fn layer(mu: f64, beta: f64) -> World {
    let params = IntegrationParameters {
        gravity_m_per_s2: DVec3::new(G * beta.sin(), 0.0, -G * beta.cos()),
        ..IntegrationParameters::default()
    };
    let mut w = World::new(ContactModel::linear(K, K), params).unwrap();
    let mat = WallMaterial {
        kn_n_per_m: K,
        ks_n_per_m: K,
        friction: 2.0,
        normal_damping_ratio: 0.0,
    };
    w.add_wall(
        TriMeshWall::quad(
            "floor",
            DVec3::new(-10.0, -10.0, 0.0),
            DVec3::X * 20.0,
            DVec3::Y * 20.0,
            mat,
        )
        .unwrap(),
    )
    .unwrap();
    for iy in 0..4 {
        for ix in 0..4 {
            let r = 0.1;
            let i = w
                .add_particle(ParticleSpec {
                    position_m: DVec3::new(0.3 * ix as f64, 0.3 * iy as f64, r),
                    radius_m: r,
                    density_kg_per_m3: 1600.0,
                    friction: mu,
                })
                .unwrap();
            let m = w.particles().masses()[i];
            let x = w.particles().positions()[i];
            w.set_position(i, x - DVec3::Z * (m * G * beta.cos() / K))
                .unwrap();
            w.set_fixity(i, Fixity::NO_ROTATION).unwrap();
        }
    }
    let dt = w.recommended_time_step();
    w.set_time_step(dt).unwrap();
    assert!(w.relax_to_equilibrium(1e-6, 50_000, 100).unwrap().reached());
    w
}

#[test]
fn fs_rises_with_water_below_22_5_percent_and_falls_above_under_eq10() {
    let law = soil_calib::FrictionLawSpec::Gu2022Eq10.validate().unwrap();
    let beta = 25f64.to_radians();
    let s = StrengthReductionSettings {
        f_min: 1.0,
        f_max: 2.0,
        tolerance: 0.005,
        ..StrengthReductionSettings::default()
    };
    // The resolution of the search on a block (dem-core `strength_reduction.rs`):
    // |FS − μ/tan β| ≤ tol/2 + F_c·r_t/(sin β − r_t).
    let fs_at = |w_pct: f64| {
        let mu = law.mu_recorded(w_pct / 100.0, &mut soil_calib::ClampRecord::default());
        let out = factor_of_safety(&layer(mu, beta), None, &s).unwrap();
        assert_eq!(out.bracket, Bracket::Held, "w = {w_pct} %");
        let fs = out.factor_of_safety.unwrap();
        let f_c = mu / beta.tan();
        let bound = 0.5 * s.tolerance + f_c * s.ratio_target / (beta.sin() - s.ratio_target);
        assert!(
            (fs - f_c).abs() <= bound,
            "w = {w_pct} %: FS {fs} vs μ/tan β = {f_c} ± {bound}"
        );
        fs
    };
    // Eq. 10: μ = 0.5456, 0.5856, 0.6056 at w = 10, 15, 20 %; its peak 0.6081 at 22.5 %;
    // 0.6056, 0.5856, 0.5456 at 25, 30, 35 %. The smallest step of F between two
    // neighbours is 0.02/tan 25° = 0.043, well above the resolution (< 0.009).
    let rising: Vec<f64> = [10.0, 15.0, 20.0].iter().map(|&w| fs_at(w)).collect();
    let falling: Vec<f64> = [25.0, 30.0, 35.0].iter().map(|&w| fs_at(w)).collect();
    assert!(
        rising.windows(2).all(|p| p[1] > p[0]),
        "FS must rise with water below 22.5 %: {rising:?}"
    );
    assert!(
        falling.windows(2).all(|p| p[1] < p[0]),
        "FS must fall with water above 22.5 %: {falling:?}"
    );
}

fn tiny_with(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(fixture("tiny/tiny.ron")).unwrap();
    assert!(text.contains(from), "fixture lacks `{from}`");
    text.replacen(from, to, 1)
}

const STABILITY: &str = "stability: (factor_of_safety: StartAndEnd, \
    strength_reduction: (f_min: 1.0, f_max: 2.0, tolerance: 0.1, max_steps_per_trial: 3000)),\n    \
    outputs:";

#[test]
fn the_tiny_basin_records_fs_at_the_start_and_the_end() {
    let text = tiny_with("outputs:", STABILITY);
    let l = parse_str(&text, "tiny.ron", &fixture("tiny")).unwrap();
    let rec = run(&l, &mut NoFrames, &mut |_| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    let st = rec.stability.as_ref().expect("a stability record");
    assert_eq!(st.schedule, "start_and_end");
    assert_eq!(st.points.len(), 2);
    assert_eq!(st.points[0].time_s, 0.0);
    assert_eq!(st.points[1].time_s, *rec.times_s.last().unwrap());
    for p in &st.points {
        // Every recorded state of the tiny basin is in equilibrium (end_to_end.rs), so
        // each search ran: trials taken, and a FS or a flag that says why there is none.
        assert_ne!(p.bracket, "not_in_equilibrium", "{p:?}");
        assert!(!p.trials.is_empty());
        assert_eq!(p.factor_of_safety.is_some(), p.bracket == "held", "{p:?}");
        assert_eq!(p.note.is_none(), p.bracket == "held", "{p:?}");
        assert!(p.infinite_slope_min.is_some_and(f64::is_finite), "{p:?}");
    }
    assert_eq!(st.maps.len(), 2);
    assert!(st.maps[1].fs.iter().any(Option::is_some));
    // Without the block, no record.
    let plain = load(&fixture("tiny/tiny.ron")).unwrap();
    assert_eq!(plain.scenario.stability, Default::default());
}

#[test]
fn bad_stability_settings_name_their_field() {
    let cases = [
        (
            "stability: (strength_reduction: (f_min: 2.0, f_max: 1.5)),\n    outputs:",
            "`stability.strength_reduction.f_max` = 1.5: a finite factor above f_min",
        ),
        (
            "stability: (strength_reduction: (tolerance: 0.0)),\n    outputs:",
            "`stability.strength_reduction.tolerance` = 0: a finite tolerance on F > 0",
        ),
        (
            "stability: (infinite_slope: (cell_m: -1.0)),\n    outputs:",
            "`stability.infinite_slope.cell_m` = -1: must be a finite cell side > 0 m",
        ),
        (
            "stability: (infinite_slope: (phi_deg: Some(95.0))),\n    outputs:",
            "`stability.infinite_slope.phi_deg` = 95",
        ),
    ];
    for (to, expect) in cases {
        let e = parse_str(&tiny_with("outputs:", to), "tiny.ron", &fixture("tiny")).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(expect), "expected `{expect}` in: {msg}");
    }
    let e = parse_str(
        &tiny_with(
            "outputs:",
            "stability: (factor_of_safty: Never),\n    outputs:",
        ),
        "tiny.ron",
        &fixture("tiny"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("factor_of_safty"), "{e}");
}
