//! Data for a chart of a μ(w) fit, for the `report` crate to draw.
//!
//! Step (4) of Gu et al. (2022) sect. 2.2: plot the friction coefficient against water
//! content and the fitted curve (their eq. 10). This module only samples; it draws
//! nothing. Points are `[w_pct, mu]` pairs.

use crate::friction_law::FrictionLaw;
use serde::{Deserialize, Serialize};

/// What a chart of the fit shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitChart {
    /// Axis label of x.
    pub x_label: String,
    /// Axis label of y.
    pub y_label: String,
    /// One point per water-content group: the μ that was fitted, `[w_pct, mu]`.
    pub group_points: Vec<[f64; 2]>,
    /// One point per lab test (the μ inverted at each normal stress), `[w_pct, mu]`.
    pub test_points: Vec<[f64; 2]>,
    /// The fitted law sampled evenly over its calibrated range, `[w_pct, mu]`.
    pub fitted_curve: Vec<[f64; 2]>,
    /// R² of the fit.
    pub r_squared: f64,
}

impl FitChart {
    /// Builds the chart data, sampling `law` at `samples` points over its range.
    pub fn new(
        group_points: Vec<[f64; 2]>,
        test_points: Vec<[f64; 2]>,
        law: &dyn FrictionLaw,
        samples: usize,
        r_squared: f64,
    ) -> Self {
        let (lo, hi) = match law.calibrated_range() {
            Some(r) => (r.min_pct, r.max_pct),
            None => group_points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p[0]), hi.max(p[0]))
                }),
        };
        FitChart {
            x_label: "water content w (%)".to_string(),
            y_label: "particle friction coefficient μ".to_string(),
            group_points,
            test_points,
            fitted_curve: sample_law(law, lo, hi, samples),
            r_squared,
        }
    }
}

/// `law` at `samples` evenly spaced water contents from `w_min_pct` to `w_max_pct`
/// (both included; one point at `w_min_pct` if `samples` is 1, none if 0 or the range is
/// not finite), as `[w_pct, mu]`. Use it to overlay another law, e.g. eq. 10.
pub fn sample_law(
    law: &dyn FrictionLaw,
    w_min_pct: f64,
    w_max_pct: f64,
    samples: usize,
) -> Vec<[f64; 2]> {
    if !(w_min_pct.is_finite() && w_max_pct.is_finite()) {
        return Vec::new();
    }
    (0..samples)
        .map(|i| {
            let w = if samples == 1 {
                w_min_pct
            } else {
                w_min_pct + (w_max_pct - w_min_pct) * i as f64 / (samples - 1) as f64
            };
            [w, law.mu_at(w / 100.0).mu]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction_law::PolynomialLaw;

    #[test]
    fn samples_eq10_at_its_ends_and_peak() {
        let s = sample_law(&PolynomialLaw::gu2022_eq10(), 5.0, 40.0, 15);
        assert_eq!(s.len(), 15);
        assert_eq!(s[0][0], 5.0);
        assert_eq!(s[14][0], 40.0);
        // w = 5 + 35·7/14 = 22.5 %, the peak 0.6081.
        assert!((s[7][0] - 22.5).abs() < 1e-12);
        assert!((s[7][1] - 0.6081).abs() < 1e-12);
    }
}
