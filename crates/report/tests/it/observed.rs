//! Observations beside runs: the Nanping tables through the generic comparison agree
//! with the Table 2 / Table 3 numbers of the summary, a user's CSV is read from disk,
//! and the comparison's chart, markdown and the combined recordings sink are written.

use report::charts::comparison_chart;
use report::comparison::MatchedTo;
use report::markdown::comparison_section;
use report::observations::APRIL_27_RAIN_END_S;
use report::{
    build_summary, compare, CsvObservations, NanpingObservations, Observations, Quantity,
    Recordings,
};
use scenario::record::FrameSink;

use crate::fixtures::{april, may_runs, out_dir, paper, particles, APRIL_FINAL_THETA};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// The April fixture with its four records spread over the event's 4 h.
fn april_to_rain_end() -> scenario::RunRecord {
    let mut a = april();
    a.times_s = vec![0.0, 4800.0, 9600.0, APRIL_27_RAIN_END_S];
    a
}

#[test]
fn table2_as_observations_gives_the_summarys_errors() {
    let a = april_to_rain_end();
    let s = build_summary(&a, &may_runs(), &paper(), 1.0).unwrap();
    let c = &s.comparisons[0];
    assert_eq!(c.series.len(), 7);
    assert!(c.unmatched.is_empty(), "{:?}", c.unmatched);
    for (k, sc) in c.series.iter().enumerate() {
        assert_eq!(sc.name, (k + 1).to_string());
        assert_eq!(sc.matched_to, MatchedTo::Sensor);
        let row = &s.water_content[k];
        // t = 0: the record's first value against Fig. 4's initial value.
        assert_eq!(sc.points[0].time_s, 0.0);
        assert!(close(sc.points[0].observed, row.initial_pct / 100.0, 1e-15));
        // The end of the rain is the last record: its θ exactly, and the paper's error
        // on it, (θ − field)/field, equal to Table 2's within round-off.
        let end = &sc.points[1];
        assert_eq!(end.time_s, APRIL_27_RAIN_END_S);
        assert_eq!(end.simulated, Some(APRIL_FINAL_THETA[k]));
        let field = row.field_pct / 100.0;
        let want = (APRIL_FINAL_THETA[k] - field) / field * 100.0;
        assert!(close(end.relative_error_pct.unwrap(), want, 1e-9));
        assert!(close(
            end.relative_error_pct.unwrap(),
            row.relative_error_pct.unwrap(),
            1e-9
        ));
    }
    // Point 6: 2.0 % against 2.50 %: −20 %.
    assert!(close(
        c.series[5].points[1].relative_error_pct.unwrap(),
        -20.0,
        1e-9
    ));
}

#[test]
fn a_run_that_ends_before_the_rain_does_leaves_the_end_uncompared() {
    // The plain fixture ends at 3 h, an hour before Table 2's readings.
    let c = compare(&april(), &NanpingObservations::table2(&paper()));
    let end = &c.series[0].points[1];
    assert_eq!(end.simulated, None);
    assert_eq!(end.relative_error_pct, None);
    assert_eq!(
        end.note.as_deref(),
        Some("t = 14400 s is after the run's last record (t = 10800 s): outside the run")
    );
}

#[test]
fn table3_as_observations_gives_the_summarys_rise_fraction_errors() {
    let s = build_summary(&april(), &may_runs(), &paper(), 1.0).unwrap();
    assert_eq!(s.comparisons.len(), 4);
    // The April run has no wall: nothing of Table 3 is compared against it, and the May
    // runs have no Table 2 observations.
    for (c, m) in s.comparisons[1..].iter().zip(&s.earth_pressure.models) {
        assert_eq!(c.model, m.name);
        assert!(c.series.is_empty() && c.unmatched.is_empty());
        let r = &c.rises[0];
        assert_eq!(r.gauge, "retaining wall");
        assert_eq!(r.quantity, Quantity::PressureUnstated);
        assert_eq!(r.simulated_start, m.start);
        assert_eq!(r.simulated_peak, m.peak);
        assert_eq!(r.simulated_rise_fraction, m.rise_fraction);
        assert_eq!(
            r.rise_fraction_relative_error_pct,
            m.rise_relative_error_pct
        );
        assert_eq!(
            r.rise_relative_error_pct, None,
            "the paper's unit is not stated"
        );
    }
    // Proposed: 1000 → 1010 Pa, f = 0.01, against the field's
    // (4.02214 − 3.99667)/3.99667.
    let f_field = (4.02214 - 3.99667) / 3.99667;
    let r = &s.comparisons[1].rises[0];
    assert!(close(
        r.rise_fraction_relative_error_pct.unwrap(),
        (0.01 - f_field) / f_field * 100.0,
        1e-9
    ));
}

#[test]
fn a_users_csv_is_read_from_disk_and_compared() {
    let dir = out_dir("observed_csv");
    let path = dir.join("readings.csv");
    // Sensor 1 at 1.5 h is halfway between the records at 1 h and 2 h.
    std::fs::write(
        &path,
        "\u{feff}sensor,time_s,value,unit\n1,5400,25,percent\n9,0,0.1,fraction\n",
    )
    .unwrap();
    let o = CsvObservations::load(&path).unwrap();
    assert_eq!(o.source(), path.display().to_string());
    let c = compare(&april(), &o);
    let (a, b) = (0.2404, APRIL_FINAL_THETA[0]);
    let (t1, t2) = (a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0);
    let sim = (t1 + t2) / 2.0;
    let p = &c.series[0].points[0];
    assert!(close(p.simulated.unwrap(), sim, 1e-15));
    assert!(close(
        p.relative_error_pct.unwrap(),
        (sim - 0.25) / 0.25 * 100.0,
        1e-9
    ));
    assert_eq!(c.unmatched.len(), 1);
    assert_eq!(c.unmatched[0].name, "9");

    let missing = CsvObservations::load(&dir.join("missing.csv")).unwrap_err();
    assert!(
        missing
            .to_string()
            .starts_with(&format!("{}: ", dir.join("missing.csv").display())),
        "{missing}"
    );
}

#[test]
fn the_comparison_is_drawn_and_tabled_with_what_was_not_compared() {
    let dir = out_dir("comparison_chart");
    let a = april_to_rain_end();
    let may = may_runs();
    let s = build_summary(&a, &may, &paper(), 1.0).unwrap();
    let runs: Vec<&scenario::RunRecord> = std::iter::once(&a).chain(&may).collect();
    let pairs: Vec<_> = runs.iter().copied().zip(&s.comparisons).collect();
    let path = dir.join("observed.svg");
    comparison_chart(&path, &pairs).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    for k in 1..=7 {
        assert!(svg.contains(&format!("{k}: nanping 2022-04-27 / proposed")));
    }
    for m in ["proposed", "saturated_water_content", "seepage_force"] {
        assert!(svg.contains(&format!("retaining wall: nanping 2022-05-12 / {m}")));
    }
    // Two observed readings per sensor, one observed start per gauge, one legend mark.
    assert_eq!(svg.matches("<circle").count(), 2 * 7 + 3 + 1);

    let mut o = s.comparisons.clone();
    o[0].unmatched.push(report::comparison::Unmatched {
        name: "8".into(),
        quantity: Quantity::WaterContent,
        reason: "no sensor named `8` in the run".into(),
    });
    let md = comparison_section(&o, Some("observed.svg"));
    // A header, a rule and 14 readings.
    let readings = md
        .split("### Readings")
        .nth(1)
        .unwrap()
        .split("\n\n")
        .nth(1)
        .unwrap();
    assert_eq!(readings.lines().count(), 2 + 14, "{readings}");
    assert!(md.contains("### Gauge rises"));
    assert!(md.contains(
        "- `8` (water content θ (fraction)), in nanping 2022-04-27 / proposed: no sensor \
         named `8` in the run"
    ));
    assert!(md.contains("![Observed against simulated](observed.svg)"));
}

#[test]
fn recordings_send_every_frame_to_both_sinks() {
    let dir = out_dir("recordings");
    let mut recs = Recordings::new();
    recs.record_mcap(&dir.join("run.mcap"), Some(0.45)).unwrap();
    recs.record_vtk(&dir.join("vtk"), "run").unwrap();
    let p = particles();
    recs.frame(&p.frame(0.0)).unwrap();
    recs.frame(&p.frame(600.0)).unwrap();
    let written = recs.finish().unwrap();
    assert_eq!(written, vec![dir.join("run.mcap"), dir.join("vtk/run.pvd")]);
    let pvd = std::fs::read_to_string(dir.join("vtk/run.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet ").count(), 2);
    let mcap = std::fs::read(dir.join("run.mcap")).unwrap();
    assert!(mcap.starts_with(b"\x89MCAP0\r\n") && mcap.ends_with(b"\x89MCAP0\r\n"));
    // No sink opened: nothing written.
    assert!(Recordings::new().finish().unwrap().is_empty());
}
