//! report.md and write_validation: assumptions first, the tables, the links.

use report::{write_validation, REPORT_MD, SUMMARY_JSON, WALL_PRESSURE_SVG, WATER_CONTENT_SVG};

use crate::fixtures::{april, may_runs, out_dir, paper};

#[test]
fn write_validation_writes_every_file_and_links_recordings() {
    let dir = out_dir("write_validation");
    std::fs::create_dir_all(dir.join("vtk")).unwrap();
    std::fs::write(dir.join("april.mcap"), b"").unwrap();
    std::fs::write(dir.join("vtk/april.pvd"), b"").unwrap();
    std::fs::write(dir.join("april27-proposed.json"), b"{}").unwrap();
    std::fs::write(dir.join("vtk/not-linked.json"), b"{}").unwrap();
    let mut a = april();
    a.assumptions
        .push("soil reading A (α = 1.76 1/m, n = 4.53)".into());
    let s = write_validation(&dir, &a, &may_runs(), &paper(), 42.0).unwrap();
    for f in [
        SUMMARY_JSON,
        REPORT_MD,
        WATER_CONTENT_SVG,
        WALL_PRESSURE_SVG,
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join(SUMMARY_JSON)).unwrap()).unwrap();
    assert_eq!(json["wall_seconds"], 42.0);
    assert_eq!(s.wall_seconds, 42.0);

    let md = std::fs::read_to_string(dir.join(REPORT_MD)).unwrap();
    let pos = |needle: &str| {
        md.find(needle)
            .unwrap_or_else(|| panic!("missing {needle}"))
    };
    // Assumptions come before any table.
    assert!(pos("The terrain is reconstructed") < pos("## Table 2"));
    assert!(pos("12 May 2022 rain is assumed") < pos("## Table 2"));
    assert!(pos("Sensor positions and depths are inferred") < pos("## Table 2"));
    // The run's own assumption, once, marked with its run; the shared fixture
    // assumption of the May runs each with their own.
    assert!(
        md.contains("- soil reading A (α = 1.76 1/m, n = 4.53) *(nanping 2022-04-27 / proposed)*")
    );
    assert!(pos("## Table 2") < pos("## Table 3"));
    assert!(md.contains("| No. 1 | 24.04 | 24.00 | 25.00 | +4.17 | 25.00 | +4.17 | 4.17 |"));
    assert!(md.contains("fraction of the start value"));
    // The wall's absolute values beside the fraction, each run by name.
    let abs = md
        .split("In the run's own unit: ")
        .nth(1)
        .expect("the absolute wall values are given");
    assert!(abs.starts_with("proposed "), "{abs}");
    assert!(abs.contains("; seepage_force "), "{abs}");
    // The models ranked by |error on the rise|, this run's and the paper's.
    let ranking = md
        .split("Ranking by the error on the rise (closest to the field's first): this run ")
        .nth(1)
        .expect("the ranking is given");
    let ranking = ranking.lines().next().unwrap();
    let mut ours: Vec<(String, f64)> = s
        .earth_pressure
        .models
        .iter()
        .filter_map(|m| Some((m.name.to_string(), m.rise_relative_error_pct?)))
        .collect();
    assert!(ours.len() >= 2, "{:?}", s.earth_pressure.models);
    ours.sort_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
    let (ours_text, paper_text) = ranking.split_once("; the paper ").expect(ranking);
    let expected: Vec<String> = ours
        .iter()
        .map(|(m, e)| format!("{m} ({e:+.1} %)"))
        .collect();
    assert_eq!(ours_text, expected.join(" < "), "{ranking}");
    assert!(paper_text.starts_with("proposed ("), "{ranking}");
    assert!(md.contains("## Water balance"));
    assert!(md.contains("## Timings per stage"));
    assert!(md.contains("](water_content.svg)"));
    assert!(md.contains("](wall_pressure.svg)"));
    assert!(md.contains("[april.mcap (MCAP, Foxglove)](april.mcap)"));
    assert!(md.contains("[vtk/april.pvd (VTK series, ParaView)](vtk/april.pvd)"));
    assert!(md.contains("[april27-proposed.json (run record, JSON)](april27-proposed.json)"));
    assert!(!md.contains("not-linked"));
    assert!(!md.contains("(summary.json)"));
    assert!(!md.contains("## Undefined values"));
}

#[test]
fn a_failed_equilibrium_is_said_at_the_top() {
    let dir = out_dir("not_converged");
    let mut a = april();
    a.equilibrium_reached = false;
    // One relaxation short of its target with 17 particles still moving (9 of its 40
    // loose grains), another reached with 5 moving and 41 loose: the table gives the
    // most of each.
    a.relaxations[1].reached = false;
    a.relaxations[1].moving_particles = 17;
    a.relaxations[1].loose_particles = 40;
    a.relaxations[1].loose_moving = 9;
    a.relaxations[2].moving_particles = 5;
    a.relaxations[2].loose_particles = 41;
    let mut may = may_runs();
    may[0].wall = None;
    may[2].failure = Some("kinetic energy grew for 100 steps".into());
    write_validation(&dir, &a, &may, &paper(), 1.0).unwrap();
    let md = std::fs::read_to_string(dir.join(REPORT_MD)).unwrap();
    let first_para = md.split("## What is").next().unwrap();
    assert!(first_para.contains("NOT reached"), "{first_para}");
    assert!(
        first_para.contains("**The run nanping 2022-05-12 / seepage_force failed** at t = 10800 s: kinetic energy grew for 100 steps."),
        "{first_para}"
    );
    assert!(md.contains("| nanping 2022-05-12 / seepage_force | 1234 | yes | 3 | 0 | 0 | 0 | 0 | 0 | reached (FAILED: see the notes) |"));
    assert!(md.contains("## Undefined values"));
    assert!(md.contains("no wall gauge"));
    assert!(md.contains(
        "| nanping 2022-04-27 / proposed | 1234 | yes | 3 | 1 | 17 | 41 | 9 | 0 | NOT reached |"
    ));
}
