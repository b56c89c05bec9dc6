//! The calibration of Gu et al. (2022), sect. 2.2 steps 3–5, on the DEM: one function
//! that both `cargo xtask calibrate` and `raindem calibrate` call.
//!
//! 1. Run the virtual direct shear test ([`crate::direct_shear`]) at every μ of a grid
//!    and every normal stress of the lab table, one prepared sample per stress:
//!    τ_f(μ_j, σ_i) tabulated ([`TabulatedOracle`]). Water content does not enter the
//!    DEM, so one table serves every group.
//! 2. Fit the DEM's own Mohr–Coulomb envelope at each grid μ (c, φ).
//! 3. Invert every lab test on the table for μ within the table's bracket, average per
//!    group and fit μ(w) by a polynomial of the given degree ([`calibrate`]).

use crate::direct_shear::{
    envelope_of, peak_strength_pa, DirectShearError, DirectShearOracle, DirectShearResult,
    DirectShearSettings,
};
use crate::inversion::{
    calibrate, Calibration, CalibrationError, CalibrationSettings, InversionSettings,
    ShearStrengthOracle,
};
use crate::lab_table::LabTable;
use crate::mohr_coulomb::MohrCoulombFit;
use crate::tabulated_oracle::{TableLookupError, TabulateError, TabulatedOracle};
use std::time::Instant;

/// Default μ grid: dense where the lab strengths of a soil like the paper's land
/// (τ/σₙ ≈ 0.5–0.65 needs μ ≈ 0.1–0.25 in these dense samples), up to 0.4, above which
/// the peak strength of rolling spheres hardly rises with μ.
pub const DEFAULT_MU_GRID: [f64; 8] = [0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4];

/// One finished DEM run, for a caller's progress line.
#[derive(Debug, Clone, Copy)]
pub struct DemRun<'a> {
    /// 1-based count of runs so far.
    pub index: usize,
    /// Runs in all.
    pub total: usize,
    /// Particle friction of the run.
    pub mu: f64,
    /// Normal stress, Pa.
    pub normal_stress_pa: f64,
    /// The run's result (peak, servo error, time).
    pub result: &'a DirectShearResult,
    /// Wall time since the calibration started, s.
    pub elapsed_s: f64,
}

/// The DEM's Mohr–Coulomb envelope at one grid μ.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DemEnvelope {
    /// The particle friction.
    pub mu: f64,
    /// The fit over the table's normal stresses, or why there is none (serialised as
    /// `{"Ok": fit}` or `{"Err": "message"}`).
    #[serde(serialize_with = "fit_or_message")]
    pub fit: Result<MohrCoulombFit, DirectShearError>,
}

/// Serialises an envelope's fit as serde serialises a `Result`, the error as its
/// message.
fn fit_or_message<S: serde::Serializer>(
    fit: &Result<MohrCoulombFit, DirectShearError>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    match fit {
        Ok(f) => serializer.serialize_newtype_variant("Result", 0, "Ok", f),
        Err(e) => serializer.serialize_newtype_variant("Result", 1, "Err", &e.to_string()),
    }
}

/// Everything a DEM calibration produced.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DemCalibration {
    /// The lab table's source name.
    pub lab: String,
    /// The shear box settings.
    pub settings: DirectShearSettings,
    /// The μ grid.
    pub mu_grid: Vec<f64>,
    /// τ_f(μ, σ) from the DEM.
    pub dem_table: TabulatedOracle,
    /// (σ, μ_a, μ_b) where the DEM strength falls as μ rises.
    pub decreasing_segments: Vec<(f64, f64, f64)>,
    /// The DEM's envelope at each grid μ.
    pub dem_envelopes: Vec<DemEnvelope>,
    /// The inversion and the fitted law.
    pub calibration: Calibration,
    /// Every shear run.
    pub runs: Vec<DirectShearResult>,
    /// Wall time, s.
    pub seconds: f64,
}

/// Why a DEM calibration failed.
#[derive(Debug, thiserror::Error)]
pub enum DemCalibrationError {
    /// A shear test failed or the grid/stresses are invalid.
    #[error("the DEM direct shear test failed: {0}")]
    Sampling(#[from] TabulateError<DirectShearError>),
    /// The inversion or the fit failed (e.g. a lab strength outside what the DEM
    /// reaches on the grid, or fewer than two water contents).
    #[error(transparent)]
    Calibration(#[from] CalibrationError<TableLookupError>),
}

/// Reports each run to `on_run`.
struct Reporting<'a> {
    dem: DirectShearOracle,
    runs: usize,
    total: usize,
    started: Instant,
    on_run: &'a mut dyn FnMut(&DemRun<'_>),
}

impl ShearStrengthOracle for Reporting<'_> {
    type Error = DirectShearError;

    fn peak_shear_strength_pa(&mut self, mu: f64, sigma_pa: f64) -> Result<f64, Self::Error> {
        self.peak_shear_strengths_pa(&[(mu, sigma_pa)])
            .pop()
            .expect("one result per point")
    }

    fn peak_shear_strengths_pa(&mut self, points: &[(f64, f64)]) -> Vec<Result<f64, Self::Error>> {
        let results = self.dem.run_many(points);
        let mut taus = Vec::with_capacity(results.len());
        for r in results {
            taus.push(r.and_then(|result| {
                let tau = peak_strength_pa(&result)?;
                self.runs += 1;
                (self.on_run)(&DemRun {
                    index: self.runs,
                    total: self.total,
                    mu: result.particle_friction,
                    normal_stress_pa: result.normal_stress_pa,
                    result: &result,
                    elapsed_s: self.started.elapsed().as_secs_f64(),
                });
                Ok(tau)
            }));
        }
        taus
    }
}

/// The normal stresses of a lab table, sorted, without repeats (Pa).
pub fn lab_stresses_pa(table: &LabTable) -> Vec<f64> {
    let mut s: Vec<f64> = table.tests.iter().map(|t| t.normal_stress_pa).collect();
    s.sort_by(f64::total_cmp);
    s.dedup();
    s
}

/// Calibrates μ(w) for `table` on the DEM shear box of `settings`, sampling the μ
/// `grid` and fitting a polynomial of `degree`; `on_run` hears of every DEM run.
pub fn calibrate_on_dem(
    table: &LabTable,
    settings: DirectShearSettings,
    grid: &[f64],
    degree: usize,
    on_run: &mut dyn FnMut(&DemRun<'_>),
) -> Result<DemCalibration, DemCalibrationError> {
    let stresses = lab_stresses_pa(table);
    let started = Instant::now();
    let mut reporting = Reporting {
        dem: DirectShearOracle::new(settings),
        runs: 0,
        total: grid.len() * stresses.len(),
        started,
        on_run,
    };
    let mut tab = TabulatedOracle::sample(&mut reporting, grid, &stresses)?;
    let runs = reporting.dem.runs().to_vec();
    let decreasing_segments = tab.decreasing_segments();
    let dem_envelopes = grid
        .iter()
        .map(|&mu| {
            let at: Vec<_> = runs
                .iter()
                .filter(|r| r.particle_friction == mu)
                .cloned()
                .collect();
            DemEnvelope {
                mu,
                fit: envelope_of(&at),
            }
        })
        .collect();
    let (mu_min, mu_max) = tab.bracket();
    let cal_settings = CalibrationSettings {
        inversion: InversionSettings {
            mu_min,
            mu_max,
            ..InversionSettings::default()
        },
        degree,
        ..CalibrationSettings::default()
    };
    let calibration = calibrate(table, &mut tab, &cal_settings)?;
    Ok(DemCalibration {
        lab: table.source_name.clone(),
        settings,
        mu_grid: grid.to_vec(),
        dem_table: tab,
        decreasing_segments,
        dem_envelopes,
        calibration,
        runs,
        seconds: started.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mohr_coulomb::fit_mohr_coulomb;

    /// The JSON of an envelope is serde's JSON of a `Result` whose error is the
    /// message: `{"Ok": fit}` or `{"Err": "message"}`.
    #[test]
    fn an_envelope_serialises_its_error_as_the_message() {
        for stresses in [&[1e4, 2e4][..], &[1e4][..]] {
            let strengths: Vec<f64> = stresses.iter().map(|s| 0.5 * s).collect();
            let fit = fit_mohr_coulomb(stresses, &strengths).map_err(DirectShearError::Envelope);
            let as_string: Result<MohrCoulombFit, String> = fit.clone().map_err(|e| e.to_string());
            let want = serde_json::json!({ "mu": 0.1, "fit": as_string });
            let got = serde_json::to_value(DemEnvelope { mu: 0.1, fit }).unwrap();
            assert_eq!(got, want);
        }
        let one = fit_mohr_coulomb(&[1e4], &[5e3]).map_err(DirectShearError::Envelope);
        let json = serde_json::to_value(DemEnvelope { mu: 0.1, fit: one }).unwrap();
        assert!(json["fit"]["Err"]
            .as_str()
            .unwrap()
            .starts_with("the Mohr–Coulomb fit of the peaks: 1 distinct normal stress"));
    }
}
