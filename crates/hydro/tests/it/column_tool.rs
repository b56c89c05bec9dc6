//! The column tool's library path (the example binary is a thin wrapper around it).

use hydro::column::{write_csv, ColumnConfig};
use hydro::Scheme;

const CELIA: &str = include_str!("../../examples/celia.ron");

#[test]
fn sample_file_runs_and_writes_the_csv_format() {
    // The sample at 5 cm spacing (same file otherwise) to keep the test fast.
    let text = CELIA.replace("spacing_m: 0.01", "spacing_m: 0.05");
    let cfg = ColumnConfig::parse(&text, "celia.ron").unwrap();
    let out = cfg.run().unwrap();
    assert_eq!(out.rows.len(), 20 * cfg.output_times_s.len());
    assert!(out.mass_balance.relative_residual().abs() < 1e-12);
    let mut csv = Vec::new();
    write_csv(&out.rows, &mut csv).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("time_s,z_m,theta,h_m"));
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(first[0], cfg.output_times_s[0]);
    assert!((first[1] - 0.025).abs() < 1e-12);
}

#[test]
fn explicit_and_implicit_columns_agree_where_both_are_stable() {
    // One hour of the Celia problem at 5 cm spacing. Both schemes are first order in time,
    // so as both steps shrink (explicit: safety factor; implicit: max step) their difference
    // must shrink about in proportion: at least 2x per 4x smaller steps.
    let base = CELIA.replace("spacing_m: 0.01", "spacing_m: 0.05").replace(
        "output_times_s: [3600.0, 43200.0, 86400.0]",
        "output_times_s: [3600.0]",
    );
    let cfg = ColumnConfig::parse(&base, "c.ron").unwrap();
    let mut diffs = Vec::new();
    for (safety, dt) in [(0.8, 40.0), (0.2, 10.0), (0.05, 2.5)] {
        let mut ex = cfg.build().unwrap();
        ex.config_mut().explicit.safety = safety;
        let rex = ex.advance(3600.0, Scheme::Explicit).unwrap();
        let mut im = cfg.build().unwrap();
        im.config_mut().implicit.max_dt_s = dt;
        im.config_mut().implicit.initial_dt_s = dt;
        let rim = im.advance(3600.0, Scheme::Implicit).unwrap();
        let worst = ex
            .theta()
            .iter()
            .zip(im.theta())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!(
            "column: explicit safety {safety} ({} steps) vs implicit ≤ {dt} s ({} steps): max |Δθ| = {worst:.2e}",
            rex.steps, rim.steps
        );
        diffs.push(worst);
    }
    assert!(
        diffs[1] < 0.5 * diffs[0] && diffs[2] < 0.5 * diffs[1],
        "{diffs:?}"
    );
}

#[test]
fn a_flux_the_soil_cannot_take_is_ponding_and_runoff() {
    let text = CELIA
        .replace("spacing_m: 0.01", "spacing_m: 0.05")
        .replace(
            "top: Head(-0.75)",
            "top: Flux([(0.0, 2.0e-4), (3600.0, 0.0)])",
        )
        .replace(
            "output_times_s: [3600.0, 43200.0, 86400.0]",
            "output_times_s: [7200.0]",
        );
    let out = ColumnConfig::parse(&text, "flux.ron")
        .unwrap()
        .run()
        .unwrap();
    let mb = out.mass_balance;
    assert!(out.first_runoff_s.is_some() && mb.runoff_m3 > 0.0, "{mb}");
    assert!((mb.rain_in_m3 - 0.72).abs() < 1e-12, "{mb}");
    assert!(mb.relative_residual().abs() < 1e-12);
}

#[test]
fn table1_sample_takes_all_of_the_papers_rain_in_both_readings_and_refuses_the_printed_triple() {
    let text =
        include_str!("../../examples/table1_rain.ron").replace("spacing_m: 0.02", "spacing_m: 0.1");
    for soil in ["n: 4.53, m: None", "n: 1.282, m: Some(0.22)"] {
        let t = text.replace("n: 4.53, m: None", soil);
        let out = ColumnConfig::parse(&t, "table1_rain.ron")
            .unwrap()
            .run()
            .unwrap();
        let mb = out.mass_balance;
        // 1.4583e-6 m/s for 14 400 s; the sum over steps is exact to round-off.
        assert!((mb.rain_in_m3 - 1.4583e-6 * 14_400.0).abs() < 1e-15, "{mb}");
        assert_eq!(mb.runoff_m3, 0.0, "{soil}: {mb}");
        assert!(out.first_runoff_s.is_none());
        assert!(mb.relative_residual().abs() < 1e-12);
    }
    let printed = text.replace("n: 4.53, m: None", "n: 0.22, m: Some(4.53)");
    let err = ColumnConfig::parse(&printed, "table1_rain.ron")
        .unwrap()
        .run()
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("`m` = 4.53") && err.contains("`n: 1.282, m: Some(0.22)`"),
        "{err}"
    );
}
