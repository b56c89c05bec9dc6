//! On a regular lattice with constant D the network reproduces the continuum diffusion
//! solution with that same D (the factor of eq. 4 is the dimension count).
//!
//! Initial step θ = θ₁ for x < x₀, θ₂ for x > x₀ in an (effectively) infinite slab; the
//! continuum solution is `θ = θ₂ + (θ₁ − θ₂)/2 · erfc((x − x₀)/(2√(Dt)))`.
//!
//! Tolerance: with a/√(Dt) = 0.2 the leading error of the 3-point Laplacian,
//! (a²/12)·∂⁴θ/∂x⁴ integrated over t, is ~ (a²/(12·Dt))·max|d⁴/dξ⁴ ½erfc(ξ/2)|·Δθ ≈
//! 0.0033·0.3·Δθ ≈ 1e-3·Δθ; forward Euler at 0.8 of the limit *reduces* it (FTCS error
//! ∝ a²/12 − D·Δt/2). We allow 4e-3·Δθ. A factor-2 error in eq. 4 (D seen as 2D) shifts
//! the profile by ~0.1·Δθ: the test also checks that the wrong D misses by > 10× tolerance.

use hydro::{FluxLaw, HydroConfig, HydroModel, Network, OwnedNetwork, Scheme};

use crate::common::{celia_soil, erfc};

const D: f64 = 1e-6;
const A: f64 = 0.01;
const T1: f64 = 0.30;
const T2: f64 = 0.15;

fn exact(x: f64, x0: f64, t: f64, d: f64) -> f64 {
    T2 + 0.5 * (T1 - T2) * erfc((x - x0) / (2.0 * (d * t).sqrt()))
}

/// Runs a step problem along x on `net` (node coordinate given by `x_of`) and returns the
/// max error against erfc with diffusivity `d_check`.
fn run(
    net: &OwnedNetwork,
    x_of: impl Fn(usize) -> f64,
    x0: f64,
    scheme: Scheme,
    d_check: f64,
) -> f64 {
    let soil = celia_soil();
    let theta0: Vec<f64> = (0..net.node_count())
        .map(|i| if x_of(i) < x0 { T1 } else { T2 })
        .collect();
    let mut cfg = HydroConfig {
        flux_law: FluxLaw::ConstantDiffusivity { d_m2_per_s: D },
        ..Default::default()
    };
    cfg.implicit.initial_dt_s = 2.0;
    cfg.implicit.max_dt_s = 2.0;
    let mut model = HydroModel::new(net, soil, &theta0, cfg).unwrap();
    let t = 2500.0; // 2√(Dt) = 0.1 m = 10 a
    model.advance(t, scheme).unwrap();
    let mb = model.mass_balance();
    assert!(mb.relative_residual().abs() < 1e-13, "{mb}");
    (0..net.node_count())
        .map(|i| (model.theta()[i] - exact(x_of(i), x0, t, d_check)).abs())
        .fold(0.0, f64::max)
}

#[test]
fn cubic_lattice_reproduces_erfc_with_the_same_d() {
    let (nx, ny, nz) = (60, 3, 3);
    let net = OwnedNetwork::cubic_lattice(nx, ny, nz, A);
    let x_of = |i: usize| ((i % nx) as f64 + 0.5) * A;
    let x0 = 30.0 * A;
    let tol = 4e-3 * (T1 - T2);
    let err = run(&net, x_of, x0, Scheme::Explicit, D);
    println!("cubic lattice, explicit: max |θ − erfc| = {err:.3e} (tolerance {tol:.1e})");
    assert!(err < tol, "max error {err}");
    let wrong = run(&net, x_of, x0, Scheme::Explicit, 2.0 * D);
    assert!(
        wrong > 10.0 * tol,
        "a factor-2 error in D would only give {wrong}"
    );
    // The implicit scheme (Δt = 2 s, time error ~ D·Δt/a² · ... ≪ space error) agrees too.
    let err_imp = run(&net, x_of, x0, Scheme::Implicit, D);
    println!("cubic lattice, implicit: max |θ − erfc| = {err_imp:.3e}");
    assert!(err_imp < tol, "implicit max error {err_imp}");
}

#[test]
fn column_reproduces_erfc_with_the_same_d() {
    // The 1-D column (dimension 1, vertical); constant D has no gravity term.
    let n = 60;
    let net = OwnedNetwork::column(n, A, 1.0);
    let err = run(
        &net,
        |i| (i as f64 + 0.5) * A,
        30.0 * A,
        Scheme::Explicit,
        D,
    );
    println!("column: max |θ − erfc| = {err:.3e}");
    assert!(err < 4e-3 * (T1 - T2), "max error {err}");
}

#[test]
fn fixed_head_face_gives_the_dirichlet_erfc_solution() {
    // Semi-infinite column held at θ_b on its top face (a fixed-head boundary link at half a
    // spacing from the top node): θ = θ₀ + (θ_b − θ₀)·erfc(d/(2√(Dt))), d the depth below
    // the face. Same spacing and time as above; the half-cell face distance is second-order
    // accurate, so the same 4e-3·Δθ tolerance applies.
    use hydro::{BoundaryKind, BoundaryLink};
    let n = 60;
    let net = OwnedNetwork::column(n, A, 1.0);
    let soil = celia_soil();
    let theta_b = soil.theta_of_head(-0.75);
    let theta0 = 0.15;
    for scheme in [Scheme::Explicit, Scheme::Implicit] {
        let mut cfg = HydroConfig {
            flux_law: FluxLaw::ConstantDiffusivity { d_m2_per_s: D },
            ..Default::default()
        };
        cfg.implicit.initial_dt_s = 2.0;
        cfg.implicit.max_dt_s = 2.0;
        let mut m = HydroModel::new(&net, soil, &vec![theta0; n], cfg).unwrap();
        m.add_boundary(BoundaryLink {
            node: n - 1,
            kind: BoundaryKind::FixedHead { h_m: -0.75 },
            area_m2: 1.0,
            distance_m: 0.5 * A,
            face_height_m: n as f64 * A,
        })
        .unwrap();
        let t = 2500.0;
        m.advance(t, scheme).unwrap();
        let mb = m.mass_balance();
        assert!(
            mb.relative_residual().abs() < 1e-13 && mb.boundary_in_m3 > 0.0,
            "{mb}"
        );
        let err = (0..n)
            .map(|k| {
                let depth = (n as f64 - (k as f64 + 0.5)) * A;
                let exact = theta0 + (theta_b - theta0) * erfc(depth / (2.0 * (D * t).sqrt()));
                (m.theta()[k] - exact).abs()
            })
            .fold(0.0, f64::max);
        println!("fixed-head face, {scheme:?}: max |θ − erfc| = {err:.3e}");
        assert!(err < 4e-3 * (theta_b - theta0), "{scheme:?}: {err}");
    }
}
