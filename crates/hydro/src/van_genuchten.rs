//! van Genuchten retention, Mualem conductivity and the diffusivity of eq. 3.
//!
//! Effective saturation and retention (eq. 9 of Gu et al. 2022; van Genuchten 1980):
//!
//! ```text
//! Se = (θ − θr) / (θs − θr) = [1 + (α|h|)ⁿ]^(−m)      (h < 0),   Se = 1 (h ≥ 0)
//! |h|(Se) = (Se^(−1/m) − 1)^(1/n) / α
//! ```
//!
//! Mualem conductivity with tortuosity exponent l = 1/2:
//!
//! ```text
//! K(Se) = Ks · Se^l · [1 − (1 − Se^(1/m))^m]²
//! ```
//!
//! Diffusivity D = K · dh/dθ, with
//!
//! ```text
//! dh/dθ = x · (x − 1)^(1/n − 1) / (α n m (θs − θr) Se),   x = Se^(−1/m)
//! ```
//!
//! When m = 1 − 1/n this is exactly eq. 3 of the paper,
//! `D = (1−m) Ks / (α m (θs−θr)) · Se^(1/2 − 1/m) · [(1 − Se^(1/m))^(−m) + (1 − Se^(1/m))^m − 2]`,
//! which [`VanGenuchten::diffusivity_eq3_m2_per_s`] evaluates literally (a unit test checks
//! the two agree). With an independent m the Mualem closed form is an approximation (as in
//! the paper); D is still K·dh/dθ so that the `paper` and `richards` flux laws describe the
//! same soil.
//!
//! # Air entry (Vogel, van Genuchten & Císlerová 2001; Ippisch, Vogel & Bastian 2006)
//!
//! For n < 2 the plain Mualem K has an infinite slope at saturation (for n = 1.1,
//! K(Se = 1 − 10⁻⁶) ≈ 0.42 Ks), so the thickness of a node sets when it saturates and a
//! numerical solution under ponding does not converge with the grid. With an air-entry
//! head h_s < 0 ([`VanGenuchtenParams::air_entry_m`]) the curve is cut at h_s and
//! rescaled:
//!
//! ```text
//! S_c = [1 + (α|h_s|)ⁿ]^(−m),   S = S_c·Se = [1 + (α|h|)ⁿ]^(−m)    (h < h_s),   Se = 1 (h ≥ h_s)
//! K(Se) = Ks · Se^½ · [(1 − (1 − S^(1/m))^m) / (1 − (1 − S_c^(1/m))^m)]²
//! ```
//!
//! so K reaches Ks at Se = 1 with a finite slope; without h_s, S_c = 1 and this is the
//! plain model. Everything below (regularisation, derivatives) applies to either.
//!
//! # Table 1 of the paper
//!
//! Table 1 prints "α, m, n = 1.76, 4.53, 0.22", unusable as printed (m must lie in (0, 1)).
//! Since 4.53 × 0.22 ≈ 1 one number was derived from the other; the two consistent readings
//! are [`Table1Reading::A`] (n = 4.53, m = 1 − 1/n = 0.779) and [`Table1Reading::B`]
//! (m = 0.22, n = 1/(1 − m) = 1.282). The printed triple is refused by
//! [`VanGenuchtenParams::build`] with an error naming both readings.
//!
//! # Regularisation of the singular ends
//!
//! - **Se → 1**: dh/dθ, dK/dθ and D diverge (h and K have infinite slope at θs, so a
//!   tiny change of θ near θs changes the fluxes by a finite amount and no Newton or
//!   Picard iteration can converge). Above `se_max` (default [`DEFAULT_SE_MAX`] = 1 − 1e-6)
//!   h(Se) is replaced by the quadratic that matches h and dh/dSe at `se_max` and reaches
//!   h = 0 at Se = 1 (so h is C¹, monotone, with finite slope), and K by the straight line
//!   from K(se_max) to Ks. h(θ) and θ(h) stay exact inverses.
//! - **Se → 0**: |h| → ∞ and D → 0. Suction is capped at `suction_cap_m` (default
//!   [`DEFAULT_SUCTION_CAP_M`] = 1e4 m of water, HYDRUS's usual `hCritA` of 10⁶ cm); below
//!   the matching saturation `se_min = Se(−suction_cap_m)` the head stays at −suction_cap_m
//!   (so the head-driven flux between two such nodes vanishes) and derivatives are those at
//!   `se_min`, an upper bound used for step limits.
//!
//! # Positive pressure (specific storage)
//!
//! A soil built with [`VanGenuchten::with_specific_storage`] (Ss > 0, 1/m) stores water
//! above θs under positive pressure, the mixed form of the saturated–unsaturated
//! equation (Freeze 1971; Celia et al. 1990 with a storage term):
//!
//! ```text
//! θ(h) = θs + Ss·h,   h = (θ − θs)/Ss,   K = Ks,   dh/dθ = 1/Ss      (h > 0, θ > θs)
//! ```
//!
//! (the elastic storage of the skeleton and the water lumped into one Ss; θ here is the
//! stored water per volume, Se = 1). Without it (the default, and the paper's model) the
//! soil holds no water above θs and h ≤ 0 everywhere.

use crate::error::HydroError;

/// Default start of the saturated segment in Se (above it h and K are regularised so that
/// dh/dθ, dK/dθ and D stay finite).
pub const DEFAULT_SE_MAX: f64 = 1.0 - 1e-6;
/// Default cap on suction |h|, m of water.
pub const DEFAULT_SUCTION_CAP_M: f64 = 1.0e4;
/// Mualem's tortuosity–connectivity exponent l.
pub const MUALEM_L: f64 = 0.5;

/// The two consistent readings of the paper's Table 1 triple "α, m, n = 1.76, 4.53, 0.22".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Table1Reading {
    /// n = 4.53, m = 1 − 1/n = 0.779 (sand-like, steep retention curve).
    A,
    /// m = 0.22, n = 1/(1 − m) = 1.282 (clay-like, flat retention curve).
    B,
}

/// Unvalidated van Genuchten–Mualem parameters as a user writes them (SI units).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VanGenuchtenParams {
    /// Residual volumetric water content θr, in [0, θs).
    pub theta_r: f64,
    /// Saturated volumetric water content θs, in (θr, 1].
    pub theta_s: f64,
    /// Inverse air-entry scale α, 1/m, > 0.
    pub alpha_per_m: f64,
    /// Shape exponent n, > 1.
    pub n: f64,
    /// Shape exponent m: `None` applies the Mualem constraint m = 1 − 1/n, `Some(x)` sets it
    /// independently (must lie in (0, 1)).
    pub m: Option<f64>,
    /// Saturated hydraulic conductivity Ks, m/s, > 0.
    pub ks_m_per_s: f64,
    /// Air-entry head h_s, m (< 0), of the modified model of Vogel et al. (2001): the
    /// soil is saturated for h ≥ h_s and K has a finite slope at saturation (module doc).
    /// `None` (the default): the plain model, h_s = 0. HYDRUS uses −0.02 m for n < 1.3;
    /// give it for fine soils, whose plain Mualem K is steeper than any grid at Se = 1.
    #[serde(default)]
    pub air_entry_m: Option<f64>,
}

impl VanGenuchtenParams {
    /// The paper's Table 1 soil (θs = 0.4, θr = 0.008, Ks = 2.46e-6 m/s, α = 1.76 1/m) in one
    /// of the two consistent readings of its (α, m, n) triple.
    pub fn table1(reading: Table1Reading) -> Self {
        let (n, m) = match reading {
            Table1Reading::A => (4.53, None),
            Table1Reading::B => (1.0 / (1.0 - 0.22), Some(0.22)),
        };
        Self {
            theta_r: 0.008,
            theta_s: 0.4,
            alpha_per_m: 1.76,
            n,
            m,
            ks_m_per_s: 2.46e-6,
            air_entry_m: None,
        }
    }

    /// The paper's Table 1 triple exactly as printed (m = 4.53, n = 0.22). [`Self::build`]
    /// refuses it; it exists so that the refusal can be shown and tested.
    pub fn table1_as_printed() -> Self {
        Self {
            theta_r: 0.008,
            theta_s: 0.4,
            alpha_per_m: 1.76,
            n: 0.22,
            m: Some(4.53),
            ks_m_per_s: 2.46e-6,
            air_entry_m: None,
        }
    }

    /// Validates the parameters and builds the soil with default regularisation.
    pub fn build(&self) -> Result<VanGenuchten, HydroError> {
        VanGenuchten::new(*self)
    }
}

/// A validated van Genuchten–Mualem soil with its regularisation caps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VanGenuchten {
    theta_r: f64,
    theta_s: f64,
    alpha_per_m: f64,
    n: f64,
    m: f64,
    ks_m_per_s: f64,
    se_max: f64,
    suction_cap_m: f64,
    se_min: f64,
    /// h at se_max, m (< 0).
    h_at_se_max_m: f64,
    /// dh/dSe at se_max, m.
    dh_dse_at_se_max_m: f64,
    /// Quadratic coefficient of the saturated segment, m.
    seg_c_m: f64,
    /// K at se_max, m/s.
    k_at_se_max_m_per_s: f64,
    /// m = 1 − 1/n holds (to round-off).
    mualem_constraint: bool,
    /// Specific storage Ss, 1/m, above θs; 0 when the soil holds no positive pressure.
    specific_storage_per_m: f64,
    /// S_c = [1 + (α|h_s|)ⁿ]^(−m), the plain curve's saturation at the air-entry head
    /// (1 without one): the curve's S is S_c·Se.
    s_c: f64,
    /// 1 / [1 − (1 − S_c^(1/m))^m]², the normalisation of K (1 without air entry).
    k_norm: f64,
    /// The air-entry head h_s, m (0 without one).
    air_entry_m: f64,
    /// 1/m, 1/n, 1/(θs − θr), 1/α (m) and 1/(α n m (θs − θr)) (m), precomputed.
    inv_m: f64,
    inv_n: f64,
    inv_dtheta: f64,
    inv_alpha_m: f64,
    inv_dh_scale: f64,
}

/// Hydraulic state of one node: everything the flux laws and step limits need, computed
/// from θ with shared powers.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Hydraulics {
    /// Pressure head h, m (≤ 0; > 0 above θs with specific storage).
    pub h_m: f64,
    /// Conductivity K, m/s.
    pub k_m_per_s: f64,
    /// dh/dθ, m (> 0, regularised).
    pub dh_dtheta_m: f64,
    /// dK/dθ, m/s (≥ 0, regularised).
    pub dk_dtheta_m_per_s: f64,
}

fn invalid(field: &'static str, value: f64, reason: impl Into<String>) -> HydroError {
    HydroError::InvalidSoil {
        field,
        value,
        reason: reason.into(),
    }
}

impl VanGenuchten {
    /// Validates `p` and builds the soil with the default caps [`DEFAULT_SE_MAX`] and
    /// [`DEFAULT_SUCTION_CAP_M`].
    pub fn new(p: VanGenuchtenParams) -> Result<Self, HydroError> {
        let finite = |field, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(invalid(field, v, "must be a finite number"))
            }
        };
        finite("theta_r", p.theta_r)?;
        finite("theta_s", p.theta_s)?;
        finite("alpha_per_m", p.alpha_per_m)?;
        finite("n", p.n)?;
        finite("ks_m_per_s", p.ks_m_per_s)?;
        if p.theta_r < 0.0 {
            return Err(invalid(
                "theta_r",
                p.theta_r,
                "residual water content must be >= 0",
            ));
        }
        if p.theta_s > 1.0 || p.theta_s <= 0.0 {
            return Err(invalid(
                "theta_s",
                p.theta_s,
                "saturated water content must lie in (0, 1] (volumetric)",
            ));
        }
        if p.theta_r >= p.theta_s {
            return Err(invalid(
                "theta_r",
                p.theta_r,
                format!(
                    "residual water content must be below theta_s = {}",
                    p.theta_s
                ),
            ));
        }
        if p.ks_m_per_s <= 0.0 {
            return Err(invalid(
                "ks_m_per_s",
                p.ks_m_per_s,
                "saturated conductivity must be > 0 (m/s)",
            ));
        }
        if p.alpha_per_m <= 0.0 {
            return Err(invalid(
                "alpha_per_m",
                p.alpha_per_m,
                "alpha must be > 0 (1/m; 1/cm values times 100)",
            ));
        }
        let m = match p.m {
            Some(m) => {
                finite("m", m)?;
                if !(m > 0.0 && m < 1.0) {
                    return Err(invalid(
                        "m",
                        m,
                        "m must lie in (0, 1) for the van Genuchten–Mualem model (eq. 3). If this is Table 1 of \
                         Gu et al. (2022) (printed alpha, m, n = 1.76, 4.53, 0.22; 4.53 x 0.22 ~ 1, so one was \
                         derived from the other), load one of its two consistent readings: A: n = 4.53, \
                         m = 1 - 1/n = 0.779, or B: m = 0.22, n = 1/(1 - m) = 1.282 \
                         (`VanGenuchtenParams::table1(Table1Reading::A | B)`; in a RON soil: `n: 4.53, m: None` or \
                         `n: 1.282, m: Some(0.22)`)",
                    ));
                }
                m
            }
            None => 1.0 - 1.0 / p.n,
        };
        if p.n <= 1.0 {
            return Err(invalid(
                "n",
                p.n,
                "n must be > 1 (retention needs m = 1 - 1/n > 0); for Table 1 of Gu et al. (2022) use reading \
                 A (n = 4.53) or B (n = 1.282)",
            ));
        }
        let air_entry_m = match p.air_entry_m {
            None => 0.0,
            Some(h) => {
                if !(h.is_finite() && h < 0.0) {
                    return Err(invalid(
                        "air_entry_m",
                        h,
                        "the air-entry head is a finite negative pressure head in m (HYDRUS \
                         uses -0.02 for fine soils); leave it out for the plain model",
                    ));
                }
                h
            }
        };
        let s_c = (1.0 + (p.alpha_per_m * -air_entry_m).powf(p.n)).powf(-m);
        let k_root = 1.0 - (1.0 - s_c.powf(1.0 / m)).powf(m);
        let mut soil = Self {
            s_c,
            k_norm: 1.0 / (k_root * k_root),
            air_entry_m,
            theta_r: p.theta_r,
            theta_s: p.theta_s,
            alpha_per_m: p.alpha_per_m,
            n: p.n,
            m,
            ks_m_per_s: p.ks_m_per_s,
            se_max: DEFAULT_SE_MAX,
            suction_cap_m: DEFAULT_SUCTION_CAP_M,
            se_min: 0.0,
            h_at_se_max_m: 0.0,
            dh_dse_at_se_max_m: 0.0,
            seg_c_m: 0.0,
            k_at_se_max_m_per_s: 0.0,
            mualem_constraint: (m - (1.0 - 1.0 / p.n)).abs() <= 4.0 * f64::EPSILON,
            specific_storage_per_m: 0.0,
            inv_m: 1.0 / m,
            inv_n: 1.0 / p.n,
            inv_dtheta: 1.0 / (p.theta_s - p.theta_r),
            inv_alpha_m: 1.0 / p.alpha_per_m,
            inv_dh_scale: 1.0 / (p.alpha_per_m * p.n * m * (p.theta_s - p.theta_r)),
        };
        soil.se_min = soil.se_of_suction(DEFAULT_SUCTION_CAP_M);
        soil.set_saturated_segment();
        Ok(soil)
    }

    /// Sets the regularisation caps: above `se_max` (in (0.5, 1)) h is the C¹ quadratic and K
    /// the straight line of the module doc, and
    /// suction is capped at `suction_cap_m` (> 0, m of water).
    pub fn with_caps(mut self, se_max: f64, suction_cap_m: f64) -> Result<Self, HydroError> {
        if !(se_max > 0.5 && se_max < 1.0) {
            return Err(invalid(
                "se_max",
                se_max,
                "the Se cap must lie in (0.5, 1); default 1 - 1e-6",
            ));
        }
        if !(suction_cap_m > 0.0 && suction_cap_m.is_finite()) {
            return Err(invalid(
                "suction_cap_m",
                suction_cap_m,
                "the suction cap must be a finite positive head in m; default 1e4",
            ));
        }
        self.se_max = se_max;
        self.suction_cap_m = suction_cap_m;
        self.se_min = self.se_of_suction(suction_cap_m);
        self.set_saturated_segment();
        if self.se_min >= se_max {
            return Err(invalid(
                "suction_cap_m",
                suction_cap_m,
                "suction cap so small that Se(cap) >= se_max; raise it",
            ));
        }
        Ok(self)
    }

    /// Lets the soil hold water above θs under positive pressure with specific storage
    /// `ss_per_m` (1/m, finite and > 0; 1e-4 to 1e-3 for dense to loose soils, Freeze &
    /// Cherry 1979): see the module doc.
    pub fn with_specific_storage(mut self, ss_per_m: f64) -> Result<Self, HydroError> {
        if !(ss_per_m > 0.0 && ss_per_m.is_finite()) {
            return Err(invalid(
                "specific_storage_per_m",
                ss_per_m,
                "specific storage must be a finite number > 0 in 1/m (typically 1e-4 to 1e-3); \
                 leave it out for a soil without positive pore pressure",
            ));
        }
        self.specific_storage_per_m = ss_per_m;
        Ok(self)
    }

    /// Specific storage Ss, 1/m, when the soil holds positive pressure.
    pub fn specific_storage_per_m(&self) -> Option<f64> {
        (self.specific_storage_per_m > 0.0).then_some(self.specific_storage_per_m)
    }

    /// The positive pressure head (θ − θs)/Ss, m, of water stored above θs; `None` at or
    /// below θs and in a soil without specific storage.
    #[inline]
    fn pressure_head_m(&self, theta: f64) -> Option<f64> {
        (theta > self.theta_s && self.specific_storage_per_m > 0.0)
            .then(|| (theta - self.theta_s) / self.specific_storage_per_m)
    }

    /// The most water one m³ of this soil holds: θs without specific storage, unbounded
    /// with it.
    pub fn theta_cap(&self) -> f64 {
        if self.specific_storage_per_m > 0.0 {
            f64::INFINITY
        } else {
            self.theta_s
        }
    }

    fn set_saturated_segment(&mut self) {
        let s0 = self.se_max;
        let y = (s0 * self.s_c).powf(1.0 / self.m);
        let x = 1.0 / y;
        let p = (x - 1.0).powf(1.0 / self.n);
        self.h_at_se_max_m = -p / self.alpha_per_m;
        // dh/dSe of the raw curve at se_max (> 0; S_c·dh/dS = dh/dS·S/Se).
        self.dh_dse_at_se_max_m = x * p / ((x - 1.0) * self.alpha_per_m * self.n * self.m * s0);
        let w = 1.0 - s0;
        // h(s0 + t) = h0 + h0'·t + c·t², h(1) = 0. c > 0 because the raw curve's chord to
        // (1, 0) is steeper than its tangent; then dh/dSe = h0' + 2ct > 0 on the segment.
        self.seg_c_m = ((-self.h_at_se_max_m - self.dh_dse_at_se_max_m * w) / (w * w)).max(0.0);
        let f = 1.0 - (1.0 - y).powf(self.m);
        self.k_at_se_max_m_per_s = self.ks_m_per_s * s0.sqrt() * f * f * self.k_norm;
    }

    /// h on the saturated segment at t = Se − se_max, m.
    #[inline]
    fn segment_head_m(&self, t: f64) -> f64 {
        (self.h_at_se_max_m + (self.dh_dse_at_se_max_m + self.seg_c_m * t) * t).min(0.0)
    }

    fn se_of_suction(&self, suction_m: f64) -> f64 {
        ((1.0 + (self.alpha_per_m * suction_m).powf(self.n)).powf(-self.m) / self.s_c).min(1.0)
    }

    /// Residual water content θr.
    pub fn theta_r(&self) -> f64 {
        self.theta_r
    }
    /// Saturated water content θs.
    pub fn theta_s(&self) -> f64 {
        self.theta_s
    }
    /// α, 1/m.
    pub fn alpha_per_m(&self) -> f64 {
        self.alpha_per_m
    }
    /// Shape exponent n.
    pub fn n(&self) -> f64 {
        self.n
    }
    /// Shape exponent m.
    pub fn m(&self) -> f64 {
        self.m
    }
    /// Saturated conductivity Ks, m/s.
    pub fn ks_m_per_s(&self) -> f64 {
        self.ks_m_per_s
    }
    /// Start of the saturated segment in Se.
    pub fn se_max(&self) -> f64 {
        self.se_max
    }
    /// Cap on suction, m.
    pub fn suction_cap_m(&self) -> f64 {
        self.suction_cap_m
    }
    /// Se at the suction cap.
    pub fn se_min(&self) -> f64 {
        self.se_min
    }
    /// The air-entry head h_s, m, of the modified model; `None` for the plain one.
    pub fn air_entry_m(&self) -> Option<f64> {
        (self.air_entry_m < 0.0).then_some(self.air_entry_m)
    }

    /// Effective saturation of θ, clamped to [0, 1].
    #[inline]
    pub fn effective_saturation(&self, theta: f64) -> f64 {
        ((theta - self.theta_r) * self.inv_dtheta).clamp(0.0, 1.0)
    }

    /// Water content θ(h) of eq. 9 (h in m; θs for h ≥ 0, or θs + Ss·h with specific
    /// storage; suction beyond the cap counts as the cap).
    #[inline]
    pub fn theta_of_head(&self, h_m: f64) -> f64 {
        if h_m >= 0.0 {
            return self.theta_s + self.specific_storage_per_m * h_m;
        }
        if h_m > self.h_at_se_max_m {
            // Saturated segment: solve c·t² + h0'·t + (h0 − h) = 0 for t ∈ [0, 1 − se_max].
            let (b, c) = (self.dh_dse_at_se_max_m, self.seg_c_m);
            let d = self.h_at_se_max_m - h_m; // < 0
            let t = if c > 0.0 {
                (2.0 * -d) / (b + (b * b - 4.0 * c * d).sqrt())
            } else {
                -d / b
            };
            let se = (self.se_max + t).min(1.0);
            return self.theta_r + (self.theta_s - self.theta_r) * se;
        }
        let s = (-h_m).min(self.suction_cap_m);
        self.theta_r + (self.theta_s - self.theta_r) * self.se_of_suction(s)
    }

    /// Pressure head h(θ), m: the inverse of eq. 9, 0 at θs, −`suction_cap_m` at and below
    /// θ(−cap); (θ − θs)/Ss above θs with specific storage.
    #[inline]
    pub fn head_m(&self, theta: f64) -> f64 {
        if let Some(h) = self.pressure_head_m(theta) {
            return h;
        }
        let se = self.effective_saturation(theta);
        if se <= self.se_min {
            return -self.suction_cap_m;
        }
        if se >= self.se_max {
            return self.segment_head_m(se - self.se_max);
        }
        // The same operations as `hydraulics`, so both give bitwise the same head.
        let x = 1.0 / (se * self.s_c).powf(self.inv_m);
        -((x - 1.0).powf(self.inv_n) * self.inv_alpha_m).min(self.suction_cap_m)
    }

    /// Mualem conductivity K(θ), m/s.
    #[inline]
    pub fn conductivity_m_per_s(&self, theta: f64) -> f64 {
        let se = self.effective_saturation(theta);
        if se <= 0.0 {
            return 0.0;
        }
        if se >= self.se_max {
            let t = (se - self.se_max) / (1.0 - self.se_max);
            return self.k_at_se_max_m_per_s + (self.ks_m_per_s - self.k_at_se_max_m_per_s) * t;
        }
        let y = (se * self.s_c).powf(1.0 / self.m);
        let f = 1.0 - (1.0 - y).powf(self.m);
        self.ks_m_per_s * se.sqrt() * f * f * self.k_norm
    }

    /// dh/dθ, m (finite and positive; regularised as in the module doc).
    #[inline]
    pub fn dh_dtheta_m(&self, theta: f64) -> f64 {
        self.hydraulics(theta).dh_dtheta_m
    }

    /// Diffusivity D(θ) = K · dh/dθ, m²/s (regularised as in the module doc).
    #[inline]
    pub fn diffusivity_m2_per_s(&self, theta: f64) -> f64 {
        let hy = self.hydraulics(theta);
        if self.effective_saturation(theta) <= self.se_min {
            // Head is flat below the cap: no head-driven flow.
            return 0.0;
        }
        hy.k_m_per_s * hy.dh_dtheta_m
    }

    /// Eq. 3 of the paper evaluated literally at Se clamped to [se_min, se_max], m²/s. Valid
    /// only for m = 1 − 1/n, where it equals [`Self::diffusivity_m2_per_s`].
    pub fn diffusivity_eq3_m2_per_s(&self, theta: f64) -> f64 {
        let se = self
            .effective_saturation(theta)
            .clamp(self.se_min, self.se_max);
        let m = self.m;
        let y = 1.0 - se.powf(1.0 / m);
        (1.0 - m) * self.ks_m_per_s / (self.alpha_per_m * m * (self.theta_s - self.theta_r))
            * se.powf(0.5 - 1.0 / m)
            * (y.powf(-m) + y.powf(m) - 2.0)
    }

    /// h, K, dh/dθ and dK/dθ at θ with shared powers (three `powf` and a `sqrt`).
    #[inline]
    pub fn hydraulics(&self, theta: f64) -> Hydraulics {
        if let Some(h_m) = self.pressure_head_m(theta) {
            return Hydraulics {
                h_m,
                k_m_per_s: self.ks_m_per_s,
                dh_dtheta_m: 1.0 / self.specific_storage_per_m,
                dk_dtheta_m_per_s: 0.0,
            };
        }
        let dth = self.theta_s - self.theta_r;
        let se_raw = ((theta - self.theta_r) * self.inv_dtheta).clamp(0.0, 1.0);
        if se_raw >= self.se_max {
            // Saturated segment: quadratic h, straight K, to (Se = 1, h = 0, K = Ks).
            let w = 1.0 - self.se_max;
            let t = se_raw - self.se_max;
            return Hydraulics {
                h_m: self.segment_head_m(t),
                k_m_per_s: self.k_at_se_max_m_per_s
                    + (self.ks_m_per_s - self.k_at_se_max_m_per_s) * (t / w),
                dh_dtheta_m: (self.dh_dse_at_se_max_m + 2.0 * self.seg_c_m * t) / dth,
                dk_dtheta_m_per_s: (self.ks_m_per_s - self.k_at_se_max_m_per_s) / (w * dth),
            };
        }
        // Derivatives at Se clamped to the suction cap.
        let se = se_raw.max(self.se_min);
        // The plain curve's saturation S = S_c·Se (S = Se without air entry).
        let s = se * self.s_c;
        let y = s.powf(self.inv_m); // S^(1/m)
        let x = 1.0 / y; // Se^(-1/m)
        let xm1 = x - 1.0;
        let p = xm1.powf(self.inv_n); // (x-1)^(1/n) = α|h|
        let inv_se = 1.0 / se;
        let sq = se.sqrt();
        let (q, dk_dse) = if self.mualem_constraint {
            // With m = 1 - 1/n: 1 - y = (x - 1)/x, x^(-m) = S and (x - 1)^m = (x - 1)/p, so
            // (1 - y)^m = S·(x - 1)/p and (1 - y)^(m-1)·y/S = 1/p: one power fewer.
            let inv_p = 1.0 / p;
            let q = s * xm1 * inv_p;
            let f = 1.0 - q;
            (
                q,
                self.ks_m_per_s
                    * self.k_norm
                    * (0.5 * f * f * sq * inv_se + 2.0 * f * sq * inv_p * self.s_c),
            )
        } else {
            let one_minus_y = 1.0 - y;
            let q = one_minus_y.powf(self.m);
            let f = 1.0 - q;
            (
                q,
                self.ks_m_per_s
                    * self.k_norm
                    * (0.5 * f * f * sq * inv_se + 2.0 * f * sq * (q / one_minus_y) * y * inv_se),
            )
        };
        let f = 1.0 - q;
        let dh_dtheta_m = x * p * inv_se * self.inv_dh_scale / xm1;
        let (h_m, k_m_per_s) = if se_raw <= self.se_min {
            (-self.suction_cap_m, self.conductivity_m_per_s(theta))
        } else {
            (
                -(p * self.inv_alpha_m).min(self.suction_cap_m),
                self.ks_m_per_s * sq * f * f * self.k_norm,
            )
        };
        Hydraulics {
            h_m,
            k_m_per_s,
            dh_dtheta_m,
            dk_dtheta_m_per_s: dk_dse * self.inv_dtheta,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn celia() -> VanGenuchten {
        VanGenuchtenParams {
            theta_r: 0.102,
            theta_s: 0.368,
            alpha_per_m: 3.35,
            n: 2.0,
            m: None,
            ks_m_per_s: 9.22e-5,
            air_entry_m: None,
        }
        .build()
        .unwrap()
    }

    #[test]
    fn above_theta_s_specific_storage_gives_a_linear_positive_head() {
        let s = celia().with_specific_storage(1e-4).unwrap();
        for &h in &[1e-3, 0.5, 3.0] {
            let th = s.theta_of_head(h);
            assert_eq!(th, 0.368 + 1e-4 * h);
            assert!((s.head_m(th) - h).abs() <= 1e-9 * h, "{h}");
            let hy = s.hydraulics(th);
            assert_eq!(hy.h_m, s.head_m(th));
            assert_eq!((hy.k_m_per_s, hy.dh_dtheta_m), (9.22e-5, 1e4));
        }
        // Below θs the soil is the same as without storage.
        let plain = celia();
        for &t in &[0.15, 0.3, 0.368] {
            assert_eq!(s.hydraulics(t), plain.hydraulics(t));
        }
        assert_eq!(plain.theta_of_head(2.0), 0.368);
        assert_eq!(plain.theta_cap(), 0.368);
        assert_eq!(s.theta_cap(), f64::INFINITY);
    }

    #[test]
    fn head_and_theta_are_inverse() {
        let s = celia();
        for &h in &[-0.01, -0.1, -0.75, -1.0, -10.0, -100.0] {
            let th = s.theta_of_head(h);
            let h2 = s.head_m(th);
            assert!(
                (h2 - h).abs() <= 1e-9 * h.abs(),
                "h {h} -> θ {th} -> h {h2}"
            );
        }
        assert_eq!(s.head_m(s.theta_s()), 0.0);
        assert_eq!(s.theta_of_head(0.5), s.theta_s());
    }

    #[test]
    fn eq3_equals_k_dh_dtheta_when_mualem_constraint_holds() {
        for soil in [
            celia(),
            VanGenuchtenParams::table1(Table1Reading::A)
                .build()
                .unwrap(),
            VanGenuchtenParams::table1(Table1Reading::B)
                .build()
                .unwrap(),
        ] {
            for k in 1..20 {
                let th = soil.theta_r() + (soil.theta_s() - soil.theta_r()) * (k as f64 / 20.0);
                if soil.effective_saturation(th) <= soil.se_min() {
                    // Below the suction cap D is 0 by construction (flat head); eq. 3 is not.
                    assert_eq!(soil.diffusivity_m2_per_s(th), 0.0);
                    continue;
                }
                let a = soil.diffusivity_m2_per_s(th);
                let b = soil.diffusivity_eq3_m2_per_s(th);
                // Two algebraically identical forms. Eq. 3 cancels in y^(-m) + y^m - 2 ≈ m²(1-y)²
                // with 1 - y = Se^(1/m): a few ε of absolute round-off on O(1) terms, so a relative
                // error ~ε/(m² Se^(2/m)); allow 8ε/(m² Se^(2/m)) on top of 1e-12 for the powers.
                let se = soil.effective_saturation(th);
                let m = soil.m();
                let tol = 1e-12 + 8.0 * f64::EPSILON / (m * m * se.powf(2.0 / m));
                assert!((a - b).abs() <= tol * a.abs(), "θ {th}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        derivatives_match_finite_differences_at(&celia(), &[0.15, 0.2, 0.3, 0.35]);
    }

    /// dh/dθ and dK/dθ of `hydraulics` against central differences of `head_m` and
    /// `conductivity_m_per_s`, and its h and K against theirs, at each θ.
    fn derivatives_match_finite_differences_at(s: &VanGenuchten, thetas: &[f64]) {
        for &th in thetas {
            let e = 1e-7;
            let hy = s.hydraulics(th);
            let dh = (s.head_m(th + e) - s.head_m(th - e)) / (2.0 * e);
            let dk = (s.conductivity_m_per_s(th + e) - s.conductivity_m_per_s(th - e)) / (2.0 * e);
            // Central difference error ~ e² h''' ~ 1e-12 relative; 1e-6 covers round-off e_mach/e.
            assert!(
                (hy.dh_dtheta_m - dh).abs() < 1e-6 * dh.abs(),
                "{} vs {dh}",
                hy.dh_dtheta_m
            );
            assert!(
                (hy.dk_dtheta_m_per_s - dk).abs() < 1e-6 * dk.abs(),
                "{} vs {dk}",
                hy.dk_dtheta_m_per_s
            );
            assert_eq!(hy.h_m, s.head_m(th));
            // K = Ks·√Se·f² with f = 1 − q: the two evaluations of q differ by a few ε, so K
            // by ~2·(few ε)/f relative; allow 8ε/f.
            let f = (hy.k_m_per_s / (s.ks_m_per_s() * s.effective_saturation(th).sqrt())).sqrt();
            assert!(
                (hy.k_m_per_s - s.conductivity_m_per_s(th)).abs()
                    <= 8.0 * f64::EPSILON / f * hy.k_m_per_s
            );
        }
    }

    #[test]
    fn table1_readings_load_and_printed_triple_is_refused() {
        let a = VanGenuchtenParams::table1(Table1Reading::A)
            .build()
            .unwrap();
        assert!((a.m() - 0.779).abs() < 5e-4);
        let b = VanGenuchtenParams::table1(Table1Reading::B)
            .build()
            .unwrap();
        assert!((b.n() - 1.282).abs() < 5e-4 && b.m() == 0.22);
        let err = VanGenuchtenParams::table1_as_printed().build().unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("`m` = 4.53"), "{msg}");
        assert!(msg.contains("must lie in (0, 1)"), "{msg}");
        assert!(
            msg.contains("n = 4.53, m = 1 - 1/n = 0.779")
                && msg.contains("m = 0.22, n = 1/(1 - m) = 1.282"),
            "{msg}"
        );
    }

    #[test]
    fn validation_names_the_field() {
        let good = VanGenuchtenParams {
            theta_r: 0.1,
            theta_s: 0.4,
            alpha_per_m: 1.0,
            n: 2.0,
            m: None,
            ks_m_per_s: 1e-5,
            air_entry_m: None,
        };
        let cases: [(VanGenuchtenParams, &str); 7] = [
            (
                VanGenuchtenParams {
                    theta_r: 0.5,
                    ..good
                },
                "`theta_r`",
            ),
            (
                VanGenuchtenParams {
                    theta_s: 1.2,
                    ..good
                },
                "`theta_s`",
            ),
            (
                VanGenuchtenParams {
                    ks_m_per_s: 0.0,
                    ..good
                },
                "`ks_m_per_s`",
            ),
            (
                VanGenuchtenParams {
                    alpha_per_m: -1.0,
                    ..good
                },
                "`alpha_per_m`",
            ),
            (VanGenuchtenParams { n: 0.9, ..good }, "`n`"),
            (
                VanGenuchtenParams {
                    m: Some(1.0),
                    ..good
                },
                "`m`",
            ),
            (
                VanGenuchtenParams {
                    theta_r: f64::NAN,
                    ..good
                },
                "`theta_r`",
            ),
        ];
        for (p, field) in cases {
            let msg = p.build().unwrap_err().to_string();
            assert!(msg.contains(field), "{msg} should name {field}");
        }
    }

    #[test]
    fn singular_ends_are_regularised_and_finite() {
        for soil in [
            celia(),
            VanGenuchtenParams::table1(Table1Reading::B)
                .build()
                .unwrap(),
        ] {
            // Se = 1: h = 0, K = Ks, derivatives finite.
            let hs = soil.hydraulics(soil.theta_s());
            assert_eq!(hs.h_m, 0.0);
            assert_eq!(hs.k_m_per_s, soil.ks_m_per_s());
            let dth = soil.theta_s() - soil.theta_r();
            let se_max = soil.se_max();
            assert!(
                hs.dh_dtheta_m.is_finite()
                    && hs.dh_dtheta_m > 0.0
                    && hs.dk_dtheta_m_per_s.is_finite()
            );
            // C¹ at se_max: h from both sides within 1e-12 in Se differs by the slope times
            // the 2e-12 offset (allow 2x); dh/dθ agrees to 1e-3 relative.
            let below = soil.hydraulics(soil.theta_r() + (se_max - 1e-12) * dth);
            let above = soil.hydraulics(soil.theta_r() + (se_max + 1e-12) * dth);
            let allowed = 2.0 * below.dh_dtheta_m * 2e-12 * dth + 1e-15;
            assert!(
                (below.h_m - above.h_m).abs() < allowed,
                "{below:?} vs {above:?}"
            );
            assert!(
                (below.dh_dtheta_m - above.dh_dtheta_m).abs() < 1e-3 * below.dh_dtheta_m,
                "{below:?} vs {above:?}"
            );
            // Monotone on the segment.
            let mut prev = below.h_m;
            for k in 1..=10 {
                let h =
                    soil.head_m(soil.theta_r() + (se_max + (1.0 - se_max) * k as f64 / 10.0) * dth);
                assert!(h >= prev);
                prev = h;
            }
            // Inverse on the segment.
            let th = soil.theta_r() + (1.0 - 0.3 * (1.0 - se_max)) * dth;
            assert!((soil.theta_of_head(soil.head_m(th)) - th).abs() < 1e-15);
            assert!(soil.diffusivity_m2_per_s(soil.theta_s()).is_finite());
            // Se = 0: head at the suction cap, K = 0, D = 0, derivatives finite.
            let h0 = soil.hydraulics(soil.theta_r());
            assert_eq!(h0.h_m, -DEFAULT_SUCTION_CAP_M);
            assert_eq!(h0.k_m_per_s, 0.0);
            assert!(h0.dh_dtheta_m.is_finite() && h0.dk_dtheta_m_per_s.is_finite());
            assert_eq!(soil.diffusivity_m2_per_s(soil.theta_r()), 0.0);
            // Just above the cap the head is the cap (continuity).
            assert!(
                (soil.head_m(soil.theta_of_head(-DEFAULT_SUCTION_CAP_M)) + DEFAULT_SUCTION_CAP_M)
                    .abs()
                    < 1e-6 * DEFAULT_SUCTION_CAP_M
            );
            // Beyond θs and below θr: clamped, no NaN.
            for th in [-0.1, 0.0, 1.0, 2.0] {
                let hy = soil.hydraulics(th);
                assert!(
                    hy.h_m.is_finite() && hy.k_m_per_s.is_finite() && hy.dh_dtheta_m.is_finite()
                );
            }
        }
        // A custom cap changes the regularised values.
        let s = celia().with_caps(0.99, 100.0).unwrap();
        assert_eq!(s.head_m(s.theta_r()), -100.0);
        assert!(s.dh_dtheta_m(s.theta_s()) < celia().dh_dtheta_m(celia().theta_s()));
        assert_eq!(s.head_m(s.theta_s()), 0.0);
        assert!(celia().with_caps(1.0, 100.0).is_err());
        assert!(celia().with_caps(0.99, -1.0).is_err());
    }

    #[test]
    fn conductivity_is_monotone() {
        let s = celia();
        let mut prev = 0.0;
        for k in 0..=100 {
            let th = s.theta_r() + (s.theta_s() - s.theta_r()) * k as f64 / 100.0;
            let kk = s.conductivity_m_per_s(th);
            assert!(kk >= prev);
            prev = kk;
        }
        assert_eq!(prev, s.ks_m_per_s());
    }

    /// Table 1's soil made fine (n = 1.1) with HYDRUS's air-entry head of −2 cm.
    fn fine_with_air_entry() -> VanGenuchten {
        VanGenuchtenParams {
            theta_r: 0.008,
            theta_s: 0.4,
            alpha_per_m: 1.76,
            n: 1.1,
            m: None,
            ks_m_per_s: 2.46e-6,
            air_entry_m: Some(-0.02),
        }
        .build()
        .unwrap()
    }

    #[test]
    fn air_entry_follows_vogel_et_al_closed_forms() {
        let s = fine_with_air_entry();
        let (tr, ts, a, n) = (0.008, 0.4, 1.76, 1.1);
        let m = 1.0 - 1.0 / n;
        let plain = |h: f64| (1.0 + (a * -h).powf(n)).powf(-m);
        let sc = plain(-0.02);
        let big_f = |x: f64| (1.0 - x.powf(1.0 / m)).powf(m);
        for &h in &[-0.05, -0.5, -5.0, -50.0] {
            let se = plain(h) / sc;
            let theta = tr + (ts - tr) * se;
            assert!((s.theta_of_head(h) - theta).abs() < 1e-14, "θ({h})");
            assert!((s.head_m(theta) - h).abs() < 1e-9 * h.abs(), "h(θ({h}))");
            let k = 2.46e-6 * se.sqrt() * ((1.0 - big_f(se * sc)) / (1.0 - big_f(sc))).powi(2);
            let got = s.conductivity_m_per_s(theta);
            assert!((got - k).abs() < 1e-12 * k, "K({h}) = {got}, Vogel {k}");
            // The two evaluations of q = 1 − f differ by a few ε: K by ~2·(few ε)/f.
            let f = 1.0 - big_f(se * sc);
            let tol = 16.0 * f64::EPSILON / f * got;
            assert!((s.hydraulics(theta).k_m_per_s - got).abs() < tol, "K({h})");
        }
        // Saturated from h_s up (within the regularised millionth of Se below θs); K
        // reaches Ks there with a finite slope.
        assert!(ts - s.theta_of_head(-0.01) <= (1.0 - s.se_max()) * (ts - tr));
        assert_eq!(s.conductivity_m_per_s(ts), 2.46e-6);
        let below = s.hydraulics(ts - 1e-6 * (ts - tr));
        assert!(below.k_m_per_s > 0.999 * 2.46e-6, "{below:?}");
        assert_eq!(s.air_entry_m(), Some(-0.02));
        assert_eq!(celia().air_entry_m(), None);
        // Without air entry the same soil's K is already 0.42 Ks a millionth below θs.
        let plain_soil = VanGenuchtenParams {
            air_entry_m: None,
            ..VanGenuchtenParams::table1(Table1Reading::A)
        };
        let plain_soil = VanGenuchtenParams {
            n: 1.1,
            ..plain_soil
        }
        .build()
        .unwrap();
        let k6 = plain_soil.conductivity_m_per_s(ts - 1e-6 * (ts - tr));
        assert!((k6 / 2.46e-6 - 0.42).abs() < 0.01, "{k6}");
    }

    #[test]
    fn air_entry_derivatives_match_finite_differences_and_k_is_monotone() {
        let s = fine_with_air_entry();
        // Above θ(−suction cap) ≈ 0.16 for n = 1.1.
        derivatives_match_finite_differences_at(&s, &[0.2, 0.25, 0.3, 0.39]);
        let mut prev = 0.0;
        for k in 0..=200 {
            let th = s.theta_r() + (s.theta_s() - s.theta_r()) * k as f64 / 200.0;
            let kk = s.conductivity_m_per_s(th);
            assert!(kk >= prev, "K falls at θ = {th}");
            prev = kk;
        }
    }

    #[test]
    fn a_non_negative_air_entry_is_refused_by_name() {
        for h in [0.0, 0.1, f64::NAN] {
            let e = VanGenuchtenParams {
                air_entry_m: Some(h),
                ..VanGenuchtenParams::table1(Table1Reading::A)
            }
            .build()
            .unwrap_err();
            assert!(e.to_string().contains("air_entry_m"), "{e}");
        }
    }
}
