//! The 1-D vertical column tool: a stack of equal nodes, described by a RON file.
//!
//! The column of length L (m) is split into N = L/Δz equal nodes of cross-section 1 m²
//! (so volumes in m³ read as water depths in m); node k is centred at z = (k + ½)Δz above
//! the bottom. Top and bottom conditions are boundary faces at z = L and z = 0
//! ([`crate::boundary`]); a `Flux` top is rain on the top node ([`crate::hyetograph`]), and
//! what the soil cannot take (ponding) is runoff. The file format is fixed (hydrologists
//! compare with HYDRUS):
//!
//! ```ron
//! (
//!     soil: (theta_r: 0.102, theta_s: 0.368, alpha_per_m: 3.35, n: 2.0, m: None, ks_m_per_s: 9.22e-5),
//!     length_m: 1.0,
//!     spacing_m: 0.01,
//!     initial: Head(-10.0),          // or Theta(0.2)
//!     top: Head(-0.75),              // or Flux([(0.0, 1.157e-5), (3600.0, 0.0)]), or Impermeable
//!     bottom: Impermeable,           // or FreeDrainage, or Head(0.0)
//!     flux_law: Richards,            // or Paper
//!     scheme: Implicit,              // or Explicit
//!     output_times_s: [3600.0, 86400.0],
//! )
//! ```
//!
//! The soil may add `air_entry_m: Some(-0.02)` (the air-entry head of Vogel et al. 2001,
//! `van_genuchten.rs`), which fine soils (n < 2) need for an answer that converges with
//! the spacing under ponding. Optional extra fields: `conductivity_mean` (`Arithmetic`, default, `Harmonic`,
//! `Geometric`, `Upstream`), `max_dt_s` (largest implicit step, default 3600 s),
//! `specific_storage_per_m` (Ss, 1/m: the soil holds positive pressure, so water over
//! an impermeable bottom builds a water table and the CSV's `h_m` is positive below it;
//! without it, the paper's model, water beyond θs runs off and h ≤ 0).

use std::io::Write;
use std::path::Path;

use serde::Deserialize;

use crate::boundary::{BoundaryKind, BoundaryLink};
use crate::error::HydroError;
use crate::flux_law::{ConductivityMean, FluxLaw};
use crate::hyetograph::Hyetograph;
use crate::mass_balance::MassBalance;
use crate::model::{HydroConfig, HydroModel, Scheme, StageTimers};
use crate::network::OwnedNetwork;
use crate::van_genuchten::VanGenuchtenParams;

/// Initial condition of the column.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub enum ColumnInitial {
    /// Uniform pressure head, m.
    Head(f64),
    /// Uniform water content.
    Theta(f64),
}

/// Condition at the top face.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub enum ColumnTop {
    /// Fixed pressure head at the surface, m.
    Head(f64),
    /// Rain: (start_s, intensity_m_per_s) steps of a hyetograph.
    Flux(Vec<(f64, f64)>),
    /// No flow.
    Impermeable,
}

/// Condition at the bottom face.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub enum ColumnBottom {
    /// No flow (default of the network).
    Impermeable,
    /// Unit gradient (gravity drainage).
    FreeDrainage,
    /// Fixed pressure head at the bottom, m.
    Head(f64),
}

/// The two flux laws by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
pub enum ColumnFluxLaw {
    /// Head-form Richards with gravity.
    #[default]
    Richards,
    /// The paper's diffusion law (eqs. 4–6).
    Paper,
}

/// A column description (the RON format of the module doc).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnConfig {
    /// The soil.
    pub soil: VanGenuchtenParams,
    /// Column length, m.
    pub length_m: f64,
    /// Node spacing, m (must divide the length).
    pub spacing_m: f64,
    /// Initial condition.
    pub initial: ColumnInitial,
    /// Top condition.
    pub top: ColumnTop,
    /// Bottom condition.
    pub bottom: ColumnBottom,
    /// Flux law (default `Richards`).
    #[serde(default)]
    pub flux_law: ColumnFluxLaw,
    /// Scheme (default `Implicit`).
    #[serde(default)]
    pub scheme: Scheme,
    /// Output times, s, increasing.
    pub output_times_s: Vec<f64>,
    /// Interface conductivity mean of the Richards law (optional, default arithmetic).
    #[serde(default)]
    pub conductivity_mean: ConductivityMean,
    /// Largest implicit step, s (optional, default 3600).
    #[serde(default)]
    pub max_dt_s: Option<f64>,
    /// Specific storage Ss, 1/m (optional): the soil holds positive pore pressure.
    #[serde(default)]
    pub specific_storage_per_m: Option<f64>,
    /// Where the description came from (set by [`ColumnConfig::parse`]; named in errors).
    #[serde(skip)]
    pub source: String,
}

/// One CSV row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnRow {
    /// Output time, s.
    pub time_s: f64,
    /// Node height above the bottom, m.
    pub z_m: f64,
    /// Water content.
    pub theta: f64,
    /// Pressure head, m.
    pub h_m: f64,
}

/// The result of a column run.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnOutput {
    /// One row per node per output time.
    pub rows: Vec<ColumnRow>,
    /// Mass balance at the end, m³ per m² of column (= m of water).
    pub mass_balance: MassBalance,
    /// Time ponding (runoff) first occurred, s.
    pub first_runoff_s: Option<f64>,
    /// Steps taken.
    pub steps: usize,
    /// Time per stage.
    pub timers: StageTimers,
}

impl ColumnConfig {
    /// Parses the RON text; `path` names the source in errors.
    pub fn parse(text: &str, path: &str) -> Result<Self, HydroError> {
        let mut cfg: Self = ron::from_str(text).map_err(|e| HydroError::InvalidColumn {
            path: path.to_string(),
            reason: e.to_string(),
        })?;
        cfg.source = path.to_string();
        Ok(cfg)
    }

    /// Reads and parses a RON file.
    pub fn load(path: &Path) -> Result<Self, HydroError> {
        let text = std::fs::read_to_string(path).map_err(|e| HydroError::Io {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    fn err(&self, reason: String) -> HydroError {
        let path = if self.source.is_empty() {
            "(in code)".to_string()
        } else {
            self.source.clone()
        };
        HydroError::InvalidColumn { path, reason }
    }

    /// Number of nodes L/Δz.
    pub fn node_count(&self) -> Result<usize, HydroError> {
        if !(self.length_m > 0.0 && self.length_m.is_finite()) {
            return Err(self.err(format!(
                "length_m = {} must be finite and > 0",
                self.length_m
            )));
        }
        if !(self.spacing_m > 0.0 && self.spacing_m <= self.length_m) {
            return Err(self.err(format!(
                "spacing_m = {} must lie in (0, length_m]",
                self.spacing_m
            )));
        }
        let n = (self.length_m / self.spacing_m).round();
        if (n * self.spacing_m - self.length_m).abs() > 1e-9 * self.length_m {
            return Err(self.err(format!(
                "spacing_m = {} does not divide length_m = {} into equal nodes; choose e.g. {}",
                self.spacing_m,
                self.length_m,
                self.length_m / n.max(1.0)
            )));
        }
        Ok(n as usize)
    }

    /// Builds the model (network, soil, initial state, boundaries, rain).
    pub fn build(&self) -> Result<HydroModel, HydroError> {
        let n = self.node_count()?;
        let mut soil = self.soil.build()?;
        if let Some(ss) = self.specific_storage_per_m {
            soil = soil
                .with_specific_storage(ss)
                .map_err(|e| self.err(format!("specific_storage_per_m: {e}")))?;
        }
        let dz = self.spacing_m;
        let net = OwnedNetwork::column(n, dz, 1.0);
        let theta0 = match self.initial {
            ColumnInitial::Head(h) if h.is_finite() => soil.theta_of_head(h),
            ColumnInitial::Theta(t) if t >= soil.theta_r() && t <= soil.theta_s() => t,
            other => {
                return Err(self.err(format!(
                    "initial {other:?} must be a finite head or a water content in [theta_r, theta_s] = [{}, {}]",
                    soil.theta_r(),
                    soil.theta_s()
                )))
            }
        };
        let mut config = HydroConfig {
            flux_law: match self.flux_law {
                ColumnFluxLaw::Richards => FluxLaw::Richards {
                    mean: self.conductivity_mean,
                },
                ColumnFluxLaw::Paper => FluxLaw::Paper,
            },
            ..Default::default()
        };
        if let Some(m) = self.max_dt_s {
            config.implicit.max_dt_s = m;
            config.implicit.initial_dt_s = config.implicit.initial_dt_s.min(m);
        }
        let mut model = HydroModel::new(&net, soil, &vec![theta0; n], config)?;
        match &self.top {
            ColumnTop::Head(h) => model.add_boundary(BoundaryLink {
                node: n - 1,
                kind: BoundaryKind::FixedHead { h_m: *h },
                area_m2: 1.0,
                distance_m: 0.5 * dz,
                face_height_m: self.length_m,
            })?,
            ColumnTop::Flux(steps) => {
                model.set_rain(&[(n - 1, 1.0)], Hyetograph::from_steps(steps)?)?
            }
            ColumnTop::Impermeable => {}
        }
        match self.bottom {
            ColumnBottom::Impermeable => {}
            ColumnBottom::FreeDrainage => model.add_boundary(BoundaryLink {
                node: 0,
                kind: BoundaryKind::FreeDrainage,
                area_m2: 1.0,
                distance_m: 0.5 * dz,
                face_height_m: 0.0,
            })?,
            ColumnBottom::Head(h) => model.add_boundary(BoundaryLink {
                node: 0,
                kind: BoundaryKind::FixedHead { h_m: h },
                area_m2: 1.0,
                distance_m: 0.5 * dz,
                face_height_m: 0.0,
            })?,
        }
        Ok(model)
    }

    /// Runs the column to each output time.
    pub fn run(&self) -> Result<ColumnOutput, HydroError> {
        let mut prev = 0.0;
        for &t in &self.output_times_s {
            if !(t.is_finite() && t >= prev) {
                return Err(self.err(format!(
                    "output_times_s must be finite, >= 0 and increasing; {t} follows {prev}"
                )));
            }
            prev = t;
        }
        let mut model = self.build()?;
        let mut rows = Vec::new();
        let mut steps = 0;
        for &t in &self.output_times_s {
            let rep = model.advance(t - model.time_s(), self.scheme)?;
            steps += rep.steps;
            let h = model.head_m();
            for (k, (&th, &hh)) in model.theta().iter().zip(&h).enumerate() {
                rows.push(ColumnRow {
                    time_s: t,
                    z_m: model.height_m()[k],
                    theta: th,
                    h_m: hh,
                });
            }
        }
        Ok(ColumnOutput {
            rows,
            mass_balance: model.mass_balance(),
            first_runoff_s: model.first_runoff_s(),
            steps,
            timers: model.timers(),
        })
    }
}

/// Writes `time_s,z_m,theta,h_m` rows.
pub fn write_csv(rows: &[ColumnRow], mut out: impl Write) -> std::io::Result<()> {
    writeln!(out, "time_s,z_m,theta,h_m")?;
    for r in rows {
        writeln!(out, "{},{},{},{}", r.time_s, r.z_m, r.theta, r.h_m)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const ISSUE_RON: &str = r#"(
    soil: (theta_r: 0.102, theta_s: 0.368, alpha_per_m: 3.35, n: 2.0, m: None, ks_m_per_s: 9.22e-5),
    length_m: 1.0,
    spacing_m: 0.01,
    initial: Head(-10.0),          // or Theta(0.2)
    top: Head(-0.75),              // or Flux([(0.0, 1.157e-5), (3600.0, 0.0)]): (start_s, intensity_m_per_s) steps
    bottom: Impermeable,           // or FreeDrainage, or Head(0.0)
    flux_law: Richards,            // or Paper
    scheme: Implicit,              // or Explicit
    output_times_s: [3600.0, 86400.0],
)"#;

    #[test]
    fn the_issue_format_parses() {
        let c = ColumnConfig::parse(ISSUE_RON, "issue.ron").unwrap();
        assert_eq!(c.node_count().unwrap(), 100);
        assert_eq!(c.soil.m, None);
        assert_eq!(c.top, ColumnTop::Head(-0.75));
        let alt = ISSUE_RON
            .replace("m: None", "m: Some(0.5)")
            .replace("Head(-10.0)", "Theta(0.2)")
            .replace(
                "top: Head(-0.75)",
                "top: Flux([(0.0, 1.157e-5), (3600.0, 0.0)])",
            )
            .replace("bottom: Impermeable", "bottom: FreeDrainage")
            .replace("flux_law: Richards", "flux_law: Paper")
            .replace("scheme: Implicit", "scheme: Explicit");
        let c = ColumnConfig::parse(&alt, "alt.ron").unwrap();
        assert_eq!(c.soil.m, Some(0.5));
        assert_eq!(c.initial, ColumnInitial::Theta(0.2));
        assert_eq!(c.top, ColumnTop::Flux(vec![(0.0, 1.157e-5), (3600.0, 0.0)]));
        assert_eq!(
            (c.bottom, c.flux_law, c.scheme),
            (
                ColumnBottom::FreeDrainage,
                ColumnFluxLaw::Paper,
                Scheme::Explicit
            )
        );
        let c =
            ColumnConfig::parse(&ISSUE_RON.replace("Impermeable", "Head(0.0)"), "b.ron").unwrap();
        assert_eq!(c.bottom, ColumnBottom::Head(0.0));
    }

    #[test]
    fn bad_files_say_what_is_wrong() {
        let e = ColumnConfig::parse(&ISSUE_RON.replace("alpha_per_m", "alpha"), "bad.ron")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("column file bad.ron:") && e.contains("alpha"),
            "{e}"
        );
        let c = ColumnConfig::parse(
            &ISSUE_RON.replace("spacing_m: 0.01", "spacing_m: 0.03"),
            "b.ron",
        )
        .unwrap();
        assert!(c
            .build()
            .unwrap_err()
            .to_string()
            .contains("does not divide"));
        let c =
            ColumnConfig::parse(&ISSUE_RON.replace("m: None", "m: Some(4.53)"), "b.ron").unwrap();
        assert!(c.build().unwrap_err().to_string().contains("`m` = 4.53"));
    }
}
