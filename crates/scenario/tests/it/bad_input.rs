//! Bad scenario files get errors that name the file, the line and column or the
//! field, and what to do.

use crate::fixture;
use scenario::{load, parse_str, ScenarioError};

#[test]
fn a_typo_in_a_field_name_fails_with_line_and_column() {
    let path = fixture("bad_field.ron");
    let e = load(&path).unwrap_err();
    match &e {
        ScenarioError::Syntax {
            line,
            column,
            message,
            ..
        } => {
            assert_eq!(*line, 8);
            assert_eq!(*column, 5, "{e}");
            assert!(message.contains("soli_typo"), "{message}");
        }
        other => panic!("not a syntax error: {other}"),
    }
    assert!(
        e.to_string()
            .starts_with(&format!("{}:8:5: ", path.display())),
        "{e}"
    );
}

fn tiny_with(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(fixture("tiny/tiny.ron")).unwrap();
    assert!(text.contains(from), "fixture lacks `{from}`");
    text.replacen(from, to, 1)
}

#[test]
fn invalid_values_name_their_field() {
    let dir = fixture("tiny");
    let cases = [
        (
            "radius_min_m: 0.25",
            "radius_min_m: -0.25",
            "`particles.radius_min_m` = -0.25: must be a finite number > 0",
        ),
        (
            "Uniform(theta: 0.15)",
            "Uniform(theta: 15.0)",
            "`initial_moisture.theta` = 15: must lie in [θr, θs] = [0.008, 0.4]",
        ),
        (
            "bed: \"bed.asc\"",
            "bed: \"nope.asc\"",
            "`terrain.bed` = nope.asc: no such file",
        ),
        (
            "coupling_interval_s: 600.0",
            "coupling_interval_s: 0.0",
            "`numerics.coupling_interval_s` = 0: must be a finite number > 0",
        ),
        (
            "radius_m: 0.8, initial_theta: 0.15),\n        (name: \"b\"",
            "radius_m: 0.8, initial_theta: 0.5),\n        (name: \"b\"",
            "`sensors[0].initial_theta` = 0.5",
        ),
        (
            "mechanics: (rolling_resistance: 0.05)",
            "mechanics: (rolling_resistance: 0.05, bond: Some((tensile_strength_pa: -1.0, shear_strength_pa: 1e3, to_bed: true)))",
            "`mechanics.bond.tensile_strength_pa` = -1: must be a finite stress >= 0 (Pa)",
        ),
        (
            "mechanics: (rolling_resistance: 0.05)",
            "mechanics: (rolling_resistance: 0.05, bond: Some((tensile_strength_pa: 0.0, shear_strength_pa: 0.0, to_bed: false)))",
            "`mechanics.bond` = 0: has both strengths 0",
        ),
        (
            "mechanics: (rolling_resistance: 0.05)",
            "mechanics: (rolling_resistance: 0.05, bond: Some((tensile_strength_pa: 1e5, shear_strength_pa: 1e5, to_bed: true, quick_strength_pa: Some(0.0))))",
            "`mechanics.bond.quick_strength_pa` = 0: must be a finite stress > 0 (Pa)",
        ),
        (
            "mechanics: (rolling_resistance: 0.05)",
            "mechanics: (rolling_resistance: 0.05, cohesion: Some(Contact(contact_pa: -5e3, to_bed: true)))",
            "`mechanics.cohesion.contact_pa` = -5000: must be a finite stress > 0 (Pa)",
        ),
        (
            "coupling_interval_s: 600.0",
            "coupling_interval_s: 600.0, max_particles: 0",
            "`numerics.max_particles` = 0: a limit must be > 0",
        ),
        (
            "coupling_interval_s: 600.0",
            "coupling_interval_s: 600.0, max_total_steps: 0",
            "`numerics.max_total_steps` = 0: a limit must be > 0",
        ),
        (
            "coupling_interval_s: 600.0",
            "coupling_interval_s: 600.0, equilibrium_hold_steps: 0",
            "`numerics.equilibrium_hold_steps` = 0: must be > 0",
        ),
        (
            "(name: \"b\"",
            "(name: \"a\"",
            "`sensors[1].name` = a: is sensors[0]'s name too; give each sensor its own",
        ),
        (
            "duration_s: 3600.0",
            "duration_s: 1e30",
            "`duration_s` = 1000000000000000000000000000000: asks for 1.667e27 coupling intervals of numerics.coupling_interval_s = 600 s; at most 1000000: shorten duration_s or lengthen the interval",
        ),
        (
            "duration_s: 3600.0",
            "duration_s: 600000001.0",
            "asks for 1.000e6 coupling intervals",
        ),
        (
            "physics: (seepage_force: true)",
            "physics: (seepage_force: true, suction_stress: true, seepage_form: TotalHead)",
            "`physics.suction_stress` = true: suction stress is the pore-water force inside and a traction on the free surface of one field: it needs `seepage_force: true` and `seepage_form: PorePressure`",
        ),
        (
            "physics: (seepage_force: true)",
            "physics: (seepage_force: true, specific_storage_per_m: Some(0.0))",
            "tiny.ron: physics.specific_storage_per_m: ",
        ),
        (
            "physics: (seepage_force: true)",
            "physics: (seepage_force: false, suction_stress: true)",
            "`physics.suction_stress` = true: suction stress is the pore-water force",
        ),
    ];
    for (from, to, expect) in cases {
        let e = parse_str(&tiny_with(from, to), "tiny.ron", &dir).unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with("tiny.ron: "), "{msg}");
        assert!(msg.contains(expect), "expected `{expect}` in: {msg}");
    }
}

#[test]
fn positive_pore_pressure_on_the_explicit_scheme_is_refused_with_what_to_set() {
    let text = tiny_with(
        "physics: (seepage_force: true)",
        "physics: (seepage_force: true, specific_storage_per_m: Some(1e-4))",
    )
    .replacen(
        "coupling_interval_s: 600.0",
        "coupling_interval_s: 600.0, hydro_scheme: Explicit",
        1,
    );
    let e = parse_str(&text, "tiny.ron", &fixture("tiny")).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("`physics.specific_storage_per_m` = 0.0001: positive pore pressure needs `flux_law: Richards` and `hydro_scheme: Implicit`"),
        "{msg}"
    );
}

#[test]
fn the_printed_table1_triple_is_refused_with_both_readings_suggested() {
    let text = tiny_with(
        "soil: Table1(A),",
        "soil: Custom((theta_r: 0.008, theta_s: 0.4, alpha_per_m: 1.76, n: 0.22, m: Some(4.53), ks_m_per_s: 2.46e-6)),",
    );
    let e = parse_str(&text, "tiny.ron", &fixture("tiny")).unwrap_err();
    let msg = e.to_string();
    assert!(msg.starts_with("tiny.ron: soil: "), "{msg}");
    assert!(msg.contains("reading"), "{msg}");
}

#[test]
fn the_quick_scene_takes_its_own_bond_strength_and_keeps_the_full_one_otherwise() {
    let dir = fixture("tiny");
    let with = |quick: &str| {
        let text = tiny_with(
            "mechanics: (rolling_resistance: 0.05)",
            &format!(
                "mechanics: (rolling_resistance: 0.05, bond: Some((tensile_strength_pa: 4e5, shear_strength_pa: 2e5, to_bed: true{quick})))"
            ),
        );
        let mut s = parse_str(&text, "tiny.ron", &dir).unwrap().scenario;
        s.make_quick();
        s.mechanics.bond.unwrap()
    };
    let b = with(", quick_strength_pa: Some(3e5)");
    assert_eq!((b.tensile_strength_pa, b.shear_strength_pa), (3e5, 3e5));
    let b = with("");
    assert_eq!((b.tensile_strength_pa, b.shear_strength_pa), (4e5, 2e5));
}

#[test]
fn the_quick_scene_takes_its_own_contact_cohesion_and_keeps_the_full_one_otherwise() {
    let dir = fixture("tiny");
    let with = |quick: &str| {
        let text = tiny_with(
            "mechanics: (rolling_resistance: 0.05)",
            &format!(
                "mechanics: (rolling_resistance: 0.05, cohesion: Some(Contact(contact_pa: 4e4, to_bed: true{quick})))"
            ),
        );
        parse_str(&text, "tiny.ron", &dir).map(|l| {
            let mut s = l.scenario;
            s.make_quick();
            match s.mechanics.cohesion {
                Some(scenario::schema::Cohesion::Contact { contact_pa, .. }) => contact_pa,
                other => panic!("{other:?}"),
            }
        })
    };
    assert_eq!(with(", quick_contact_pa: Some(2e4)").unwrap(), 2e4);
    assert_eq!(with("").unwrap(), 4e4);
    let e = with(", quick_contact_pa: Some(-1.0)")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`mechanics.cohesion.quick_contact_pa` = -1"),
        "{e}"
    );
}

#[test]
fn a_byte_order_mark_before_the_scenario_is_skipped() {
    let dir = fixture("tiny");
    let text = std::fs::read_to_string(dir.join("tiny.ron")).unwrap();
    let plain = parse_str(&text, "tiny.ron", &dir).unwrap().scenario;
    let bom = parse_str(&format!("\u{feff}{text}"), "tiny.ron", &dir)
        .unwrap()
        .scenario;
    assert_eq!(format!("{plain:?}"), format!("{bom:?}"));
}

/// A terrain path that is a folder or a loop of symbolic links says which, not "no such
/// file".
#[cfg(unix)]
#[test]
fn a_terrain_path_that_is_a_folder_or_a_link_loop_says_so() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("scenario-terrain-paths");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("beds")).unwrap();
    std::os::unix::fs::symlink("loop-b", dir.join("loop-a")).unwrap();
    std::os::unix::fs::symlink("loop-a", dir.join("loop-b")).unwrap();
    for (to, expect) in [
        (
            "bed: \"beds\"",
            "`terrain.bed` = beds: is a directory, not a terrain file",
        ),
        (
            "bed: \"loop-a\"",
            "`terrain.bed` = loop-a: is a symbolic link that cannot be resolved",
        ),
    ] {
        let e = parse_str(&tiny_with("bed: \"bed.asc\"", to), "tiny.ron", &dir)
            .unwrap_err()
            .to_string();
        assert!(e.contains(expect), "expected `{expect}` in: {e}");
        assert!(!e.contains("no such file"), "{e}");
    }
}
