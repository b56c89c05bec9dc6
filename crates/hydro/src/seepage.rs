//! Seepage force per node (eqs. 7–8).
//!
//! Total head `H = z + h(θ)` (eq. 8 with the velocity head neglected; h is already a head
//! in m, the paper's h/γw). The hydraulic gradient at node i is the least-squares fit of
//! the neighbour differences,
//!
//! ```text
//! ∇Hᵢ = argmin_g Σⱼ (Hⱼ − Hᵢ − g·Δxᵢⱼ)²  ⇒  (Σⱼ Δx Δxᵀ) g = Σⱼ Δx (Hⱼ − Hᵢ),
//! ```
//!
//! with Δxᵢⱼ = L_ij·n̂ᵢⱼ, solved by the pseudo-inverse of the symmetric 3×3 matrix
//! (Jacobi eigen-decomposition): directions whose eigenvalue is below
//! [`GRADIENT_CUTOFF`] × the largest are not spanned by the neighbours and get no
//! gradient. A node whose neighbours lie almost on a line or a plane (one or two
//! contacts, common at the surface of a packing) would otherwise get an enormous
//! gradient across the direction nobody measures — and an enormous seepage force.
//! Boundary links do not enter the fit. Eq. 7: `F = γw·I·Vᵢ`, γw = 9.8 kN/m³, with the direction either
//!
//! - [`SeepageDirection::AlongGradient`]: `F = −γw·∇H·Vᵢ` (the physical direction);
//! - [`SeepageDirection::Fixed`]: `F = γw·|∇H|·Vᵢ·d̂` (the paper's "toward the toe").

use glam::{DMat3, DVec3};

use crate::model::HydroModel;

/// Relative eigenvalue below which a direction counts as not spanned by a node's
/// neighbours in the gradient fit (dimensionless). 1e-2: a direction measured with a
/// tenth of the typical lever arm is left out rather than amplified a hundredfold.
pub const GRADIENT_CUTOFF: f64 = 1e-2;

/// Unit weight of water γw, N/m³ (the paper's 9.8 kN/m³).
pub const GAMMA_W_N_PER_M3: f64 = 9800.0;

/// Direction of the seepage force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeepageDirection {
    /// Along −∇H, the physical direction.
    AlongGradient,
    /// A fixed direction (normalised on use), magnitude γw·|∇H|·V: the paper's choice.
    Fixed(DVec3),
}

impl HydroModel {
    /// Least-squares gradient of the total head per node (dimensionless, m/m).
    pub fn hydraulic_gradients(&self) -> Vec<DVec3> {
        self.gradients_of(&self.total_head_m())
    }

    /// Least-squares gradient of a per-node field (per m) by the fit of the module doc.
    pub(crate) fn gradients_of(&self, head: &[f64]) -> Vec<DVec3> {
        let g = &self.geo;
        let n = head.len();
        let mut out = vec![DVec3::ZERO; n];
        for i in 0..n {
            let mut m = DMat3::ZERO;
            let mut b = DVec3::ZERO;
            for p in g.adj_start[i] as usize..g.adj_start[i + 1] as usize {
                let e = g.adj_edge[p] as usize;
                let (d, other) = if g.edge_i[e] as usize == i {
                    (g.edge_offset_m[e], g.edge_j[e] as usize)
                } else {
                    (-g.edge_offset_m[e], g.edge_i[e] as usize)
                };
                m += outer(d, d);
                b += d * (head[other] - head[i]);
            }
            let s = pseudo_inverse_solve(m, b, GRADIENT_CUTOFF);
            if s.is_finite() {
                out[i] = s;
            }
        }
        out
    }

    /// The force of the pore water on each node when the node's weight already includes
    /// its water (m = ρ_dry V_s + ρ_w θ V), N:
    ///
    /// ```text
    /// F = −γw ∇(Se·h) V
    /// ```
    ///
    /// the gradient of the pore-water pressure γw·h weighted by the effective
    /// saturation (Bishop's χ = Se), over the equivalent volume. It is the form eq. 7 must
    /// take to be consistent with wet weights: in a hydrostatic saturated body it is the
    /// buoyancy γw V upward, under unit-gradient drainage at uniform θ it is zero (the
    /// water's weight is already carried by the particle), and it stays bounded in dry
    /// soil (Se·|h| → 0 as Se → 0 for van Genuchten soils with m·n > 1). Eq. 7 as printed
    /// ([`HydroModel::seepage_forces_n`]) adds γw·I·V on top of the wet weight, which under
    /// gravity drainage (I ≈ 1) is a second copy of a saturated volume's water weight.
    pub fn pore_pressure_forces_n(&self) -> Vec<DVec3> {
        self.bishop_pressure_field()
            .1
            .iter()
            .zip(&self.geo.volume_m3)
            .map(|(g, &v)| -*g * v)
            .collect()
    }

    /// Seepage force per node, N (eq. 7).
    pub fn seepage_forces_n(&self, direction: SeepageDirection) -> Vec<DVec3> {
        let grads = self.hydraulic_gradients();
        let dir = match direction {
            SeepageDirection::Fixed(d) => Some(d.normalize_or_zero()),
            SeepageDirection::AlongGradient => None,
        };
        grads
            .iter()
            .zip(&self.geo.volume_m3)
            .map(|(g, &v)| match dir {
                None => -*g * (GAMMA_W_N_PER_M3 * v),
                Some(d) => d * (GAMMA_W_N_PER_M3 * g.length() * v),
            })
            .collect()
    }
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Eigenvalues and eigenvectors (columns) of a symmetric 3×3 matrix by cyclic Jacobi
/// rotations (converges quadratically; a few sweeps reach round-off).
fn symmetric_eigen(m: DMat3) -> ([f64; 3], DMat3) {
    let mut a = [
        [m.x_axis.x, m.y_axis.x, m.z_axis.x],
        [m.x_axis.y, m.y_axis.y, m.z_axis.y],
        [m.x_axis.z, m.y_axis.z, m.z_axis.z],
    ];
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..32 {
        let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        let diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        if off <= 1e-30 * diag || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let vecs = DMat3::from_cols(
        DVec3::new(v[0][0], v[1][0], v[2][0]),
        DVec3::new(v[0][1], v[1][1], v[2][1]),
        DVec3::new(v[0][2], v[1][2], v[2][2]),
    );
    ([a[0][0], a[1][1], a[2][2]], vecs)
}

/// x = M⁺ b for symmetric positive semi-definite M, with eigenvalues below
/// `rel_cutoff` × the largest treated as zero.
fn pseudo_inverse_solve(m: DMat3, b: DVec3, rel_cutoff: f64) -> DVec3 {
    let (vals, vecs) = symmetric_eigen(m);
    let max = vals.iter().copied().fold(0.0, f64::max);
    if max.is_nan() || max <= 0.0 {
        return DVec3::ZERO;
    }
    let mut x = DVec3::ZERO;
    for k in 0..3 {
        if vals[k] > rel_cutoff * max {
            let u = vecs.col(k);
            x += u * (u.dot(b) / vals[k]);
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loam-like soil for the gradient tests.
    fn test_soil() -> crate::van_genuchten::VanGenuchten {
        VanGenuchtenParams {
            theta_r: 0.1,
            theta_s: 0.4,
            alpha_per_m: 2.0,
            n: 2.0,
            m: None,
            ks_m_per_s: 1e-5,
            air_entry_m: None,
        }
        .build()
        .unwrap()
    }

    #[test]
    fn pseudo_inverse_solves_full_rank_and_drops_unspanned_directions() {
        // Full rank: an SPD matrix and its exact solution.
        let m = DMat3::from_cols(
            DVec3::new(4.0, 1.0, 0.5),
            DVec3::new(1.0, 3.0, 0.2),
            DVec3::new(0.5, 0.2, 2.0),
        );
        let x = DVec3::new(0.3, -1.2, 2.5);
        let got = pseudo_inverse_solve(m, m * x, 1e-2);
        assert!((got - x).length() < 1e-12, "{got}");
        // Two neighbours almost on a line: d1 = (1, 0, 0), d2 = (1, 1e-3, 0), true gradient
        // (1, 0, 0) and a head error of 1e-3 on d2. Inverting the full matrix puts
        // 1e-3 / 1e-3 = 1 of gradient across the line nobody measures; the cutoff drops
        // that direction and keeps the measured one.
        // A third neighbour along z (no head change) makes the matrix invertible.
        let (d1, d2) = (DVec3::X, DVec3::new(1.0, 1e-3, 0.0));
        let mm = outer(d1, d1) + outer(d2, d2) + outer(DVec3::Z, DVec3::Z);
        let b = d1 * 1.0 + d2 * (1.0 + 1e-3);
        let full = mm.inverse() * b;
        assert!(full.y.abs() > 0.5, "the full inverse amplifies: {full}");
        let g = pseudo_inverse_solve(mm, b, 1e-2);
        assert!(
            (g.x - 1.0).abs() < 1e-3 && g.y.abs() < 1e-2 && g.z == 0.0,
            "{g}"
        );
        // Nothing spanned: zero.
        assert_eq!(
            pseudo_inverse_solve(DMat3::ZERO, DVec3::X, 1e-2),
            DVec3::ZERO
        );
    }
    use crate::model::HydroConfig;
    use crate::network::OwnedNetwork;
    use crate::van_genuchten::VanGenuchtenParams;

    #[test]
    fn gradient_of_hydrostatic_column_is_zero_and_of_uniform_theta_is_ez() {
        let soil = test_soil();
        let net = OwnedNetwork::column(10, 0.1, 1.0);
        // Uniform θ: H = z + const, ∇H = e_z, force along −e_z of γw·V.
        let model = HydroModel::new(&net, soil, &[0.25; 10], HydroConfig::default()).unwrap();
        for g in model.hydraulic_gradients() {
            assert!((g - DVec3::Z).length() < 1e-9, "{g}");
        }
        let f = model.seepage_forces_n(SeepageDirection::AlongGradient);
        assert!((f[3] + DVec3::Z * GAMMA_W_N_PER_M3 * 0.1).length() < 1e-6);
        let toe = DVec3::new(1.0, 0.0, -1.0);
        let f = model.seepage_forces_n(SeepageDirection::Fixed(toe));
        assert!((f[3] - toe.normalize() * GAMMA_W_N_PER_M3 * 0.1).length() < 1e-6);
        // Hydrostatic: h = -z + c ⇒ H = c, no force.
        let theta: Vec<f64> = (0..10)
            .map(|k| soil.theta_of_head(-0.5 - (k as f64 + 0.5) * 0.1))
            .collect();
        let model = HydroModel::new(&net, soil, &theta, HydroConfig::default()).unwrap();
        for f in model.seepage_forces_n(SeepageDirection::AlongGradient) {
            assert!(f.length() < 1e-6, "{f}");
        }
    }

    #[test]
    fn pore_pressure_force_vanishes_at_uniform_theta_and_follows_the_pressure_gradient() {
        let soil = test_soil();
        let net = OwnedNetwork::column(10, 0.1, 1.0);
        // Uniform θ: the pressure is uniform, so no force, however fast the water drains
        // (eq. 7 as printed gives γw·V downward here).
        let model = HydroModel::new(&net, soil, &[0.25; 10], HydroConfig::default()).unwrap();
        for f in model.pore_pressure_forces_n() {
            assert!(f.length() < 1e-9, "{f}");
        }
        // Hydrostatic suction profile h = −0.5 − z: interior nodes of a column see the
        // central difference of Se·h, times −γw·V (V = 0.1 m³ here), pointing up where
        // Se·h grows downward.
        let theta: Vec<f64> = (0..10)
            .map(|k| soil.theta_of_head(-0.5 - (k as f64 + 0.5) * 0.1))
            .collect();
        let model = HydroModel::new(&net, soil, &theta, HydroConfig::default()).unwrap();
        let phi = |t: f64| soil.effective_saturation(t) * soil.head_m(t);
        let f = model.pore_pressure_forces_n();
        for k in 1..9 {
            let dphi_dz = (phi(theta[k + 1]) - phi(theta[k - 1])) / 0.2;
            let expect = -dphi_dz * GAMMA_W_N_PER_M3 * 0.1;
            assert!(
                (f[k].z - expect).abs() < 1e-9 * expect.abs().max(1.0),
                "node {k}: {} vs {expect}",
                f[k].z
            );
            assert!(
                f[k].z > 0.0,
                "drier above: the suction pulls the node up ({})",
                f[k].z
            );
            assert!(f[k].truncate().length() < 1e-12);
        }
    }
}
