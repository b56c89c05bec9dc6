//! The calls a coupling loop makes: advance by an interval with rain on surface nodes,
//! read θ, seepage forces and the mass balance, swap the network when contacts change.
//! Also the seepage gradient on a lattice and the conductivity means on a dry column.

use glam::DVec3;
use hydro::{
    ConductivityMean, FluxLaw, HydroConfig, HydroModel, Hyetograph, OwnedNetwork, Scheme,
    SeepageDirection, Table1Reading, VanGenuchtenParams, GAMMA_W_N_PER_M3,
};

use crate::common::celia_soil;

#[test]
fn coupling_loop_calls() {
    let (nx, a) = (8, 0.5);
    let net = OwnedNetwork::cubic_lattice(nx, nx, nx, a);
    let n = nx * nx * nx;
    let soil = VanGenuchtenParams::table1(Table1Reading::B)
        .build()
        .unwrap();
    let mut m = HydroModel::new(&net, soil, &vec![0.2; n], HydroConfig::default()).unwrap();
    let surface: Vec<(usize, f64)> = (n - nx * nx..n).map(|i| (i, a * a)).collect();
    m.set_rain(
        &surface,
        Hyetograph::from_steps(&[(0.0, 1.46e-6), (14_400.0, 0.0)]).unwrap(),
    )
    .unwrap();
    for _interval in 0..8 {
        m.advance(1800.0, Scheme::Implicit).unwrap();
        let theta = m.theta();
        let forces = m.seepage_forces_n(SeepageDirection::AlongGradient);
        assert_eq!((theta.len(), forces.len()), (n, n));
        assert!(forces.iter().all(|f| f.is_finite()));
        let mb = m.mass_balance();
        assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
    }
    assert!((m.time_s() - 14_400.0).abs() < 1e-9);
    assert!(
        (m.mass_balance().rain_in_m3 - 1.46e-6 * 14_400.0 * (nx * nx) as f64 * a * a).abs() < 1e-12
    );
    // Contacts changed: same nodes, one edge fewer. θ and the balance carry over.
    let before = (m.theta().to_vec(), m.mass_balance());
    let mut net2 = net.clone();
    for v in [&mut net2.l_ic_m, &mut net2.l_jc_m] {
        v.pop();
    }
    net2.edge_i.pop();
    net2.edge_j.pop();
    net2.branch.pop();
    m.set_network(&net2).unwrap();
    assert_eq!((m.theta().to_vec(), m.mass_balance()), before);
    m.advance(600.0, Scheme::Explicit).unwrap();
    assert!(m.mass_balance().relative_residual().abs() < 1e-12);
    let small = OwnedNetwork::column(3, 0.1, 1.0);
    assert!(m
        .set_network(&small)
        .unwrap_err()
        .to_string()
        .contains("build a new model"));
}

#[test]
fn least_squares_gradient_is_exact_for_a_linear_head_field() {
    // H = −1 − 0.5·x: choose h = H − z at every node (h < 0 everywhere).
    let (nx, a) = (5, 0.2);
    let net = OwnedNetwork::cubic_lattice(nx, nx, nx, a);
    let soil = celia_soil();
    let theta: Vec<f64> = (0..nx * nx * nx)
        .map(|i| {
            let x = ((i % nx) as f64 + 0.5) * a;
            let z = ((i / (nx * nx)) as f64 + 0.5) * a;
            soil.theta_of_head(-1.0 - 0.5 * x - z)
        })
        .collect();
    let m = HydroModel::new(&net, soil, &theta, HydroConfig::default()).unwrap();
    // h(θ(h)) round-trips to ~1e-12 m; over a 0.2 m spacing that is ~1e-11 in gradient.
    for g in m.hydraulic_gradients() {
        assert!((g - DVec3::new(-0.5, 0.0, 0.0)).length() < 1e-9, "{g}");
    }
    let f = m.seepage_forces_n(SeepageDirection::AlongGradient);
    let v = a * a * a;
    assert!(
        (f[62] - DVec3::new(0.5 * GAMMA_W_N_PER_M3 * v, 0.0, 0.0)).length()
            < 1e-6 * GAMMA_W_N_PER_M3 * v
    );
}

#[test]
fn harmonic_mean_blocks_infiltration_into_dry_soil_arithmetic_does_not() {
    // Top node wet, the one below at θr: K = 0 there.
    let soil = celia_soil();
    let net = OwnedNetwork::column(2, 0.05, 1.0);
    let flux = |mean| {
        let cfg = HydroConfig {
            flux_law: FluxLaw::Richards { mean },
            ..Default::default()
        };
        let mut m = HydroModel::new(&net, soil, &[soil.theta_r(), 0.3], cfg).unwrap();
        m.edge_fluxes_m3_per_s()[0]
    };
    assert_eq!(flux(ConductivityMean::Harmonic), 0.0);
    assert_eq!(flux(ConductivityMean::Geometric), 0.0);
    assert!(flux(ConductivityMean::Arithmetic) > 0.0);
    assert!(flux(ConductivityMean::Upstream) > 0.0);
}

#[test]
fn richards_drains_under_gravity_the_paper_law_does_not() {
    // Uniform θ in a column: no θ gradient, so the paper's diffusion moves nothing, while
    // Richards' gravity term moves water down (every edge flux into the lower node i > 0).
    let soil = celia_soil();
    let net = OwnedNetwork::column(10, 0.1, 1.0);
    let fluxes = |flux_law| {
        let mut m = HydroModel::new(
            &net,
            soil,
            &[0.3; 10],
            HydroConfig {
                flux_law,
                ..Default::default()
            },
        )
        .unwrap();
        m.edge_fluxes_m3_per_s()
    };
    assert!(fluxes(FluxLaw::Paper).iter().all(|&q| q == 0.0));
    let k = soil.conductivity_m_per_s(0.3);
    for q in fluxes(FluxLaw::default()) {
        // Q = K·G·Δz with G = A/Δz: exactly K·A.
        assert!((q - k).abs() <= 1e-15 * k, "{q} vs {k}");
    }
}

#[test]
fn two_soils_in_hydrostatic_equilibrium_do_not_exchange_water() {
    // Sand over clay with h = −0.5 − z everywhere: θ jumps at the interface, H is uniform,
    // so no edge carries water although θ differs.
    let sand = VanGenuchtenParams::table1(Table1Reading::A)
        .build()
        .unwrap();
    let clay = VanGenuchtenParams::table1(Table1Reading::B)
        .build()
        .unwrap();
    let net = OwnedNetwork::column(10, 0.1, 1.0);
    let soil_of_node: Vec<u16> = (0..10).map(|k| if k < 5 { 1 } else { 0 }).collect();
    let theta: Vec<f64> = (0..10)
        .map(|k| {
            let s = if k < 5 { clay } else { sand };
            s.theta_of_head(-0.5 - (k as f64 + 0.5) * 0.1)
        })
        .collect();
    let mut m = HydroModel::with_soils(
        &net,
        vec![sand, clay],
        soil_of_node,
        &theta,
        HydroConfig::default(),
    )
    .unwrap();
    assert!((theta[4] - theta[5]).abs() > 0.05);
    let kmax = sand.ks_m_per_s();
    for q in m.edge_fluxes_m3_per_s() {
        // h(θ(h)) round-trips to ~1e-12 m, so |Q| ≤ K·G·1e-12 ≪ 1e-12·Ks.
        assert!(q.abs() < 1e-12 * kmax, "{q}");
    }
    m.advance(86_400.0, Scheme::Implicit).unwrap();
    for (a, b) in m.theta().iter().zip(&theta) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
}
