//! Cohesion from contact bonds in the virtual direct shear (soil-calib
//! `strength_envelope.rs`): the bonds the sample is given before shearing raise its
//! Mohr–Coulomb intercept c′ by far more than the packing's scatter, and by no more than
//! the bonds' strength itself.
//!
//! The bounds, with their reasons:
//! - **gain**: with σ_b = 400 kPa and μ = 0.5 the bonded c′ exceeds the unbonded one by
//!   more than 20 kPa — the unbonded intercepts of three packings at 400 particles spread
//!   over −11…+4 kPa (measured), so a bond stage that did nothing could not pass;
//! - **ceiling**: c′ ≤ σ_b — a bond carries at most σ_b over its area π·min(rᵢ, rⱼ)², and
//!   the bond areas of the pairs that straddle the shear plane cannot cover more than the
//!   plane;
//! - **breakage**: bonds were made in every sample and some broke (the peak is where
//!   they go).

use soil_calib::{DirectShearSettings, MicroParameters, StrengthSamples};

#[test]
fn contact_bonds_give_the_sample_a_cohesion_bounded_by_their_strength() {
    let settings = DirectShearSettings {
        particle_count: 200,
        shear_displacement_fraction: 0.1,
        ..DirectShearSettings::default()
    };
    let samples = StrengthSamples::prepare(&settings, &[50e3, 100e3, 200e3], &[1]).unwrap();
    let bond_pa = 400e3;
    let dry = samples
        .envelope(MicroParameters {
            particle_friction: 0.5,
            bond_strength_pa: 0.0,
            contact_cohesion_pa: 0.0,
        })
        .unwrap();
    let bonded = samples
        .envelope(MicroParameters {
            particle_friction: 0.5,
            bond_strength_pa: bond_pa,
            contact_cohesion_pa: 0.0,
        })
        .unwrap();
    let (c0, c1) = (dry.pooled.c_pa, bonded.pooled.c_pa);
    assert!(
        c1 - c0 > 20e3,
        "bonds of {bond_pa} Pa moved c′ from {c0:.0} to {c1:.0} Pa only"
    );
    assert!(c1 <= bond_pa, "c′ = {c1:.0} Pa exceeds the bond strength");
    assert_eq!(dry.bonds_made, 0);
    assert!(
        bonded.runs.iter().all(|r| r.bonds_made > 0),
        "{:?}",
        bonded.runs
    );
    assert!(
        bonded.bonds_left < bonded.bonds_made,
        "{} of {} bonds left",
        bonded.bonds_left,
        bonded.bonds_made
    );
}

#[test]
fn a_negative_bond_strength_is_refused_by_name() {
    let settings = DirectShearSettings {
        particle_count: 40,
        ..DirectShearSettings::default()
    };
    let samples = StrengthSamples::prepare(&settings, &[50e3, 100e3], &[1]).unwrap();
    let e = samples
        .envelope(MicroParameters {
            particle_friction: 0.5,
            bond_strength_pa: -1.0,
            contact_cohesion_pa: 0.0,
        })
        .unwrap_err();
    assert!(e.to_string().starts_with("bond_strength_pa = -1"), "{e}");
    let one = StrengthSamples::prepare(&settings, &[50e3, 50e3], &[1]).unwrap_err();
    assert!(one.to_string().contains("normal_stresses_pa"), "{one}");
}

/// The ductile contact cohesion (dem-core's `ContactCohesion`) at the stresses of a
/// slope 1–3 m deep (10/25/50 kPa): it raises c′ by far more than the frictional
/// packings' scatter, more for a larger c_c, and by less than c_c itself (each contact
/// adds at most c_c over its bond area π·min(rᵢ, rⱼ)² in shear and as much in tension,
/// and a shear plane is crossed by fewer bond areas than it has area, as for the
/// bonds' ceiling above). It needs no bonds.
#[test]
fn a_contact_cohesion_gives_the_sample_a_cohesion_that_grows_with_it() {
    let settings = DirectShearSettings {
        particle_count: 200,
        shear_displacement_fraction: 0.1,
        radius_min_m: 0.40,
        radius_max_m: 0.55,
        ..DirectShearSettings::default()
    };
    let samples = StrengthSamples::prepare(&settings, &[10e3, 25e3, 50e3], &[1, 2]).unwrap();
    let at = |c_c: f64| {
        samples
            .envelope(MicroParameters {
                contact_cohesion_pa: c_c,
                ..MicroParameters::frictional(0.5)
            })
            .unwrap()
    };
    let (dry, weak, strong) = (at(0.0), at(10e3), at(30e3));
    let scatter = dry.c_spread_pa.1 - dry.c_spread_pa.0;
    let (c0, c1, c2) = (dry.pooled.c_pa, weak.pooled.c_pa, strong.pooled.c_pa);
    assert!(
        c2 - c0 > 3.0 * scatter.max(500.0),
        "c_c = 30 kPa moved c′ from {c0:.0} to {c2:.0} Pa only (scatter {scatter:.0} Pa)"
    );
    assert!(c0 < c1 && c1 < c2, "c′ {c0:.0}, {c1:.0}, {c2:.0} Pa");
    assert!(c2 < 30e3, "c′ = {c2:.0} Pa exceeds c_c");
    assert_eq!(strong.bonds_made, 0);
    let e = samples
        .envelope(MicroParameters {
            contact_cohesion_pa: -1.0,
            ..MicroParameters::frictional(0.5)
        })
        .unwrap_err();
    assert!(e.to_string().contains("contact_cohesion_pa"), "{e}");
}
