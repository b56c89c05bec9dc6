//! `raindem calibrate`: the example lab table calibrates on a small DEM shear box and
//! the fitted law reads back; bad tables exit 2 with the line.

use crate::*;

#[test]
fn calibrate_fits_a_law_that_reads_back() {
    let dir = example("calibrate-ok");
    let out_dir = dir.join("cal");
    // A 60-particle box on a 3-point grid: 6 DEM runs in seconds (rough, but the
    // workflow is the one a full calibration runs).
    let (out, _) = assert_code(
        &raindem([
            Path::new("calibrate"),
            &dir.join("lab.csv"),
            Path::new("--out"),
            &out_dir,
            Path::new("--particles"),
            Path::new("60"),
            Path::new("--grid"),
            Path::new("0.05,0.3,1.0"),
        ]),
        0,
    );
    assert!(out.contains("6 DEM runs"), "{out}");
    // The example's rows are τ = 1 kPa + σ·μ(w) of eq. 10: its own envelope has
    // c′ = 1 kPa and tan φ′ = μ(w) at every water content (μ(10) = 0.5456: 28.62°).
    assert!(
        out.contains("lab, w =    10 %: c′ = 1.00 kPa, φ′ = 28.62°"),
        "{out}"
    );
    let ron = std::fs::read_to_string(out_dir.join("friction_law.ron")).unwrap();
    let law = soil_calib::FrictionLawSpec::load_ron_str(&ron, "friction_law.ron").unwrap();
    assert!(
        matches!(law.spec(), soil_calib::FrictionLawSpec::Polynomial { .. }),
        "{ron}"
    );
    let svg = std::fs::read_to_string(out_dir.join("friction_fit.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"), "{svg}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("calibration.json")).unwrap())
            .unwrap();
    assert_eq!(json["runs"].as_array().unwrap().len(), 6);
}

#[test]
fn bad_lab_tables_exit_2_with_the_line() {
    let dir = scratch("calibrate-bad");
    let (_, err) = assert_code(&raindem([Path::new("calibrate"), &dir.join("none.csv")]), 2);
    assert!(err.contains("none.csv"), "{err}");

    let bad = dir.join("bad.csv");
    std::fs::write(
        &bad,
        "water_content_pct,normal_stress_kpa,shear_strength_kpa\n10,50,28.28\n10,100,abc\n",
    )
    .unwrap();
    let (_, err) = assert_code(&raindem([Path::new("calibrate"), &bad]), 2);
    assert!(err.contains("bad.csv:3:"), "{err}");

    let one = dir.join("one.csv");
    std::fs::write(
        &one,
        "water_content_pct,normal_stress_kpa,shear_strength_kpa\n10,50,28.28\n10,100,55.56\n",
    )
    .unwrap();
    let (_, err) = assert_code(&raindem([Path::new("calibrate"), &one]), 2);
    assert!(err.contains("two or more"), "{err}");

    let (_, err) = assert_code(
        &raindem([
            Path::new("calibrate"),
            &one,
            Path::new("--grid"),
            Path::new("0.3,0.1"),
        ]),
        2,
    );
    assert!(err.contains("--grid"), "{err}");

    let (_, err) = assert_code(
        &raindem([
            Path::new("calibrate"),
            &one,
            Path::new("--rolling-resistance=-1"),
        ]),
        2,
    );
    assert!(err.contains("rolling_resistance"), "{err}");
}

/// Bad input found before any DEM run, with exit 2: a fit the table cannot fix, and a
/// box too large for the limit or for the machine's memory.
#[test]
fn a_calibration_that_cannot_be_done_exits_2_before_any_shear_run() {
    let dir = scratch("calibrate-early");
    let two = dir.join("two.csv");
    std::fs::write(
        &two,
        "water_content_pct,normal_stress_kpa,shear_strength_kpa\n10,50,28.28\n10,100,55.56\n\
         20,50,31.28\n20,100,61.56\n",
    )
    .unwrap();
    let (out, err) = assert_code(&raindem([Path::new("calibrate"), &two]), 2);
    assert!(
        err.contains("two.csv: tests at 2 water contents cannot fix a polynomial μ(w) of --degree 2 (it needs 3); use --degree 1"),
        "{err}"
    );
    assert!(!err.contains("runs"), "a shear run started:\n{err}");
    assert!(out.is_empty(), "{out}");
    assert!(!dir.join("two-calibration").exists());

    let (_, err) = assert_code(
        &raindem([
            Path::new("calibrate"),
            &two,
            Path::new("--particles"),
            Path::new("100000000000"),
        ]),
        2,
    );
    assert!(
        err.contains("--particles 100000000000: more than --max-particles 100000"),
        "{err}"
    );
    let (_, err) = assert_code(
        &raindem([
            Path::new("calibrate"),
            &two,
            Path::new("--particles"),
            Path::new("100000000000"),
            Path::new("--max-particles"),
            Path::new("100000000000"),
        ]),
        2,
    );
    assert!(
        err.contains("--particles 100000000000: a box of this many particles needs about "),
        "{err}"
    );
}
