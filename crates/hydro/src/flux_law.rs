//! Flux laws along one edge: the paper's diffusion law (eqs. 2, 4–6) and Richards' law.
//!
//! Both give the volume rate Q (m³/s) flowing from node j into node i along an edge of
//! length L_ij = L_ic + L_jc. With `w_i = k·Vᵢ / Σ_c L_ic` (eq. 4 without D, m²; see
//! [`crate::network`]):
//!
//! - **`Paper`** (eqs. 4–6, with the typo of eq. 5 fixed to a harmonic mean):
//!   `d_ic = D(θᵢ)·w_i`, `d_ij = 2·d_ic·d_jc / (d_ic + d_jc)`, `Q = d_ij·(θⱼ − θᵢ) / L_ij`.
//!   Pure diffusion: water never drains under its own weight.
//! - **`Richards`** (the default): `Q = K_ij · G_ij · (Hⱼ − Hᵢ)`, `H = z + h(θ)` the total
//!   head and `G_ij = 2·w_i·w_j / (w_i + w_j) / L_ij` (m) the edge's geometric conductance.
//!   Since D·∇θ = K·∇h, this is the paper's diffusion plus the gravity term K·Δz/L, written
//!   in head form so that flow always runs from high to low total head and stays defined at
//!   saturation. The interface conductivity K_ij is the arithmetic mean of K(θᵢ) and K(θⱼ)
//!   by default ([`ConductivityMean`]); the harmonic mean is zero as soon as one side is at
//!   θr and so blocks infiltration into dry soil.
//! - **`ConstantDiffusivity`**: the paper's law with D fixed (verification against the
//!   continuum diffusion equation).
//!
//! On a cubic lattice of spacing a with wall contacts counted (Σ_c L_ic = 6·a/2 = 3a,
//! Vᵢ = a³), `w = 3a³/3a = a²` and `G = a`, so `dθᵢ/dt = (D/a²)·Σⱼ(θⱼ − θᵢ)`: the continuum
//! diffusion equation with the same D. This is why the factor 3 of eq. 4 is the dimension
//! count (a column of cross-section A has k = 1, `w = A`, `G = A/a`).

use serde::{Deserialize, Serialize};

/// How the interface conductivity K_ij of the `richards` law is formed from the two nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ConductivityMean {
    /// (Kᵢ + Kⱼ)/2 — the default; lets water enter dry soil.
    #[default]
    Arithmetic,
    /// 2KᵢKⱼ/(Kᵢ + Kⱼ) — blocks flow into a node at θr (K = 0).
    Harmonic,
    /// √(KᵢKⱼ) — between the two; also blocks flow into a node at θr.
    Geometric,
    /// K of the node with the higher total head (upstream weighting) — robust for
    /// infiltration fronts, first-order accurate.
    Upstream,
}

impl ConductivityMean {
    /// The interface conductivity for nodes with conductivities `ki`, `kj` and total heads
    /// `hi`, `hj` (m/s).
    #[inline]
    pub fn combine(self, ki: f64, kj: f64, hi: f64, hj: f64) -> f64 {
        match self {
            Self::Arithmetic => 0.5 * (ki + kj),
            Self::Harmonic => {
                let s = ki + kj;
                if s > 0.0 {
                    2.0 * ki * kj / s
                } else {
                    0.0
                }
            }
            Self::Geometric => (ki * kj).sqrt(),
            Self::Upstream => {
                if hi >= hj {
                    ki
                } else {
                    kj
                }
            }
        }
    }
}

/// The flux law used on every edge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FluxLaw {
    /// Eqs. 4–6 of Gu et al. (2022) with D(θ) of eq. 3 and the harmonic mean of eq. 5.
    Paper,
    /// Head-form Richards flux with gravity, the given interface conductivity mean.
    Richards {
        /// Interface conductivity weighting (default arithmetic).
        mean: ConductivityMean,
    },
    /// Eqs. 4–6 with a constant diffusivity, m²/s (verification only).
    ConstantDiffusivity {
        /// The diffusivity D, m²/s.
        d_m2_per_s: f64,
    },
}

impl Default for FluxLaw {
    fn default() -> Self {
        Self::Richards {
            mean: ConductivityMean::Arithmetic,
        }
    }
}

/// The harmonic mean 2ab/(a+b), 0 when both vanish (eq. 5).
#[inline]
pub fn harmonic_mean(a: f64, b: f64) -> f64 {
    let s = a + b;
    if s > 0.0 {
        2.0 * a * b / s
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn means_are_ordered_and_harmonic_blocks_dry_soil() {
        let (a, b) = (1e-5, 1e-7);
        let ar = ConductivityMean::Arithmetic.combine(a, b, 0.0, 0.0);
        let ge = ConductivityMean::Geometric.combine(a, b, 0.0, 0.0);
        let ha = ConductivityMean::Harmonic.combine(a, b, 0.0, 0.0);
        assert!(ar > ge && ge > ha);
        assert_eq!(ConductivityMean::Harmonic.combine(a, 0.0, 0.0, 0.0), 0.0);
        assert_eq!(ConductivityMean::Geometric.combine(a, 0.0, 0.0, 0.0), 0.0);
        assert_eq!(
            ConductivityMean::Arithmetic.combine(a, 0.0, 0.0, 0.0),
            0.5 * a
        );
        assert_eq!(ConductivityMean::Upstream.combine(a, b, 1.0, 0.0), a);
        assert_eq!(ConductivityMean::Upstream.combine(a, b, 0.0, 1.0), b);
        assert_eq!(harmonic_mean(0.0, 0.0), 0.0);
        assert_eq!(harmonic_mean(2.0, 2.0), 2.0);
    }
}
