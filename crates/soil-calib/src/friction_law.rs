//! Particle friction coefficient as a function of water content, μ(θ).
//!
//! Gu et al. (2022), sect. 2.2 and 3.3, replace the loss of soil strength on wetting by a
//! loss of the inter-particle friction coefficient μ of the linear contact model, and fit
//! from direct shear tests at seven water contents (5, 10, 15, 20, 25, 30 and 40 %):
//!
//! ```text
//! μ(w) = −0.0004·w² + 0.018·w + 0.4056,   w = 100·θ in %            (eq. 10)
//! ```
//!
//! **Eq. 10 is not monotonic.** dμ/dw = 0.018 − 0.0008·w vanishes at w = 22.5 %, where μ
//! peaks at 0.6081; μ rises from 0.4856 at 5 % to the peak and falls back to 0.4856 at
//! 40 %. Wetting a dry soil therefore *strengthens* it below 22.5 % in this law, and only
//! weakens it above. [`slope_sign`] and [`turning_points`] report this for any law, so a
//! user can see it before a run rather than in its results.
//!
//! A law is valid over its calibrated range only (eq. 10: 5–40 %). Outside it a law
//! **clamps**: it returns μ at the nearest end of the range and says so in
//! [`FrictionValue::clamp`]. A run carries a [`ClampRecord`] that counts those events, so
//! the run record can warn that the law was used outside the data it was fitted to.
//!
//! The laws are data ([`FrictionLawSpec`], read from RON) so a scenario chooses one:
//!
//! * `Gu2022Eq10` — eq. 10 above, range 5–40 %;
//! * `Polynomial(coefficients: [c0, c1, …], w_min_pct, w_max_pct)` — μ = Σ cₖ·wᵏ, w in %;
//! * `Table(points: [(w_pct: …, mu: …), …])` — piecewise linear between points sorted by
//!   strictly increasing w, range = first to last point;
//! * `Constant(mu: …)` — no range, never clamps.
//!
//! [`FrictionLawSpec::validate`] turns the data into an [`AnyFrictionLaw`], the type a
//! scenario calls per particle through the [`FrictionLaw`] trait. Validation requires
//! finite numbers, a range inside 0–100 %, a strictly increasing table and μ > 0 over the
//! range (for a polynomial, checked at [`POSITIVITY_SAMPLES`] evenly spaced points).

use serde::{Deserialize, Serialize};
use std::fmt;

/// Number of evenly spaced points (ends included) at which a polynomial law is checked
/// for μ > 0 over its range during validation.
pub const POSITIVITY_SAMPLES: usize = 1001;

/// Eq. 10 coefficients, lowest degree first: μ = c0 + c1·w + c2·w², w in %.
pub const GU2022_EQ10_COEFFICIENTS: [f64; 3] = [0.4056, 0.018, -0.0004];
/// Lower end of eq. 10's calibrated range, % (the driest lab group).
pub const GU2022_EQ10_W_MIN_PCT: f64 = 5.0;
/// Upper end of eq. 10's calibrated range, % (the wettest lab group).
pub const GU2022_EQ10_W_MAX_PCT: f64 = 40.0;

/// Whether, and why, a law evaluated its input at a point other than the one asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Clamp {
    /// The input was inside the calibrated range (or the law has no range).
    None,
    /// The input was below the range; μ is the value at the range's lower end.
    BelowRange,
    /// The input was above the range; μ is the value at the range's upper end.
    AboveRange,
    /// The input was NaN or infinite; μ is the value at the range's lower end (for a
    /// constant law, the constant). The caller has a bug or a blown-up water field.
    NonFiniteInput,
}

/// μ returned by a law, with a flag saying whether it was clamped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionValue {
    /// Friction coefficient, dimensionless, always finite and > 0 for a validated law.
    pub mu: f64,
    /// Whether the input was outside the calibrated range (see [`Clamp`]).
    pub clamp: Clamp,
}

impl FrictionValue {
    /// True if the law did not evaluate at the requested water content.
    pub fn is_clamped(&self) -> bool {
        self.clamp != Clamp::None
    }
}

/// A calibrated range of water content in percent, w = 100·θ with θ volumetric.
///
/// The paper does not say whether its w is gravimetric or volumetric; this crate reads it
/// as 100·θ, consistent with its θ_s = 0.4 (Table 1) and wettest group of 40 %.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaterRange {
    /// Lower end, %.
    pub min_pct: f64,
    /// Upper end, %.
    pub max_pct: f64,
}

impl WaterRange {
    /// Clamps `w_pct` into the range and says which way, NaN/∞ going to the lower end.
    pub fn clamp_pct(&self, w_pct: f64) -> (f64, Clamp) {
        if !w_pct.is_finite() {
            (self.min_pct, Clamp::NonFiniteInput)
        } else if w_pct < self.min_pct {
            (self.min_pct, Clamp::BelowRange)
        } else if w_pct > self.max_pct {
            (self.max_pct, Clamp::AboveRange)
        } else {
            (w_pct, Clamp::None)
        }
    }
}

/// A friction law μ(θ), called per particle.
///
/// θ is the volumetric water content (0..1); the paper's w in % is 100·θ. Implementations
/// never panic and never return NaN: out-of-range or non-finite inputs are clamped and
/// flagged.
pub trait FrictionLaw {
    /// μ at volumetric water content `theta` (dimensionless, 0..1), with the clamp flag.
    fn mu_at(&self, theta: f64) -> FrictionValue;

    /// The calibrated range, or `None` for a law valid everywhere (a constant).
    fn calibrated_range(&self) -> Option<WaterRange>;

    /// dμ/dw at `w_pct`, per percentage point of water content. Zero outside the
    /// calibrated range, where the clamped law is flat; for a table, the slope of the
    /// segment to the right of a knot (to the left at the last knot).
    fn dmu_dw_per_pct(&self, w_pct: f64) -> f64;

    /// μ at `theta`, counting a clamp in `record`.
    fn mu_recorded(&self, theta: f64, record: &mut ClampRecord) -> f64 {
        let v = self.mu_at(theta);
        record.record(theta, v);
        v.mu
    }
}

/// The sign of dμ/dw: whether wetting raises or lowers the friction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SlopeSign {
    /// dμ/dw > 0: wetting raises μ.
    Rising,
    /// dμ/dw < 0: wetting lowers μ.
    Falling,
    /// |dμ/dw| ≤ [`FLAT_SLOPE_PER_PCT`], or outside the range where a law is clamped.
    Flat,
}

/// |dμ/dw| at or below which [`slope_sign`] reports [`SlopeSign::Flat`], per %.
/// Eq. 10's slope at its peak evaluates to a few 1e-18 in floating point.
pub const FLAT_SLOPE_PER_PCT: f64 = 1e-12;

/// Reports whether `law` rises, falls or is flat at `w_pct` (see [`SlopeSign`]).
pub fn slope_sign(law: &dyn FrictionLaw, w_pct: f64) -> SlopeSign {
    let d = law.dmu_dw_per_pct(w_pct);
    if d.is_nan() || d.abs() <= FLAT_SLOPE_PER_PCT {
        SlopeSign::Flat
    } else if d > 0.0 {
        SlopeSign::Rising
    } else {
        SlopeSign::Falling
    }
}

/// Whether a turning point is a peak or a trough of μ(w).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TurningKind {
    /// μ rises before and falls after.
    Maximum,
    /// μ falls before and rises after.
    Minimum,
}

/// A point inside the calibrated range where dμ/dw changes sign.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TurningPoint {
    /// Water content, %, located to 1e-9 % by bisection on the sign of dμ/dw.
    pub w_pct: f64,
    /// μ there.
    pub mu: f64,
    /// Peak or trough.
    pub kind: TurningKind,
}

/// The turning points of `law` inside its calibrated range, found by scanning the sign
/// of dμ/dw at `samples` evenly spaced points and bisecting each change of sign. A law
/// with no range or fewer than 2 samples has none. Turning points closer together than
/// the sample spacing can be missed; eq. 10 has exactly one, at 22.5 %.
pub fn turning_points(law: &dyn FrictionLaw, samples: usize) -> Vec<TurningPoint> {
    let Some(range) = law.calibrated_range() else {
        return Vec::new();
    };
    if samples < 2 {
        return Vec::new();
    }
    let step = (range.max_pct - range.min_pct) / (samples - 1) as f64;
    let mut out = Vec::new();
    let mut prev_w = range.min_pct;
    let mut prev_sign = slope_sign(law, prev_w);
    for i in 1..samples {
        let w = if i == samples - 1 {
            range.max_pct
        } else {
            range.min_pct + step * i as f64
        };
        let sign = slope_sign(law, w);
        if sign == SlopeSign::Flat {
            continue;
        }
        if prev_sign != SlopeSign::Flat && sign != prev_sign {
            let (mut lo, mut hi) = (prev_w, w);
            while hi - lo > 1e-9 {
                let mid = 0.5 * (lo + hi);
                let s = slope_sign(law, mid);
                if s == prev_sign {
                    lo = mid;
                } else if s == sign {
                    hi = mid;
                } else {
                    lo = mid;
                    hi = mid;
                }
            }
            let w_turn = 0.5 * (lo + hi);
            out.push(TurningPoint {
                w_pct: w_turn,
                mu: law.mu_at(w_turn / 100.0).mu,
                kind: if prev_sign == SlopeSign::Rising {
                    TurningKind::Maximum
                } else {
                    TurningKind::Minimum
                },
            });
        }
        prev_sign = sign;
        prev_w = w;
    }
    out
}

/// Counts of clamped evaluations over a run, to put in the run record.
///
/// Cheap to update per particle; [`ClampRecord::merge`] combines per-thread records in a
/// fixed order for deterministic totals.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ClampRecord {
    /// Evaluations recorded, clamped or not.
    pub evaluations: u64,
    /// Inputs below the calibrated range.
    pub below_range: u64,
    /// Inputs above the calibrated range.
    pub above_range: u64,
    /// NaN or infinite inputs.
    pub non_finite_input: u64,
    /// Lowest water content seen below the range, %.
    pub lowest_below_pct: Option<f64>,
    /// Highest water content seen above the range, %.
    pub highest_above_pct: Option<f64>,
}

impl ClampRecord {
    /// Records one evaluation at volumetric water content `theta` that gave `value`.
    pub fn record(&mut self, theta: f64, value: FrictionValue) {
        self.evaluations += 1;
        let w_pct = 100.0 * theta;
        match value.clamp {
            Clamp::None => {}
            Clamp::BelowRange => {
                self.below_range += 1;
                self.lowest_below_pct = Some(self.lowest_below_pct.map_or(w_pct, |m| m.min(w_pct)));
            }
            Clamp::AboveRange => {
                self.above_range += 1;
                self.highest_above_pct =
                    Some(self.highest_above_pct.map_or(w_pct, |m| m.max(w_pct)));
            }
            Clamp::NonFiniteInput => self.non_finite_input += 1,
        }
    }

    /// Adds `other`'s counts to this record.
    pub fn merge(&mut self, other: &ClampRecord) {
        self.evaluations += other.evaluations;
        self.below_range += other.below_range;
        self.above_range += other.above_range;
        self.non_finite_input += other.non_finite_input;
        self.lowest_below_pct = match (self.lowest_below_pct, other.lowest_below_pct) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        self.highest_above_pct = match (self.highest_above_pct, other.highest_above_pct) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
    }

    /// Number of clamped evaluations of any kind.
    pub fn clamped(&self) -> u64 {
        self.below_range + self.above_range + self.non_finite_input
    }

    /// A one-paragraph warning for the run record, or `None` if nothing was clamped.
    pub fn warning(&self, range: Option<WaterRange>) -> Option<String> {
        if self.clamped() == 0 {
            return None;
        }
        let mut parts = Vec::new();
        if self.below_range > 0 {
            parts.push(format!(
                "{} below the range (lowest w = {:.3} %)",
                self.below_range,
                self.lowest_below_pct.unwrap_or(f64::NAN)
            ));
        }
        if self.above_range > 0 {
            parts.push(format!(
                "{} above the range (highest w = {:.3} %)",
                self.above_range,
                self.highest_above_pct.unwrap_or(f64::NAN)
            ));
        }
        if self.non_finite_input > 0 {
            parts.push(format!(
                "{} with a NaN or infinite water content",
                self.non_finite_input
            ));
        }
        let range_text = match range {
            Some(r) => format!("{} to {} %", r.min_pct, r.max_pct),
            None => "its range".to_string(),
        };
        Some(format!(
            "the friction law was clamped in {} of {} evaluations: {}; μ there is the value at the \
             nearest end of the calibrated range {}, which the lab data does not support",
            self.clamped(),
            self.evaluations,
            parts.join(", "),
            range_text
        ))
    }
}

/// One point of a piecewise-linear table law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TablePoint {
    /// Water content, %.
    pub w_pct: f64,
    /// Friction coefficient there.
    pub mu: f64,
}

/// A friction law as data, as read from and written to RON, unchecked:
/// [`FrictionLawSpec::validate`] checks it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum FrictionLawSpec {
    /// Gu et al. (2022) eq. 10, range 5–40 %.
    Gu2022Eq10,
    /// μ = Σ `coefficients[k]`·wᵏ with w in %, valid on `w_min_pct..=w_max_pct`.
    Polynomial {
        /// Coefficients, lowest degree first (c0, c1, c2, …), w in %.
        coefficients: Vec<f64>,
        /// Lower end of the calibrated range, %.
        w_min_pct: f64,
        /// Upper end of the calibrated range, %.
        w_max_pct: f64,
    },
    /// Piecewise-linear interpolation between points of strictly increasing `w_pct`.
    Table {
        /// The points, sorted by strictly increasing `w_pct`; at least two.
        points: Vec<TablePoint>,
    },
    /// A constant μ, independent of water content.
    Constant {
        /// The friction coefficient, > 0.
        mu: f64,
    },
}

/// What is wrong with one field of a friction law, and what to do about it.
#[derive(Debug, Clone, PartialEq)]
pub struct InvalidLaw {
    /// Path of the field, e.g. `Table.points[2].w_pct`.
    pub field: String,
    /// What is wrong.
    pub problem: String,
    /// What to do.
    pub fix: String,
}

impl fmt::Display for InvalidLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "field `{}`: {}; {}", self.field, self.problem, self.fix)
    }
}

impl std::error::Error for InvalidLaw {}

fn invalid(
    field: impl Into<String>,
    problem: impl Into<String>,
    fix: impl Into<String>,
) -> InvalidLaw {
    InvalidLaw {
        field: field.into(),
        problem: problem.into(),
        fix: fix.into(),
    }
}

/// Errors reading or writing a friction law file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrictionLawError {
    /// The text is not valid RON for a [`FrictionLawSpec`].
    #[error(
        "{source_name}:{line}:{col}: not a friction law: {message}; the accepted forms are \
         `Gu2022Eq10`, `Polynomial(coefficients: [..], w_min_pct: .., w_max_pct: ..)`, \
         `Table(points: [(w_pct: .., mu: ..), ..])`, `Constant(mu: ..)`"
    )]
    Syntax {
        /// File name or other label of the text.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// The RON parser's message.
        message: String,
    },
    /// The RON parsed but a field is invalid.
    #[error("{source_name}: {invalid}")]
    Invalid {
        /// File name or other label of the text.
        source_name: String,
        /// The field and the problem.
        invalid: InvalidLaw,
    },
    /// Serialising to RON failed (should not happen for a validated law).
    #[error("cannot write the friction law as RON: {message}")]
    Write {
        /// The serialiser's message.
        message: String,
    },
    /// The file could not be read.
    #[error("{path}: cannot read the friction law file: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's message.
        message: String,
    },
}

impl FrictionLawSpec {
    /// Parses RON text and validates it; `source_name` (usually the file path) prefixes
    /// every error message.
    pub fn load_ron_str(text: &str, source_name: &str) -> Result<AnyFrictionLaw, FrictionLawError> {
        let spec: FrictionLawSpec = ron::from_str(text).map_err(|e| FrictionLawError::Syntax {
            source_name: source_name.to_string(),
            line: e.span.start.line,
            col: e.span.start.col,
            message: e.code.to_string(),
        })?;
        spec.validate()
            .map_err(|invalid| FrictionLawError::Invalid {
                source_name: source_name.to_string(),
                invalid,
            })
    }

    /// Reads and validates a RON friction law file.
    pub fn load_ron_file(path: &std::path::Path) -> Result<AnyFrictionLaw, FrictionLawError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| FrictionLawError::Io {
            path: name.clone(),
            message: e.to_string(),
        })?;
        Self::load_ron_str(&text, &name)
    }

    /// Checks the data and builds the law a scenario evaluates.
    pub fn validate(&self) -> Result<AnyFrictionLaw, InvalidLaw> {
        let kind = match self {
            FrictionLawSpec::Gu2022Eq10 => LawKind::Polynomial(PolynomialLaw::gu2022_eq10()),
            FrictionLawSpec::Polynomial {
                coefficients,
                w_min_pct,
                w_max_pct,
            } => LawKind::Polynomial(PolynomialLaw::new(
                coefficients.clone(),
                *w_min_pct,
                *w_max_pct,
            )?),
            FrictionLawSpec::Table { points } => LawKind::Table(TableLaw::new(points)?),
            FrictionLawSpec::Constant { mu } => LawKind::Constant(ConstantLaw::new(*mu)?),
        };
        Ok(AnyFrictionLaw {
            spec: self.clone(),
            kind,
        })
    }

    /// The spec as pretty RON, which [`FrictionLawSpec::load_ron_str`] reads back to the
    /// same values (f64 is written in its shortest round-trip form).
    pub fn to_ron_string(&self) -> Result<String, FrictionLawError> {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default()).map_err(|e| {
            FrictionLawError::Write {
                message: e.to_string(),
            }
        })
    }
}

fn check_finite(field: &str, value: f64, what: &str) -> Result<(), InvalidLaw> {
    if value.is_nan() {
        Err(invalid(
            field,
            "is NaN",
            format!("write {what} as a finite number"),
        ))
    } else if value.is_infinite() {
        Err(invalid(
            field,
            format!("is {value}"),
            format!("write {what} as a finite number"),
        ))
    } else {
        Ok(())
    }
}

fn check_w_pct(field: &str, w_pct: f64) -> Result<(), InvalidLaw> {
    check_finite(field, w_pct, "the water content in %")?;
    if !(0.0..=100.0).contains(&w_pct) {
        return Err(invalid(
            field,
            format!("{w_pct} % is outside 0–100 %"),
            "give the water content in percent (w = 100·θ), not as a fraction above 1 or below 0",
        ));
    }
    Ok(())
}

fn check_mu(field: &str, mu: f64) -> Result<(), InvalidLaw> {
    check_finite(field, mu, "the friction coefficient")?;
    if mu <= 0.0 {
        return Err(invalid(
            field,
            format!("μ = {mu} is not positive"),
            "a friction coefficient must be > 0: correct the value",
        ));
    }
    Ok(())
}

/// μ = Σ cₖ·wᵏ (w in %) on a calibrated range; eq. 10 is one.
#[derive(Debug, Clone, PartialEq)]
pub struct PolynomialLaw {
    coefficients: Vec<f64>,
    range: WaterRange,
}

impl PolynomialLaw {
    /// Validates coefficients (lowest degree first, w in %) and a range in % with
    /// 0 ≤ `w_min_pct` < `w_max_pct` ≤ 100 on which μ > 0.
    pub fn new(coefficients: Vec<f64>, w_min_pct: f64, w_max_pct: f64) -> Result<Self, InvalidLaw> {
        if coefficients.is_empty() {
            return Err(invalid(
                "Polynomial.coefficients",
                "is empty",
                "give at least one coefficient, lowest degree first (μ = c0 + c1·w + …, w in %)",
            ));
        }
        for (k, c) in coefficients.iter().enumerate() {
            check_finite(
                &format!("Polynomial.coefficients[{k}]"),
                *c,
                "the coefficient",
            )?;
        }
        check_w_pct("Polynomial.w_min_pct", w_min_pct)?;
        check_w_pct("Polynomial.w_max_pct", w_max_pct)?;
        if w_min_pct >= w_max_pct {
            return Err(invalid(
                "Polynomial.w_max_pct",
                format!("{w_max_pct} % is not above w_min_pct = {w_min_pct} %"),
                "give the calibrated range as w_min_pct < w_max_pct",
            ));
        }
        let law = PolynomialLaw {
            coefficients,
            range: WaterRange {
                min_pct: w_min_pct,
                max_pct: w_max_pct,
            },
        };
        let n = POSITIVITY_SAMPLES;
        for i in 0..n {
            let w = w_min_pct + (w_max_pct - w_min_pct) * i as f64 / (n - 1) as f64;
            let mu = law.eval_pct(w);
            if !(mu.is_finite() && mu > 0.0) {
                return Err(invalid(
                    "Polynomial.coefficients",
                    format!(
                        "μ({w} %) = {mu} is not a positive finite friction coefficient \
                         (checked at {n} evenly spaced points of {w_min_pct}–{w_max_pct} %)"
                    ),
                    "correct the coefficients or narrow the range to where μ > 0",
                ));
            }
        }
        Ok(law)
    }

    /// Eq. 10 of Gu et al. (2022) on 5–40 %.
    pub fn gu2022_eq10() -> Self {
        PolynomialLaw {
            coefficients: GU2022_EQ10_COEFFICIENTS.to_vec(),
            range: WaterRange {
                min_pct: GU2022_EQ10_W_MIN_PCT,
                max_pct: GU2022_EQ10_W_MAX_PCT,
            },
        }
    }

    /// Coefficients, lowest degree first, w in %.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// μ at `w_pct` by Horner's rule, without clamping.
    pub fn eval_pct(&self, w_pct: f64) -> f64 {
        self.coefficients
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * w_pct + c)
    }

    fn derivative_pct(&self, w_pct: f64) -> f64 {
        self.coefficients
            .iter()
            .enumerate()
            .skip(1)
            .rev()
            .fold(0.0, |acc, (k, c)| acc * w_pct + k as f64 * c)
    }
}

impl FrictionLaw for PolynomialLaw {
    fn mu_at(&self, theta: f64) -> FrictionValue {
        let (w, clamp) = self.range.clamp_pct(100.0 * theta);
        FrictionValue {
            mu: self.eval_pct(w),
            clamp,
        }
    }

    fn calibrated_range(&self) -> Option<WaterRange> {
        Some(self.range)
    }

    fn dmu_dw_per_pct(&self, w_pct: f64) -> f64 {
        if self.range.clamp_pct(w_pct).1 != Clamp::None {
            return 0.0;
        }
        self.derivative_pct(w_pct)
    }
}

/// Piecewise-linear μ(w) through points of strictly increasing w (%).
#[derive(Debug, Clone, PartialEq)]
pub struct TableLaw {
    w_pct: Vec<f64>,
    mu: Vec<f64>,
}

impl TableLaw {
    /// Validates at least two points, sorted by strictly increasing `w_pct` in 0–100 %,
    /// each with a finite μ > 0.
    pub fn new(points: &[TablePoint]) -> Result<Self, InvalidLaw> {
        if points.len() < 2 {
            return Err(invalid(
                "Table.points",
                format!("has {} point(s)", points.len()),
                "give at least two (w_pct: .., mu: ..) points, or use Constant(mu: ..)",
            ));
        }
        for (i, p) in points.iter().enumerate() {
            check_w_pct(&format!("Table.points[{i}].w_pct"), p.w_pct)?;
            check_mu(&format!("Table.points[{i}].mu"), p.mu)?;
            if i > 0 && p.w_pct <= points[i - 1].w_pct {
                return Err(invalid(
                    format!("Table.points[{i}].w_pct"),
                    format!(
                        "{} % is not greater than points[{}].w_pct = {} %",
                        p.w_pct,
                        i - 1,
                        points[i - 1].w_pct
                    ),
                    "sort the points by increasing w_pct and merge duplicates",
                ));
            }
        }
        Ok(TableLaw {
            w_pct: points.iter().map(|p| p.w_pct).collect(),
            mu: points.iter().map(|p| p.mu).collect(),
        })
    }

    /// Index i of the segment [w_i, w_{i+1}] holding `w` (clamped to the first/last).
    fn segment(&self, w: f64) -> usize {
        let n = self.w_pct.len();
        self.w_pct
            .partition_point(|&x| x <= w)
            .saturating_sub(1)
            .min(n - 2)
    }
}

impl FrictionLaw for TableLaw {
    fn mu_at(&self, theta: f64) -> FrictionValue {
        let range = self.calibrated_range_inner();
        let (w, clamp) = range.clamp_pct(100.0 * theta);
        let i = self.segment(w);
        let (w0, w1, m0, m1) = (self.w_pct[i], self.w_pct[i + 1], self.mu[i], self.mu[i + 1]);
        // Convex combination: stays within [min(m0, m1), max(m0, m1)].
        let t = ((w - w0) / (w1 - w0)).clamp(0.0, 1.0);
        FrictionValue {
            mu: m0 + (m1 - m0) * t,
            clamp,
        }
    }

    fn calibrated_range(&self) -> Option<WaterRange> {
        Some(self.calibrated_range_inner())
    }

    fn dmu_dw_per_pct(&self, w_pct: f64) -> f64 {
        if self.calibrated_range_inner().clamp_pct(w_pct).1 != Clamp::None {
            return 0.0;
        }
        let i = self.segment(w_pct);
        (self.mu[i + 1] - self.mu[i]) / (self.w_pct[i + 1] - self.w_pct[i])
    }
}

impl TableLaw {
    fn calibrated_range_inner(&self) -> WaterRange {
        WaterRange {
            min_pct: self.w_pct[0],
            max_pct: self.w_pct[self.w_pct.len() - 1],
        }
    }
}

/// μ independent of water content; never clamps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantLaw {
    mu: f64,
}

impl ConstantLaw {
    /// Validates a finite μ > 0.
    pub fn new(mu: f64) -> Result<Self, InvalidLaw> {
        check_mu("Constant.mu", mu)?;
        Ok(ConstantLaw { mu })
    }
}

impl FrictionLaw for ConstantLaw {
    fn mu_at(&self, theta: f64) -> FrictionValue {
        let clamp = if theta.is_finite() {
            Clamp::None
        } else {
            Clamp::NonFiniteInput
        };
        FrictionValue { mu: self.mu, clamp }
    }

    fn calibrated_range(&self) -> Option<WaterRange> {
        None
    }

    fn dmu_dw_per_pct(&self, _w_pct: f64) -> f64 {
        0.0
    }
}

#[derive(Debug, Clone, PartialEq)]
enum LawKind {
    Polynomial(PolynomialLaw),
    Table(TableLaw),
    Constant(ConstantLaw),
}

/// A validated friction law of any kind: what a scenario holds and calls per particle.
#[derive(Debug, Clone, PartialEq)]
pub struct AnyFrictionLaw {
    spec: FrictionLawSpec,
    kind: LawKind,
}

impl AnyFrictionLaw {
    /// The data this law was built from (write it back with
    /// [`FrictionLawSpec::to_ron_string`]).
    pub fn spec(&self) -> &FrictionLawSpec {
        &self.spec
    }
}

impl FrictionLaw for AnyFrictionLaw {
    fn mu_at(&self, theta: f64) -> FrictionValue {
        match &self.kind {
            LawKind::Polynomial(l) => l.mu_at(theta),
            LawKind::Table(l) => l.mu_at(theta),
            LawKind::Constant(l) => l.mu_at(theta),
        }
    }

    fn calibrated_range(&self) -> Option<WaterRange> {
        match &self.kind {
            LawKind::Polynomial(l) => l.calibrated_range(),
            LawKind::Table(l) => l.calibrated_range(),
            LawKind::Constant(l) => l.calibrated_range(),
        }
    }

    fn dmu_dw_per_pct(&self, w_pct: f64) -> f64 {
        match &self.kind {
            LawKind::Polynomial(l) => l.dmu_dw_per_pct(w_pct),
            LawKind::Table(l) => l.dmu_dw_per_pct(w_pct),
            LawKind::Constant(l) => l.dmu_dw_per_pct(w_pct),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eq10() -> AnyFrictionLaw {
        FrictionLawSpec::Gu2022Eq10.validate().unwrap()
    }

    #[test]
    fn eq10_matches_hand_computed_values() {
        // −0.0004·w² + 0.018·w + 0.4056 worked by hand:
        let cases = [
            (5.0, 0.4856),  // −0.01 + 0.09 + 0.4056
            (10.0, 0.5456), // −0.04 + 0.18 + 0.4056
            (20.0, 0.6056), // −0.16 + 0.36 + 0.4056
            (22.5, 0.6081), // −0.2025 + 0.405 + 0.4056
            (30.0, 0.5856), // −0.36 + 0.54 + 0.4056
            (40.0, 0.4856), // −0.64 + 0.72 + 0.4056
        ];
        for (w, mu) in cases {
            let v = eq10().mu_at(w / 100.0);
            assert!((v.mu - mu).abs() < 1e-12, "w = {w}: {} vs {mu}", v.mu);
            assert_eq!(v.clamp, Clamp::None, "w = {w}");
        }
    }

    #[test]
    fn eq10_clamps_outside_5_to_40_pct_and_says_so() {
        let law = eq10();
        let below = law.mu_at(0.02);
        assert_eq!(below.clamp, Clamp::BelowRange);
        assert!((below.mu - 0.4856).abs() < 1e-12);
        let above = law.mu_at(0.45);
        assert_eq!(above.clamp, Clamp::AboveRange);
        assert!((above.mu - 0.4856).abs() < 1e-12);
        let nan = law.mu_at(f64::NAN);
        assert_eq!(nan.clamp, Clamp::NonFiniteInput);
        assert!(nan.mu.is_finite());
    }

    #[test]
    fn eq10_is_not_monotonic_and_the_helpers_say_so() {
        let law = eq10();
        assert_eq!(slope_sign(&law, 10.0), SlopeSign::Rising);
        assert_eq!(slope_sign(&law, 22.5), SlopeSign::Flat);
        assert_eq!(slope_sign(&law, 30.0), SlopeSign::Falling);
        assert_eq!(slope_sign(&law, 45.0), SlopeSign::Flat);
        let tp = turning_points(&law, 101);
        assert_eq!(tp.len(), 1);
        assert!((tp[0].w_pct - 22.5).abs() < 1e-8, "{tp:?}");
        assert!((tp[0].mu - 0.6081).abs() < 1e-12);
        assert_eq!(tp[0].kind, TurningKind::Maximum);
    }

    #[test]
    fn table_interpolates_linearly_and_clamps() {
        let law = TableLaw::new(&[
            TablePoint {
                w_pct: 10.0,
                mu: 0.6,
            },
            TablePoint {
                w_pct: 20.0,
                mu: 0.4,
            },
            TablePoint {
                w_pct: 30.0,
                mu: 0.5,
            },
        ])
        .unwrap();
        assert!((law.mu_at(0.15).mu - 0.5).abs() < 1e-15);
        assert!((law.mu_at(0.25).mu - 0.45).abs() < 1e-15);
        assert_eq!(law.mu_at(0.20).mu, 0.4);
        assert_eq!(law.mu_at(0.30).mu, 0.5);
        assert_eq!(law.mu_at(0.30).clamp, Clamp::None);
        assert_eq!(
            law.mu_at(0.05),
            FrictionValue {
                mu: 0.6,
                clamp: Clamp::BelowRange
            }
        );
        assert_eq!(
            law.mu_at(0.35),
            FrictionValue {
                mu: 0.5,
                clamp: Clamp::AboveRange
            }
        );
        let tp = turning_points(&law, 11);
        assert_eq!(tp.len(), 1);
        assert!((tp[0].w_pct - 20.0).abs() < 1e-8);
        assert_eq!(tp[0].kind, TurningKind::Minimum);
    }

    #[test]
    fn constant_never_clamps_a_finite_input() {
        let law = ConstantLaw::new(0.5).unwrap();
        assert_eq!(
            law.mu_at(2.0),
            FrictionValue {
                mu: 0.5,
                clamp: Clamp::None
            }
        );
        assert_eq!(law.mu_at(f64::INFINITY).clamp, Clamp::NonFiniteInput);
        assert!(ConstantLaw::new(0.0).is_err());
        assert!(ConstantLaw::new(f64::NAN).is_err());
    }

    #[test]
    fn polynomial_negative_inside_range_is_rejected_with_the_point() {
        // μ = −0.1 + 0.01·w is negative below 10 %; the first sample, w = 0, fails.
        let err = PolynomialLaw::new(vec![-0.1, 0.01], 0.0, 50.0).unwrap_err();
        assert_eq!(err.field, "Polynomial.coefficients");
        assert_eq!(
            err.to_string(),
            "field `Polynomial.coefficients`: μ(0 %) = -0.1 is not a positive finite friction \
             coefficient (checked at 1001 evenly spaced points of 0–50 %); correct the \
             coefficients or narrow the range to where μ > 0"
        );
    }

    #[test]
    fn clamp_record_counts_and_merges() {
        let law = eq10();
        let mut a = ClampRecord::default();
        let mut b = ClampRecord::default();
        for theta in [0.01, 0.10, 0.20] {
            law.mu_recorded(theta, &mut a);
        }
        for theta in [0.5, 0.03, f64::NAN] {
            law.mu_recorded(theta, &mut b);
        }
        a.merge(&b);
        assert_eq!(a.evaluations, 6);
        assert_eq!(
            (a.below_range, a.above_range, a.non_finite_input),
            (2, 1, 1)
        );
        assert_eq!(a.lowest_below_pct, Some(1.0));
        assert_eq!(a.highest_above_pct, Some(50.0));
        let w = a.warning(law.calibrated_range()).unwrap();
        assert!(
            w.starts_with("the friction law was clamped in 4 of 6 evaluations: 2 below"),
            "{w}"
        );
        assert_eq!(ClampRecord::default().warning(None), None);
    }
}
