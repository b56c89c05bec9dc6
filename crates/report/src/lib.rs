//! report: the paper's validation tables beside the runs, `summary.json`, `report.md`,
//! SVG charts, and recordings of a run for Foxglove (MCAP) and ParaView (VTK).
//!
//! - [`paper_data`]: Table 2 and Table 3 of Gu et al. (2022) from `data/nanping/*.csv`;
//! - [`summary`]: [`build_summary`], the `summary.json` structure of issue 4 (relative
//!   errors as the paper defines them, the wall-pressure rise as a fraction of its start);
//! - [`tables`]: Table 2, Table 3, water balance, equilibrium and timings as text and
//!   markdown;
//! - [`charts`]: SVG charts (plotters, SVG backend only): water content per sensor,
//!   normalised wall pressure per model, and speed against accuracy with its Pareto
//!   front;
//!
//! For the terminal, [`terminal_tables`] gives Table 2, Table 3 and the balance as
//! aligned text.

pub mod charts;
pub mod error;
pub mod paper_data;
pub mod summary;
pub mod tables;

pub use error::ReportError;
pub use paper_data::PaperData;
pub use summary::{build_summary, Summary};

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
    for n in &summary.notes {
        out.push_str(&format!("note: {n}\n"));
    }
    out
}
