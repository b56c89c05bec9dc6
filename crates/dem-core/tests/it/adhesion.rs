//! Adhesion at touching contacts (`contact_adhesion.rs`) against statics.
//!
//! - Two spheres without gravity, each of adhesion A, come to rest at the overlap where
//!   the spring balances the pull: k_n δ = A (linear law).
//! - A sphere of weight W on a floor with adhesion A rests at k_n δ = W + A.
//! - On a plane of angle β the pull presses the sphere on without entering the
//!   Coulomb limit: the elastic normal force is W cos β + A, so strength reduction
//!   finds F_c = μ (W cos β + A) / (W sin β), with the bound of `strength_reduction.rs`
//!   (the contact force at the limit is still W, the unbalanced force
//!   W sin β (1 − F_c/F)).

use crate::common::*;
use dem_core::{
    factor_of_safety, Bracket, DVec3, Fixity, IntegrationParameters, StrengthReductionSettings,
    World,
};

const G: f64 = 9.81;

#[test]
fn two_spheres_close_on_their_pull_until_the_spring_balances_it() {
    let p = IntegrationParameters {
        gravity_m_per_s2: DVec3::ZERO,
        ..IntegrationParameters::default()
    };
    let mut w = World::new(dem_core::ContactModel::linear(K, K), p).unwrap();
    let r = 0.1;
    let a = w.add_particle(sphere(DVec3::ZERO, r, 0.5)).unwrap();
    let b = w
        .add_particle(sphere(DVec3::new(2.0 * r - 1e-6, 0.0, 0.0), r, 0.5))
        .unwrap();
    let (pull_a, pull_b) = (30.0, 50.0);
    w.set_adhesion(a, pull_a).unwrap();
    w.set_adhesion(b, pull_b).unwrap();
    w.set_time_step(w.recommended_time_step()).unwrap();
    // The pair's contact force is zero at rest (spring and pull balance), so the
    // unbalanced-force ratio is not defined: step with local damping instead.
    for _ in 0..20_000 {
        w.step().unwrap();
    }
    let x = w.particles().positions();
    let delta = 2.0 * r - (x[b] - x[a]).length();
    // Equal radii: the pull is the mean of the two adhesions.
    let expected = 0.5 * (pull_a + pull_b) / K;
    assert!(
        (delta - expected).abs() <= 1e-6 * expected,
        "δ = {delta}, expected {expected}"
    );
    // The reported contact force is the spring and the pull together: zero at rest.
    let c = w.contacts().next().unwrap();
    assert!(c.force_on_i_n.length() <= 1e-6 * pull_a, "{c:?}");
}

#[test]
fn a_sphere_with_adhesion_rests_deeper_on_a_floor() {
    let p = IntegrationParameters {
        gravity_m_per_s2: DVec3::new(0.0, 0.0, -G),
        ..IntegrationParameters::default()
    };
    let mut w = World::new(dem_core::ContactModel::linear(K, K), p).unwrap();
    w.add_wall(floor(1.0, material(0.5, 0.0))).unwrap();
    let r = 0.1;
    let i = w
        .add_particle(sphere(DVec3::new(0.0, 0.0, r - 1e-6), r, 0.5))
        .unwrap();
    let weight = w.particles().masses()[i] * G;
    let pull = 2.0 * weight;
    w.set_adhesion(i, pull).unwrap();
    w.set_time_step(w.recommended_time_step()).unwrap();
    let out = w.relax_to_equilibrium(1e-9, 200_000, 100).unwrap();
    assert!(out.reached(), "{out:?}");
    let delta = r - w.particles().positions()[i].z;
    let expected = (weight + pull) / K;
    assert!(
        (delta - expected).abs() <= 1e-6 * expected,
        "δ = {delta}, expected {expected}"
    );
    // The wall reports the contact's whole force: the weight it carries.
    let c = w.wall_contacts().next().unwrap();
    assert!(
        (c.force_on_particle_n.z - weight).abs() <= 1e-6 * weight,
        "{c:?}"
    );
}

/// A 3×3 layer of separated spheres, rotation locked, with adhesion `pull_per_weight`
/// × its weight each, on a floor of friction `mu_wall` under gravity tilted by β.
fn adhesive_layer(beta_deg: f64, mu_wall: f64, pull_per_weight: f64) -> World {
    let b = beta_deg.to_radians();
    let params = IntegrationParameters {
        gravity_m_per_s2: DVec3::new(G * b.sin(), 0.0, -G * b.cos()),
        ..IntegrationParameters::default()
    };
    let mut w = World::new(dem_core::ContactModel::linear(K, K), params).unwrap();
    w.add_wall(floor(6.0, material(mu_wall, 0.0))).unwrap();
    let r = 0.1;
    for iy in 0..3 {
        for ix in 0..3 {
            let x = DVec3::new(0.3 * ix as f64, 0.3 * iy as f64, r);
            let i = w.add_particle(sphere(x, r, 1.0)).unwrap();
            let weight = w.particles().masses()[i] * G;
            let pull = pull_per_weight * weight;
            w.set_adhesion(i, pull).unwrap();
            w.set_position(i, x - DVec3::Z * ((weight * b.cos() + pull) / K))
                .unwrap();
            w.set_fixity(i, Fixity::NO_ROTATION).unwrap();
        }
    }
    w.set_time_step(w.recommended_time_step()).unwrap();
    let out = w.relax_to_equilibrium(1e-6, 50_000, 100).unwrap();
    assert!(out.reached(), "the layer did not settle: {out:?}");
    w
}

#[test]
fn adhesion_adds_mu_times_its_pull_to_the_strength_on_a_plane() {
    let (beta_deg, mu_wall) = (35.0f64, 0.8);
    let b = beta_deg.to_radians();
    for pull_per_weight in [0.0, 0.5, 1.5] {
        let w = adhesive_layer(beta_deg, mu_wall, pull_per_weight);
        let f_c = mu_wall * (b.cos() + pull_per_weight) / b.sin();
        let s = StrengthReductionSettings {
            f_min: 1.0,
            f_max: 5.0,
            tolerance: 0.005,
            ..StrengthReductionSettings::default()
        };
        let out = factor_of_safety(&w, None, &s).unwrap();
        assert_eq!(out.bracket, Bracket::Held, "{out:#?}");
        let fs = out.factor_of_safety.unwrap();
        let r_t = s.ratio_target;
        let bound = 0.5 * s.tolerance + f_c * r_t / (b.sin() - r_t);
        eprintln!("A/W = {pull_per_weight}: FS = {fs:.5}, F_c = {f_c:.5} ± {bound:.5}");
        assert!(
            (fs - f_c).abs() <= bound,
            "A/W = {pull_per_weight}: FS {fs} vs {f_c} ± {bound}"
        );
    }
}

/// A stack of two spheres on a floor: wᵢ = 3 Vᵢ / Σ L_ic with the levers to the
/// contact points, and Σ_c F_a l_c = 3 σ Σ Vᵢ for adhesions σ wᵢ (Love–Weber).
#[test]
fn adhesion_areas_make_the_contacts_carry_the_mean_stress() {
    let p = IntegrationParameters {
        gravity_m_per_s2: DVec3::ZERO,
        ..IntegrationParameters::default()
    };
    let mut w = World::new(dem_core::ContactModel::linear(K, K), p).unwrap();
    w.add_wall(floor(1.0, material(0.5, 0.0))).unwrap();
    let (r, d_wall, d_pair) = (0.1, 2e-3, 4e-3);
    let a = w
        .add_particle(sphere(DVec3::new(0.0, 0.0, r - d_wall), r, 0.5))
        .unwrap();
    let b = w
        .add_particle(sphere(
            DVec3::new(0.0, 0.0, r - d_wall + 2.0 * r - d_pair),
            r,
            0.5,
        ))
        .unwrap();
    w.set_time_step(w.recommended_time_step()).unwrap();
    w.step().unwrap(); // finds the contacts
    let porosity = 0.4;
    let areas = w.adhesion_areas_m2(porosity).unwrap();
    let v = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) / (1.0 - porosity);
    // The levers where the step left the spheres.
    let x = w.particles().positions();
    let (l_pair, l_wall) = (0.5 * (x[b].z - x[a].z), x[a].z);
    let expected = [3.0 * v / (l_wall + l_pair), 3.0 * v / l_pair];
    for (i, e) in [a, b].into_iter().zip(expected) {
        assert!(
            (areas[i] - e).abs() <= 1e-9 * e,
            "w[{i}] = {}, expected {e}",
            areas[i]
        );
    }
    // With Aᵢ = σ wᵢ the pulls' virial is 3 σ Σ Vᵢ.
    let sigma = 5e3;
    let pair = (sigma * areas[a] * l_pair + sigma * areas[b] * l_pair) / (2.0 * l_pair);
    let virial = pair * 2.0 * l_pair + sigma * areas[a] * l_wall;
    assert!((virial - 3.0 * sigma * 2.0 * v).abs() <= 1e-9 * virial);
    assert!(w.adhesion_areas_m2(1.0).is_err());
    assert!(w.adhesion_areas_m2(f64::NAN).is_err());
}

#[test]
fn a_negative_or_non_finite_adhesion_is_refused() {
    let mut w = dynamic_world(0.0);
    let i = w.add_particle(sphere(DVec3::ZERO, 0.1, 0.5)).unwrap();
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let e = w.set_adhesion(i, bad).unwrap_err();
        assert!(e.to_string().contains("adhesion"), "{e}");
    }
    assert!(w.set_adhesion(7, 1.0).is_err());
    assert_eq!(w.particles().adhesions()[i], 0.0);
}
