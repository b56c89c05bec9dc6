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
//! with Δxᵢⱼ = L_ij·n̂ᵢⱼ; a tiny Tikhonov term (1e-12·trace) picks the minimum-norm
//! gradient when the neighbours span less than 3-D (a column). Boundary links do not enter
//! the fit. Eq. 7: `F = γw·I·Vᵢ`, γw = 9.8 kN/m³, with the direction either
//!
//! - [`SeepageDirection::AlongGradient`]: `F = −γw·∇H·Vᵢ` (the physical direction);
//! - [`SeepageDirection::Fixed`]: `F = γw·|∇H|·Vᵢ·d̂` (the paper's "toward the toe").

use glam::{DMat3, DVec3};

use crate::model::HydroModel;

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
        let g = &self.geo;
        let head = self.total_head_m();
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
            let tr = m.x_axis.x + m.y_axis.y + m.z_axis.z;
            if tr > 0.0 {
                let reg = m + DMat3::from_diagonal(DVec3::splat(1e-12 * tr));
                let det = reg.determinant();
                if det.is_finite() && det != 0.0 {
                    let s = reg.inverse() * b;
                    if s.is_finite() {
                        out[i] = s;
                    }
                }
            }
        }
        out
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::HydroConfig;
    use crate::network::OwnedNetwork;
    use crate::van_genuchten::VanGenuchtenParams;

    #[test]
    fn gradient_of_hydrostatic_column_is_zero_and_of_uniform_theta_is_ez() {
        let soil = VanGenuchtenParams {
            theta_r: 0.1,
            theta_s: 0.4,
            alpha_per_m: 2.0,
            n: 2.0,
            m: None,
            ks_m_per_s: 1e-5,
        }
        .build()
        .unwrap();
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
}
