//! SVG charts drawn with plotters' SVG backend alone (no `ttf`/`ab_glyph` feature, so
//! no font file is read at build or run time: plotters lays text out with its built-in
//! size estimate and the SVG carries it as `<text font-family="sans-serif">`, which the
//! viewer renders with its own fonts).
//!
//! - [`water_content_chart`]: one panel per sensor, θ (%) against time (h), simulated,
//!   with the field's initial value (hollow circle, t = 0), the field's final value
//!   (filled circle, end) and the paper's simulated final value (triangle, end);
//! - [`wall_pressure_chart`]: p(t)/p(0) of each May run, the field's peak/start of
//!   Table 3 as a horizontal line, the paper's peak/start per model as triangles;
//! - [`speed_accuracy_chart`]: runs as (wall seconds, |error|) points with their labels,
//!   the Pareto front ([`pareto_front`]: no other point is both as fast and as accurate,
//!   and strictly better in one) drawn as a red step line through filled points;
//! - [`factor_of_safety_chart`]: the rain above, the strength-reduction FS and the
//!   smallest infinite-slope FS below, against time;
//! - [`infinite_slope_map_chart`]: the infinite-slope FS per plan column, in classes;
//! - [`comparison_chart`]: any run's series beside observed readings
//!   ([`crate::comparison`]), one panel per sensor or gauge.
//!
//! The style every chart of the project shares lives here too: [`PALETTE`] (with
//! [`colour`]), [`padded`] and [`padded_range`] for axis ranges, [`hours`] for time
//! axes; the `raindem` command line draws its run charts with them.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use scenario::record::RunRecord;
use scenario::schema::ModelVariant;

use crate::comparison::{simulated_series, Comparison, RiseComparison, SeriesComparison};
use crate::error::ReportError;
use crate::observations::Quantity;
use crate::paper_data::PaperData;
use crate::summary::rise_fraction;

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A named, coloured line of (x, y) points.
type Series = (String, RGBColor, Vec<(f64, f64)>);

fn chart_err(path: &Path, e: impl std::fmt::Display) -> ReportError {
    ReportError::Chart {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn write_svg(path: &Path, svg: &str) -> Result<(), ReportError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
    }
    std::fs::write(path, svg).map_err(|e| ReportError::io(path, e))
}

/// Colours of the series, in order (then repeated): matplotlib's `tab10`.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The `k`-th colour of [`PALETTE`], repeating.
pub fn colour(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// A range padded by 10 % on each side (at least `min_pad`), never empty: (0, 1) padded
/// when `lo..hi` is not a finite range.
pub fn padded(lo: f64, hi: f64, min_pad: f64) -> (f64, f64) {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() && lo <= hi {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    let pad = ((hi - lo) * 0.1).max(min_pad);
    (lo - pad, hi + pad)
}

/// The [`padded`] range of the finite values.
pub fn padded_range(values: impl IntoIterator<Item = f64>, min_pad: f64) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    padded(lo, hi, min_pad)
}

/// Times in hours from times in seconds.
pub fn hours(t_s: &[f64]) -> Vec<f64> {
    t_s.iter().map(|s| s / 3600.0).collect()
}

/// The colour of a model, fixed per model.
fn model_colour(model: ModelVariant) -> RGBColor {
    match model {
        ModelVariant::Proposed => PALETTE[0],
        ModelVariant::SaturatedWaterContent => PALETTE[2],
        ModelVariant::SeepageForce => PALETTE[3],
    }
}

fn sensor_panel(
    area: &Area<'_>,
    path: &Path,
    april: &RunRecord,
    row: &crate::paper_data::Table2Row,
) -> Result<(), ReportError> {
    let e = |x| chart_err(path, x);
    let sensor = april.sensors.iter().find(|s| {
        let digits: String = s.name.chars().filter(char::is_ascii_digit).collect();
        digits.parse::<u32>().ok() == Some(row.point)
    });
    let t_h = hours(&april.times_s);
    let t_end = t_h.last().copied().filter(|t| *t > 0.0).unwrap_or(1.0);
    let sim: Vec<(f64, f64)> = match sensor {
        Some(s) => t_h
            .iter()
            .zip(&s.theta)
            .filter(|(t, v)| t.is_finite() && v.is_finite())
            .map(|(t, v)| (*t, 100.0 * v))
            .collect(),
        None => Vec::new(),
    };
    let mut lo = row.initial_pct.min(row.field_pct).min(row.paper_pct);
    let mut hi = row.initial_pct.max(row.field_pct).max(row.paper_pct);
    for &(_, v) in &sim {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let (y0, y1) = padded(lo, hi, 0.5);
    let caption = match sensor {
        Some(s) => format!(
            "No. {} (sensor {}, {} particles)",
            row.point, s.name, s.particles
        ),
        None => format!("No. {} (no sensor in the run)", row.point),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(52)
        .build_cartesian_2d(0.0..t_end * 1.04, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("time (h)")
        .y_desc("θ (%)")
        .label_style(("sans-serif", 14))
        .x_labels(5)
        .y_labels(5)
        .draw()
        .map_err(e)?;
    chart
        .draw_series(LineSeries::new(sim, PALETTE[0].stroke_width(2)))
        .map_err(e)?;
    chart
        .draw_series(std::iter::once(Circle::new(
            (0.0, row.initial_pct),
            5,
            BLACK.stroke_width(2),
        )))
        .map_err(e)?;
    chart
        .draw_series(std::iter::once(Circle::new(
            (t_end, row.field_pct),
            5,
            BLACK.filled(),
        )))
        .map_err(e)?;
    chart
        .draw_series(std::iter::once(TriangleMarker::new(
            (t_end, row.paper_pct),
            7,
            PALETTE[3].filled(),
        )))
        .map_err(e)?;
    Ok(())
}

fn legend_panel(area: &Area<'_>, path: &Path) -> Result<(), ReportError> {
    let e = |x| chart_err(path, x);
    let style = ("sans-serif", 17).into_font();
    let rows: [(&str, u8); 4] = [
        ("simulated (this run)", 0),
        ("field, initial (Fig. 4)", 1),
        ("field, end of rain (Table 2)", 2),
        ("paper's simulation (Table 2)", 3),
    ];
    for (i, (label, kind)) in rows.iter().enumerate() {
        let y = 40 + 30 * i as i32;
        match kind {
            0 => area
                .draw(&PathElement::new(
                    vec![(20, y), (50, y)],
                    PALETTE[0].stroke_width(2),
                ))
                .map_err(e)?,
            1 => area
                .draw(&Circle::new((35, y), 5, BLACK.stroke_width(2)))
                .map_err(e)?,
            2 => area
                .draw(&Circle::new((35, y), 5, BLACK.filled()))
                .map_err(e)?,
            _ => area
                .draw(&TriangleMarker::new((35, y), 7, PALETTE[3].filled()))
                .map_err(e)?,
        }
        area.draw(&Text::new(label.to_string(), (60, y - 7), style.clone()))
            .map_err(e)?;
    }
    Ok(())
}

/// Draws the water content of every Table 2 point of the April run into `path` (SVG).
///
/// A point with no matching sensor (by the digits of the sensor's name) gets an empty
/// panel that says so.
pub fn water_content_chart(
    path: &Path,
    april: &RunRecord,
    paper: &PaperData,
) -> Result<(), ReportError> {
    let n = paper.table2.len() + 1; // + legend
    let cols = 4usize;
    let rows = n.div_ceil(cols).max(1);
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (1500, 380 * rows as u32 + 50)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| chart_err(path, x))?;
        let root = root
            .titled(
                &format!(
                    "Water content at the sensors: {} ({} particles)",
                    april.scenario, april.particles
                ),
                ("sans-serif", 22),
            )
            .map_err(|x| chart_err(path, x))?;
        let panels = root.split_evenly((rows, cols));
        for (row, area) in paper.table2.iter().zip(&panels) {
            sensor_panel(area, path, april, row)?;
        }
        if let Some(area) = panels.get(paper.table2.len()) {
            legend_panel(area, path)?;
        }
        root.present().map_err(|x| chart_err(path, x))?;
    }
    write_svg(path, &svg)
}

/// Draws p(t)/p(0) of the May runs' wall gauges into `path` (SVG), with the field's
/// peak/start (Table 3) as a horizontal line and the paper's peak/start of each model
/// as a triangle at the end of the event.
///
/// A run without a wall, or whose start pressure is 0, is left out of the plot (the
/// summary's notes say why).
pub fn wall_pressure_chart(
    path: &Path,
    may: &[RunRecord],
    paper: &PaperData,
) -> Result<(), ReportError> {
    let e = |x| chart_err(path, x);
    let field = &paper.table3.field;
    let field_ratio = rise_fraction(field.start, field.peak).map(|f| 1.0 + f);
    let mut series: Vec<Series> = Vec::new();
    let mut t_end: f64 = 0.0;
    for r in may {
        let Some(w) = &r.wall else { continue };
        let Some(&p0) = w.pressure_pa.first() else {
            continue;
        };
        if !p0.is_finite() || p0 == 0.0 {
            continue;
        }
        let pts: Vec<(f64, f64)> = hours(&r.times_s)
            .into_iter()
            .zip(&w.pressure_pa)
            .map(|(t, p)| (t, p / p0))
            .filter(|(t, v)| t.is_finite() && v.is_finite())
            .collect();
        if let Some(&(t, _)) = pts.last() {
            t_end = t_end.max(t);
        }
        series.push((r.model.to_string(), model_colour(r.model), pts));
    }
    let t_end = if t_end > 0.0 { t_end } else { 1.0 };
    let paper_marks: Vec<(String, RGBColor, f64)> = may
        .iter()
        .filter_map(|r| {
            let p = paper.table3.model(r.model)?;
            let f = rise_fraction(p.start, p.peak)?;
            Some((r.model.to_string(), model_colour(r.model), 1.0 + f))
        })
        .collect();
    let mut lo: f64 = 1.0;
    let mut hi: f64 = field_ratio.unwrap_or(1.0);
    for (_, _, pts) in &series {
        for &(_, v) in pts {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    for (_, _, v) in &paper_marks {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    let (y0, y1) = padded(lo, hi, 1e-4);

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Retaining-wall pressure, 12 May 2022 (rain assumed), normalised by its start value",
                ("sans-serif", 22),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end * 1.04, y0..y1)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("time since the start of the rain (h)")
            .y_desc("p(t) / p(0)")
            .label_style(("sans-serif", 16))
            .y_label_formatter(&|v| format!("{v:.4}"))
            .draw()
            .map_err(e)?;
        chart
            .draw_series(LineSeries::new(
                vec![(0.0, 1.0), (t_end * 1.04, 1.0)],
                BLACK.stroke_width(1),
            ))
            .map_err(e)?
            .label("start (p / p(0) = 1)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
        if let Some(fr) = field_ratio {
            chart
                .draw_series(LineSeries::new(
                    vec![(0.0, fr), (t_end * 1.04, fr)],
                    BLACK.stroke_width(3),
                ))
                .map_err(e)?
                .label(format!("field peak / start (Table 3): {fr:.5}"))
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(3))
                });
        }
        for (name, colour, pts) in &series {
            let c = *colour;
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                .map_err(e)?
                .label(format!("{name}: this run"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        for (name, colour, v) in &paper_marks {
            let c = *colour;
            chart
                .draw_series(std::iter::once(TriangleMarker::new(
                    (t_end, *v),
                    8,
                    c.filled(),
                )))
                .map_err(e)?
                .label(format!("{name}: paper's peak / start"))
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, c.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    write_svg(path, &svg)
}

/// Indices of the Pareto front of `(label, wall seconds, error)` points, minimising the
/// wall seconds and |error|; sorted by wall seconds (then |error|, then index). A point
/// with a non-finite value is never on the front. Equal points are all on it.
pub fn pareto_front(points: &[(String, f64, f64)]) -> Vec<usize> {
    let ok = |p: &(String, f64, f64)| p.1.is_finite() && p.2.is_finite();
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| ok(&points[i]))
        .filter(|&i| {
            let (xi, yi) = (points[i].1, points[i].2.abs());
            !points.iter().any(|q| {
                ok(q) && {
                    let (xj, yj) = (q.1, q.2.abs());
                    xj <= xi && yj <= yi && (xj < xi || yj < yi)
                }
            })
        })
        .collect();
    front.sort_by(|&a, &b| {
        let (pa, pb) = (&points[a], &points[b]);
        pa.1.total_cmp(&pb.1)
            .then(pa.2.abs().total_cmp(&pb.2.abs()))
            .then(a.cmp(&b))
    });
    front
}

/// Draws the speed-versus-accuracy chart into `path` (SVG): every point
/// `(label, wall seconds, error)` as a circle with its label, the Pareto front filled
/// and joined by a step line. The error is plotted as |error| in the caller's unit,
/// named by `error_label` (for example `"|error on rise / start| (%)"`). Returns the
/// front's indices ([`pareto_front`]). Points with a non-finite value are left out.
pub fn speed_accuracy_chart(
    path: &Path,
    title: &str,
    error_label: &str,
    points: &[(String, f64, f64)],
) -> Result<Vec<usize>, ReportError> {
    let e = |x| chart_err(path, x);
    let front = pareto_front(points);
    let finite: Vec<(usize, f64, f64)> = points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.1.is_finite() && p.2.is_finite())
        .map(|(i, p)| (i, p.1, p.2.abs()))
        .collect();
    let (x_lo, x_hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let (y_lo, y_hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.2), b.max(p.2))
        });
    let (x0, x1) = padded(x_lo.min(0.0), x_hi, 1e-3);
    let (y0, y1) = padded(y_lo.min(0.0), y_hi, 1e-3);
    let x0 = if x_lo >= 0.0 { x0.max(0.0) } else { x0 };
    let y0 = y0.max(0.0);

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 750)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("wall time (s)")
            .y_desc(error_label)
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(e)?;
        chart
            .draw_series(
                finite
                    .iter()
                    .map(|&(_, x, y)| Circle::new((x, y), 5, PALETTE[0].stroke_width(2))),
            )
            .map_err(e)?
            .label("run")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, PALETTE[0].stroke_width(2)));
        // The front as a staircase: from each front point right to the next one's
        // wall time, then down to its error.
        let mut stair = Vec::new();
        for (k, &i) in front.iter().enumerate() {
            let (x, y) = (points[i].1, points[i].2.abs());
            if k > 0 {
                let prev_y = points[front[k - 1]].2.abs();
                stair.push((x, prev_y));
            }
            stair.push((x, y));
        }
        chart
            .draw_series(LineSeries::new(stair, PALETTE[3].stroke_width(2)))
            .map_err(e)?
            .label("Pareto front")
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], PALETTE[3].stroke_width(2))
            });
        chart
            .draw_series(
                front.iter().map(|&i| {
                    Circle::new((points[i].1, points[i].2.abs()), 5, PALETTE[3].filled())
                }),
            )
            .map_err(e)?;
        chart
            .draw_series(finite.iter().map(|&(i, x, y)| {
                // The label 8 px right of and 20 px above its point.
                EmptyElement::at((x, y))
                    + Text::new(
                        points[i].0.clone(),
                        (8, -20),
                        ("sans-serif", 15).into_font(),
                    )
            }))
            .map_err(e)?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    write_svg(path, &svg)?;
    Ok(front)
}

/// Draws the factor of safety through the runs that computed it into `path` (SVG): the
/// cumulative rain (mm) above, the strength-reduction FS and the smallest
/// infinite-slope FS below, against time (h), with FS = 1 marked. A state without a
/// strength-reduction FS (bracket not held, or not in equilibrium) is drawn as a hollow
/// marker at the bound it is known to lie beyond, when there is one.
pub fn factor_of_safety_chart(path: &Path, runs: &[&RunRecord]) -> Result<(), ReportError> {
    let e = |x| chart_err(path, x);
    let runs: Vec<&RunRecord> = runs
        .iter()
        .copied()
        .filter(|r| r.stability.is_some())
        .collect();
    let mut t_end: f64 = 0.0;
    let mut rain_max: f64 = 0.0;
    let (mut lo, mut hi) = (1.0f64, 1.0f64);
    for r in &runs {
        t_end = t_end.max(hours(&r.times_s).last().copied().unwrap_or(0.0));
        rain_max = rain_max.max(r.rain_depth_m.iter().copied().fold(0.0, f64::max) * 1e3);
        for p in &r.stability.as_ref().unwrap().points {
            for v in [
                p.factor_of_safety,
                p.infinite_slope_min,
                p.highest_holding,
                p.lowest_failing,
            ]
            .into_iter()
            .flatten()
            .filter(|v| v.is_finite())
            {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    let t_end = if t_end > 0.0 { t_end } else { 1.0 };
    let (y0, y1) = padded(lo, hi, 0.05);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 800)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let (top, bottom) = root.split_vertically(250);
        let mut rain = ChartBuilder::on(&top)
            .caption(
                "Factor of safety through the storm, beside the rain",
                ("sans-serif", 22),
            )
            .margin(15)
            .x_label_area_size(30)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end * 1.04, 0.0..(rain_max * 1.1).max(1.0))
            .map_err(e)?;
        rain.configure_mesh()
            .y_desc("rain (mm)")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(e)?;
        for (i, r) in runs.iter().enumerate() {
            let c = colour(i);
            let pts: Vec<(f64, f64)> = hours(&r.times_s)
                .into_iter()
                .zip(r.rain_depth_m.iter().map(|d| d * 1e3))
                .collect();
            rain.draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(e)?;
        }
        let mut chart = ChartBuilder::on(&bottom)
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end * 1.04, y0..y1)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("time since the start of the rain (h)")
            .y_desc("factor of safety")
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(e)?;
        chart
            .draw_series(LineSeries::new(
                vec![(0.0, 1.0), (t_end * 1.04, 1.0)],
                BLACK.stroke_width(2),
            ))
            .map_err(e)?
            .label("FS = 1")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        for (i, r) in runs.iter().enumerate() {
            let c = colour(i);
            let st = r.stability.as_ref().unwrap();
            let name = format!("{} / {}", r.scenario, r.model);
            let sr: Vec<(f64, f64)> = st
                .points
                .iter()
                .filter_map(|p| Some((p.time_s / 3600.0, p.factor_of_safety?)))
                .collect();
            chart
                .draw_series(LineSeries::new(sr.clone(), c.stroke_width(2)))
                .map_err(e)?
                .label(format!("{name}: strength reduction"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
            chart
                .draw_series(sr.iter().map(|&p| Circle::new(p, 5, c.filled())))
                .map_err(e)?;
            // Bounds only: FS ≤ f_min or FS > f_max.
            let bounds: Vec<(f64, f64)> = st
                .points
                .iter()
                .filter(|p| p.factor_of_safety.is_none())
                .filter_map(|p| Some((p.time_s / 3600.0, p.lowest_failing.or(p.highest_holding)?)))
                .collect();
            chart
                .draw_series(bounds.iter().map(|&p| Circle::new(p, 6, c.stroke_width(2))))
                .map_err(e)?;
            let inf: Vec<(f64, f64)> = st
                .points
                .iter()
                .filter_map(|p| Some((p.time_s / 3600.0, p.infinite_slope_min?)))
                .collect();
            chart
                .draw_series(LineSeries::new(inf.clone(), c.stroke_width(1)))
                .map_err(e)?
                .label(format!("{name}: infinite slope, smallest column"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(1))
                });
            chart
                .draw_series(
                    inf.iter()
                        .map(|&p| TriangleMarker::new(p, 5, c.stroke_width(1))),
                )
                .map_err(e)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    write_svg(path, &svg)
}

/// The colour classes of the infinite-slope map: (upper bound of FS, colour, label).
const FS_CLASSES: [(f64, RGBColor, &str); 5] = [
    (1.0, RGBColor(215, 25, 28), "FS < 1"),
    (1.3, RGBColor(253, 174, 97), "1 ≤ FS < 1.3"),
    (1.5, RGBColor(255, 255, 191), "1.3 ≤ FS < 1.5"),
    (2.0, RGBColor(166, 217, 106), "1.5 ≤ FS < 2"),
    (f64::INFINITY, RGBColor(26, 150, 65), "FS ≥ 2"),
];

/// Draws an infinite-slope FS map into `path` (SVG): one square per plan column,
/// coloured by class (`FS < 1`, `1–1.3`, `1.3–1.5`, `1.5–2`, `≥ 2`); columns without
/// FS (no soil, a flat bed, no particle at the base) are left white.
pub fn infinite_slope_map_chart(
    path: &Path,
    title: &str,
    map: &scenario::record::FsMapRecord,
) -> Result<(), ReportError> {
    let e = |x| chart_err(path, x);
    let (x0, y0) = (map.origin_m[0], map.origin_m[1]);
    let (x1, y1) = (
        x0 + map.nx as f64 * map.cell_m,
        y0 + map.ny as f64 * map.cell_m,
    );
    let mut svg = String::new();
    {
        let w = 900u32;
        let h = ((w as f64 - 100.0) * (y1 - y0) / (x1 - x0).max(1e-9) + 120.0).clamp(300.0, 1400.0);
        let root = SVGBackend::with_string(&mut svg, (w + 220, h as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let (plot, legend) = root.split_horizontally(w);
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .disable_mesh()
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(e)?;
        let cells = (0..map.ny).flat_map(|j| (0..map.nx).map(move |i| (i, j)));
        chart
            .draw_series(cells.filter_map(|(i, j)| {
                let v = map.fs[j * map.nx + i]?;
                let (_, colour, _) = FS_CLASSES.iter().find(|(up, _, _)| v < *up)?;
                let a = (x0 + i as f64 * map.cell_m, y0 + j as f64 * map.cell_m);
                let b = (a.0 + map.cell_m, a.1 + map.cell_m);
                Some(Rectangle::new([a, b], colour.filled()))
            }))
            .map_err(e)?;
        for (k, (_, colour, label)) in FS_CLASSES.iter().enumerate() {
            let y = 60 + 30 * k as i32;
            legend
                .draw(&Rectangle::new([(10, y), (30, y + 20)], colour.filled()))
                .map_err(e)?;
            legend
                .draw(&Text::new(*label, (40, y + 3), ("sans-serif", 16)))
                .map_err(e)?;
        }
        root.present().map_err(e)?;
    }
    write_svg(path, &svg)
}

/// What one panel of the comparison chart shows.
enum ComparisonPanel<'a> {
    /// An observed series and the run's series of the same name.
    Series(&'a SeriesComparison),
    /// A gauge's rise with no observed series of its own (start and peak only).
    Rise(&'a RiseComparison),
}

/// The scale of a panel's values: θ in %, pressure in kPa, or a pressure of unstated
/// unit divided by its start (the run's by the run's start).
#[derive(Clone, Copy)]
enum PanelScale {
    Percent,
    KPa,
    OfStart { simulated: f64, observed: f64 },
}

impl PanelScale {
    fn of(quantity: Quantity, simulated_start: Option<f64>, observed_start: f64) -> Self {
        match quantity {
            Quantity::WaterContent => PanelScale::Percent,
            Quantity::PressurePa => PanelScale::KPa,
            Quantity::PressureUnstated => PanelScale::OfStart {
                simulated: simulated_start.filter(|s| *s != 0.0).unwrap_or(f64::NAN),
                observed: observed_start,
            },
        }
    }

    fn simulated(self, v: f64) -> f64 {
        match self {
            PanelScale::Percent => 100.0 * v,
            PanelScale::KPa => v / 1e3,
            PanelScale::OfStart { simulated, .. } => v / simulated,
        }
    }

    fn observed(self, v: f64) -> f64 {
        match self {
            PanelScale::OfStart { observed, .. } => v / observed,
            _ => self.simulated(v),
        }
    }

    fn axis(self) -> &'static str {
        match self {
            PanelScale::Percent => "θ (%)",
            PanelScale::KPa => "pressure (kPa)",
            PanelScale::OfStart { .. } => "p / p(start)",
        }
    }
}

fn comparison_panel(
    area: &Area<'_>,
    path: &Path,
    rec: &RunRecord,
    panel: &ComparisonPanel<'_>,
) -> Result<(), ReportError> {
    let e = |x| chart_err(path, x);
    let (name, quantity) = match panel {
        ComparisonPanel::Series(s) => (&s.name, s.quantity),
        ComparisonPanel::Rise(r) => (&r.gauge, r.quantity),
    };
    let scale = match panel {
        ComparisonPanel::Series(s) => {
            let first = s.points.first();
            PanelScale::of(
                quantity,
                first.and_then(|p| p.simulated),
                first.map_or(f64::NAN, |p| p.observed),
            )
        }
        ComparisonPanel::Rise(r) => PanelScale::of(quantity, r.simulated_start, r.observed_start),
    };
    let sim: Vec<(f64, f64)> = match simulated_series(rec, name, quantity) {
        Ok((_, times, values)) => hours(times)
            .into_iter()
            .zip(values.iter().map(|&v| scale.simulated(v)))
            .filter(|(t, v)| t.is_finite() && v.is_finite())
            .collect(),
        Err(_) => Vec::new(),
    };
    let observed: Vec<(f64, f64)> = match panel {
        ComparisonPanel::Series(s) => s
            .points
            .iter()
            .map(|p| (p.time_s / 3600.0, scale.observed(p.observed)))
            .filter(|(t, v)| t.is_finite() && v.is_finite())
            .collect(),
        ComparisonPanel::Rise(r) => {
            vec![(r.start_time_s / 3600.0, scale.observed(r.observed_start))]
        }
    };
    let peak = match panel {
        ComparisonPanel::Rise(r) => Some((
            r.start_time_s / 3600.0,
            r.end_time_s / 3600.0,
            scale.observed(r.observed_peak),
        ))
        .filter(|p| p.2.is_finite()),
        ComparisonPanel::Series(_) => None,
    };
    let times = sim.iter().chain(&observed).map(|p| p.0);
    let (t0, t1) = times.fold((0.0f64, 0.0f64), |(a, b), t| (a.min(t), b.max(t)));
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    let (y0, y1) = padded_range(
        sim.iter()
            .chain(&observed)
            .map(|p| p.1)
            .chain(peak.map(|p| p.2)),
        match scale {
            PanelScale::Percent => 0.5,
            PanelScale::KPa => 1e-3,
            PanelScale::OfStart { .. } => 1e-4,
        },
    );
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("{name}: {} / {}", rec.scenario, rec.model),
            ("sans-serif", 16),
        )
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t1 * 1.04, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("time (h)")
        .y_desc(scale.axis())
        .label_style(("sans-serif", 14))
        .x_labels(5)
        .y_labels(5)
        .draw()
        .map_err(e)?;
    chart
        .draw_series(LineSeries::new(sim, PALETTE[0].stroke_width(2)))
        .map_err(e)?;
    if let Some((a, b, v)) = peak {
        chart
            .draw_series(DashedLineSeries::new(
                vec![(a, v), (b, v)],
                8,
                5,
                BLACK.stroke_width(2),
            ))
            .map_err(e)?;
    }
    chart
        .draw_series(observed.iter().map(|&p| Circle::new(p, 5, BLACK.filled())))
        .map_err(e)?;
    Ok(())
}

fn comparison_legend(area: &Area<'_>, path: &Path) -> Result<(), ReportError> {
    let e = |x| chart_err(path, x);
    let style = ("sans-serif", 17).into_font();
    area.draw(&PathElement::new(
        vec![(20, 40), (50, 40)],
        PALETTE[0].stroke_width(2),
    ))
    .map_err(e)?;
    area.draw(&Circle::new((35, 70), 5, BLACK.filled()))
        .map_err(e)?;
    area.draw(&PathElement::new(
        vec![(20, 100), (50, 100)],
        BLACK.stroke_width(2),
    ))
    .map_err(e)?;
    for (k, label) in [
        "simulated (this run)",
        "observed",
        "observed peak (dashed; its time not given)",
    ]
    .iter()
    .enumerate()
    {
        area.draw(&Text::new(
            label.to_string(),
            (60, 33 + 30 * k as i32),
            style.clone(),
        ))
        .map_err(e)?;
    }
    Ok(())
}

/// Draws the observed readings beside the runs into `path` (SVG): one panel per
/// matched series (the run's series as a line, the observed readings as filled circles)
/// and one per gauge rise given without a series (the observed start as a circle, the
/// observed peak as a dashed line over its window). θ is in %, pressure in kPa, a
/// pressure of unstated unit divided by its start (the run's by the run's own start).
pub fn comparison_chart(
    path: &Path,
    runs: &[(&RunRecord, &Comparison)],
) -> Result<(), ReportError> {
    let mut panels: Vec<(&RunRecord, ComparisonPanel<'_>)> = Vec::new();
    for &(rec, c) in runs {
        panels.extend(c.series.iter().map(|s| (rec, ComparisonPanel::Series(s))));
        panels.extend(
            c.rises
                .iter()
                .filter(|r| !c.series.iter().any(|s| s.name == r.gauge))
                .map(|r| (rec, ComparisonPanel::Rise(r))),
        );
    }
    let n = panels.len() + 1; // + legend
    let cols = n.min(4);
    let rows = n.div_ceil(cols).max(1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (375 * cols as u32, 380 * rows as u32 + 50))
            .into_drawing_area();
        root.fill(&WHITE).map_err(|x| chart_err(path, x))?;
        let root = root
            .titled("Observed against simulated", ("sans-serif", 22))
            .map_err(|x| chart_err(path, x))?;
        let areas = root.split_evenly((rows, cols));
        for ((rec, panel), area) in panels.iter().zip(&areas) {
            comparison_panel(area, path, rec, panel)?;
        }
        if let Some(area) = areas.get(panels.len()) {
            comparison_legend(area, path)?;
        }
        root.present().map_err(|x| chart_err(path, x))?;
    }
    write_svg(path, &svg)
}
