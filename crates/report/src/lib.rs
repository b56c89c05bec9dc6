//! report: the paper's validation tables beside the runs, `summary.json`, `report.md`,
//! SVG charts, and recordings of a run for Foxglove (MCAP) and ParaView (VTK).
//!
//! - [`paper_data`]: Table 2 and Table 3 of Gu et al. (2022) from `data/nanping/*.csv`;
//! - [`observations`]: the [`Observations`] seam, a site's monitored sensors and gauges,
//!   with the Nanping tables ([`NanpingObservations`]) and a user's CSV
//!   ([`observed_csv`], [`CsvObservations`]) as its two implementations;
//! - [`comparison`]: [`compare`], any run beside any observations (the simulated value
//!   at each observed time, the paper's relative errors, gauge rises, what matched
//!   nothing);
//! - [`summary`]: [`build_summary`], the `summary.json` structure (relative
//!   errors as the paper defines them, the wall-pressure rise as a fraction of its start);
//! - [`tables`]: Table 2, Table 3, water balance, equilibrium and timings as text and
//!   markdown;
//! - [`charts`]: SVG charts (plotters, SVG backend only): water content per sensor,
//!   normalised wall pressure per model, and speed against accuracy with its Pareto
//!   front;
//! - [`markdown`]: `report.md`, assumptions first;
//! - [`mcap_sink`]: [`McapSink`], a [`scenario::FrameSink`] writing `foxglove.PointCloud`
//!   messages on `/particles` into an MCAP file (Foxglove);
//! - [`vtk_sink`]: [`VtkSink`], a [`scenario::FrameSink`] writing one `.vtp` per frame
//!   and a `.pvd` series (ParaView);
//! - [`recordings`]: [`Recordings`], both sinks as the one sink a run is given.
//!
//! # Use from the xtask
//!
//! ```no_run
//! # fn main() {}
//! fn validation(
//!     april: &scenario::RunRecord,   // the 27 April run, proposed model
//!     may: &[scenario::RunRecord],   // the 12 May runs, one per model
//! ) -> Result<(), report::ReportError> {
//!     let paper = report::PaperData::load(std::path::Path::new("data/nanping"))?;
//!     let summary = report::write_validation(
//!         std::path::Path::new("target/nanping"),
//!         april,
//!         may,
//!         &paper,
//!         123.4,  // wall seconds of the whole validation
//!     )?;
//!     print!("{}", report::terminal_tables(&summary));
//!     Ok(())
//! }
//! ```
//!
//! [`write_validation`] writes, in `out_dir`: `summary.json` ([`Summary`]),
//! `report.md`, `water_content.svg`, `wall_pressure.svg` and `observed.svg` (the runs
//! beside the tables as observations, [`Summary::comparisons`]); the report links every
//! `*.mcap` and `*.pvd` it finds in `out_dir` and its immediate subdirectories (and the
//! run records, `*.json` in `out_dir`), so write the recordings there first. [`charts::speed_accuracy_chart`] draws the
//! speed-versus-accuracy study.
//!
//! Any run beside a user's readings:
//!
//! ```no_run
//! # fn main() {}
//! fn beside_readings(rec: &scenario::RunRecord) -> Result<(), report::ReportError> {
//!     let observed = report::CsvObservations::load(std::path::Path::new("readings.csv"))?;
//!     let comparison = report::compare(rec, &observed);
//!     report::charts::comparison_chart(std::path::Path::new("observed.svg"), &[(rec, &comparison)])?;
//!     print!("{}", report::markdown::comparison_section(&[comparison], Some("observed.svg")));
//!     Ok(())
//! }
//! ```
//!
//! Recordings are sinks passed to the run; finish them after it:
//!
//! ```no_run
//! # fn main() -> Result<(), report::ReportError> {
//! let mut recs = report::Recordings::new();
//! recs.record_mcap(std::path::Path::new("target/nanping/april.mcap"), None)?;
//! recs.record_vtk(std::path::Path::new("target/nanping/vtk"), "april")?;
//! // … scenario::run(…, &mut recs, …) calls `FrameSink::frame` once per coupling interval …
//! let written = recs.finish()?; // april.mcap, vtk/april.pvd
//! # Ok(()) }
//! ```

pub mod charts;
pub mod comparison;
pub mod error;
pub mod markdown;
pub mod mcap_sink;
pub mod observations;
pub mod observed_csv;
pub mod paper_data;
pub mod recordings;
pub mod summary;
pub mod tables;
pub mod vtk_sink;

use std::path::Path;

use scenario::record::RunRecord;

pub use comparison::{compare, Comparison};
pub use error::{NoMatch, ObservedError, ReportError, StartPeakError};
pub use mcap_sink::McapSink;
pub use observations::{NanpingObservations, Observations, Quantity, Unit};
pub use observed_csv::CsvObservations;
pub use paper_data::PaperData;
pub use recordings::Recordings;
pub use summary::{build_summary, Summary};
pub use vtk_sink::VtkSink;

/// File name of the water-content chart written by [`write_validation`].
pub const WATER_CONTENT_SVG: &str = "water_content.svg";
/// File name of the wall-pressure chart written by [`write_validation`].
pub const WALL_PRESSURE_SVG: &str = "wall_pressure.svg";
/// File name of the factor-of-safety chart written by [`write_validation`] when a run
/// computed the FS.
pub const FACTOR_OF_SAFETY_SVG: &str = "factor_of_safety.svg";
/// File name of the infinite-slope map written by [`write_validation`] when a run
/// computed the FS.
pub const INFINITE_SLOPE_SVG: &str = "infinite_slope_fs.svg";
/// File name of the chart of the runs beside the tables as observations, written by
/// [`write_validation`].
pub const OBSERVED_SVG: &str = "observed.svg";
/// File name of the summary written by [`write_validation`].
pub const SUMMARY_JSON: &str = "summary.json";
/// File name of the report written by [`write_validation`].
pub const REPORT_MD: &str = "report.md";

/// Builds the summary and writes `summary.json`, `report.md`, `water_content.svg`,
/// `wall_pressure.svg` and `observed.svg` into `out_dir` (created if missing); returns
/// the summary. When a
/// run computed the factor of safety, also `factor_of_safety.svg` and
/// `infinite_slope_fs.svg` (the last map of the first run that has one).
///
/// `april` is the 27 April run (proposed model, Table 2), `may` the 12 May runs (one
/// per model, Table 3), `wall_seconds` the measured wall time of the whole validation,
/// s. Degenerate data (no wall, empty series, a zero reference) gives `null` values and
/// notes, not an error; the errors are I/O, a chart that cannot be drawn, or a bad
/// `wall_seconds`.
pub fn write_validation(
    out_dir: &Path,
    april: &RunRecord,
    may: &[RunRecord],
    paper: &PaperData,
    wall_seconds: f64,
) -> Result<Summary, ReportError> {
    std::fs::create_dir_all(out_dir).map_err(|e| ReportError::io(out_dir, e))?;
    let summary = build_summary(april, may, paper, wall_seconds)?;
    let json_path = out_dir.join(SUMMARY_JSON);
    std::fs::write(&json_path, summary.to_json() + "\n")
        .map_err(|e| ReportError::io(&json_path, e))?;
    charts::water_content_chart(&out_dir.join(WATER_CONTENT_SVG), april, paper)?;
    charts::wall_pressure_chart(&out_dir.join(WALL_PRESSURE_SVG), may, paper)?;
    let mut charts = vec![
        markdown::Link {
            label: "Water content at the sensors, 27 April 2022".into(),
            path: WATER_CONTENT_SVG.into(),
        },
        markdown::Link {
            label: "Retaining-wall pressure, 12 May 2022, normalised by its start".into(),
            path: WALL_PRESSURE_SVG.into(),
        },
    ];
    let runs: Vec<&RunRecord> = std::iter::once(april).chain(may).collect();
    let compared: Vec<(&RunRecord, &Comparison)> =
        runs.iter().copied().zip(&summary.comparisons).collect();
    charts::comparison_chart(&out_dir.join(OBSERVED_SVG), &compared)?;
    charts.push(markdown::Link {
        label: "The runs beside Table 2 and Table 3 as observations".into(),
        path: OBSERVED_SVG.into(),
    });
    if runs.iter().any(|r| r.stability.is_some()) {
        charts::factor_of_safety_chart(&out_dir.join(FACTOR_OF_SAFETY_SVG), &runs)?;
        charts.push(markdown::Link {
            label: "Factor of safety through the storm, beside the rain".into(),
            path: FACTOR_OF_SAFETY_SVG.into(),
        });
    }
    let last_map = runs.iter().find_map(|r| {
        let m = r.stability.as_ref()?.maps.last()?;
        Some((r, m))
    });
    if let Some((r, m)) = last_map {
        let title = format!(
            "Infinite-slope FS per column at t = {:.2} h: {} / {}",
            m.time_s / 3600.0,
            r.scenario,
            r.model
        );
        charts::infinite_slope_map_chart(&out_dir.join(INFINITE_SLOPE_SVG), &title, m)?;
        charts.push(markdown::Link {
            label: title,
            path: INFINITE_SLOPE_SVG.into(),
        });
    }
    let artifacts = markdown::Artifacts {
        charts,
        recordings: find_recordings(out_dir)?,
    };
    let md_path = out_dir.join(REPORT_MD);
    std::fs::write(&md_path, markdown::report_markdown(&summary, &artifacts))
        .map_err(|e| ReportError::io(&md_path, e))?;
    Ok(summary)
}

/// `*.mcap` and `*.pvd` files in `dir` and its immediate subdirectories, and the run
/// records (`*.json` in `dir` other than `summary.json`), as links relative to `dir`,
/// sorted by path.
pub fn find_recordings(dir: &Path) -> Result<Vec<markdown::Link>, ReportError> {
    fn scan(
        dir: &Path,
        prefix: &str,
        depth: usize,
        out: &mut Vec<markdown::Link>,
    ) -> Result<(), ReportError> {
        let entries = std::fs::read_dir(dir).map_err(|e| ReportError::io(dir, e))?;
        for entry in entries {
            let entry = entry.map_err(|e| ReportError::io(dir, e))?;
            let path = entry.path();
            let name = entry.file_name().to_string_lossy().into_owned();
            let rel = format!("{prefix}{name}");
            if path.is_dir() {
                if depth == 0 {
                    scan(&path, &format!("{rel}/"), 1, out)?;
                }
                continue;
            }
            let label = match path.extension().and_then(|e| e.to_str()) {
                Some("mcap") => format!("{rel} (MCAP, Foxglove)"),
                Some("pvd") => format!("{rel} (VTK series, ParaView)"),
                Some("json") if depth == 0 && name != SUMMARY_JSON => {
                    format!("{rel} (run record, JSON)")
                }
                _ => continue,
            };
            out.push(markdown::Link { label, path: rel });
        }
        Ok(())
    }
    let mut out = Vec::new();
    scan(dir, "", 0, &mut out)?;
    out.sort_by(|a, b| a.path.cmp(&b.path));
    Ok(out)
}

/// Table 2, Table 3, the water balance and equilibrium as aligned text for the terminal.
pub fn terminal_tables(summary: &Summary) -> String {
    let mut out = String::new();
    out.push_str("Table 2 — water content at the end of the 27 April 2022 rain (%), error = (simulated − field)/field × 100\n");
    out.push_str(&tables::table2(summary).to_text());
    out.push('\n');
    out.push_str("Table 3 — retaining-wall pressure, 12 May 2022 (rain assumed); rise compared as a fraction of the start value\n");
    out.push_str(&tables::table3(summary).to_text());
    out.push('\n');
    out.push_str("Water balance (m³)\n");
    out.push_str(&tables::mass_balance(summary).to_text());
    out.push('\n');
    out.push_str(&format!(
        "Equilibrium: {}; {} particles; {:.1} s wall time\n",
        if summary.equilibrium_reached {
            "reached in every run"
        } else {
            "NOT reached in at least one run (see report.md)"
        },
        summary.particles,
        summary.wall_seconds
    ));
    if summary.failed_runs > 0 {
        out.push_str(&format!(
            "{} run(s) FAILED (mechanical instability): see the notes\n",
            summary.failed_runs
        ));
    }
    for n in &summary.notes {
        out.push_str(&format!("note: {n}\n"));
    }
    out
}
