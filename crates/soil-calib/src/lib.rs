//! soil-calib: particle friction as a function of water content, and its calibration.
//!
//! Gu et al. (2022, *Water* 14, 3663), sect. 2.2 and 3.3, model the loss of soil strength
//! on wetting as a loss of the inter-particle friction coefficient μ, calibrated by
//! direct shear tests and fitted as μ(w) (their eq. 10). This crate holds all of it, the
//! laws and fits and the virtual direct shear test on dem-core they are calibrated on:
//!
//! 1. [`friction_law`] — the [`FrictionLaw`] trait a scenario calls per particle, the laws
//!    (eq. 10, polynomial, table, constant) as RON data ([`FrictionLawSpec`]), clamping
//!    outside the calibrated range with a visible flag ([`Clamp`], [`ClampRecord`]), and
//!    the slope helpers that show eq. 10 is not monotonic.
//! 2. [`mod@polyfit`] — least-squares polynomial fit by Householder QR, with R² and residuals.
//! 3. [`mohr_coulomb`] — τ = c + σ·tan φ fitted over normal stresses.
//! 4. [`lab_table`] — the lab CSV `water_content_pct,normal_stress_kpa,shear_strength_kpa`.
//! 5. [`inversion`] — the [`ShearStrengthOracle`] seam that the DEM direct shear test
//!    implements, the bracketed root finder for μ, and [`calibrate`]: lab table → μ per
//!    water content → fitted law + chart data ([`fit_chart`]).
//! 6. [`tabulated_oracle`] — τ_f(μ, σₙ) sampled once on a μ grid and interpolated, so the
//!    DEM runs a fixed, small number of tests for all water contents.
//! 7. [`direct_shear`] — the virtual direct shear test on dem-core: split box, servo
//!    platen, peak and residual, [`DirectShearOracle`] (the [`ShearStrengthOracle`] the
//!    calibration runs on); its sample comes from [`sample_packing`].
//! 8. [`strength_envelope`] — c′ (kPa) and φ′ of the micro-parameters μ and contact bond
//!    strength σ_b over several packings ([`StrengthSamples`]), and the (μ, σ_b) that
//!    give a stated c′ and φ′ ([`calibrate_strength`]).
//! 9. [`chart_svg`] — a minimal hand-made SVG of a [`FitChart`].
//!
//! ## How the DEM half plugs in
//!
//! The virtual direct shear test ([`DirectShearOracle`]) implements
//! [`ShearStrengthOracle`]; `cargo xtask calibrate` then reads a [`LabTable`], calls [`calibrate`], writes
//! [`Calibration::law_ron_string`] and draws [`Calibration::chart`] with
//! [`chart_svg::fit_chart_svg`].
//! Here with an analytic stand-in for the shear box (τ_f = 1 kPa + σ·μ, the forward
//! relation of `data/lab/synthetic_direct_shear.csv`):
//!
//! ```
//! use soil_calib::{calibrate, CalibrationSettings, FrictionLaw, FrictionLawSpec, LabTable,
//!                  ShearStrengthOracle};
//!
//! struct StandIn;
//! impl ShearStrengthOracle for StandIn {
//!     type Error = std::convert::Infallible;
//!     fn peak_shear_strength_pa(&mut self, mu: f64, sigma_pa: f64) -> Result<f64, Self::Error> {
//!         Ok(1e3 + sigma_pa * mu)
//!     }
//! }
//!
//! let csv = "water_content_pct,normal_stress_kpa,shear_strength_kpa\n\
//!            10,50,28.28\n10,100,55.56\n20,50,31.28\n20,100,61.56\n30,50,30.28\n30,100,59.56\n";
//! let table = LabTable::parse_str(csv, "lab.csv")?;
//! let cal = calibrate(&table, &mut StandIn, &CalibrationSettings::default())?;
//! let ron = cal.law_ron_string("lab.csv")?;
//! let law = FrictionLawSpec::load_ron_str(&ron, "fitted.ron")?;
//! // Eq. 10 at 20 %: −0.16 + 0.36 + 0.4056.
//! assert!((law.mu_at(0.20).mu - 0.6056).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! SI inside: stresses in Pa, water content as θ (0..1) at the [`FrictionLaw`] call and
//! as w in % (= 100·θ) where the paper uses it, always named `_pct`. Only
//! [`direct_shear`] uses dem-core; everything else is plain numerics.

pub mod chart_svg;
pub mod dem_calibration;
pub mod direct_shear;
pub mod fit_chart;
pub mod friction_law;
pub mod inversion;
pub mod lab_table;
pub mod mohr_coulomb;
pub mod polyfit;
pub mod sample_packing;
pub mod strength_envelope;
pub mod tabulated_oracle;

pub use chart_svg::fit_chart_svg;
pub use dem_calibration::{
    calibrate_on_dem, lab_stresses_pa, DemCalibration, DemCalibrationError, DemEnvelope, DemRun,
    DEFAULT_MU_GRID,
};
pub use direct_shear::{
    envelope_of, peak_strength_pa, prepare_sample, run_direct_shear, Consolidation,
    DirectShearError, DirectShearOracle, DirectShearResult, DirectShearSettings, PeakStatus,
    PreparedSample, ShearRecord,
};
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
pub use strength_envelope::{
    calibrate_cohesion, calibrate_strength, CohesionBy, DirectShearSummary, MicroParameters,
    StrengthCalibration, StrengthCalibrationError, StrengthCalibrationSettings, StrengthEnvelope,
    StrengthSamples, StrengthTarget,
};
pub use tabulated_oracle::TabulatedOracle;
