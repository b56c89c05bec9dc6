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
        })
        .unwrap();
    let bonded = samples
        .envelope(MicroParameters {
            particle_friction: 0.5,
            bond_strength_pa: bond_pa,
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
        })
        .unwrap_err();
    assert!(e.to_string().starts_with("bond_strength_pa = -1"), "{e}");
    let one = StrengthSamples::prepare(&settings, &[50e3, 50e3], &[1]).unwrap_err();
    assert!(one.to_string().contains("normal_stresses_pa"), "{one}");
}
