//! The cost of a scenario before any work: the fill's count bounds what the fill places,
//! the step budget is the budgets' sum, a scenario beyond its limits is refused with the
//! number it would need, the plausibility warnings catch unit slips and spare the
//! committed scenarios, and a stop flag ends a run inside its interval.

use crate::fixture;
use scenario::cost::{self, BASE_BYTES, BYTES_PER_PARTICLE};
use scenario::load::{hyetograph, terrain_source};
use scenario::plausibility::warnings;
use scenario::{load, parse_str, run_stoppable, NoFrames, RunPhase};
use std::ops::ControlFlow;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

fn tiny_with(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(fixture("tiny/tiny.ron")).unwrap();
    assert!(text.contains(from), "fixture lacks `{from}`");
    text.replacen(from, to, 1)
}

#[test]
fn the_cost_bounds_the_fill_and_sums_the_step_budgets() {
    let l = load(&fixture("tiny/tiny.ron")).unwrap();
    let source = terrain_source(&l).unwrap();
    let c = cost::plan(&l, &*source).unwrap();
    // 3600 s in 600 s intervals; settle 40 000 (3/2 of it) and 8 000 per interval.
    assert_eq!(c.intervals, 6);
    assert_eq!(c.step_budget, 60_000 + 6 * 8_000);
    assert_eq!(
        c.memory_bytes,
        BASE_BYTES + c.particles() * BYTES_PER_PARTICLE
    );
    let built = scenario::world_build::build_on(&l, source).unwrap();
    let placed = built.world.len() as u64;
    assert!(
        placed <= c.particles(),
        "{placed} placed of a plan of {}",
        c.particles()
    );
    assert_eq!(built.fill.placed as u64, c.particles());
    assert!((c.fill.body_volume_m3 - built.fill.body_volume_m3).abs() < 1e-12);
    assert_eq!(c.fs_step_budget, 0, "no factor of safety asked for");
    // The factor of safety at every recorded state (the start and six intervals): each
    // search tries at most f_min, the narrow bracket's two ends and the 8 halvings that
    // bring [1, 4] down to 0.02 (3/2⁸ = 0.0117), 20 000 steps a trial.
    let every = tiny_with(
        "    outputs:",
        "    stability: (factor_of_safety: EveryInterval),\n    outputs:",
    );
    let l = parse_str(&every, "tiny.ron", &fixture("tiny")).unwrap();
    let c = cost::plan(&l, &*terrain_source(&l).unwrap()).unwrap();
    assert_eq!(c.fs_step_budget, 7 * 11 * 20_000);
    assert_eq!(c.step_budget, 60_000 + 6 * 8_000 + 7 * 11 * 20_000);
    let ends = every.replace("EveryInterval", "StartAndEnd");
    let l = parse_str(&ends, "tiny.ron", &fixture("tiny")).unwrap();
    let c = cost::plan(&l, &*terrain_source(&l).unwrap()).unwrap();
    assert_eq!(c.fs_step_budget, 2 * 11 * 20_000);
}

#[test]
fn a_scenario_beyond_its_limits_is_refused_naming_what_it_would_need() {
    let dir = fixture("tiny");
    let tiny = "radius_min_m: 0.25, radius_max_m: 0.35";
    // Radii of 3–4 mm in the basin: about 10⁸ particles.
    let small = tiny_with(tiny, "radius_min_m: 0.003, radius_max_m: 0.004");
    let l = parse_str(&small, "tiny.ron", &dir).unwrap();
    let e = scenario::world_build::build(&l).unwrap_err().to_string();
    assert!(
        e.starts_with("tiny.ron: `numerics.max_particles` = 1000000: the body of "),
        "{e}"
    );
    assert!(
        e.contains("particles of radius 0.003 .. 0.004 m (about "),
        "{e}"
    );
    assert!(
        e.contains("raise numerics.max_particles (raindem: --max-particles "),
        "{e}"
    );
    // Raised past what memory holds: refused by memory, with both figures.
    let mut raised = l.clone();
    raised.scenario.numerics.max_particles = u64::MAX;
    let source = terrain_source(&raised).unwrap();
    let c = cost::plan(&raised, &*source).unwrap();
    let e = cost::enforce(&raised, &c, Some(1 << 30))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("need about ") && e.contains("this machine has 1.00 GiB available"),
        "{e}"
    );
    // A gap that is the fill's business is not blamed for radii below it.
    let tiny_radii = tiny_with(tiny, "radius_min_m: 0.0005, radius_max_m: 0.0006");
    let l = parse_str(&tiny_radii, "tiny.ron", &dir).unwrap();
    let e = scenario::world_build::build(&l).unwrap_err().to_string();
    assert!(!e.contains("gap_m"), "{e}");
    assert!(e.contains("`numerics.max_particles`"), "{e}");
    // Step budgets beyond the limit.
    let long = tiny_with("max_relax_steps: 8000", "max_relax_steps: 1000000000");
    let l = parse_str(&long, "tiny.ron", &dir).unwrap();
    let e = scenario::world_build::build(&l).unwrap_err().to_string();
    assert!(
        e.contains(
            "`numerics.max_total_steps` = 1000000000: the step budgets allow 6000060000 DEM steps"
        ),
        "{e}"
    );
}

#[test]
fn a_ground_beside_the_bed_is_named_as_such_not_as_a_thin_body() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("scenario-ground-beside-bed");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["bed.asc", "tiny.ron"] {
        std::fs::copy(fixture("tiny").join(name), dir.join(name)).unwrap();
    }
    let ground = std::fs::read_to_string(fixture("tiny/ground.asc")).unwrap();
    // The same grid shifted 1000 m east: no overlap in plan.
    let shifted: String = ground
        .lines()
        .map(|l| {
            if let Some(x) = l.strip_prefix("xllcenter") {
                let x: f64 = x.trim().parse().unwrap();
                format!("xllcenter {}\n", x + 1000.0)
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    assert_ne!(shifted, ground, "the fixture's grid has an xllcenter line");
    std::fs::write(dir.join("ground.asc"), shifted).unwrap();
    let l = load(&dir.join("tiny.ron")).unwrap();
    let e = scenario::world_build::build(&l).unwrap_err().to_string();
    assert!(
        e.contains(
            "the ground and the bed do not overlap in plan: give both in the same coordinates"
        ),
        "{e}"
    );
    assert!(!e.contains("too thin"), "{e}");
}

#[test]
fn warnings_catch_unit_slips() {
    let dir = fixture("tiny");
    let cases = [
        ("(0.0, 5.0e-6)", "(0.0, 18.0)", "rainfall", "was it mm/h?"),
        (
            "radius_max_m: 0.35, seed: 3",
            "radius_max_m: 0.35, seed: 3, fill_porosity: 0.01",
            "particles.fill_porosity",
            "outside 0.25 .. 0.70",
        ),
        (
            "coupling_interval_s: 600.0",
            "coupling_interval_s: 3600.0",
            "numerics.coupling_interval_s",
            "the water and the mechanics meet once",
        ),
        (
            "mechanics: (rolling_resistance: 0.05)",
            "mechanics: (rolling_resistance: 0.05, density_kg_per_m3: 1.6)",
            "mechanics.density_kg_per_m3",
            "was it g/cm³?",
        ),
        (
            "mechanics: (rolling_resistance: 0.05)",
            "mechanics: (rolling_resistance: 0.05, wall_friction: 30.0)",
            "mechanics.wall_friction",
            "was it an angle in degrees?",
        ),
        (
            "mechanics: (rolling_resistance: 0.05)",
            "mechanics: (rolling_resistance: 0.05, cohesion: Some(Contact(contact_pa: 20.0, to_bed: true)))",
            "mechanics.cohesion.contact_pa",
            "was it kPa?",
        ),
        (
            "mechanics: (rolling_resistance: 0.05)",
            "mechanics: (rolling_resistance: 0.05, cohesion: Some(Soil(c_prime_kpa: 5000.0, to_bed: true)))",
            "mechanics.cohesion.c_prime_kpa",
            "was it Pa?",
        ),
        (
            "soil: Table1(A)",
            "soil: Custom((theta_r: 0.05, theta_s: 0.45, alpha_per_m: 1.76, n: 1.0001, ks_m_per_s: 1e-5))",
            "initial_moisture.theta",
            "drier than this soil is at the model's largest suction",
        ),
    ];
    for (from, to, field, words) in cases {
        let l = parse_str(&tiny_with(from, to), "tiny.ron", &dir).unwrap();
        let w = warnings(&l, &hyetograph(&l).unwrap());
        assert!(
            w.iter()
                .any(|w| w.field == field && w.message.contains(words)),
            "no `{field}` warning with `{words}` for `{to}`: {w:?}"
        );
    }
}

#[test]
fn the_committed_scenarios_give_no_warning() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for f in [
        "data/nanping/april27.ron",
        "data/nanping/may12.ron",
        "data/storm/storm.ron",
        "crates/raindem/src/init/scenario.ron",
        "crates/scenario/tests/it/fixtures/tiny/tiny.ron",
    ] {
        let l = load(&root.join(f)).unwrap();
        let w = warnings(&l, &hyetograph(&l).unwrap());
        assert!(w.is_empty(), "{f}: {w:?}");
    }
}

/// The flag is set while the body settles; the settle ends as usual and the first
/// interval's water stops at once, so the record holds the settled state only. Without
/// the flag being read inside the interval, the run would do all six intervals (the
/// progress callback never asks to stop).
#[test]
fn a_stop_flag_ends_the_run_inside_its_first_interval() {
    let l = load(&fixture("tiny/tiny.ron")).unwrap();
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    let rec = run_stoppable(
        &l,
        &mut None,
        &mut NoFrames,
        &mut |p| {
            if p.phase != RunPhase::Interval {
                f.store(true, Ordering::Relaxed);
            }
            ControlFlow::Continue(())
        },
        Some(flag),
    )
    .unwrap();
    assert!(rec.settle.reached, "{:?}", rec.settle);
    assert!(rec.stopped_early);
    assert_eq!(rec.times_s, vec![0.0]);
    assert!(rec.relaxations.is_empty());
    assert_eq!(rec.failure, None);
}
