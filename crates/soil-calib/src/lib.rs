//! soil-calib: particle friction as a function of water content, and its calibration.
//!
//! Gu et al. (2022, *Water* 14, 3663), sect. 2.2 and 3.3, model the loss of soil strength
//! on wetting as a loss of the inter-particle friction coefficient μ, calibrated by
//! direct shear tests and fitted as μ(w) (their eq. 10). This crate holds everything of
//! that which does not need the DEM:
//!
//! 1. [`friction_law`] — the [`FrictionLaw`] trait a scenario calls per particle, the laws
//!    (eq. 10, polynomial, table, constant) as RON data ([`FrictionLawSpec`]), clamping
//!    outside the calibrated range with a visible flag ([`Clamp`], [`ClampRecord`]), and
//!    the slope helpers that show eq. 10 is not monotonic.
//! 2. [`polyfit`] — least-squares polynomial fit by Householder QR, with R² and residuals.
//! 3. [`mohr_coulomb`] — τ = c + σ·tan φ fitted over normal stresses.
//! 4. [`lab_table`] — the lab CSV `water_content_pct,normal_stress_kpa,shear_strength_kpa`.
//! 5. [`inversion`] — the [`ShearStrengthOracle`] seam that the DEM direct shear test will
//!    implement, the bracketed root finder for μ, and [`calibrate`]: lab table → μ per
//!    water content → fitted law + chart data ([`fit_chart`]).
//!
//! SI inside: stresses in Pa, water content as θ (0..1) at the [`FrictionLaw`] call and
//! as w in % (= 100·θ) where the paper uses it, always named `_pct`. No DEM dependency.

pub mod fit_chart;
pub mod friction_law;
pub mod inversion;
pub mod lab_table;
pub mod mohr_coulomb;
pub mod polyfit;

pub use fit_chart::{sample_law, FitChart};
pub use friction_law::{
    AnyFrictionLaw, Clamp, ClampRecord, FrictionLaw, FrictionLawError, FrictionLawSpec,
    FrictionValue, InvalidLaw, SlopeSign, TablePoint, WaterRange,
};
pub use inversion::{
    calibrate, invert_friction, Calibration, CalibrationError, CalibrationSettings,
    FrictionInversion, GroupTarget, InversionError, InversionSettings, ShearStrengthOracle,
};
pub use lab_table::{LabGroup, LabTable, LabTableError, LabTest};
pub use mohr_coulomb::{fit_mohr_coulomb, MohrCoulombError, MohrCoulombFit};
pub use polyfit::{polyfit, PolyFit, PolyFitError};
