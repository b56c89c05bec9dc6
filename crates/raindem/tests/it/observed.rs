//! `raindem run --observed FILE.csv`: the run beside a site's readings on the example
//! basin, each value checked against the run's own sensors.csv and wall.csv; a bad
//! observed file exits 2 with its file:line message before any run starts.

use crate::*;

/// A fixture of `tests/fixtures/observed/`.
fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/observed")
        .join(name)
}

/// The rows of a CSV the run wrote, as numbers, under its header.
/// `raindem run` of the example in `dir` into `out_dir` beside the readings `observed`.
fn run_observed(dir: &Path, out_dir: &Path, observed: &Path) -> std::process::Output {
    raindem([
        Path::new("run"),
        &dir.join("scenario.ron"),
        Path::new("--out"),
        out_dir,
        Path::new("--observed"),
        observed,
    ])
}

fn table(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Linear interpolation of column `col` of `rows` (time in column 0) at `t`.
fn at(rows: &[Vec<f64>], col: usize, t: f64) -> f64 {
    let k = rows.iter().position(|r| r[0] >= t).unwrap();
    if rows[k][0] == t {
        return rows[k][col];
    }
    let (a, b) = (&rows[k - 1], &rows[k]);
    a[col] + (t - a[0]) / (b[0] - a[0]) * (b[col] - a[col])
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-3)
}

fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

#[test]
fn run_with_observed_readings_writes_the_comparison() {
    let dir = example("observed-ok");
    let out_dir = dir.join("results");
    let observed = fixture("good.csv");
    let (out, err) = assert_code(&run_observed(&dir, &out_dir, &observed), 0);
    assert!(
        err.starts_with(&format!(
            "warning: {}: `c` (water content θ (fraction)) is not in the scenario (its \
             sensors: a, b); it is listed as not compared\n",
            observed.display()
        )),
        "{err}"
    );
    for f in ["comparison.json", "comparison.md", "comparison.svg"] {
        assert!(
            out.contains(&format!("wrote {}", out_dir.join(f).display())),
            "{out}"
        );
    }
    let c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("comparison.json")).unwrap())
            .unwrap();
    let (header, sensors) = table(&out_dir.join("sensors.csv"));
    assert_eq!(header, ["time_s", "rain_depth_m", "theta_a", "theta_b"]);
    let (_, wall) = table(&out_dir.join("wall.csv"));

    let series = c["series"].as_array().unwrap();
    assert_eq!(series.len(), 3, "a, b and the wall: {c}");
    let a = &series[0];
    assert_eq!(a["name"], "a");
    assert_eq!(a["matched_to"], "sensor");
    // (time, observed θ as a fraction): percent converted, rows sorted by time.
    let want = [(0.0, 0.15), (900.0, 0.16), (3600.0, 0.165)];
    let pts = a["points"].as_array().unwrap();
    assert_eq!(pts.len(), 4);
    for (p, (t, obs)) in pts.iter().zip(want) {
        assert_eq!(num(&p["time_s"]), t);
        assert!(close(num(&p["observed"]), obs));
        // 900 s lies between the records at 600 and 1200 s.
        let sim = at(&sensors, 2, t);
        assert!(close(num(&p["simulated"]), sim), "{p} against {sim}");
        let e = (sim - obs) / obs * 100.0;
        assert!(close(num(&p["relative_error_pct"]), e), "{p} against {e}");
    }
    assert_eq!(pts[3]["simulated"], serde_json::Value::Null);
    assert_eq!(
        pts[3]["note"],
        "t = 4000 s is after the run's last record (t = 3600 s): outside the run"
    );
    let b = &series[1]["points"][0];
    assert!(close(num(&b["simulated"]), at(&sensors, 3, 1200.0)));

    let w = &series[2];
    assert_eq!(w["name"], "south wall");
    assert_eq!(w["matched_to"], "wall_gauge");
    assert_eq!(w["quantity"], "pressure_pa");
    for (p, (t, obs)) in w["points"].as_array().unwrap().iter().zip([
        (0.0, 1000.0),
        (1800.0, 1100.0),
        (3600.0, 1050.0),
    ]) {
        assert_eq!(num(&p["time_s"]), t);
        assert!(close(num(&p["observed"]), obs));
        assert!(close(num(&p["simulated"]), at(&wall, 1, t)));
    }
    // The rise over 0..3600 s: observed 1000 → 1100 Pa; the run's start at 0 and its
    // largest pressure after it.
    let r = &c["rises"][0];
    assert_eq!(r["gauge"], "south wall");
    let start = wall[0][1];
    let peak = wall[1..].iter().map(|r| r[1]).fold(f64::MIN, f64::max);
    assert!(close(num(&r["simulated_start"]), start));
    assert!(close(num(&r["simulated_peak"]), peak));
    assert!(close(num(&r["observed_rise"]), 100.0));
    assert!(close(
        num(&r["rise_relative_error_pct"]),
        (peak - start - 100.0) / 100.0 * 100.0
    ));

    assert_eq!(
        c["unmatched"],
        serde_json::json!([{
            "name": "c",
            "quantity": "water_content",
            "reason": "no sensor named `c` in the run (its sensors: a, b)"
        }])
    );
    let md = std::fs::read_to_string(out_dir.join("comparison.md")).unwrap();
    assert!(md.starts_with("# example basin / proposed: observed against simulated\n"));
    assert!(md.contains("![Observed against simulated](comparison.svg)"));
    let svg = std::fs::read_to_string(out_dir.join("comparison.svg")).unwrap();
    assert!(svg.contains("south wall: example basin / proposed"));
    assert!(
        out.contains("observed c: not compared: no sensor named `c`"),
        "{out}"
    );
}

#[test]
fn a_bad_observed_file_exits_2_before_the_run() {
    let cases = [
        (
            "bad_unit.csv",
            "3: unit `mV` is not accepted: write one of fraction, percent, Pa, kPa, \
             pressure_unstated",
        ),
        (
            "bad_nan.csv",
            "3: value `NaN` is not a finite number: leave out a reading that was not taken",
        ),
        (
            "bad_duplicate.csv",
            "4: sensor `a` has a second reading at t = 600 s (the first is on line 2): keep \
             one reading per sensor and time",
        ),
        (
            "bad_header.csv",
            "2: header is `time_s,a,b`, expected `sensor,time_s,value,unit` (one reading a \
             row)",
        ),
        (
            "bad_range.csv",
            "2: water content 15 fraction is outside 0..1: write the unit `percent` if the \
             file is in %",
        ),
        (
            "bad_mixed.csv",
            "4: sensor `a` is in `kPa` here but in `percent` on line 2: one sensor measures \
             one quantity (fraction or percent; Pa or kPa; pressure_unstated)",
        ),
    ];
    let dir = example("observed-bad");
    let out_dir = dir.join("results");
    for (file, message) in cases {
        let path = fixture(file);
        let (out, err) = assert_code(&run_observed(&dir, &out_dir, &path), 2);
        assert_eq!(
            err,
            format!("error: {}:{message}\n", path.display()),
            "{file}"
        );
        assert_eq!(out, "", "{file}");
        assert!(!out_dir.exists(), "{file}: the run started");
    }
    let missing = dir.join("readings.csv");
    let (_, err) = assert_code(
        &raindem([
            Path::new("run"),
            &dir.join("scenario.ron"),
            Path::new("--observed"),
            &missing,
        ]),
        2,
    );
    assert_eq!(
        err,
        format!(
            "error: {}: No such file or directory (os error 2) (check that the path exists \
             and is writable/readable)\n",
            missing.display()
        )
    );
    assert!(!dir.join("scenario-out").exists());
}
