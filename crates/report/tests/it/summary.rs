//! summary.json: relative errors, rise fractions and undefined values, against hand
//! computation.

use report::build_summary;
use report::summary::{relative_error_pct, rise_fraction, start_and_peak};
use report::StartPeakError;
use scenario::schema::ModelVariant;

use crate::fixtures::{april, bare, may, may_runs, paper};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn relative_error_is_the_papers_definition() {
    // Point 1 of Table 2: (25.00 − 24.00)/24.00 = 4.1667 %.
    assert!(close(
        relative_error_pct(25.0, 24.0).unwrap(),
        4.166_666_666_7,
        1e-9
    ));
    // Point 2: (33.37 − 36.40)/36.40 = −8.3242 %.
    assert!(close(
        relative_error_pct(33.37, 36.40).unwrap(),
        -8.324_175_824_2,
        1e-9
    ));
    assert_eq!(relative_error_pct(1.0, 0.0), None);
    assert_eq!(relative_error_pct(f64::NAN, 1.0), None);
    assert_eq!(rise_fraction(0.0, 1.0), None);
    assert!(close(rise_fraction(1000.0, 1010.0).unwrap(), 0.01, 1e-15));
}

#[test]
fn start_is_at_t0_and_peak_after_it() {
    // The largest value is at t = 0; the peak is taken after it.
    assert_eq!(
        start_and_peak(&[0.0, 1.0, 2.0], &[5.0, 3.0, 4.0]),
        Ok((5.0, 4.0))
    );
    assert_eq!(start_and_peak(&[], &[]), Err(StartPeakError::Empty));
    assert_eq!(
        start_and_peak(&[0.0], &[1.0]),
        Err(StartPeakError::NoneAfterStart)
    );
    assert_eq!(
        start_and_peak(&[1.0, 2.0], &[1.0, 2.0]),
        Err(StartPeakError::FirstNotAtZero { time_s: 1.0 })
    );
    assert_eq!(
        start_and_peak(&[0.0, 1.0], &[1.0]),
        Err(StartPeakError::LengthMismatch {
            times: 2,
            values: 1
        })
    );
    let messages = [
        (start_and_peak(&[], &[]), "the series is empty"),
        (start_and_peak(&[0.0], &[1.0]), "no record after t = 0"),
        (
            start_and_peak(&[1.0, 2.0], &[1.0, 2.0]),
            "the first record is at t = 1 s, not at t = 0",
        ),
        (
            start_and_peak(&[0.0, 1.0], &[1.0]),
            "2 record times but 1 values",
        ),
        (
            start_and_peak(&[0.0, 1.0], &[f64::NAN, 1.0]),
            "the value at t = 0 is NaN",
        ),
        (
            start_and_peak(&[0.0, 1.5], &[1.0, f64::INFINITY]),
            "the value at t = 1.5 s is inf",
        ),
    ];
    for (got, want) in messages {
        assert_eq!(got.unwrap_err().to_string(), want);
    }
}

#[test]
fn water_content_rows_match_hand_computation() {
    let s = build_summary(&april(), &may_runs(), &paper(), 12.5).unwrap();
    assert_eq!(s.particles, 1234);
    assert_eq!(s.wall_seconds, 12.5);
    assert_eq!(s.water_content.len(), 7);
    let p1 = &s.water_content[0];
    assert_eq!(p1.point, 1);
    assert_eq!(p1.sensor.as_deref(), Some("1"));
    assert!(close(p1.simulated_pct.unwrap(), 25.0, 1e-12));
    assert!(close(p1.simulated_initial_pct.unwrap(), 24.04, 1e-12));
    assert!(close(p1.relative_error_pct.unwrap(), 100.0 / 24.0, 1e-9));
    assert!(close(
        p1.paper_relative_error_pct.unwrap(),
        100.0 / 24.0,
        1e-9
    ));
    assert_eq!(p1.paper_printed_error_pct, Some(4.17));
    // Point 2: 36.4 % simulated against 36.40 % in the field.
    assert!(close(
        s.water_content[1].relative_error_pct.unwrap(),
        0.0,
        1e-9
    ));
    // Point 6: 2.0 % against 2.50 %: −20 %.
    assert!(close(
        s.water_content[5].relative_error_pct.unwrap(),
        -20.0,
        1e-9
    ));
    // The paper's own errors, recomputed, round to the printed magnitudes.
    for w in &s.water_content {
        let printed = w.paper_printed_error_pct.unwrap();
        let recomputed = w.paper_relative_error_pct.unwrap().abs();
        assert!(
            close(recomputed, printed, 0.006),
            "point {}: {recomputed} vs {printed}",
            w.point
        );
    }
    assert!(s.notes.is_empty(), "{:?}", s.notes);
}

#[test]
fn earth_pressure_rise_is_compared_as_a_fraction() {
    let s = build_summary(&april(), &may_runs(), &paper(), 1.0).unwrap();
    let e = &s.earth_pressure;
    // Field: (4.02214 − 3.99667)/3.99667 = 0.006372805.
    assert!(close(
        e.field.rise_fraction.unwrap(),
        0.006_372_805_36,
        1e-11
    ));
    let names: Vec<ModelVariant> = e.models.iter().map(|m| m.name).collect();
    assert_eq!(names, report::summary::MODELS);
    let p = &e.models[0];
    assert_eq!(
        (p.start, p.peak, p.rise),
        (Some(1000.0), Some(1010.0), Some(10.0))
    );
    // (0.01 − 0.006372805)/0.006372805 = +56.9168 %.
    assert!(close(
        p.rise_relative_error_pct.unwrap(),
        56.916_764_82,
        1e-6
    ));
    let sat = &e.models[1];
    assert_eq!(sat.peak, Some(2010.0));
    // (0.005 − 0.006372805)/0.006372805 = −21.5416 %.
    assert!(close(
        sat.rise_relative_error_pct.unwrap(),
        -21.541_617_59,
        1e-6
    ));
    // Seepage force: the peak after t = 0 is 1000 Pa, the start: no rise, −100 %.
    let sf = &e.models[2];
    assert_eq!(sf.rise, Some(0.0));
    assert!(close(sf.rise_relative_error_pct.unwrap(), -100.0, 1e-9));
    // The paper's proposed model: its own measure −11.58 % (printed 11.5), the
    // fraction measure −11.58 %.
    let pp = p.paper.unwrap();
    assert!(close(
        pp.difference_relative_error_pct.unwrap(),
        -11.582_253_63,
        1e-6
    ));
    assert!(close(
        pp.rise_relative_error_pct.unwrap(),
        -11.576_058_80,
        1e-6
    ));
    assert_eq!(pp.printed_error_pct, Some(11.5));
    assert!(e.comparison.contains("fraction of the start value"));
}

#[test]
fn degenerate_records_give_null_and_a_note_not_nan() {
    let mut a = april();
    a.sensors.remove(6); // no sensor 7
    a.sensors[0].theta.clear(); // sensor 1 read nothing
    let mut zero_start = may(ModelVariant::SaturatedWaterContent, [0.0, 1.0, 2.0, 3.0]);
    zero_start.equilibrium_reached = false;
    let runs = vec![
        bare(ModelVariant::Proposed),
        zero_start,
        may(ModelVariant::SeepageForce, [1.0, 2.0, 3.0, 4.0]),
    ];
    // A Table 3 without the seepage-force row.
    let mut paper = paper();
    paper
        .table3
        .models
        .retain(|(m, _)| *m != ModelVariant::SeepageForce);
    let s = build_summary(&a, &runs, &paper, 0.0).unwrap();
    assert_eq!(s.water_content[0].simulated_pct, None);
    assert_eq!(s.water_content[0].relative_error_pct, None);
    assert_eq!(s.water_content[6].sensor, None);
    assert_eq!(s.earth_pressure.models[0].start, None);
    assert_eq!(s.earth_pressure.models[1].start, Some(0.0));
    assert_eq!(s.earth_pressure.models[1].rise_fraction, None);
    assert_eq!(s.earth_pressure.models[2].paper, None);
    assert!(!s.equilibrium_reached);
    assert_eq!(s.notes.len(), 5, "{:#?}", s.notes);
    assert!(s.notes.iter().any(|n| n.contains("no wall gauge")));
    assert!(s.notes.iter().any(|n| n.contains("no sensor named 7")));
    let json = s.to_json();
    assert!(!json.contains("NaN"));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(v["water_content"][0]["simulated_pct"].is_null());
    assert!(report::build_summary(&a, &runs, &paper, f64::NAN).is_err());
}

#[test]
fn json_has_the_shape_issue_4_asks_for() {
    let s = build_summary(&april(), &may_runs(), &paper(), 3.0).unwrap();
    let v: serde_json::Value = serde_json::from_str(&s.to_json()).unwrap();
    assert_eq!(v["particles"], 1234);
    assert_eq!(v["wall_seconds"], 3.0);
    let wc = v["water_content"].as_array().unwrap();
    assert_eq!(wc.len(), 7);
    for key in [
        "point",
        "initial_pct",
        "field_pct",
        "paper_pct",
        "simulated_pct",
        "relative_error_pct",
    ] {
        assert!(wc[3][key].is_number(), "{key}");
    }
    for key in ["start", "peak", "rise"] {
        assert!(v["earth_pressure"]["field"][key].is_number(), "{key}");
    }
    let models = v["earth_pressure"]["models"].as_array().unwrap();
    assert_eq!(models.len(), 3);
    for key in ["start", "peak", "rise", "rise_relative_error_pct"] {
        assert!(models[0][key].is_number(), "{key}");
    }
    assert_eq!(models[2]["name"], "seepage_force");
    for key in [
        "rain_in_m3",
        "storage_change_m3",
        "runoff_m3",
        "boundary_out_m3",
        "closure_relative",
    ] {
        assert!(v["mass_balance"][key].is_number(), "{key}");
    }
    assert_eq!(v["equilibrium_reached"], true);
    assert_eq!(v["failed_runs"], 0);
    // It reads back as a Summary (floats to serde_json's default parsing precision).
    let back: report::Summary = serde_json::from_str(&s.to_json()).unwrap();
    assert_eq!(back.water_content.len(), 7);
    assert_eq!(back.runs.len(), 4);
}
