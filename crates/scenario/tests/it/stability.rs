//! The stability block of a scenario end to end: the factor of safety at the start and
//! the end of the tiny basin, and bad stability settings named by their field.

use crate::fixture;
use scenario::{load, parse_str, run, NoFrames};

fn tiny_with(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(fixture("tiny/tiny.ron")).unwrap();
    assert!(text.contains(from), "fixture lacks `{from}`");
    text.replacen(from, to, 1)
}

const STABILITY: &str = "stability: (factor_of_safety: StartAndEnd, \
    strength_reduction: (f_min: 1.0, f_max: 2.0, tolerance: 0.1, max_steps_per_trial: 3000)),\n    \
    outputs:";

#[test]
fn the_tiny_basin_records_fs_at_the_start_and_the_end() {
    let text = tiny_with("outputs:", STABILITY);
    let l = parse_str(&text, "tiny.ron", &fixture("tiny")).unwrap();
    let rec = run(&l, &mut NoFrames, &mut |_| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    let st = rec.stability.as_ref().expect("a stability record");
    assert_eq!(st.schedule, "start_and_end");
    assert_eq!(st.points.len(), 2);
    assert_eq!(st.points[0].time_s, 0.0);
    assert_eq!(st.points[1].time_s, *rec.times_s.last().unwrap());
    for p in &st.points {
        // Every recorded state of the tiny basin is in equilibrium (end_to_end.rs), so
        // each search ran: trials taken, and a FS or a flag that says why there is none.
        assert_ne!(p.bracket, "not_in_equilibrium", "{p:?}");
        assert!(!p.trials.is_empty());
        assert_eq!(p.factor_of_safety.is_some(), p.bracket == "held", "{p:?}");
        assert_eq!(p.note.is_none(), p.bracket == "held", "{p:?}");
        assert!(p.infinite_slope_min.is_some_and(f64::is_finite), "{p:?}");
    }
    assert_eq!(st.maps.len(), 2);
    assert!(st.maps[1].fs.iter().any(Option::is_some));
    // The searches' time is its own phase, part of the whole.
    let t = rec.timings;
    assert!(t.stability_s > 0.0 && t.stability_s < t.total_s, "{t:?}");
    // Without the block, no record.
    let plain = load(&fixture("tiny/tiny.ron")).unwrap();
    assert_eq!(plain.scenario.stability, Default::default());
}

#[test]
fn bad_stability_settings_name_their_field() {
    let cases = [
        (
            "stability: (strength_reduction: (f_min: 2.0, f_max: 1.5)),\n    outputs:",
            "`stability.strength_reduction.f_max` = 1.5: a finite factor above f_min",
        ),
        (
            "stability: (strength_reduction: (tolerance: 0.0)),\n    outputs:",
            "`stability.strength_reduction.tolerance` = 0: a finite tolerance on F > 0",
        ),
        (
            "stability: (infinite_slope: (cell_m: -1.0)),\n    outputs:",
            "`stability.infinite_slope.cell_m` = -1: must be a finite cell side > 0 m",
        ),
        (
            "stability: (infinite_slope: (phi_deg: Some(95.0))),\n    outputs:",
            "`stability.infinite_slope.phi_deg` = 95",
        ),
        (
            "stability: (failure: (displacement_m: Some(0.0))),\n    outputs:",
            "`stability.failure.displacement_m` = 0: must be a finite displacement > 0 m",
        ),
        (
            "stability: (failure: (moved_fraction: 1.5)),\n    outputs:",
            "`stability.failure.moved_fraction` = 1.5: must be a share of the body's volume in (0, 1]",
        ),
        (
            "stability: (failure: (moved_fraction: 0.0)),\n    outputs:",
            "`stability.failure.moved_fraction` = 0",
        ),
    ];
    for (to, expect) in cases {
        let e = parse_str(&tiny_with("outputs:", to), "tiny.ron", &fixture("tiny")).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(expect), "expected `{expect}` in: {msg}");
    }
    let e = parse_str(
        &tiny_with(
            "outputs:",
            "stability: (factor_of_safty: Never),\n    outputs:",
        ),
        "tiny.ron",
        &fixture("tiny"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("factor_of_safty"), "{e}");
}
