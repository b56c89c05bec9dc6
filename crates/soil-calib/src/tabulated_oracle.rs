//! A shear-strength oracle sampled once on a μ grid and interpolated: τ_f(μ, σₙ) tabulated.
//!
//! The DEM peak strength τ_f(μ, σₙ) does not depend on water content: water enters only
//! through the μ it selects (Gu et al. 2022, sect. 2.2). Every water-content group is
//! therefore inverted against the *same* function, and sampling it once is enough:
//!
//! ```text
//! τ_ij = τ_f(μ_j, σ_i)   for μ_0 < μ_1 < … < μ_{m−1},  σ_i the lab's normal stresses
//! τ_f(μ, σ_i) ≈ τ_ij + (τ_i,j+1 − τ_ij)·(μ − μ_j)/(μ_{j+1} − μ_j),   μ_j ≤ μ ≤ μ_{j+1}
//! ```
//!
//! For the paper's 7 water contents × 3 stresses, direct inversion costs about 21 × 5 DEM
//! runs; a 10-point grid costs 30 and makes the inversion deterministic. The price is the
//! interpolation error, |Δτ| ≤ h²/8 · max|∂²τ_f/∂μ²| for grid spacing h, i.e. an error in
//! μ of about that over ∂τ_f/∂μ. [`TabulatedOracle::decreasing_segments`] lists where the
//! sampled τ_f falls as μ rises, which physics (macroscopic φ rises with particle μ) says
//! should not happen beyond noise.

use crate::inversion::ShearStrengthOracle;
use serde::{Deserialize, Serialize};

/// Relative tolerance within which a requested normal stress matches a tabulated one.
pub const STRESS_MATCH_REL: f64 = 1e-9;

/// τ_f sampled on a μ grid at a set of normal stresses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TabulatedOracle {
    mu: Vec<f64>,
    normal_stresses_pa: Vec<f64>,
    /// `tau_pa[i][j]` = τ_f(μ_j, σ_i), Pa.
    tau_pa: Vec<Vec<f64>>,
}

/// Why a table could not be built.
#[derive(Debug, thiserror::Error)]
pub enum TabulateError<E: std::error::Error + 'static> {
    /// The μ grid is unusable.
    #[error("mu_grid[{index}] = {value}: {problem}; give at least two finite μ ≥ 0 in strictly increasing order")]
    Grid {
        /// Index of the offending entry (0 if the grid is too short).
        index: usize,
        /// Its value (NaN if the grid is too short).
        value: f64,
        /// What is wrong.
        problem: &'static str,
    },
    /// A normal stress is unusable.
    #[error(
        "normal_stresses_pa[{index}] = {value}: {problem}; give distinct finite stresses > 0 Pa"
    )]
    Stress {
        /// Index of the offending entry.
        index: usize,
        /// Its value.
        value: f64,
        /// What is wrong.
        problem: &'static str,
    },
    /// A sample run failed.
    #[error("the shear test failed at μ = {mu}, σ = {normal_stress_pa} Pa: {source}")]
    Oracle {
        /// μ of the run.
        mu: f64,
        /// σₙ of the run, Pa.
        normal_stress_pa: f64,
        /// The oracle's error.
        source: E,
    },
    /// A sample run returned NaN or ±∞.
    #[error("the shear test returned τ_f = {value} at μ = {mu}, σ = {normal_stress_pa} Pa; it must be finite")]
    NonFinite {
        /// μ of the run.
        mu: f64,
        /// σₙ of the run, Pa.
        normal_stress_pa: f64,
        /// The value returned.
        value: f64,
    },
}

/// Why a lookup in the table failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableLookupError {
    /// σₙ was not one of the tabulated stresses.
    #[error(
        "σ = {normal_stress_pa} Pa was not tabulated (tabulated: {tabulated_pa:?} Pa); sample the \
         oracle at every normal stress of the lab table"
    )]
    StressNotTabulated {
        /// The stress asked for, Pa.
        normal_stress_pa: f64,
        /// The tabulated stresses, Pa.
        tabulated_pa: Vec<f64>,
    },
    /// μ outside the grid.
    #[error(
        "μ = {mu} is outside the tabulated range [{mu_min}, {mu_max}]; set the inversion bracket \
         to the grid's ends (TabulatedOracle::bracket)"
    )]
    MuOutsideGrid {
        /// μ asked for.
        mu: f64,
        /// First grid point.
        mu_min: f64,
        /// Last grid point.
        mu_max: f64,
    },
}

impl TabulatedOracle {
    /// Runs `oracle` at every (μ in `mu_grid`, σ in `normal_stresses_pa`), stress by
    /// stress, μ increasing.
    pub fn sample<O: ShearStrengthOracle>(
        oracle: &mut O,
        mu_grid: &[f64],
        normal_stresses_pa: &[f64],
    ) -> Result<Self, TabulateError<O::Error>> {
        check_grid(mu_grid)?;
        check_stresses(normal_stresses_pa)?;
        let mut tau_pa = Vec::with_capacity(normal_stresses_pa.len());
        // One row (one σₙ, every μ) per batch: the oracle may run a row's points at
        // once, and a failed row stops the sampling before the next.
        for &s in normal_stresses_pa {
            let points: Vec<(f64, f64)> = mu_grid.iter().map(|&mu| (mu, s)).collect();
            let mut row = Vec::with_capacity(mu_grid.len());
            for (&mu, t) in mu_grid.iter().zip(oracle.peak_shear_strengths_pa(&points)) {
                let t = t.map_err(|source| TabulateError::Oracle {
                    mu,
                    normal_stress_pa: s,
                    source,
                })?;
                if !t.is_finite() {
                    return Err(TabulateError::NonFinite {
                        mu,
                        normal_stress_pa: s,
                        value: t,
                    });
                }
                row.push(t);
            }
            tau_pa.push(row);
        }
        Ok(TabulatedOracle {
            mu: mu_grid.to_vec(),
            normal_stresses_pa: normal_stresses_pa.to_vec(),
            tau_pa,
        })
    }

    /// The μ grid.
    pub fn mu_grid(&self) -> &[f64] {
        &self.mu
    }

    /// The tabulated normal stresses, Pa.
    pub fn normal_stresses_pa(&self) -> &[f64] {
        &self.normal_stresses_pa
    }

    /// τ_f on the grid at the `i`-th tabulated stress, Pa (`None` past the end).
    pub fn shear_strengths_pa(&self, i: usize) -> Option<&[f64]> {
        self.tau_pa.get(i).map(Vec::as_slice)
    }

    /// (first, last) grid point: the bracket to give the inversion.
    pub fn bracket(&self) -> (f64, f64) {
        (self.mu[0], self.mu[self.mu.len() - 1])
    }

    /// Grid segments `(σ_pa, μ_j, μ_j+1)` over which the sampled τ_f decreases.
    pub fn decreasing_segments(&self) -> Vec<(f64, f64, f64)> {
        let mut out = Vec::new();
        for (i, row) in self.tau_pa.iter().enumerate() {
            for j in 0..row.len() - 1 {
                if row[j + 1] < row[j] {
                    out.push((self.normal_stresses_pa[i], self.mu[j], self.mu[j + 1]));
                }
            }
        }
        out
    }
}

fn check_grid<E: std::error::Error>(mu: &[f64]) -> Result<(), TabulateError<E>> {
    if mu.len() < 2 {
        return Err(TabulateError::Grid {
            index: 0,
            value: mu.first().copied().unwrap_or(f64::NAN),
            problem: "the grid has fewer than two points",
        });
    }
    for (index, &value) in mu.iter().enumerate() {
        if !(value.is_finite() && value >= 0.0) {
            return Err(TabulateError::Grid {
                index,
                value,
                problem: "not a finite μ ≥ 0",
            });
        }
        if index > 0 && value <= mu[index - 1] {
            return Err(TabulateError::Grid {
                index,
                value,
                problem: "not above the previous point",
            });
        }
    }
    Ok(())
}

fn check_stresses<E: std::error::Error>(s: &[f64]) -> Result<(), TabulateError<E>> {
    if s.is_empty() {
        return Err(TabulateError::Stress {
            index: 0,
            value: f64::NAN,
            problem: "no stresses given",
        });
    }
    for (index, &value) in s.iter().enumerate() {
        if !(value.is_finite() && value > 0.0) {
            return Err(TabulateError::Stress {
                index,
                value,
                problem: "not a finite stress > 0",
            });
        }
        if s[..index]
            .iter()
            .any(|&o| (o - value).abs() <= STRESS_MATCH_REL * value)
        {
            return Err(TabulateError::Stress {
                index,
                value,
                problem: "repeats an earlier stress",
            });
        }
    }
    Ok(())
}

impl ShearStrengthOracle for TabulatedOracle {
    type Error = TableLookupError;

    fn peak_shear_strength_pa(
        &mut self,
        mu: f64,
        normal_stress_pa: f64,
    ) -> Result<f64, TableLookupError> {
        let Some(i) = self
            .normal_stresses_pa
            .iter()
            .position(|&s| (s - normal_stress_pa).abs() <= STRESS_MATCH_REL * s)
        else {
            return Err(TableLookupError::StressNotTabulated {
                normal_stress_pa,
                tabulated_pa: self.normal_stresses_pa.clone(),
            });
        };
        let (mu_min, mu_max) = self.bracket();
        if !(mu >= mu_min && mu <= mu_max) {
            return Err(TableLookupError::MuOutsideGrid { mu, mu_min, mu_max });
        }
        let j = self
            .mu
            .partition_point(|&m| m <= mu)
            .saturating_sub(1)
            .min(self.mu.len() - 2);
        let row = &self.tau_pa[i];
        let t = (mu - self.mu[j]) / (self.mu[j + 1] - self.mu[j]);
        Ok(row[j] + (row[j + 1] - row[j]) * t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    /// τ_f = σ·μ²: curved, so interpolation error is visible and known.
    struct Square;
    impl ShearStrengthOracle for Square {
        type Error = Infallible;
        fn peak_shear_strength_pa(&mut self, mu: f64, s: f64) -> Result<f64, Infallible> {
            Ok(s * mu * mu)
        }
    }

    #[test]
    fn interpolates_linearly_between_samples() {
        let mut tab = TabulatedOracle::sample(&mut Square, &[0.0, 0.5, 1.0], &[100e3]).unwrap();
        // Chord of σμ² between 0.5 and 1.0 at 0.75: σ·(0.25 + 1)/2 = 62.5 kPa.
        let t = tab.peak_shear_strength_pa(0.75, 100e3).unwrap();
        assert!((t - 62.5e3).abs() < 1e-9);
        assert_eq!(tab.peak_shear_strength_pa(1.0, 100e3).unwrap(), 100e3);
        assert_eq!(tab.bracket(), (0.0, 1.0));
        assert!(tab.decreasing_segments().is_empty());
    }

    #[test]
    fn lookups_outside_the_table_are_errors_not_extrapolations() {
        let mut tab = TabulatedOracle::sample(&mut Square, &[0.1, 0.5], &[50e3, 100e3]).unwrap();
        assert_eq!(
            tab.peak_shear_strength_pa(0.3, 200e3)
                .unwrap_err()
                .to_string(),
            "σ = 200000 Pa was not tabulated (tabulated: [50000.0, 100000.0] Pa); sample the \
             oracle at every normal stress of the lab table"
        );
        assert_eq!(
            tab.peak_shear_strength_pa(0.6, 50e3)
                .unwrap_err()
                .to_string(),
            "μ = 0.6 is outside the tabulated range [0.1, 0.5]; set the inversion bracket to the \
             grid's ends (TabulatedOracle::bracket)"
        );
    }

    #[test]
    fn bad_grids_and_decreasing_strength_are_reported() {
        let e = TabulatedOracle::sample(&mut Square, &[0.1, 0.1], &[50e3]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "mu_grid[1] = 0.1: not above the previous point; give at least two finite μ ≥ 0 in \
             strictly increasing order"
        );
        let e = TabulatedOracle::sample(&mut Square, &[0.1, 0.2], &[50e3, 50e3]).unwrap_err();
        assert!(matches!(e, TabulateError::Stress { index: 1, .. }));
        struct Humped;
        impl ShearStrengthOracle for Humped {
            type Error = Infallible;
            fn peak_shear_strength_pa(&mut self, mu: f64, s: f64) -> Result<f64, Infallible> {
                Ok(s * (mu - (mu - 0.5).max(0.0) * 2.0))
            }
        }
        let tab = TabulatedOracle::sample(&mut Humped, &[0.0, 0.5, 1.0], &[1e5]).unwrap();
        assert_eq!(tab.decreasing_segments(), vec![(1e5, 0.5, 1.0)]);
    }
}
