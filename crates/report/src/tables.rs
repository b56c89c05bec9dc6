//! Table 2, Table 3, the water balance and the timings as text (aligned columns, for
//! the terminal) and as markdown (for `report.md`), from a [`Summary`]; the readings
//! and gauge rises of any [`Comparison`] ([`comparison_readings`],
//! [`comparison_rises`]).
//!
//! Undefined values (see [`crate::summary`]) are written `—`. Errors are signed,
//! (simulated − field)/field × 100 %; the paper's printed errors are magnitudes and are
//! shown as printed in their own column.

use crate::comparison::Comparison;
use crate::observations::Quantity;
use crate::summary::{ModelPressure, Summary};

/// Column headers and cell rows of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Header cells.
    pub headers: Vec<String>,
    /// Data rows, each as long as `headers`.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Aligned plain text: a header line, a rule, the rows; numbers right-aligned.
    pub fn to_text(&self) -> String {
        let n = self.headers.len();
        let mut w = vec![0usize; n];
        for row in std::iter::once(&self.headers).chain(&self.rows) {
            for (i, c) in row.iter().enumerate().take(n) {
                w[i] = w[i].max(c.chars().count());
            }
        }
        let line = |row: &[String]| {
            let cells: Vec<String> = (0..n)
                .map(|i| {
                    let c = row.get(i).map(String::as_str).unwrap_or("");
                    let pad = w[i].saturating_sub(c.chars().count());
                    if i == 0 {
                        format!("{c}{}", " ".repeat(pad))
                    } else {
                        format!("{}{c}", " ".repeat(pad))
                    }
                })
                .collect();
            cells.join("  ").trim_end().to_string()
        };
        let mut out = line(&self.headers);
        out.push('\n');
        out.push_str(&"-".repeat(w.iter().sum::<usize>() + 2 * n.saturating_sub(1)));
        out.push('\n');
        for r in &self.rows {
            out.push_str(&line(r));
            out.push('\n');
        }
        out
    }

    /// A GitHub-flavoured markdown table; the first column left-aligned, the others right.
    pub fn to_markdown(&self) -> String {
        let esc = |c: &str| c.replace('|', "\\|");
        let mut out = format!(
            "| {} |\n",
            self.headers
                .iter()
                .map(|h| esc(h))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        let rule: Vec<&str> = (0..self.headers.len())
            .map(|i| if i == 0 { ":---" } else { "---:" })
            .collect();
        out.push_str(&format!("| {} |\n", rule.join(" | ")));
        for r in &self.rows {
            out.push_str(&format!(
                "| {} |\n",
                r.iter().map(|c| esc(c)).collect::<Vec<_>>().join(" | ")
            ));
        }
        out
    }
}

/// `v` with `decimals` decimals, `—` when undefined.
pub fn cell(v: Option<f64>, decimals: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.decimals$}"),
        _ => "—".to_string(),
    }
}

/// A signed value with an explicit `+`, `—` when undefined.
pub fn signed_cell(v: Option<f64>, decimals: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:+.decimals$}"),
        _ => "—".to_string(),
    }
}

/// A pressure of the paper (unit not stated), printed to 5 decimals as in Table 3.
fn pressure_cell(v: Option<f64>) -> String {
    cell(v, 5)
}

/// A pressure of a run given in Pa, written in kPa to 6 decimals (a mPa).
fn kpa_cell(v_pa: Option<f64>) -> String {
    cell(v_pa.map(|p| p / 1e3), 6)
}

/// Table 2: water content at the end of the 27 April rain, %.
pub fn table2(summary: &Summary) -> Table {
    let headers = [
        "point",
        "initial %",
        "field %",
        "simulated %",
        "error %",
        "paper sim. %",
        "paper error %",
        "paper printed |error| %",
    ];
    let rows = summary
        .water_content
        .iter()
        .map(|p| {
            vec![
                format!("No. {}", p.point),
                cell(Some(p.initial_pct), 2),
                cell(Some(p.field_pct), 2),
                cell(p.simulated_pct, 2),
                signed_cell(p.relative_error_pct, 2),
                cell(Some(p.paper_pct), 2),
                signed_cell(p.paper_relative_error_pct, 2),
                cell(p.paper_printed_error_pct, 2),
            ]
        })
        .collect();
    Table {
        headers: headers.iter().map(|s| s.to_string()).collect(),
        rows,
    }
}

fn model_rows(m: &ModelPressure) -> Vec<Vec<String>> {
    let mut rows = vec![vec![
        format!("{}: this run (kPa)", m.name),
        kpa_cell(m.start),
        kpa_cell(m.peak),
        kpa_cell(m.rise),
        cell(m.rise_fraction.map(|f| 100.0 * f), 4),
        signed_cell(m.rise_relative_error_pct, 2),
        "—".to_string(),
        "—".to_string(),
    ]];
    if let Some(p) = &m.paper {
        rows.push(vec![
            format!("{}: paper", m.name),
            pressure_cell(Some(p.start)),
            pressure_cell(Some(p.peak)),
            pressure_cell(Some(p.rise)),
            cell(p.rise_fraction.map(|f| 100.0 * f), 4),
            signed_cell(p.rise_relative_error_pct, 2),
            signed_cell(p.difference_relative_error_pct, 2),
            cell(p.printed_error_pct, 2),
        ]);
    }
    rows
}

/// Table 3: retaining-wall pressure on 12 May 2022, the field, each run and the paper's
/// simulation of the same model.
pub fn table3(summary: &Summary) -> Table {
    let headers = [
        "series",
        "start",
        "peak",
        "rise",
        "rise / start %",
        "error on rise/start %",
        "paper's error on rise %",
        "paper printed |error| %",
    ];
    let f = &summary.earth_pressure.field;
    let mut rows = vec![vec![
        "field (monitored, unit not stated)".to_string(),
        pressure_cell(Some(f.start)),
        pressure_cell(Some(f.peak)),
        pressure_cell(Some(f.rise)),
        cell(f.rise_fraction.map(|x| 100.0 * x), 4),
        "—".to_string(),
        "—".to_string(),
        "—".to_string(),
    ]];
    for m in &summary.earth_pressure.models {
        rows.extend(model_rows(m));
    }
    Table {
        headers: headers.iter().map(|s| s.to_string()).collect(),
        rows,
    }
}

/// The water balance of every run, m³.
pub fn mass_balance(summary: &Summary) -> Table {
    let headers = [
        "run",
        "rain in m³",
        "storage change m³",
        "runoff m³",
        "boundary out m³",
        "closure (relative)",
    ];
    let rows = summary
        .runs
        .iter()
        .map(|r| {
            let m = &r.mass_balance;
            vec![
                format!("{} / {}", r.scenario, r.model),
                cell(Some(m.rain_in_m3), 4),
                cell(Some(m.storage_change_m3), 4),
                cell(Some(m.runoff_m3), 4),
                cell(Some(m.boundary_out_m3), 4),
                match m.closure_relative {
                    c if c.is_finite() => format!("{c:.2e}"),
                    _ => "—".to_string(),
                },
            ]
        })
        .collect();
    Table {
        headers: headers.iter().map(|s| s.to_string()).collect(),
        rows,
    }
}

/// Equilibrium of every run: settle, relaxations not reached, friction clamps.
pub fn equilibrium(summary: &Summary) -> Table {
    let headers = [
        "run",
        "particles",
        "settle reached",
        "relaxations",
        "not reached",
        "most still moving (> 1 cm/s)",
        "most loose",
        "most loose and moving",
        "friction clamped",
        "equilibrium",
        "slope failed",
    ];
    let rows = summary
        .runs
        .iter()
        .map(|r| {
            vec![
                format!("{} / {}", r.scenario, r.model),
                r.particles.to_string(),
                if r.settle_reached { "yes" } else { "no" }.to_string(),
                r.relaxations.to_string(),
                r.relaxations_not_reached.to_string(),
                r.most_moving_particles.to_string(),
                r.most_loose_particles.to_string(),
                r.most_loose_moving.to_string(),
                r.friction_clamped.to_string(),
                format!(
                    "{}{}{}",
                    if r.equilibrium_reached {
                        "reached"
                    } else {
                        "NOT reached"
                    },
                    if r.stopped_early {
                        " (stopped early)"
                    } else {
                        ""
                    },
                    if r.failure.is_some() {
                        " (FAILED: see the notes)"
                    } else {
                        ""
                    }
                ),
                match &r.slope_failure {
                    Some(f) => format!(
                        "{:.2}–{:.2} h: {:.0} of {:.0} m³ {}, {:.2} m at most",
                        f.interval_start_s / 3600.0,
                        f.time_s / 3600.0,
                        f.slide_volume_m3,
                        f.body_volume_m3,
                        f.by.words(),
                        f.max_displacement_m
                    ),
                    None => "no".to_string(),
                },
            ]
        })
        .collect();
    Table {
        headers: headers.iter().map(|s| s.to_string()).collect(),
        rows,
    }
}

/// Wall-clock seconds per stage of every run.
pub fn timings(summary: &Summary) -> Table {
    let headers = [
        "run",
        "build s",
        "settle s",
        "hydro s",
        "mechanics s",
        "factor of safety s",
        "dem neighbours s",
        "dem contacts s",
        "dem forces s",
        "dem integration s",
        "total s",
    ];
    let rows = summary
        .runs
        .iter()
        .map(|r| {
            let t = &r.timings;
            let mut row = vec![format!("{} / {}", r.scenario, r.model)];
            row.extend(
                [
                    t.build_s,
                    t.settle_s,
                    t.hydro_s,
                    t.mechanics_s,
                    t.stability_s,
                    t.dem_neighbours_s,
                    t.dem_contacts_s,
                    t.dem_forces_s,
                    t.dem_integration_s,
                    t.total_s,
                ]
                .iter()
                .map(|&v| cell(Some(v), 2)),
            );
            row
        })
        .collect();
    Table {
        headers: headers.iter().map(|s| s.to_string()).collect(),
        rows,
    }
}

/// A comparison value in the quantity's display unit: θ in %, Pa, or as read when the
/// unit is not stated.
fn quantity_cell(q: Quantity, v: Option<f64>) -> String {
    match q {
        Quantity::WaterContent => cell(v.map(|x| 100.0 * x), 2),
        Quantity::PressurePa => cell(v, 1),
        Quantity::PressureUnstated => cell(v, 5),
    }
}

/// The display unit of a quantity's values in [`comparison_readings`].
fn quantity_unit(q: Quantity) -> &'static str {
    match q {
        Quantity::WaterContent => "θ %",
        Quantity::PressurePa => "Pa",
        Quantity::PressureUnstated => "not stated",
    }
}

/// Every observed reading beside the run: time, observed, simulated (θ in %, pressure
/// in Pa; the simulated value of a gauge of unstated unit in Pa) and the signed error.
pub fn comparison_readings(comparisons: &[Comparison]) -> Table {
    let headers = [
        "run",
        "series",
        "unit",
        "t (h)",
        "observed",
        "simulated",
        "error %",
        "note",
    ];
    let mut rows = Vec::new();
    for c in comparisons {
        for s in &c.series {
            for p in &s.points {
                let sim_q = match s.quantity {
                    Quantity::PressureUnstated => Quantity::PressurePa,
                    q => q,
                };
                rows.push(vec![
                    format!("{} / {}", c.scenario, c.model),
                    s.name.clone(),
                    quantity_unit(s.quantity).to_string(),
                    cell(Some(p.time_s / 3600.0), 3),
                    quantity_cell(s.quantity, Some(p.observed)),
                    quantity_cell(sim_q, p.simulated),
                    signed_cell(p.relative_error_pct, 2),
                    p.note.clone().unwrap_or_default(),
                ]);
            }
        }
    }
    Table {
        headers: headers.iter().map(|s| s.to_string()).collect(),
        rows,
    }
}

/// Every gauge rise beside the run's: start, peak and rise observed and simulated (Pa),
/// the paper's error on the rise and the error on the rise as a fraction of the start.
pub fn comparison_rises(comparisons: &[Comparison]) -> Table {
    let headers = [
        "run",
        "gauge",
        "observed unit",
        "window (h)",
        "observed start",
        "observed peak",
        "observed rise / start %",
        "simulated start Pa",
        "simulated peak Pa",
        "simulated rise / start %",
        "error on rise %",
        "error on rise/start %",
    ];
    let mut rows = Vec::new();
    for c in comparisons {
        for r in &c.rises {
            rows.push(vec![
                format!("{} / {}", c.scenario, c.model),
                r.gauge.clone(),
                quantity_unit(r.quantity).to_string(),
                format!(
                    "{:.3}–{:.3}",
                    r.start_time_s / 3600.0,
                    r.end_time_s / 3600.0
                ),
                quantity_cell(r.quantity, Some(r.observed_start)),
                quantity_cell(r.quantity, Some(r.observed_peak)),
                cell(r.observed_rise_fraction.map(|f| 100.0 * f), 4),
                cell(r.simulated_start, 1),
                cell(r.simulated_peak, 1),
                cell(r.simulated_rise_fraction.map(|f| 100.0 * f), 4),
                signed_cell(r.rise_relative_error_pct, 2),
                signed_cell(r.rise_fraction_relative_error_pct, 2),
            ]);
        }
    }
    Table {
        headers: headers.iter().map(|s| s.to_string()).collect(),
        rows,
    }
}
