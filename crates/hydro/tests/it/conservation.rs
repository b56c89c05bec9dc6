//! Property tests on random networks with random rain: water volume conserved to
//! round-off, θ within [θr, θs], and flow from high to low total head.
//!
//! Tolerances: the mass balance residual is pure round-off of O(steps·ε) relative, held
//! to 1e-12. Bounds: θ is clamped exactly at θs by the overflow and held
//! ≥ θr by the outflow limiter up to one rounding of θ + Δt·net/V, so 1e-14 absolute.

use glam::DVec3;
use hydro::{
    BoundaryKind, BoundaryLink, ConductivityMean, FluxLaw, HydroConfig, HydroModel, Hyetograph,
    OverflowPolicy, OwnedNetwork, Scheme, Table1Reading, VanGenuchten, VanGenuchtenParams,
};
use proptest::prelude::*;

use crate::common::celia_soil;

#[derive(Debug, Clone)]
struct Case {
    pos: Vec<(f64, f64, f64)>,
    vol: Vec<f64>,
    edges: Vec<(usize, usize, f64, f64)>,
    frac: Vec<f64>,
    rain: Vec<(usize, f64)>,
    intensity: f64,
    soil_b: bool,
    law: u8,
    pass: bool,
    drain: bool,
}

fn case() -> impl Strategy<Value = Case> {
    (2usize..10).prop_flat_map(|n| {
        (
            proptest::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64), n),
            proptest::collection::vec(0.5e-3..2e-3f64, n),
            proptest::collection::vec((0..n, 0..n, 0.02..0.1f64, 0.02..0.1f64), 1..(3 * n)),
            proptest::collection::vec(0.0..1.0f64, n),
            proptest::collection::vec((0..n, 0.0..0.05f64), 0..3),
            0.0..2e-4f64,
            any::<bool>(),
            0u8..3,
            any::<bool>(),
            any::<bool>(),
        )
            .prop_map(
                |(pos, vol, edges, frac, rain, intensity, soil_b, law, pass, drain)| Case {
                    pos,
                    vol,
                    edges,
                    frac,
                    rain,
                    intensity,
                    soil_b,
                    law,
                    pass,
                    drain,
                },
            )
    })
}

fn soil(c: &Case) -> VanGenuchten {
    if c.soil_b {
        VanGenuchtenParams::table1(Table1Reading::B)
            .build()
            .unwrap()
    } else {
        celia_soil()
    }
}

fn build(c: &Case) -> HydroModel {
    let mut net = OwnedNetwork::new(3);
    for (k, &(x, y, z)) in c.pos.iter().enumerate() {
        let _ = (x, y);
        net.add_node(c.vol[k], z);
    }
    for &(i, j, li, lj) in &c.edges {
        if i == j {
            continue;
        }
        let (pi, pj) = (DVec3::from(c.pos[i]), DVec3::from(c.pos[j]));
        let b = (pj - pi).try_normalize().unwrap_or(DVec3::X);
        net.add_edge(i, j, li, lj, b);
    }
    let s = soil(c);
    let theta: Vec<f64> = c
        .frac
        .iter()
        .map(|f| s.theta_r() + f * (s.theta_s() - s.theta_r()))
        .collect();
    let flux_law = match c.law {
        0 => FluxLaw::Paper,
        1 => FluxLaw::Richards {
            mean: ConductivityMean::Arithmetic,
        },
        _ => FluxLaw::Richards {
            mean: ConductivityMean::Upstream,
        },
    };
    let mut cfg = HydroConfig {
        flux_law,
        overflow: if c.pass {
            OverflowPolicy::PassDownslope
        } else {
            OverflowPolicy::Runoff
        },
        ..Default::default()
    };
    cfg.explicit.max_substeps = 3000;
    cfg.implicit.initial_dt_s = 30.0;
    cfg.implicit.min_dt_s = 1e-6;
    let mut m = HydroModel::new(&net, s, &theta, cfg).unwrap();
    m.set_rain(
        &c.rain,
        Hyetograph::from_steps(&[(0.0, c.intensity), (40.0, 0.5 * c.intensity)]).unwrap(),
    )
    .unwrap();
    if c.drain {
        m.add_boundary(BoundaryLink {
            node: 0,
            kind: BoundaryKind::FreeDrainage,
            area_m2: 0.01,
            distance_m: 0.05,
            face_height_m: 0.0,
        })
        .unwrap();
        let last = c.pos.len() - 1;
        m.add_boundary(BoundaryLink {
            node: last,
            kind: BoundaryKind::FixedHead { h_m: -0.3 },
            area_m2: 0.01,
            distance_m: 0.05,
            face_height_m: 1.0,
        })
        .unwrap();
    }
    m
}

fn check_state(m: &HydroModel) -> Result<(), TestCaseError> {
    let mb = m.mass_balance();
    prop_assert!(mb.relative_residual().abs() < 1e-12, "{}", mb);
    for (i, &t) in m.theta().iter().enumerate() {
        let s = m.soil(i);
        prop_assert!(
            t >= s.theta_r() - 1e-14 && t <= s.theta_s() + 1e-14,
            "node {} θ {}",
            i,
            t
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn explicit_conserves_water_and_bounds(c in case()) {
        let mut m = build(&c);
        // Either the interval completes or the sub-step budget runs out near saturation; the
        // balance and bounds must hold in both cases.
        let _ = m.advance(60.0, Scheme::Explicit);
        check_state(&m)?;
    }

    #[test]
    fn implicit_conserves_water_and_bounds(c in case()) {
        let mut m = build(&c);
        let _ = m.advance(600.0, Scheme::Implicit);
        check_state(&m)?;
    }

    #[test]
    fn flow_runs_from_high_to_low_head(c in case()) {
        let mut m = build(&c);
        let q = m.edge_fluxes_m3_per_s();
        let head = m.total_head_m();
        let theta = m.theta().to_vec();
        let mut k = 0;
        for &(i, j, _, _) in &c.edges {
            if i == j { continue; }
            match c.law {
                // Paper law: pure diffusion, from high to low θ.
                0 => prop_assert!(q[k] * (theta[j] - theta[i]) >= 0.0, "edge {} q {}", k, q[k]),
                // Richards: from high to low total head H = z + h.
                _ => prop_assert!(q[k] * (head[j] - head[i]) >= 0.0, "edge {} q {} ΔH {}", k, q[k], head[j] - head[i]),
            }
            k += 1;
        }
    }
}

#[test]
fn long_run_conserves_to_1e12() {
    // A 6x6x6 lattice, Richards, rain on the top layer, free drainage under one corner:
    // 10 days of explicit stepping (thousands of steps).
    let net = OwnedNetwork::cubic_lattice(6, 6, 6, 0.1);
    let s = VanGenuchtenParams::table1(Table1Reading::A)
        .build()
        .unwrap();
    let theta = vec![0.1; 216];
    let mut m = HydroModel::new(&net, s, &theta, HydroConfig::default()).unwrap();
    let top: Vec<(usize, f64)> = (180..216).map(|i| (i, 0.01)).collect();
    m.set_rain(
        &top,
        Hyetograph::from_steps(&[
            (0.0, 1.46e-6),
            (14_400.0, 0.0),
            (86_400.0, 5e-6),
            (90_000.0, 0.0),
        ])
        .unwrap(),
    )
    .unwrap();
    m.add_boundary(BoundaryLink {
        node: 0,
        kind: BoundaryKind::FreeDrainage,
        area_m2: 0.01,
        distance_m: 0.05,
        face_height_m: 0.0,
    })
    .unwrap();
    let mut steps = 0;
    for _ in 0..10 {
        steps += m.advance(86_400.0, Scheme::Explicit).unwrap().steps;
        let mb = m.mass_balance();
        assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
    }
    let mb = m.mass_balance();
    println!("long run: {steps} explicit steps, {mb}");
    assert!(steps > 300 && mb.rain_in_m3 > 0.0 && mb.boundary_out_m3 > 0.0);
}
