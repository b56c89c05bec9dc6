//! Charts of any run, from its record alone (SVG, plotters' SVG backend, no fonts
//! read): report's charts compare with the paper's Nanping data, which a user's own
//! slope does not have.
//!
//! - `water_content.svg`: θ (volumetric, %) against time (h) at every sensor, the
//!   body's volume-weighted mean dashed, and the cumulative rain (mm) on the right
//!   axis;
//! - `wall_pressure.svg` (with a wall gauge): the earth pressure on the gauge (kPa)
//!   against time (h).
//!
//! The palette and the axis helpers are report's ([`report::charts`]), shared by every
//! chart of the project.

use crate::failure::Failure;
use plotters::prelude::*;
use report::charts::{colour, hours, padded_range, PALETTE};
use scenario::RunRecord;
use std::path::{Path, PathBuf};

/// Why plotters could not draw a chart into an SVG string.
pub type DrawError = DrawingAreaErrorKind<std::io::Error>;

fn time_range_h(rec: &RunRecord) -> f64 {
    rec.times_s.last().map_or(1.0, |t| (t / 3600.0).max(1e-3))
}

/// The water-content chart as SVG text.
pub fn water_content_svg(rec: &RunRecord) -> Result<String, DrawError> {
    let t = hours(&rec.times_s);
    let t_end = time_range_h(rec);
    let pct = |v: &f64| v * 100.0;
    let (y0, y1) = padded_range(
        rec.sensors
            .iter()
            .flat_map(|s| s.theta.iter().map(pct))
            .chain(rec.mean_theta.iter().map(pct)),
        0.05,
    );
    let rain_max = rec
        .rain_depth_m
        .iter()
        .fold(0.0_f64, |m, d| m.max(d * 1e3))
        .max(1e-3);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 620)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "Water content at the sensors: {} ({} particles)",
                    rec.scenario, rec.particles
                ),
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .right_y_label_area_size(65)
            .build_cartesian_2d(0.0..t_end, y0..y1)?
            .set_secondary_coord(0.0..t_end, 0.0..rain_max * 1.1);
        chart
            .configure_mesh()
            .x_desc("time since the start of the rain (h)")
            .y_desc("volumetric water content θ (%)")
            .label_style(("sans-serif", 15))
            .draw()?;
        chart
            .configure_secondary_axes()
            .y_desc("cumulative rain (mm)")
            .label_style(("sans-serif", 15))
            .draw()?;
        let grey = RGBColor(150, 150, 150);
        chart
            .draw_secondary_series(LineSeries::new(
                t.iter()
                    .copied()
                    .zip(rec.rain_depth_m.iter().map(|d| d * 1e3)),
                grey.stroke_width(1),
            ))?
            .label("cumulative rain (right axis)")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(1))
            });
        for (k, s) in rec.sensors.iter().enumerate() {
            let c = colour(k);
            chart
                .draw_series(LineSeries::new(
                    t.iter().copied().zip(s.theta.iter().map(pct)),
                    c.stroke_width(2),
                ))?
                .label(format!("sensor {}", s.name))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        let pts: Vec<(f64, f64)> = t
            .iter()
            .copied()
            .zip(rec.mean_theta.iter().map(pct))
            .collect();
        chart
            .draw_series(DashedLineSeries::new(pts, 8, 5, BLACK.stroke_width(2)))?
            .label("whole body (volume-weighted mean)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()?;
        root.present()?;
    }
    Ok(svg)
}

/// The wall-pressure chart as SVG text, if the record has a gauge.
pub fn wall_pressure_svg(rec: &RunRecord) -> Option<Result<String, DrawError>> {
    let w = rec.wall.as_ref()?;
    let draw = || -> Result<String, DrawError> {
        let t = hours(&rec.times_s);
        let t_end = time_range_h(rec);
        let kpa: Vec<f64> = w.pressure_pa.iter().map(|p| p / 1e3).collect();
        let (y0, y1) = padded_range(kpa.iter().copied(), 1e-3);
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (1000, 620)).into_drawing_area();
            root.fill(&WHITE)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(
                    format!(
                        "Earth pressure on {} ({:.1} m²): {}",
                        w.name, w.area_m2, rec.scenario
                    ),
                    ("sans-serif", 20),
                )
                .margin(15)
                .x_label_area_size(45)
                .y_label_area_size(75)
                .build_cartesian_2d(0.0..t_end, y0..y1)?;
            chart
                .configure_mesh()
                .x_desc("time since the start of the rain (h)")
                .y_desc("earth pressure (kPa)")
                .label_style(("sans-serif", 15))
                .y_label_formatter(&|v| format!("{v:.3}"))
                .draw()?;
            chart.draw_series(LineSeries::new(
                t.iter().copied().zip(kpa.iter().copied()),
                PALETTE[0].stroke_width(2),
            ))?;
            chart.draw_series(
                t.iter()
                    .zip(&kpa)
                    .map(|(&x, &y)| Circle::new((x, y), 3, PALETTE[0].filled())),
            )?;
            root.present()?;
        }
        Ok(svg)
    };
    Some(draw())
}

/// Writes the charts of `rec` into `dir`, returning the files written.
pub fn write_charts(rec: &RunRecord, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let mut written = Vec::new();
    let chart_err = |path: &Path, e: DrawError| {
        Failure::failed(format!("{}: chart not drawn: {e}", path.display()))
    };
    let path = dir.join("water_content.svg");
    let svg = water_content_svg(rec).map_err(|e| chart_err(&path, e))?;
    crate::outputs::write_atomically(&path, &svg)?;
    written.push(path);
    if let Some(svg) = wall_pressure_svg(rec) {
        let path = dir.join("wall_pressure.svg");
        let svg = svg.map_err(|e| chart_err(&path, e))?;
        crate::outputs::write_atomically(&path, &svg)?;
        written.push(path);
    }
    Ok(written)
}
