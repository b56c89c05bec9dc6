//! Positive pore pressure: soils with specific storage hold water above θs at h > 0.
//!
//! Checked against analytic results: a column over an impermeable base comes to rest
//! hydrostatic, h = H − z at every node with H fixed by the water it holds; rain below
//! Ks on a column over an impermeable base raises the water table at q/(θs − θ_wet),
//! θ_wet the water content whose conductivity is q; a saturated layer of thickness d on
//! an impermeable plane inclined at β carries Ks·d·sin β per unit width, hydrostatic
//! normal to the plane. Water balances close to round-off with the runoff from the
//! seepage face counted. The explicit scheme refuses at once an interval its step
//! cannot cover under positive pressure.

use crate::common::celia_soil;
use glam::DVec3;
use hydro::{HydroConfig, HydroError, HydroModel, Hyetograph, OwnedNetwork, Scheme, VanGenuchten};

/// Specific storage of a dense sand, 1/m (Freeze & Cherry 1979, table 2.5: 1e-4 to
/// 2e-4 for dense sand).
const SS_PER_M: f64 = 1e-4;

fn pressure_soil() -> VanGenuchten {
    celia_soil().with_specific_storage(SS_PER_M).unwrap()
}

/// Bisection for the root of a function increasing on [lo, hi].
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Height of the water table (h = 0) in a column, by linear interpolation between the
/// highest node under pressure and the one above it, m.
fn water_table_m(z: &[f64], h: &[f64]) -> Option<f64> {
    let k = (0..h.len() - 1).rev().find(|&k| h[k] > 0.0)?;
    Some(z[k] + h[k] / (h[k] - h[k + 1]) * (z[k + 1] - z[k]))
}

#[test]
fn a_column_over_an_impermeable_base_comes_to_rest_hydrostatic() {
    // 2 m of the Celia soil, 40 nodes, 0.30 everywhere: the water sinks and builds a
    // water table. At rest no edge carries water, so h + z = H at every node, and H is
    // the one value at which the nodes hold the water they started with.
    let (n, dz) = (40, 0.05);
    let net = OwnedNetwork::column(n, dz, 1.0);
    let soil = pressure_soil();
    let theta0 = 0.30;
    let mut m = HydroModel::new(&net, soil, &vec![theta0; n], HydroConfig::default()).unwrap();
    m.advance(30.0 * 86_400.0, Scheme::Implicit).unwrap();
    let z = m.height_m().to_vec();
    let water = |big_h: f64| -> f64 {
        z.iter()
            .map(|&zk| dz * soil.theta_of_head(big_h - zk))
            .sum::<f64>()
            - theta0 * dz * n as f64
    };
    let big_h = bisect(0.0, 2.0, water);
    let h = m.head_m();
    let worst = (0..n)
        .map(|k| (h[k] - (big_h - z[k])).abs())
        .fold(0.0, f64::max);
    let wt = water_table_m(&z, &h).expect("a water table");
    println!("H = {big_h:.5} m, water table at {wt:.4} m, worst |h − (H − z)| = {worst:.2e} m");
    assert!(h[0] > 0.5, "the base is under pressure: h = {}", h[0]);
    assert!(m.theta()[0] > soil.theta_s());
    assert!(worst < 1e-6, "{worst}");
    // Below the table the pore-water force −γw·∇(Se·h)·V is the buoyancy γw·V upward.
    let f = m.pore_pressure_forces_n();
    let buoyancy = hydro::GAMMA_W_N_PER_M3 * dz;
    for k in 1..n {
        if z[k] + 0.5 * dz < wt {
            let rel = (f[k] - glam::DVec3::Z * buoyancy).length() / buoyancy;
            assert!(
                rel < 1e-4,
                "node {k} at z = {}: {} against {buoyancy} N",
                z[k],
                f[k]
            );
        }
    }
    // The Bishop pressure γw·Se·h is the pore pressure γw·h below the table and the
    // suction stress above it; its gradient is the force over −V.
    let (chi_u, grad) = m.bishop_pressure_field();
    for k in 0..n {
        let t = m.theta()[k];
        let expected = hydro::GAMMA_W_N_PER_M3 * soil.effective_saturation(t) * h[k];
        assert_eq!(chi_u[k], expected, "node {k}");
        if h[k] < 0.0 {
            assert_eq!(chi_u[k], hydro::suction_stress::suction_stress_pa(&soil, t));
        }
        assert!(
            (f[k] + grad[k] * dz).length() <= 1e-12 * buoyancy,
            "node {k}"
        );
    }
    let mb = m.mass_balance();
    assert_eq!(mb.runoff_m3, 0.0, "{mb}");
    assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
}

#[test]
fn without_specific_storage_the_same_column_cannot_hold_its_water() {
    // The paper's model: a node at θs has h = 0 and water pushed into it runs off, so
    // the column loses water and no node is under pressure.
    let (n, dz) = (40, 0.05);
    let net = OwnedNetwork::column(n, dz, 1.0);
    let mut m =
        HydroModel::new(&net, celia_soil(), &vec![0.30; n], HydroConfig::default()).unwrap();
    m.advance(30.0 * 86_400.0, Scheme::Implicit).unwrap();
    assert!(m.head_m().iter().all(|&h| h <= 0.0));
    let mb = m.mass_balance();
    assert!(mb.runoff_m3 > 0.01, "{mb}");
}

#[test]
fn rain_below_ks_raises_the_water_table_at_q_over_the_fillable_porosity() {
    // 4 m column at θ_wet, where K(θ_wet) = q: the rain passes through at unit gradient
    // and, over the impermeable base, fills the pores left: dz_wt/dt = q/(θs − θ_wet)
    // (plus Ss·h of storage under the water table, 1e-4 of it here).
    let (n, dz) = (80, 0.05);
    let net = OwnedNetwork::column(n, dz, 1.0);
    let soil = pressure_soil();
    let q = 0.1 * soil.ks_m_per_s();
    let theta_wet = bisect(soil.theta_r() + 1e-9, soil.theta_s(), |t| {
        soil.conductivity_m_per_s(t) - q
    });
    let mut m = HydroModel::new(&net, soil, &vec![theta_wet; n], HydroConfig::default()).unwrap();
    m.set_rain(&[(n - 1, 1.0)], Hyetograph::constant(q).unwrap())
        .unwrap();
    let z = m.height_m().to_vec();
    // Rise from 0.5 m to 1.5 m: the fringe above the table has formed and the table is
    // still far below the surface.
    let mut t = Vec::new();
    let mut wt = Vec::new();
    for _ in 0..400 {
        m.advance(60.0, Scheme::Implicit).unwrap();
        if let Some(w) = water_table_m(&z, &m.head_m()) {
            if (0.5..=1.5).contains(&w) {
                t.push(m.time_s());
                wt.push(w);
            }
        }
    }
    assert!(t.len() > 20, "{} samples", t.len());
    // Least-squares slope of the water table height against time.
    let nf = t.len() as f64;
    let (mt, mw) = (t.iter().sum::<f64>() / nf, wt.iter().sum::<f64>() / nf);
    let sxy: f64 = t.iter().zip(&wt).map(|(a, b)| (a - mt) * (b - mw)).sum();
    let sxx: f64 = t.iter().map(|a| (a - mt) * (a - mt)).sum();
    let rate = sxy / sxx;
    let expect = q / (soil.theta_s() - theta_wet);
    let err = (rate - expect) / expect;
    println!(
        "θ_wet = {theta_wet:.4}; rise {rate:.4e} m/s against q/(θs − θ_wet) = {expect:.4e} m/s ({:+.2} %)",
        100.0 * err
    );
    assert!(err.abs() < 0.03, "{err}");
    let mb = m.mass_balance();
    assert_eq!(mb.runoff_m3, 0.0, "{mb}");
    assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
}

#[test]
fn a_rain_node_inside_the_body_lets_the_water_table_rise_past_it_when_closed() {
    // The same column, with a share of the rain on a node 1 m above the base as well (a
    // ray through a gap between surface grains). Open to the air, that node caps θ at θs
    // and sheds what reaches it as runoff: the water table stops there. Closed
    // (interior), it holds positive pressure like its neighbours and the table rises
    // past it, the rain being all stored.
    let (n, dz) = (80, 0.05);
    let net = OwnedNetwork::column(n, dz, 1.0);
    let soil = pressure_soil();
    let q = 0.1 * soil.ks_m_per_s();
    let inner = 20; // centre at 1.025 m
    let run = |closed: bool| {
        let mut m = HydroModel::new(&net, soil, &vec![0.3; n], HydroConfig::default()).unwrap();
        m.set_rain(
            &[(n - 1, 0.8), (inner, 0.2)],
            Hyetograph::constant(q).unwrap(),
        )
        .unwrap();
        if closed {
            m.close_rain_nodes(&[inner]).unwrap();
        }
        let z = m.height_m().to_vec();
        // 4 h: 0.13 m of rain against 0.068 of fillable porosity, a table ≈ 1.9 m high.
        for _ in 0..24 {
            m.advance(600.0, Scheme::Implicit).unwrap();
        }
        (water_table_m(&z, &m.head_m()), m.mass_balance())
    };
    let (open_wt, open_mb) = run(false);
    let (closed_wt, closed_mb) = run(true);
    let open_wt = open_wt.expect("a table below the open node");
    let closed_wt = closed_wt.expect("a table");
    assert!(open_wt < 1.1, "the open node drains the table: {open_wt} m");
    assert!(open_mb.runoff_m3 > 0.0, "{open_mb}");
    assert!(
        closed_wt > 1.5,
        "the closed node lets it rise: {closed_wt} m"
    );
    assert_eq!(closed_mb.runoff_m3, 0.0, "{closed_mb}");
    assert!(closed_mb.relative_residual().abs() < 1e-12, "{closed_mb}");
    let e = HydroModel::new(&net, soil, &vec![0.3; n], HydroConfig::default())
        .unwrap()
        .close_rain_nodes(&[3])
        .unwrap_err();
    assert!(e.to_string().contains("closed rain node"), "{e}");
}

#[test]
fn the_rain_of_a_closed_node_runs_off_once_its_gap_is_full_to_the_surface() {
    // A column over an impermeable base, open at its top, whose rain all reaches a node
    // 0.125 m above the base through a gap 0.3 m deep. The gap is pore space: the rain
    // goes into the node while the water stands below the surface there, and the table
    // rises. Once the node's head reaches the gap's depth the gap is full, and its rain
    // runs off: rain alone cannot push the head past the 0.3 m of water the gap holds
    // (by the step's lag, at most one step's rise past it). The column starts dry
    // (θ = 0.15, near θr = 0.102), so the table is the rain's. With a gap that never
    // fills, the same rain is all stored: 0.33 m of it over 0.218 of fillable porosity
    // raises the table about 1.5 m.
    let (n, dz) = (40, 0.05);
    let net = OwnedNetwork::column(n, dz, 1.0);
    let soil = pressure_soil();
    let q = 0.25 * soil.ks_m_per_s();
    let node = 2; // centre at 0.125 m
    let run = |gap_m: f64| {
        let mut m = HydroModel::new(&net, soil, &vec![0.15; n], HydroConfig::default()).unwrap();
        m.set_rain(
            &[(n - 1, 0.0), (node, 1.0)],
            Hyetograph::constant(q).unwrap(),
        )
        .unwrap();
        m.close_rain_nodes_below(&[(node, gap_m)]).unwrap();
        let z = m.height_m().to_vec();
        for _ in 0..24 {
            m.advance(600.0, Scheme::Implicit).unwrap();
        }
        let head = m.head_m();
        (water_table_m(&z, &head), head[node], m.mass_balance())
    };
    let (table, head, mb) = run(0.3);
    println!("gap 0.3 m: table {table:?} m, head at the node {head} m; {mb}");
    assert!(head >= 0.3 - 1e-9 && head < 0.3 + dz, "{head}");
    let table = table.expect("a table");
    assert!(table < 0.125 + 0.3 + dz, "{table}");
    assert!(mb.runoff_m3 > 0.0, "{mb}");
    assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
    let (deep, _, deep_mb) = run(f64::INFINITY);
    assert!(deep.expect("a table") > 1.0, "{deep:?}");
    assert_eq!(deep_mb.runoff_m3, 0.0, "{deep_mb}");
    let mut m = HydroModel::new(&net, soil, &vec![0.15; n], HydroConfig::default()).unwrap();
    m.set_rain(&[(node, 1.0)], Hyetograph::constant(q).unwrap())
        .unwrap();
    let e = m.close_rain_nodes_below(&[(node, 0.0)]).unwrap_err();
    assert!(e.to_string().contains("closed rain node depth_m"), "{e}");
}

#[test]
fn closed_rain_nodes_cut_off_from_every_open_one_shed_their_rain_instead_of_pressurising() {
    // A column open at its top, and beside it two grains in contact and one grain with
    // no contact at all, every one of the three marked interior (closed): grains that
    // rolled free of the body after the rain surface was picked. Nothing connects them
    // to a node open to the air, so nothing can take their water away: under positive
    // pressure they would store the rain without bound (10 mm of rain in a grain of
    // 0.3 fillable porosity at Ss = 1e-4 is a head of about 300 m). They hold θs at
    // h = 0 and the rest runs off, while the column's own closed node, which reaches
    // the open top, still lets its water table rise past it.
    let (n, dz) = (40, 0.05);
    let mut net = OwnedNetwork::column(n, dz, 1.0);
    let pair = [net.add_node(0.05, 0.5), net.add_node(0.05, 0.6)];
    net.add_edge(pair[0], pair[1], 0.05, 0.05, DVec3::Z);
    let lone = net.add_node(0.05, 0.5);
    let soil = pressure_soil();
    let q = 0.5 * soil.ks_m_per_s();
    let theta0 = vec![0.3; net.volume_m3.len()];
    let mut m = HydroModel::new(&net, soil, &theta0, HydroConfig::default()).unwrap();
    let inner = 10;
    m.set_rain(
        &[
            (n - 1, 0.8),
            (inner, 0.2),
            (pair[0], 0.2),
            (pair[1], 0.2),
            (lone, 0.2),
        ],
        Hyetograph::constant(q).unwrap(),
    )
    .unwrap();
    m.close_rain_nodes(&[inner, pair[0], pair[1], lone])
        .unwrap();
    let z = m.height_m().to_vec();
    for _ in 0..24 {
        m.advance(600.0, Scheme::Implicit).unwrap();
    }
    let (theta, head) = (m.theta().to_vec(), m.head_m());
    let theta_s = soil.theta_s();
    for i in [pair[0], pair[1], lone] {
        assert!(theta[i] <= theta_s, "node {i}: θ {} above θs", theta[i]);
        assert!(head[i] <= 0.0, "node {i}: h {} m", head[i]);
    }
    assert_eq!(theta[lone], theta_s, "the lone grain filled with its rain");
    let column_table = water_table_m(&z[..n], &head[..n]).expect("a table in the column");
    assert!(
        column_table > z[inner],
        "the column's closed node lets the table rise past it: {column_table} m"
    );
    let mb = m.mass_balance();
    assert!(mb.runoff_m3 > 0.0, "{mb}");
    assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
}

#[test]
fn a_saturated_layer_on_an_inclined_bed_carries_ks_d_sin_beta() {
    // A layer of 5 × 0.2 m over an impermeable plane at 20°, 48 nodes along the slope
    // (a cubic lattice one node wide, its heights set on the incline). Rain beyond Ks
    // on the surface keeps the layer saturated; the downslope end is a seepage face
    // (nodes open to the air, no catchment). At steady state, away from both ends, the
    // flow is parallel to the bed: Q = Ks·d·sin β per unit width, and h is hydrostatic
    // normal to the bed, h = (surface − n)·cos β. The ends disturb that over a few
    // layer thicknesses (as e^(−πx/2d), 2.6 % at 2.4 d in a shorter slab); the section
    // is measured 4.8 d from either end, where that is below 10⁻³.
    let (nx, nz, a) = (48usize, 5usize, 0.2);
    let beta = 20f64.to_radians();
    let mut net = OwnedNetwork::cubic_lattice(nx, 1, nz, a);
    let idx = |ix: usize, iz: usize| ix + nx * iz;
    for iz in 0..nz {
        for ix in 0..nx {
            let (s, nn) = ((ix as f64 + 0.5) * a, (iz as f64 + 0.5) * a);
            // Downslope is +x: the bed falls as s grows.
            net.height_m[idx(ix, iz)] = -s * beta.sin() + nn * beta.cos();
        }
    }
    let soil = pressure_soil();
    let n = nx * nz;
    let mut m =
        HydroModel::new(&net, soil, &vec![soil.theta_s(); n], HydroConfig::default()).unwrap();
    let mut surface: Vec<(usize, f64)> = (0..nx).map(|ix| (idx(ix, nz - 1), a * a)).collect();
    surface.extend((0..nz - 1).map(|iz| (idx(nx - 1, iz), 0.0)));
    m.set_rain(
        &surface,
        Hyetograph::constant(2.0 * soil.ks_m_per_s()).unwrap(),
    )
    .unwrap();
    m.advance(2.0 * 86_400.0, Scheme::Implicit).unwrap();
    let q = m.edge_fluxes_m3_per_s();
    // The section between columns 23 and 24: Q into i from j, i upslope of j.
    let mut through = 0.0;
    for e in 0..net.edge_i.len() {
        let (i, j) = (net.edge_i[e] as usize, net.edge_j[e] as usize);
        if i % nx == 23 && j % nx == 24 {
            through -= q[e];
        }
    }
    let d = nz as f64 * a;
    let expect = soil.ks_m_per_s() * d * a * beta.sin();
    let err = (through - expect) / expect;
    let h = m.head_m();
    let worst_h = (0..nz)
        .map(|iz| (h[idx(23, iz)] - (nz - 1 - iz) as f64 * a * beta.cos()).abs())
        .fold(0.0, f64::max);
    println!(
        "Q = {through:.5e} m³/s against Ks·d·sin β·width = {expect:.5e} ({:+.3} %); worst |h − h_hydrostatic| = {worst_h:.2e} m",
        100.0 * err
    );
    assert!(err.abs() < 0.01, "{err}");
    assert!(worst_h < 5e-3, "{worst_h}");
    let mb = m.mass_balance();
    assert!(mb.runoff_m3 > 0.0);
    assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
}

#[test]
fn the_explicit_scheme_refuses_at_once_a_step_positive_pressure_makes_too_small() {
    let (n, dz) = (40, 0.05);
    let net = OwnedNetwork::column(n, dz, 1.0);
    let soil = pressure_soil();
    // The lower half saturated and pressed: h = 0.5 m at the base.
    let theta: Vec<f64> = (0..n)
        .map(|k| {
            if k < n / 2 {
                soil.theta_of_head(0.5 - k as f64 * dz)
            } else {
                0.25
            }
        })
        .collect();
    let mut m = HydroModel::new(&net, soil, &vec![0.25; n], HydroConfig::default()).unwrap();
    m.set_theta(&theta).unwrap();
    assert!(m.head_m()[0] > 0.49);
    let e = m.advance(86_400.0, Scheme::Explicit).unwrap_err();
    assert!(matches!(e, HydroError::TooManySubsteps { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("positive pressure") && text.contains("implicit"),
        "{text}"
    );
    // Refused before the first step, not after ten million.
    assert_eq!(m.time_s(), 0.0);
    // The same state over a short interval the budget covers runs and conserves water.
    m.advance(1.0, Scheme::Explicit).unwrap();
    assert!(m.mass_balance().relative_residual().abs() < 1e-12);
}

#[test]
fn a_specific_storage_that_is_not_positive_is_refused_naming_the_field() {
    for ss in [0.0, -1e-4, f64::NAN, f64::INFINITY] {
        let e = celia_soil().with_specific_storage(ss).unwrap_err();
        let text = e.to_string();
        assert!(text.contains("specific_storage_per_m"), "{text}");
    }
}

#[test]
fn the_column_tool_reports_the_positive_head_of_a_perched_water_table() {
    // The tool's RON with the optional specific storage: rain at a tenth of Ks for two
    // hours on a 2 m column over an impermeable bottom, wet enough that the front is
    // at the bottom within the first hour.
    let text = r#"(
        soil: (theta_r: 0.102, theta_s: 0.368, alpha_per_m: 3.35, n: 2.0, m: None, ks_m_per_s: 9.22e-5),
        length_m: 2.0,
        spacing_m: 0.05,
        initial: Theta(0.29),
        top: Flux([(0.0, 9.22e-6)]),
        bottom: Impermeable,
        output_times_s: [7200.0],
        specific_storage_per_m: Some(1e-4),
    )"#;
    let cfg = hydro::column::ColumnConfig::parse(text, "perched.ron").unwrap();
    let out = cfg.run().unwrap();
    let bottom = &out.rows[0];
    assert!(bottom.z_m < 0.05 && bottom.h_m > 0.0, "{bottom:?}");
    let mut csv = Vec::new();
    hydro::column::write_csv(&out.rows, &mut csv).unwrap();
    let first = String::from_utf8(csv)
        .unwrap()
        .lines()
        .nth(1)
        .unwrap()
        .to_string();
    let h: f64 = first.rsplit(',').next().unwrap().parse().unwrap();
    assert_eq!(h, bottom.h_m, "{first}");
    assert!(out.mass_balance.relative_residual().abs() < 1e-12);
    // A storage that is not positive names the file and the field.
    let bad = text.replace(
        "specific_storage_per_m: Some(1e-4)",
        "specific_storage_per_m: Some(-1.0)",
    );
    let e = hydro::column::ColumnConfig::parse(&bad, "perched.ron")
        .and_then(|c| c.run())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("perched.ron") && e.contains("specific_storage_per_m"),
        "{e}"
    );
}
