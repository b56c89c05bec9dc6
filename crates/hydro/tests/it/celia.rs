//! The Celia, Bouloutas & Zarba (1990) infiltration problem against an independent
//! fine-grid finite-volume solution written here.
//!
//! Problem: van Genuchten soil α = 0.0335 1/cm, n = 2, θs = 0.368, θr = 0.102,
//! Ks = 0.00922 cm/s; 100 cm column, initial h = −1000 cm, top h = −75 cm, bottom
//! h = −1000 cm (Celia's), 1 day.
//!
//! Reference: a vertex-centred finite-difference/finite-volume solver in h (nodes on the
//! boundaries, Dirichlet nodes), Celia's modified Picard, tridiagonal Thomas solve,
//! constitutive laws written here in head form — no code shared with hydro. Our network
//! (cell-centred, θ state, CG solve) at 4, 2 and 1 cm must converge to it.

use hydro::column::{ColumnBottom, ColumnConfig, ColumnFluxLaw, ColumnInitial, ColumnTop};
use hydro::{ConductivityMean, Scheme, VanGenuchtenParams};

const TS: f64 = 0.368;
const TR: f64 = 0.102;
const ALPHA: f64 = 3.35; // 1/m
const N: f64 = 2.0;
const M: f64 = 0.5;
const KS: f64 = 9.22e-5; // m/s
const H0: f64 = -10.0;
const HTOP: f64 = -0.75;
const L: f64 = 1.0;
const T_END: f64 = 86_400.0;

fn se(h: f64) -> f64 {
    if h >= 0.0 {
        1.0
    } else {
        (1.0 + (ALPHA * -h).powf(N)).powf(-M)
    }
}
fn theta(h: f64) -> f64 {
    TR + (TS - TR) * se(h)
}
fn cap(h: f64) -> f64 {
    let a = ALPHA * -h;
    (TS - TR) * ALPHA * N * M * a.powf(N - 1.0) * (1.0 + a.powf(N)).powf(-M - 1.0)
}
fn cond(h: f64) -> f64 {
    let s = se(h);
    KS * s.sqrt() * (1.0 - (1.0 - s.powf(1.0 / M)).powf(M)).powi(2)
}

/// Reference solution: θ at nodes z_k = k·L/cells, k = 0..=cells, after T_END.
fn reference(cells: usize, dt: f64) -> Vec<f64> {
    let dz = L / cells as f64;
    let np = cells + 1;
    let mut h = vec![H0; np];
    h[cells] = HTOP;
    let (mut a, mut b, mut c, mut r) = (vec![0.0; np], vec![0.0; np], vec![0.0; np], vec![0.0; np]);
    let steps = (T_END / dt).round() as usize;
    for _ in 0..steps {
        let th_n: Vec<f64> = h.iter().map(|&x| theta(x)).collect();
        let mut hm = h.clone();
        for _iter in 0..100 {
            let k: Vec<f64> = hm.iter().map(|&x| cond(x)).collect();
            for i in 1..cells {
                let kp = 0.5 * (k[i] + k[i + 1]);
                let km = 0.5 * (k[i] + k[i - 1]);
                let ci = cap(hm[i]);
                a[i] = -km / (dz * dz);
                c[i] = -kp / (dz * dz);
                b[i] = ci / dt + (kp + km) / (dz * dz);
                r[i] = (kp * (hm[i + 1] - hm[i]) - km * (hm[i] - hm[i - 1])) / (dz * dz)
                    + (kp - km) / dz
                    - (theta(hm[i]) - th_n[i]) / dt;
            }
            // Thomas algorithm on interior nodes 1..cells-1 (δ = 0 on the Dirichlet nodes).
            let mut cp = vec![0.0; np];
            let mut dp = vec![0.0; np];
            for i in 1..cells {
                let denom = b[i] - if i > 1 { a[i] * cp[i - 1] } else { 0.0 };
                cp[i] = c[i] / denom;
                dp[i] = (r[i] - if i > 1 { a[i] * dp[i - 1] } else { 0.0 }) / denom;
            }
            let mut delta = vec![0.0; np];
            for i in (1..cells).rev() {
                delta[i] = dp[i]
                    - if i + 1 < cells {
                        cp[i] * delta[i + 1]
                    } else {
                        0.0
                    };
            }
            let mut worst: f64 = 0.0;
            for i in 1..cells {
                hm[i] += delta[i];
                worst = worst.max(delta[i].abs());
            }
            if worst < 1e-9 {
                break;
            }
        }
        h = hm;
    }
    h.iter().map(|&x| theta(x)).collect()
}

/// Linear interpolation of the reference at height z.
fn interp(reference: &[f64], z: f64) -> f64 {
    let cells = reference.len() - 1;
    let s = z / L * cells as f64;
    let k = (s.floor() as usize).min(cells - 1);
    let f = s - k as f64;
    reference[k] * (1.0 - f) + reference[k + 1] * f
}

/// Our network column at `spacing_m`: (z, θ) per node and the mass-balance residual.
fn network(spacing_m: f64) -> (Vec<(f64, f64)>, f64) {
    let cfg = ColumnConfig {
        soil: VanGenuchtenParams {
            theta_r: TR,
            theta_s: TS,
            alpha_per_m: ALPHA,
            n: N,
            m: None,
            ks_m_per_s: KS,
            air_entry_m: None,
        },
        length_m: L,
        spacing_m,
        initial: ColumnInitial::Head(H0),
        top: ColumnTop::Head(HTOP),
        bottom: ColumnBottom::Head(H0),
        flux_law: ColumnFluxLaw::Richards,
        scheme: Scheme::Implicit,
        output_times_s: vec![T_END],
        conductivity_mean: ConductivityMean::Arithmetic,
        max_dt_s: Some(10.0),
        specific_storage_per_m: None,
        source: "celia test".into(),
    };
    let out = cfg.run().unwrap();
    (
        out.rows.iter().map(|r| (r.z_m, r.theta)).collect(),
        out.mass_balance.relative_residual(),
    )
}

/// L1 error ∫|θ − θ_ref| dz, m of water.
fn l1(profile: &[(f64, f64)], reference: &[f64], dz: f64) -> f64 {
    profile
        .iter()
        .map(|&(z, t)| (t - interp(reference, z)).abs() * dz)
        .sum()
}

#[test]
fn richards_column_converges_to_the_celia_reference() {
    let fine = reference(800, 10.0);
    let half = reference(400, 10.0);
    let half_coarse_dt = reference(400, 20.0);
    // The reference's own errors: grid (400 vs 800 cells) and time step (20 s vs 10 s).
    let ref_grid: f64 = (0..=400)
        .map(|k| (half[k] - fine[2 * k]).abs() * (L / 400.0))
        .sum();
    let ref_time: f64 = (0..=400)
        .map(|k| (half[k] - half_coarse_dt[k]).abs() * (L / 400.0))
        .sum();
    let infiltrated: f64 = (0..800)
        .map(|k| 0.5 * (fine[k] + fine[k + 1]) * (L / 800.0))
        .sum::<f64>()
        - theta(H0) * L;
    let mut errors = Vec::new();
    for spacing in [0.04, 0.02, 0.01] {
        let (profile, resid) = network(spacing);
        assert!(resid.abs() < 1e-12, "mass balance residual {resid}");
        let e = l1(&profile, &fine, spacing);
        println!(
            "Celia: spacing {:.0} cm: L1 error {:.4e} m of water ({:.2} % of the {:.4} m infiltrated)",
            spacing * 100.0,
            e,
            100.0 * e / infiltrated,
            infiltrated
        );
        errors.push(e);
    }
    println!("Celia: reference error estimates: grid {ref_grid:.3e} m, time step {ref_time:.3e} m");
    // The reference must be much more accurate than what it measures (5x margin), else the
    // refinement below would measure the reference.
    assert!(
        ref_grid < 0.2 * errors[2] && ref_time < 0.2 * errors[2],
        "reference not converged enough"
    );
    // Convergence: the sharp wetting front makes the scheme first order at worst (second
    // order in smooth parts); 1.8 = 2^0.85 per halving accepts a pre-asymptotic first order.
    for k in 1..errors.len() {
        let ratio = errors[k - 1] / errors[k];
        println!("Celia: error ratio {:.2}", ratio);
        assert!(
            ratio > 1.8,
            "error did not drop with refinement: {errors:?}"
        );
    }
}
