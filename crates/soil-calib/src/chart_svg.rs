//! A minimal hand-made SVG of a μ(w) fit ([`FitChart`]): axes with ticks, the per-test
//! and per-group points, the fitted curve, labels and R².
//!
//! Gu et al. (2022), sect. 2.2 step (4): "draw curves, water content as the abscissa and
//! the friction coefficient as the ordinate". soil-calib sits below `report` (which draws
//! its charts with plotters) and does not depend on a plotting library: this writes the
//! few SVG elements by hand. Data coordinates map linearly to the plot box:
//!
//! ```text
//! X(w) = x₀ + (w − w_lo)/(w_hi − w_lo)·width,   Y(μ) = y₀ + height − (μ − μ_lo)/(μ_hi − μ_lo)·height
//! ```
//!
//! with the data range padded by 5 % and widened to a non-zero span. Non-finite points
//! are left out, never drawn at NaN.

use crate::fit_chart::FitChart;

const WIDTH: f64 = 640.0;
const HEIGHT: f64 = 420.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 55.0;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Range [lo, hi] of the finite values, padded by 5 % and never of zero span.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = if hi > lo {
        hi - lo
    } else {
        lo.abs().max(1.0) * 0.1
    };
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// Tick values: five to ten "nice" steps (1, 2 or 5 × 10ᵏ) inside [lo, hi].
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 8.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let k0 = (lo / step).ceil() as i64;
    (0..20)
        .map(|k| (k0 + k) as f64 * step)
        .take_while(|t| *t <= hi + 1e-9 * step)
        .collect()
}

/// The chart as an SVG document (UTF-8 text), `title` above the plot.
pub fn fit_chart_svg(chart: &FitChart, title: &str) -> String {
    let all = || {
        chart
            .group_points
            .iter()
            .chain(&chart.test_points)
            .chain(&chart.fitted_curve)
    };
    let (x_lo, x_hi) = padded_range(all().map(|p| p[0]));
    let (y_lo, y_hi) = padded_range(all().map(|p| p[1]));
    let (pw, ph) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
    let sx = |x: f64| LEFT + (x - x_lo) / (x_hi - x_lo) * pw;
    let sy = |y: f64| TOP + ph - (y - y_lo) / (y_hi - y_lo) * ph;
    let finite = |p: &&[f64; 2]| p[0].is_finite() && p[1].is_finite();
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{HEIGHT}\" \
         viewBox=\"0 0 {WIDTH} {HEIGHT}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n",
        WIDTH / 2.0,
        escape(title)
    );
    // Axes box and ticks.
    s.push_str(&format!(
        "<rect x=\"{LEFT}\" y=\"{TOP}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"black\"/>\n"
    ));
    for t in ticks(x_lo, x_hi) {
        let x = sx(t);
        s.push_str(&format!(
            "<line x1=\"{x:.2}\" y1=\"{:.2}\" x2=\"{x:.2}\" y2=\"{:.2}\" stroke=\"black\"/>\
             <text x=\"{x:.2}\" y=\"{:.2}\" text-anchor=\"middle\">{}</text>\n",
            TOP + ph,
            TOP + ph + 5.0,
            TOP + ph + 18.0,
            fmt_tick(t)
        ));
    }
    for t in ticks(y_lo, y_hi) {
        let y = sy(t);
        s.push_str(&format!(
            "<line x1=\"{:.2}\" y1=\"{y:.2}\" x2=\"{LEFT}\" y2=\"{y:.2}\" stroke=\"black\"/>\
             <text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"end\">{}</text>\n",
            LEFT - 5.0,
            LEFT - 8.0,
            y + 4.0,
            fmt_tick(t)
        ));
    }
    s.push_str(&format!(
        "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"middle\">{}</text>\n\
         <text x=\"16\" y=\"{:.2}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {:.2})\">{}</text>\n",
        LEFT + pw / 2.0,
        HEIGHT - 12.0,
        escape(&chart.x_label),
        TOP + ph / 2.0,
        TOP + ph / 2.0,
        escape(&chart.y_label)
    ));
    // Fitted curve.
    let pts: Vec<String> = chart
        .fitted_curve
        .iter()
        .filter(finite)
        .map(|p| format!("{:.2},{:.2}", sx(p[0]), sy(p[1])))
        .collect();
    if !pts.is_empty() {
        s.push_str(&format!(
            "<polyline class=\"fit\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\" points=\"{}\"/>\n",
            pts.join(" ")
        ));
    }
    for p in chart.test_points.iter().filter(finite) {
        s.push_str(&format!(
            "<circle class=\"test\" cx=\"{:.2}\" cy=\"{:.2}\" r=\"3\" fill=\"none\" stroke=\"#7f7f7f\"/>\n",
            sx(p[0]),
            sy(p[1])
        ));
    }
    for p in chart.group_points.iter().filter(finite) {
        s.push_str(&format!(
            "<circle class=\"group\" cx=\"{:.2}\" cy=\"{:.2}\" r=\"5\" fill=\"#d62728\"/>\n",
            sx(p[0]),
            sy(p[1])
        ));
    }
    // Legend.
    let lx = LEFT + 12.0;
    s.push_str(&format!(
        "<circle cx=\"{lx}\" cy=\"{:.2}\" r=\"5\" fill=\"#d62728\"/><text x=\"{:.2}\" y=\"{:.2}\">group μ (mean over σₙ)</text>\n\
         <circle cx=\"{lx}\" cy=\"{:.2}\" r=\"3\" fill=\"none\" stroke=\"#7f7f7f\"/><text x=\"{:.2}\" y=\"{:.2}\">μ per test</text>\n\
         <line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"#1f77b4\" stroke-width=\"2\"/><text x=\"{:.2}\" y=\"{:.2}\">fit, R² = {:.4}</text>\n",
        TOP + 14.0, lx + 10.0, TOP + 18.0,
        TOP + 30.0, lx + 10.0, TOP + 34.0,
        lx - 6.0, TOP + 46.0, lx + 6.0, TOP + 46.0, lx + 10.0, TOP + 50.0,
        chart.r_squared
    ));
    s.push_str("</svg>\n");
    s
}

fn fmt_tick(t: f64) -> String {
    let s = format!("{t:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart() -> FitChart {
        FitChart {
            x_label: "w (%)".into(),
            y_label: "μ".into(),
            group_points: vec![[5.0, 0.5], [40.0, 0.6]],
            test_points: vec![[5.0, 0.49], [f64::NAN, 0.5]],
            fitted_curve: vec![[5.0, 0.5], [22.5, 0.55], [40.0, 0.6]],
            r_squared: 0.98765,
        }
    }

    #[test]
    fn points_land_where_the_linear_map_puts_them() {
        let svg = fit_chart_svg(&chart(), "a < b");
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert!(svg.contains("a &lt; b"));
        // x range 5..40 padded by 1.75 → [3.25, 41.75]; w = 5 at
        // 70 + 1.75/38.5·550 = 95.00. y range 0.49..0.6 padded by 0.0055 →
        // [0.4845, 0.6055]; μ = 0.5 at 40 + 325 − 0.0155/0.121·325 = 323.37.
        assert!(svg.contains("cx=\"95.00\" cy=\"323.37\" r=\"5\""), "{svg}");
        // The NaN test point is left out; one finite test point drawn.
        assert_eq!(svg.matches("class=\"test\"").count(), 1);
        assert!(!svg.contains("NaN"));
        assert!(svg.contains("R² = 0.9877"));
        // Steps of 1, 2 or 5 × 10ᵏ, at least span/8: [0, 1] → 0.2.
        let t = ticks(0.0, 1.0);
        let want = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];
        assert_eq!(t.len(), want.len());
        assert!(
            t.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
            "{t:?}"
        );
        assert_eq!(fmt_tick(0.6000000000000001), "0.6");
    }

    #[test]
    fn empty_chart_is_still_a_document() {
        let c = FitChart {
            group_points: vec![],
            test_points: vec![],
            fitted_curve: vec![],
            ..chart()
        };
        let svg = fit_chart_svg(&c, "empty");
        assert!(svg.ends_with("</svg>\n") && !svg.contains("NaN") && !svg.contains("polyline"));
    }
}
