//! `raindem check`: the example passes and says what it builds; each kind of bad input
//! exits 2 with a message naming the file and what to change.

use crate::*;

#[test]
fn check_passes_on_the_example_and_prints_what_it_would_build() {
    let dir = example("check-ok");
    let (out, _) = assert_code(&raindem([Path::new("check"), &dir.join("scenario.ron")]), 0);
    for needle in [
        "is valid",
        "bed: 128 facets in groups [0, 1]",
        "wall gauge: facet group 1 of the bed, ",
        "particles: ",
        "sensor        a",
        "rain: 9.00 mm",
        "0.576 m³ over the ground's plan area of 64.0 m²",
        "coupling: 6 intervals of 600 s",
    ] {
        assert!(out.contains(needle), "`{needle}` not in\n{out}");
    }
}

#[test]
fn a_ron_typo_exits_2_with_its_line_and_column() {
    let dir = example("check-typo");
    let file = dir.join("scenario.ron");
    edit(&file, "    duration_s: 3600.0,", "    duraton_s: 3600.0,");
    let line = line_of(&file, "duraton_s");
    let (_, err) = assert_code(&raindem([Path::new("check"), &file]), 2);
    assert!(
        err.contains(&format!("scenario.ron:{line}:")),
        "no line {line} in\n{err}"
    );
    assert!(err.contains("duraton_s"), "{err}");
    // `run` refuses it the same way, before doing anything.
    let (_, err) = assert_code(&raindem([Path::new("run"), &file]), 2);
    assert!(err.contains(&format!("scenario.ron:{line}:")), "{err}");
}

#[test]
fn a_missing_terrain_file_exits_2_naming_the_field_and_the_path() {
    let dir = example("check-missing");
    std::fs::remove_file(dir.join("bed.obj")).unwrap();
    let (_, err) = assert_code(&raindem([Path::new("check"), &dir.join("scenario.ron")]), 2);
    assert!(err.contains("terrain.bed"), "{err}");
    assert!(err.contains("bed.obj"), "{err}");
    assert!(err.contains("no such file"), "{err}");
}

#[test]
fn a_missing_scenario_file_exits_2() {
    let dir = scratch("check-no-scenario");
    let (_, err) = assert_code(&raindem([Path::new("check"), &dir.join("nope.ron")]), 2);
    assert!(err.contains("nope.ron"), "{err}");
}

#[test]
fn a_sensor_outside_the_body_exits_2() {
    let dir = example("check-sensor");
    let file = dir.join("scenario.ron");
    // 5 m above the ground, no depth below the surface: it reads no particle.
    edit(
        &file,
        "(name: \"b\", position_m: (5.0, 5.0, 0.0), depth_below_surface_m: Some(0.8),",
        "(name: \"b\", position_m: (5.0, 5.0, 7.0), depth_below_surface_m: None,",
    );
    let (_, err) = assert_code(&raindem([Path::new("check"), &file]), 2);
    assert!(err.contains("sensors[1]"), "{err}");
    assert!(err.contains("outside the body"), "{err}");
}

#[test]
fn a_water_content_in_percent_exits_2_naming_the_field() {
    let dir = example("check-theta");
    let file = dir.join("scenario.ron");
    edit(&file, "Uniform(theta: 0.15)", "Uniform(theta: 15.0)");
    let (_, err) = assert_code(&raindem([Path::new("check"), &file]), 2);
    assert!(err.contains("initial_moisture.theta"), "{err}");
    assert!(err.contains("not %"), "{err}");
}

#[test]
fn a_duration_of_more_intervals_than_a_run_can_take_exits_2_before_any_work() {
    let dir = example("check-duration");
    let file = dir.join("scenario.ron");
    edit(&file, "    duration_s: 3600.0,", "    duration_s: 1e30,");
    for cmd in ["check", "run"] {
        let (_, err) = assert_code(&raindem([Path::new(cmd), &file]), 2);
        assert!(
            err.contains("`duration_s` = 1000000000000000000000000000000"),
            "{err}"
        );
        assert!(err.contains("at most 1000000"), "{err}");
        assert!(err.contains("shorten duration_s"), "{err}");
    }
}

/// The storm scenario the README points to (`data/storm/`) is valid as committed, with
/// its suction stress and positive pressure, and `check` says what it builds.
#[test]
fn check_passes_on_the_committed_storm_scenario() {
    let file = repo_root().join("data/storm/storm.ron");
    let (out, _) = assert_code(&raindem([Path::new("check"), &file]), 0);
    for needle in [
        "is valid",
        "sensor    upper",
        "coupling: 72 intervals of 3600 s",
        "water on the soil: suction stress (Bishop's effective stress, χ = Se); positive pore pressure with specific storage 1e-4 /m",
    ] {
        assert!(out.contains(needle), "`{needle}` not in\n{out}");
    }
}

#[test]
fn check_prints_the_cost_before_a_run() {
    let dir = example("check-cost");
    let (out, _) = assert_code(&raindem([Path::new("check"), &dir.join("scenario.ron")]), 0);
    for needle in [
        "cost: ",
        "(the fill's plan: at most ",
        " of memory",
        // 3/2 × 50 000 settle steps and 6 intervals × 3 000.
        "at most 93000 DEM steps (every step budget used): at most ",
    ] {
        assert!(out.contains(needle), "`{needle}` not in\n{out}");
    }
}

#[test]
fn a_scenario_of_too_many_particles_exits_2_before_any_work() {
    let dir = example("check-too-many");
    let file = dir.join("scenario.ron");
    edit(
        &file,
        "radius_min_m: 0.25, radius_max_m: 0.35",
        "radius_min_m: 0.003, radius_max_m: 0.004",
    );
    for cmd in ["check", "run"] {
        let (_, err) = assert_code(&raindem([Path::new(cmd), &file]), 2);
        assert!(
            err.contains("scenario.ron: `numerics.max_particles` = 1000000: the body of "),
            "{err}"
        );
        assert!(err.contains("--max-particles "), "{err}");
    }
    // Radii of half a millimetre: raising the limit meets the machine's memory.
    edit(
        &file,
        "radius_min_m: 0.003, radius_max_m: 0.004",
        "radius_min_m: 0.0005, radius_max_m: 0.0006",
    );
    let (_, err) = assert_code(
        &raindem([
            Path::new("check"),
            &file,
            Path::new("--max-particles"),
            Path::new("1000000000000"),
        ]),
        2,
    );
    assert!(
        err.contains("scenario.ron: `particles` = radius 0.0005 .. 0.0006 m: "),
        "{err}"
    );
    assert!(err.contains("of memory and this machine has "), "{err}");
    assert!(!err.contains("gap_m"), "{err}");
}

#[test]
fn unit_slips_are_warned_about_and_the_check_goes_on() {
    let dir = example("check-warnings");
    let file = dir.join("scenario.ron");
    // Rain of 18 mm/h typed as 18 m/s, and one interval as long as the run.
    edit(&file, "(0.0, 5.0e-6)", "(0.0, 18.0)");
    edit(
        &file,
        "coupling_interval_s: 600.0",
        "coupling_interval_s: 3600.0",
    );
    let (_, err) = assert_code(&raindem([Path::new("check"), &file]), 0);
    assert!(
        err.contains("warning: ") && err.contains("scenario.ron: `rainfall` = peak 1.8e1 m/s: that is 64800000 mm/h, above 100 mm/h (a cloudburst)"),
        "{err}"
    );
    assert!(
        err.contains(
            "`numerics.coupling_interval_s` = 3600 s: not shorter than duration_s = 3600 s"
        ),
        "{err}"
    );
    // `run` warns the same before it starts, and runs (one interval, the rain restored).
    edit(&file, "(0.0, 18.0)", "(0.0, 5.0e-6)");
    let (_, err) = assert_code(&raindem([Path::new("run"), &file]), 0);
    let warned = err.lines().position(|l| {
        l.contains("warning: ") && l.contains("`numerics.coupling_interval_s` = 3600 s")
    });
    let started = err.lines().position(|l| l.starts_with("raindem run: "));
    assert!(
        matches!((warned, started), (Some(w), Some(s)) if w < s),
        "{err}"
    );
    assert!(!err.contains("`rainfall`"), "{err}");
}

/// `check --strength` shears the scenario's own particles at μ of its friction law at
/// the initial water content and prints the c′ and φ′ they give; bad options exit 2
/// before any work.
#[test]
fn check_strength_prints_the_cohesion_and_friction_angle_of_the_micro_parameters() {
    let dir = example("check-strength");
    let file = dir.join("scenario.ron");
    let (out, _) = assert_code(
        &raindem([
            Path::new("check"),
            &file,
            Path::new("--strength"),
            Path::new("--strength-particles"),
            Path::new("60"),
        ]),
        0,
    );
    // Eq. 10 at w = 15 %: μ = −0.0004·15² + 0.018·15 + 0.4056.
    let mu = -0.0004 * 15.0f64.powi(2) + 0.018 * 15.0 + 0.4056;
    assert!(
        out.contains(&format!("μ = {mu:.4} at θ₀ = 0.15, no bonds, no suction")),
        "{out}"
    );
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("c′ = "))
        .unwrap_or_else(|| panic!("no c′ line in\n{out}"));
    let number_after = |key: &str| -> f64 {
        let rest = &line[line.find(key).unwrap() + key.len()..];
        rest.split([' ', '°']).next().unwrap().parse().unwrap()
    };
    let (c_kpa, phi) = (number_after("c′ = "), number_after("φ′ = "));
    assert!(c_kpa.is_finite(), "{line}");
    // A dense packing's peak friction angle exceeds its particles' (atan μ = 30.4°).
    assert!(phi > mu.atan().to_degrees() && phi < 70.0, "{line}");
    for (flag, value, expect) in [
        ("--strength-particles", "10", "--strength-particles 10: "),
        (
            "--strength-stresses-kpa",
            "10",
            "--strength-stresses-kpa [10.0]: give two or more distinct normal stresses",
        ),
    ] {
        let (out, err) = assert_code(
            &raindem([
                Path::new("check"),
                &file,
                Path::new("--strength"),
                Path::new(flag),
                Path::new(value),
            ]),
            2,
        );
        assert!(err.contains(expect), "{err}");
        assert!(out.is_empty(), "{out}");
    }
}
