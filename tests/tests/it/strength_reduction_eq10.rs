//! dem-core's factor of safety by strength reduction under soil-calib's eq. 10: on a
//! layer of blocks, FS rises with water below the law's peak at 22.5 % and falls above
//! it, each FS within the search's resolution of the sliding condition μ/tan β.

use dem_core::{
    factor_of_safety, Bracket, ContactModel, DVec3, Fixity, IntegrationParameters, ParticleSpec,
    StrengthReductionSettings, TriMeshWall, WallMaterial, World,
};
use soil_calib::FrictionLaw;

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
