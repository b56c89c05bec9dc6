//! Least-squares polynomial fit y ≈ Σₖ aₖ·xᵏ, k = 0..=d, of points (xᵢ, yᵢ).
//!
//! Used for step (5) of Gu et al. (2022) sect. 2.2: fitting μ(w) to the inverted friction
//! coefficients of each water-content group, which gave their eq. 10 for d = 2.
//!
//! ## Method
//!
//! 1. Centre and scale the abscissa onto [−1, 1]: t = (x − x̄)/s with
//!    x̄ = (x_min + x_max)/2 and s = (x_max − x_min)/2. A Vandermonde matrix in raw w
//!    (5–40 %) has columns 1, w, w², … differing by orders of magnitude; in t they do not.
//! 2. Solve min ‖V b − y‖₂ with Vᵢₖ = tᵢᵏ by Householder QR: V = Q R, then R b = Qᵀ y by
//!    back substitution. QR never forms VᵀV, so it loses half as many digits as the
//!    normal equations (condition κ(V) rather than κ(V)²).
//! 3. Expand to raw coefficients, aⱼ = Σ_{k≥j} bₖ · C(k, j) · (−x̄)^(k−j) / sᵏ.
//! 4. Residuals rᵢ = yᵢ − p(xᵢ) (evaluated in t), R² = 1 − Σ rᵢ² / Σ (yᵢ − ȳ)²; when all
//!    yᵢ are equal Σ (yᵢ − ȳ)² = 0 and R² is reported as 1 (the constant term fits it).
//!
//! A fit of degree d needs d + 1 distinct abscissae; with fewer the problem is singular and
//! [`PolyFitError::TooFewDistinct`] says so before any arithmetic.
//!
//! **Why no crate:** the problem is a few points and d ≤ ~5, i.e. a 60-line routine; a
//! linear-algebra crate (nalgebra, faer) would be the largest dependency of the workspace
//! and a long compile on 2 shared cores for no gain in accuracy.

use serde::{Deserialize, Serialize};

/// |R_kk| / max |R_jj| below which a column is treated as dependent on the others.
/// Only reached for near-coincident abscissae; exactly repeated ones are caught earlier.
pub const RANK_TOLERANCE: f64 = 1e-12;

/// Result of [`polyfit()`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolyFit {
    /// Coefficients in x, lowest degree first: p(x) = Σ aₖ·xᵏ.
    pub coefficients: Vec<f64>,
    /// Centre x̄ of the scaled abscissa t = (x − x̄)/s.
    pub centre: f64,
    /// Scale s of the scaled abscissa (1 if all x are equal).
    pub scale: f64,
    /// Coefficients in t, lowest degree first (better conditioned for evaluation).
    pub scaled_coefficients: Vec<f64>,
    /// yᵢ − p(xᵢ), in the order of the input points.
    pub residuals: Vec<f64>,
    /// Coefficient of determination, 1 − SS_res/SS_tot (1 if SS_tot = 0).
    pub r_squared: f64,
    /// √(Σ rᵢ²/n).
    pub rms_residual: f64,
}

impl PolyFit {
    /// The fitted degree d.
    pub fn degree(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// p(x), evaluated in the scaled abscissa by Horner's rule.
    pub fn eval(&self, x: f64) -> f64 {
        let t = (x - self.centre) / self.scale;
        horner(&self.scaled_coefficients, t)
    }
}

fn horner(coefficients: &[f64], t: f64) -> f64 {
    coefficients.iter().rev().fold(0.0, |acc, c| acc * t + c)
}

/// Why a fit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolyFitError {
    /// x and y differ in length.
    #[error("{x_len} abscissae but {y_len} ordinates; give one y per x")]
    LengthMismatch {
        /// Number of x values.
        x_len: usize,
        /// Number of y values.
        y_len: usize,
    },
    /// Fewer points than coefficients.
    #[error(
        "a degree-{degree} fit needs at least {} points, got {points}; lower the degree or add points",
        .degree + 1
    )]
    TooFewPoints {
        /// Points given.
        points: usize,
        /// Degree asked for.
        degree: usize,
    },
    /// A NaN or infinite value.
    #[error("point {index}: {axis} = {value} is not finite; remove the point or correct it")]
    NonFinite {
        /// 0-based index of the point.
        index: usize,
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// The value.
        value: f64,
    },
    /// Fewer distinct abscissae than coefficients: the least-squares problem is singular.
    #[error(
        "only {distinct} distinct abscissae: a degree-{degree} fit needs {} and is singular \
         otherwise; lower the degree or add points at other abscissae",
        .degree + 1
    )]
    TooFewDistinct {
        /// Distinct x values.
        distinct: usize,
        /// Degree asked for.
        degree: usize,
    },
    /// The abscissae are distinct but so close that the problem is numerically singular.
    #[error(
        "the fit is numerically singular at coefficient {column} (|R_kk|/max|R_jj| = {ratio:e}); \
         the abscissae are too close together for degree {degree}: lower the degree"
    )]
    IllConditioned {
        /// Index of the dependent column.
        column: usize,
        /// |R_kk| / max |R_jj|.
        ratio: f64,
        /// Degree asked for.
        degree: usize,
    },
}

/// Least-squares fit of a polynomial of `degree` to the points (`x[i]`, `y[i]`).
pub fn polyfit(x: &[f64], y: &[f64], degree: usize) -> Result<PolyFit, PolyFitError> {
    if x.len() != y.len() {
        return Err(PolyFitError::LengthMismatch {
            x_len: x.len(),
            y_len: y.len(),
        });
    }
    let m = x.len();
    let n = degree + 1;
    if m < n {
        return Err(PolyFitError::TooFewPoints { points: m, degree });
    }
    for (index, (&xi, &yi)) in x.iter().zip(y).enumerate() {
        if !xi.is_finite() {
            return Err(PolyFitError::NonFinite {
                index,
                axis: "x",
                value: xi,
            });
        }
        if !yi.is_finite() {
            return Err(PolyFitError::NonFinite {
                index,
                axis: "y",
                value: yi,
            });
        }
    }
    let mut sorted = x.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    if sorted.len() < n {
        return Err(PolyFitError::TooFewDistinct {
            distinct: sorted.len(),
            degree,
        });
    }
    let (x_min, x_max) = (sorted[0], sorted[sorted.len() - 1]);
    let centre = 0.5 * (x_min + x_max);
    let half = 0.5 * (x_max - x_min);
    let scale = if half > 0.0 { half } else { 1.0 };
    let t: Vec<f64> = x.iter().map(|&xi| (xi - centre) / scale).collect();

    // Column-major Vandermonde matrix in t: a[k*m + i] = t_i^k.
    let mut a = vec![0.0; m * n];
    for i in 0..m {
        let mut p = 1.0;
        for k in 0..n {
            a[k * m + i] = p;
            p *= t[i];
        }
    }
    let mut qty = y.to_vec();
    let mut diag = vec![0.0; n];
    let mut v = vec![0.0; m];
    for k in 0..n {
        let col = &a[k * m..(k + 1) * m];
        let norm = col[k..].iter().map(|c| c * c).sum::<f64>().sqrt();
        let alpha = if col[k] > 0.0 { -norm } else { norm };
        diag[k] = alpha;
        if norm == 0.0 {
            continue;
        }
        // Householder vector v = col[k..] − α e₁; H = I − 2 v vᵀ / (vᵀ v).
        v[k..].copy_from_slice(&col[k..]);
        v[k] -= alpha;
        let vtv: f64 = v[k..].iter().map(|c| c * c).sum();
        if vtv == 0.0 {
            continue;
        }
        for j in k..n {
            let cj = &mut a[j * m..(j + 1) * m];
            let s = 2.0 * (k..m).map(|i| v[i] * cj[i]).sum::<f64>() / vtv;
            for i in k..m {
                cj[i] -= s * v[i];
            }
        }
        let s = 2.0 * (k..m).map(|i| v[i] * qty[i]).sum::<f64>() / vtv;
        for i in k..m {
            qty[i] -= s * v[i];
        }
    }
    let max_diag = diag.iter().fold(0.0_f64, |acc, d| acc.max(d.abs()));
    for (column, d) in diag.iter().enumerate() {
        let ratio = d.abs() / max_diag;
        if ratio.is_nan() || ratio <= RANK_TOLERANCE {
            return Err(PolyFitError::IllConditioned {
                column,
                ratio,
                degree,
            });
        }
    }
    // Back substitution R b = Qᵀy; R's diagonal is `diag`, above it a[j*m + k], k < j.
    let mut b = vec![0.0; n];
    for k in (0..n).rev() {
        let mut s = qty[k];
        for j in k + 1..n {
            s -= a[j * m + k] * b[j];
        }
        b[k] = s / diag[k];
    }

    // Raw coefficients a_j = Σ_{k≥j} b_k C(k, j) (−x̄)^(k−j) / s^k.
    let mut raw = vec![0.0; n];
    for k in 0..n {
        let bk = b[k] / scale.powi(k as i32);
        let mut binom = 1.0; // C(k, j), starting at j = k
        for j in (0..=k).rev() {
            raw[j] += bk * binom * (-centre).powi((k - j) as i32);
            // C(k, j−1) = C(k, j) · j / (k − j + 1)
            binom = binom * j as f64 / (k - j + 1) as f64;
        }
    }

    let residuals: Vec<f64> = t
        .iter()
        .zip(y)
        .map(|(&ti, &yi)| yi - horner(&b, ti))
        .collect();
    let ss_res: f64 = residuals.iter().map(|r| r * r).sum();
    let y_mean = y.iter().sum::<f64>() / m as f64;
    let ss_tot: f64 = y.iter().map(|yi| (yi - y_mean) * (yi - y_mean)).sum();
    let r_squared = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    Ok(PolyFit {
        coefficients: raw,
        centre,
        scale,
        scaled_coefficients: b,
        rms_residual: (ss_res / m as f64).sqrt(),
        residuals,
        r_squared,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_eq10_from_its_seven_exact_points() {
        let w = [5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0];
        let mu: Vec<f64> = w
            .iter()
            .map(|w| -0.0004 * w * w + 0.018 * w + 0.4056)
            .collect();
        let fit = polyfit(&w, &mu, 2).unwrap();
        let expected = [0.4056, 0.018, -0.0004];
        for (a, e) in fit.coefficients.iter().zip(expected) {
            assert!((a - e).abs() < 1e-10, "{:?}", fit.coefficients);
        }
        assert!(fit.r_squared > 1.0 - 1e-12);
        assert!(fit.rms_residual < 1e-14);
    }

    #[test]
    fn straight_line_through_two_points_is_exact() {
        let fit = polyfit(&[1.0, 3.0], &[2.0, 6.0], 1).unwrap();
        assert!((fit.coefficients[0]).abs() < 1e-15);
        assert!((fit.coefficients[1] - 2.0).abs() < 1e-15);
        assert!((fit.eval(2.0) - 4.0).abs() < 1e-15);
    }

    #[test]
    fn mean_is_the_degree_zero_fit_with_hand_computed_r_squared() {
        // Points (0,1), (1,3), (2,2): mean 2, SS_res = 1+1+0 = 2 = SS_tot, R² = 0.
        let fit = polyfit(&[0.0, 1.0, 2.0], &[1.0, 3.0, 2.0], 0).unwrap();
        assert!((fit.coefficients[0] - 2.0).abs() < 1e-15);
        assert!(fit.r_squared.abs() < 1e-15);
        // Line fit: slope 0.5, intercept 1.5, residuals (−0.5, 1, −0.5), SS_res = 1.5,
        // R² = 1 − 1.5/2 = 0.25.
        let fit = polyfit(&[0.0, 1.0, 2.0], &[1.0, 3.0, 2.0], 1).unwrap();
        assert!((fit.coefficients[0] - 1.5).abs() < 1e-15);
        assert!((fit.coefficients[1] - 0.5).abs() < 1e-15);
        assert!((fit.r_squared - 0.25).abs() < 1e-15);
        for (r, e) in fit.residuals.iter().zip([-0.5, 1.0, -0.5]) {
            assert!((r - e).abs() < 1e-15);
        }
    }

    #[test]
    fn errors_say_what_is_wrong() {
        assert_eq!(
            polyfit(&[1.0, 2.0], &[1.0, 2.0], 2)
                .unwrap_err()
                .to_string(),
            "a degree-2 fit needs at least 3 points, got 2; lower the degree or add points"
        );
        assert_eq!(
            polyfit(&[1.0, 1.0, 2.0, 2.0], &[1.0, 2.0, 3.0, 4.0], 2)
                .unwrap_err()
                .to_string(),
            "only 2 distinct abscissae: a degree-2 fit needs 3 and is singular otherwise; \
             lower the degree or add points at other abscissae"
        );
        assert_eq!(
            polyfit(&[1.0, 2.0], &[1.0, f64::NAN], 1)
                .unwrap_err()
                .to_string(),
            "point 1: y = NaN is not finite; remove the point or correct it"
        );
        assert!(matches!(
            polyfit(&[1.0], &[1.0, 2.0], 0),
            Err(PolyFitError::LengthMismatch { x_len: 1, y_len: 2 })
        ));
        assert!(matches!(
            polyfit(&[0.0, 1e-14, 1.0], &[1.0, 2.0, 3.0], 2),
            Err(PolyFitError::IllConditioned { .. })
        ));
    }
}
