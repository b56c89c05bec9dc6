//! SVG charts: the files exist, carry the expected series and labels, and the Pareto
//! front of a known point set.

use report::charts::{
    pareto_front, speed_accuracy_chart, wall_pressure_chart, water_content_chart,
};

use crate::fixtures::{april, may_runs, out_dir, paper};

fn count(hay: &str, needle: &str) -> usize {
    hay.matches(needle).count()
}

/// Polylines (plotters' data series and legend samples; axes and ticks are black
/// width 1) whose attributes contain `attr`.
fn polylines_with(svg: &str, attr: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|el| el.split("/>").next().unwrap_or("").contains(attr))
        .count()
}

#[test]
fn pareto_front_of_a_known_set() {
    let p = |l: &str, x: f64, y: f64| (l.to_string(), x, y);
    let pts = vec![
        p("a", 10.0, 5.0),     // front: fastest
        p("b", 20.0, 2.0),     // front
        p("c", 25.0, 3.0),     // dominated by b
        p("d", 40.0, -1.0),    // front: |error| 1
        p("e", 40.0, 1.5),     // dominated by d (same time, larger |error|)
        p("f", 5.0, f64::NAN), // not finite: never on the front
        p("g", 60.0, 1.0),     // dominated by d (slower, same error)
        p("h", 20.0, 2.0),     // equal to b: both on the front
    ];
    // Sorted by wall time, then |error|, then index.
    assert_eq!(pareto_front(&pts), vec![0, 1, 7, 3]);
    assert_eq!(pareto_front(&[]), Vec::<usize>::new());
}

#[test]
fn speed_accuracy_svg_has_points_labels_and_front() {
    let dir = out_dir("speed_accuracy");
    let path = dir.join("speed_accuracy.svg");
    let pts = vec![
        ("r=0.40 m".to_string(), 10.0, 5.0),
        ("r=0.30 m".to_string(), 20.0, 2.0),
        ("dt=2h".to_string(), 25.0, 3.0),
    ];
    let front = speed_accuracy_chart(&path, "speed against accuracy", "|error| (%)", &pts).unwrap();
    assert_eq!(front, vec![0, 1]);
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..50]);
    for label in [
        "r=0.40 m",
        "r=0.30 m",
        "dt=2h",
        "Pareto front",
        "wall time (s)",
        "|error| (%)",
    ] {
        assert!(svg.contains(label), "missing {label}");
    }
    // Three run circles and two front dots, plus the legend's circle.
    assert_eq!(count(&svg, "<circle"), 3 + 2 + 1);
}

#[test]
fn water_content_svg_has_a_panel_per_sensor() {
    let dir = out_dir("water_content");
    let path = dir.join("water_content.svg");
    water_content_chart(&path, &april(), &paper()).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    for k in 1..=7 {
        assert!(
            svg.contains(&format!("No. {k} (sensor {k}, 8 particles)")),
            "panel {k}"
        );
    }
    assert!(svg.contains("paper&apos;s simulation") || svg.contains("paper's simulation"));
    // One simulated line per sensor plus the legend's sample line.
    assert_eq!(
        polylines_with(&svg, r##"stroke="#1F77B4" stroke-width="2""##),
        7 + 1
    );
    // Field initial and final circles per sensor plus two in the legend.
    assert_eq!(count(&svg, "<circle"), 2 * 7 + 2);
}

#[test]
fn wall_pressure_svg_has_three_models_and_the_field_line() {
    let dir = out_dir("wall_pressure");
    let path = dir.join("wall_pressure.svg");
    wall_pressure_chart(&path, &may_runs(), &paper()).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    for name in [
        "proposed: this run",
        "saturated_water_content: this run",
        "seepage_force: this run",
    ] {
        assert!(svg.contains(name), "missing {name}");
    }
    // Field peak/start 4.02214/3.99667 = 1.00637.
    assert!(svg.contains("field peak / start (Table 3): 1.00637"));
    // Field line and three models, each with a legend sample.
    assert_eq!(polylines_with(&svg, r#"stroke-width="3""#), 2);
    for colour in ["#1F77B4", "#2CA02C", "#D62728"] {
        assert_eq!(
            polylines_with(&svg, &format!(r#"stroke="{colour}" stroke-width="2""#)),
            2,
            "{colour}"
        );
    }
    // A run without a wall is left out, not an error.
    let mut runs = may_runs();
    runs[1].wall = None;
    wall_pressure_chart(&path, &runs, &paper()).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        polylines_with(&svg, r##"stroke="#2CA02C" stroke-width="2""##),
        0
    );
    assert_eq!(
        polylines_with(&svg, r##"stroke="#1F77B4" stroke-width="2""##),
        2
    );
}
