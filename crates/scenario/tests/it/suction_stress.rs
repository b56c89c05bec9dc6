//! Suction stress and positive pore pressure against the infinite slope, by strength
//! reduction in the DEM.
//!
//! A layer of equal spheres in a simple cubic lattice (rotation locked, so the lattice
//! is a block and slips at the bed) rests on a flat bed of friction tan φ' under gravity
//! tilted by β (a plane of angle β); frictionless side walls close it across the slope,
//! its ends are free. The water acts through the model of `physics.suction_stress`
//! (`water_mechanics.rs`): the pore-water force −γ_w∇(Se·h)V of hydro on the lattice's
//! contact network, and the suction stress σˢ = γ_w·Se·h pressing the top layer (the
//! free surface, each particle a lattice cell of plan area) into the layer. The bed has
//! no cohesion (c' = 0).
//!
//! **References, written here.** Lu & Godt (2008), slip at depth z (vertical) below
//! the ground, bulk unit weight γ:
//!
//! ```text
//! FS = tan φ'/tan β + 2c'/(γ z sin 2β) − σˢ (tan β + cot β) tan φ'/(γ z)
//! ```
//!
//! and with a water table of height d (normal to the slope) above the bed under
//! slope-parallel seepage, the pressure head at the bed ψ = d cos β, the TRIGRS form
//! (Baum et al. 2008, Se = 1 at the bed):
//!
//! ```text
//! FS = tan φ'/tan β + (c' − ψ γ_w tan φ')/(γ z sin β cos β)
//! ```
//!
//! **Tolerance.** Within 5 %: strength reduction brackets FS within its bisection
//! tolerance and the ratio bound of dem-core's `strength_reduction.rs` test (under
//! 0.5 % here). The body force is hydro's least-squares gradient of χu_w and the
//! traction takes χu_w carried by that gradient from the top layer's centres to the
//! surface, so the discrete forces sum to the bed's pore pressure as the continuum's do.

use dem_core::{
    factor_of_safety, Bracket, ContactModel, DVec3, Fixity, IntegrationParameters, ParticleSpec,
    StrengthReductionSettings, TriMeshWall, WallMaterial, World,
};
use hydro::suction_stress::suction_stress_pa;
use hydro::{HydroConfig, HydroModel, VanGenuchten, VanGenuchtenParams, GAMMA_W_N_PER_M3};
use scenario::network::ContactNetwork;
use scenario::schema::SeepageForm;
use scenario::water_mechanics::{
    Proposed, Seepage, SurfaceParticle, WaterMechanics, WithSuctionStress,
};
use soil_calib::AnyFrictionLaw;

const G: f64 = 9.81;
const K: f64 = 1e6;
const R: f64 = 0.1;
const BETA_DEG: f64 = 15.0;
const TAN_PHI: f64 = 0.5;
const NX: usize = 12;
const NY: usize = 2;
const NZ: usize = 4;
/// Lattice spacing: neighbours overlap by 0.1 % of a diameter, so every lattice
/// contact touches from the start.
const SPACING: f64 = 2.0 * R * (1.0 - 1e-3);
/// Porosity of a simple cubic packing, 1 − π/6 (V = V_s/(1 − n) = the lattice cell).
const POROSITY: f64 = 1.0 - std::f64::consts::PI / 6.0;
/// Specific storage of the soil under the water table, 1/m.
const SS: f64 = 1e-4;

fn sand() -> VanGenuchten {
    VanGenuchtenParams {
        theta_r: 0.05,
        theta_s: 0.40,
        alpha_per_m: 3.0,
        n: 2.5,
        m: None,
        ks_m_per_s: 1e-5,
        air_entry_m: None,
    }
    .build()
    .unwrap()
    .with_specific_storage(SS)
    .unwrap()
}

fn wall(name: &str, corner: DVec3, e1: DVec3, e2: DVec3, friction: f64) -> TriMeshWall {
    let mat = WallMaterial {
        kn_n_per_m: K,
        ks_n_per_m: K,
        friction,
        normal_damping_ratio: 0.0,
    };
    TriMeshWall::quad(name, corner, e1, e2, mat).unwrap()
}

/// The lattice on its bed between its side walls, rotation locked, as built (before any
/// relaxation).
fn lattice() -> World {
    let b = BETA_DEG.to_radians();
    let params = IntegrationParameters {
        gravity_m_per_s2: DVec3::new(G * b.sin(), 0.0, -G * b.cos()),
        ..IntegrationParameters::default()
    };
    let mut w = World::new(ContactModel::linear(K, K), params).unwrap();
    let (lx, ly) = (SPACING * NX as f64 + 4.0, SPACING * NY as f64);
    let z_top = SPACING * NZ as f64 + 1.0;
    w.add_wall(wall(
        "bed",
        DVec3::new(-2.0, -2.0, 0.0),
        DVec3::X * lx,
        DVec3::Y * (ly + 4.0),
        TAN_PHI,
    ))
    .unwrap();
    let y_lo = -R * (1.0 - 1e-3);
    let y_hi = SPACING * (NY - 1) as f64 + R * (1.0 - 1e-3);
    for (name, y) in [("side -y", y_lo), ("side +y", y_hi)] {
        w.add_wall(wall(
            name,
            DVec3::new(-2.0, y, 0.0),
            DVec3::X * lx,
            DVec3::Z * z_top,
            0.0,
        ))
        .unwrap();
    }
    for iz in 0..NZ {
        for iy in 0..NY {
            for ix in 0..NX {
                let x = DVec3::new(
                    SPACING * ix as f64,
                    SPACING * iy as f64,
                    R * (1.0 - 1e-3) + SPACING * iz as f64,
                );
                let i = w
                    .add_particle(ParticleSpec {
                        position_m: x,
                        radius_m: R,
                        density_kg_per_m3: 2650.0,
                        friction: 1.0,
                    })
                    .unwrap();
                w.set_fixity(i, Fixity::NO_ROTATION).unwrap();
            }
        }
    }
    w.set_time_step(w.recommended_time_step()).unwrap();
    w
}

/// The bulk unit weight of the lattice, N/m³: one sphere's weight per cell.
fn unit_weight(w: &World) -> f64 {
    w.particles().masses()[0] * G / SPACING.powi(3)
}

/// The state's water as the suction-stress model puts it on the lattice: the pore-water
/// force of `theta` on the contact network and the suction's traction on the top layer;
/// relaxed.
fn wet_lattice(theta: &[f64]) -> World {
    let soil = sand();
    let mut w = lattice();
    w.step().unwrap(); // finds the contacts
    let top: Vec<SurfaceParticle> = (NX * NY * (NZ - 1)..w.len())
        .map(|i| SurfaceParticle {
            index: i,
            vector_m2: -DVec3::Z * SPACING * SPACING,
            radius_m: R,
        })
        .collect();
    let model = WithSuctionStress {
        inner: Proposed {
            seepage: Some(Seepage {
                form: SeepageForm::PorePressure,
                direction: hydro::SeepageDirection::AlongGradient,
            }),
        },
        soil,
        surface: top,
    };
    let net = ContactNetwork::new(&w, POROSITY);
    let hydro = HydroModel::new(&net, soil, theta, HydroConfig::default()).unwrap();
    let forces =
        WaterMechanics::<AnyFrictionLaw>::external_forces_n(&model, &hydro, theta).unwrap();
    w.external_forces_mut().copy_from_slice(&forces);
    let out = w.relax_to_equilibrium(1e-6, 100_000, 100).unwrap();
    assert!(out.reached(), "the lattice did not settle: {out:?}");
    w
}

/// FS of the lattice by strength reduction, with its bracket checked.
fn dem_fs(w: &World) -> f64 {
    let s = StrengthReductionSettings {
        f_min: 1.0,
        f_max: 4.0,
        tolerance: 0.01,
        ..StrengthReductionSettings::default()
    };
    let out = factor_of_safety(w, None, &s).unwrap();
    assert_eq!(out.bracket, Bracket::Held, "{out:#?}");
    out.factor_of_safety.unwrap()
}

fn z_vertical() -> f64 {
    SPACING * NZ as f64 / BETA_DEG.to_radians().cos()
}

#[test]
fn a_layer_with_suction_stress_holds_as_lu_and_godt_say_from_dry_to_saturated() {
    let soil = sand();
    let b = BETA_DEG.to_radians();
    let n = NX * NY * NZ;
    let (theta_r, theta_s) = (soil.theta_r(), soil.theta_s());
    let mut seen = Vec::new();
    for se in [0.05, 0.5, 1.0] {
        let theta = theta_r + se * (theta_s - theta_r);
        let sigma_s = suction_stress_pa(&soil, theta);
        let w = wet_lattice(&vec![theta; n]);
        let gamma = unit_weight(&w);
        let z = z_vertical();
        let reference =
            TAN_PHI / b.tan() - sigma_s * (b.tan() + 1.0 / b.tan()) * TAN_PHI / (gamma * z);
        let fs = dem_fs(&w);
        let err = (fs - reference) / reference;
        eprintln!(
            "Se = {se}: σˢ = {sigma_s:.1} Pa, FS = {fs:.4}, Lu & Godt {reference:.4} ({:+.2} %)",
            100.0 * err
        );
        assert!(err.abs() <= 0.05, "Se = {se}: FS {fs} vs {reference}");
        seen.push((sigma_s, fs));
    }
    // Suction strengthens and saturation takes it away.
    assert!(seen[0].0 < 0.0 && seen[1].0 < 0.0 && seen[2].0 == 0.0);
    assert!(seen[1].1 > seen[2].1 && seen[0].1 > seen[2].1);
}

#[test]
fn a_water_table_over_the_bed_weakens_the_layer_as_trigrs_says() {
    let soil = sand();
    let b = BETA_DEG.to_radians();
    // The table at the top of the second layer, d = 2 spacings above the bed;
    // slope-parallel seepage, h = (d − ζ) cos β at height ζ above the bed.
    let d = 2.0 * SPACING;
    let w0 = lattice();
    let theta: Vec<f64> = w0
        .particles()
        .positions()
        .iter()
        .map(|x| soil.theta_of_head((d - x.z) * b.cos()))
        .collect();
    let w = wet_lattice(&theta);
    let gamma = unit_weight(&w);
    let z = z_vertical();
    let psi = d * b.cos();
    let reference =
        TAN_PHI / b.tan() - psi * GAMMA_W_N_PER_M3 * TAN_PHI / (gamma * z * b.sin() * b.cos());
    let fs = dem_fs(&w);
    let err = (fs - reference) / reference;
    eprintln!(
        "water table d = {d:.3} m: FS = {fs:.4}, TRIGRS {reference:.4} ({:+.2} %), dry {:.4}",
        100.0 * err,
        TAN_PHI / b.tan()
    );
    assert!(err.abs() <= 0.05, "FS {fs} vs {reference}");
    assert!(fs < TAN_PHI / b.tan());
}
