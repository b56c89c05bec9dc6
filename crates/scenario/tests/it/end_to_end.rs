//! The tiny basin end to end: the record's shape, the water balance closing to
//! round-off, and every number finite.

use crate::fixture;
use scenario::{load, run, NoFrames, RunPhase};

#[test]
fn tiny_basin_runs_end_to_end_and_closes_its_water_balance() {
    let l = load(&fixture("tiny/tiny.ron")).unwrap();
    let mut steps = 0;
    let rec = run(&l, &mut NoFrames, &mut |_| {
        steps += 1;
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    assert!(!rec.stopped_early);
    assert_eq!(rec.failure, None);
    assert!(steps > 0, "progress was never reported");
    assert!(rec.particles > 100, "{} particles", rec.particles);
    assert!(
        rec.settle.reached,
        "the tiny basin did not settle: {:?}",
        rec.settle
    );
    assert!(rec.equilibrium_reached, "{:?}", rec.relaxations);
    // 3600 s in 600 s intervals: 6 intervals and the initial state.
    assert_eq!(rec.times_s.len(), 7);
    assert_eq!(rec.relaxations.len(), 6);
    assert_eq!(rec.sensors.len(), 2);
    assert!(rec
        .sensors
        .iter()
        .all(|s| s.theta.len() == 7 && s.particles > 0));
    // 5e-6 m/s for 1800 s.
    let depth = *rec.rain_depth_m.last().unwrap();
    assert!((depth - 9e-3).abs() < 1e-15, "{depth}");
    let mb = rec.mass_balance;
    assert!(mb.rain_in_m3 > 0.0);
    // The rain on the body cannot exceed the depth times the basin's 64 m² plan.
    assert!(mb.rain_in_m3 <= 64.0 * 9e-3 * (1.0 + 1e-12), "{mb:?}");
    assert!(mb.closure_relative <= 1e-9, "{mb:?}");
    // Water was added, so the body's mean θ rose.
    assert!(rec.mean_theta.last().unwrap() > &rec.mean_theta[0]);
    // The basin holds its body: moved mass judged at every record time, none failed.
    let m = &rec.movement;
    assert_eq!(m.points.len(), 7);
    assert_eq!(m.points[0].max_displacement_m, 0.0);
    assert!(m.failure.is_none(), "{m:?}");
    let diameter = 2.0 * 0.5 * (0.25 + 0.35);
    assert!(
        (m.displacement_threshold_m - diameter).abs() < 0.03,
        "{m:?}"
    );
    assert!(
        m.body_volume_m3 > 0.0 && m.body_volume_m3 <= 64.0 * 1.3,
        "{m:?}"
    );
    let json = serde_json::to_value(&rec).unwrap();
    assert_all_finite(&json, "record");
}

fn assert_all_finite(v: &serde_json::Value, path: &str) {
    match v {
        serde_json::Value::Number(n) => {
            assert!(n.as_f64().is_some_and(f64::is_finite), "{path} = {n}")
        }
        serde_json::Value::Null => panic!("{path} is null (a NaN or infinity became null)"),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(k, x)| assert_all_finite(x, &format!("{path}[{k}]"))),
        serde_json::Value::Object(o) => o
            .iter()
            .filter(|(k, _)| k.as_str() != "wall" && k.as_str() != "failure")
            .for_each(|(k, x)| assert_all_finite(x, &format!("{path}.{k}"))),
        _ => {}
    }
}

#[test]
fn a_run_stopped_by_its_caller_keeps_what_it_did_and_says_so() {
    let l = load(&fixture("tiny/tiny.ron")).unwrap();
    let mut intervals = 0;
    let rec = run(&l, &mut NoFrames, &mut |p| {
        // The report at t = 0 (the rain starts) is no interval.
        if p.phase == RunPhase::Interval && p.time_s > 0.0 {
            intervals += 1;
        }
        if intervals == 2 {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    })
    .unwrap();
    assert!(rec.stopped_early);
    assert_eq!(rec.times_s.len(), 3, "{:?}", rec.times_s);
    assert!(rec.mass_balance.closure_relative <= 1e-9);
}

#[test]
fn a_settle_stopped_by_its_caller_is_not_kept_for_a_later_run() {
    let l = load(&fixture("tiny/tiny.ron")).unwrap();
    let mut cache = None;
    let rec = scenario::run_cached(&l, &mut cache, &mut NoFrames, &mut |p| {
        if p.phase.is_settling() {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    })
    .unwrap();
    assert!(rec.stopped_early);
    assert!(!rec.settle.reached, "{:?}", rec.settle);
    assert!(cache.is_none(), "a settle cut short was kept");
}

#[test]
fn a_run_from_a_cached_settle_gives_the_same_numbers_as_a_fresh_one() {
    // Zones, so that the initial θ depends on where each particle was before settling.
    let text = std::fs::read_to_string(fixture("tiny/tiny.ron")).unwrap();
    assert!(text.contains("Uniform(theta: 0.15)"));
    let text = text.replacen("Uniform(theta: 0.15)", "Zones", 1).replacen(
        "radius_m: 0.8, initial_theta: 0.15),\n    ]",
        "radius_m: 0.8, initial_theta: 0.25),\n    ]",
        1,
    );
    assert!(text.contains("initial_theta: 0.25"));
    let mut l = scenario::parse_str(&text, "tiny.ron", &fixture("tiny")).unwrap();
    // And the factor of safety, whose start is kept with the settle.
    l.scenario.stability.factor_of_safety = scenario::schema::FsSchedule::StartAndEnd;
    let go = |cache: &mut Option<scenario::SettleCache>| {
        scenario::run_cached(&l, cache, &mut NoFrames, &mut |_| {
            std::ops::ControlFlow::Continue(())
        })
        .unwrap()
    };
    let mut cache = None;
    let fresh = go(&mut cache);
    assert!(cache.is_some(), "the first run leaves its settled state");
    let reused = go(&mut cache);
    same_numbers(&fresh, &reused);

    // On disk: written, read back into a rebuilt world, run — the same numbers again.
    use scenario::settle_cache::{cache_file, load, save, CacheLoad};
    let dir = std::env::temp_dir().join(format!("raindem-settle-{}", std::process::id()));
    let path = cache_file(&dir, &l);
    save(cache.as_ref().unwrap(), &l, &path).unwrap();
    let mut from_disk = match load(&path, &l).unwrap() {
        CacheLoad::Hit(c) => Some(*c),
        CacheLoad::Miss(why) => panic!("{why}"),
    };
    same_numbers(&fresh, &go(&mut from_disk));
    // Other settling inputs: another file name, and this file refused by its key.
    let mut other = l.clone();
    other.scenario.particles.seed += 1;
    assert_ne!(cache_file(&dir, &other), path);
    match load(&path, &other).unwrap() {
        CacheLoad::Miss(why) => assert!(why.contains("other settling inputs"), "{why}"),
        CacheLoad::Hit(_) => panic!("a state read for other inputs"),
    }
    // A damaged file is a miss that says why, never an error or a wrong state.
    let bytes = std::fs::read(&path).unwrap();
    for (cut, says) in [(bytes.len() - 3, "past the end"), (5, "not a raindem")] {
        std::fs::write(&path, &bytes[..cut]).unwrap();
        match load(&path, &l).unwrap() {
            CacheLoad::Miss(why) => assert!(why.contains(says), "{why}"),
            CacheLoad::Hit(_) => panic!("a damaged file read"),
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    match load(&path, &l).unwrap() {
        CacheLoad::Miss(why) => assert!(why.contains("no settled state"), "{why}"),
        CacheLoad::Hit(_) => panic!("a missing file read"),
    }
}

/// A run that reused the settled state gives the numbers of the run that settled.
fn same_numbers(fresh: &scenario::RunRecord, reused: &scenario::RunRecord) {
    assert!(reused
        .assumptions
        .iter()
        .any(|a| a.contains("settled state was reused")));
    assert_eq!(fresh.settle, reused.settle);
    assert_eq!(fresh.sensors, reused.sensors);
    assert_eq!(fresh.wall, reused.wall);
    assert_eq!(fresh.mean_theta, reused.mean_theta);
    assert_eq!(fresh.relaxations, reused.relaxations);
    assert_eq!(fresh.mass_balance, reused.mass_balance);
    assert_eq!(fresh.movement, reused.movement);
    let (mut a, mut b) = (
        fresh.stability.clone().unwrap(),
        reused.stability.clone().unwrap(),
    );
    assert_eq!(a.points.len(), 2, "start and end");
    // The start point is the same record; the end search ran twice (its wall time
    // differs, nothing else may).
    assert_eq!(a.points[0], b.points[0]);
    a.points[1].wall_s = 0.0;
    b.points[1].wall_s = 0.0;
    assert_eq!(a.points, b.points);
}

/// The tiny basin with `physics.suction_stress` and a specific storage: it settles
/// again with the suction of its initial water on its free surface, runs its rain,
/// closes its water balance and says so in its record.
#[test]
fn the_tiny_basin_runs_with_suction_stress_and_positive_pressure() {
    let text = std::fs::read_to_string(fixture("tiny/tiny.ron"))
        .unwrap()
        .replacen(
        "physics: (seepage_force: true)",
        "physics: (seepage_force: true, suction_stress: true, specific_storage_per_m: Some(1e-4))",
        1,
    );
    let l = scenario::parse_str(&text, "tiny.ron", &fixture("tiny")).unwrap();
    let mut phases = Vec::new();
    let rec = run(&l, &mut NoFrames, &mut |p| {
        if phases.last() != Some(&p.phase) {
            phases.push(p.phase);
        }
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    assert!(
        phases.contains(&RunPhase::SettlingWithSuction),
        "{phases:?}"
    );
    assert!(rec.settle.reached, "{:?}", rec.settle);
    assert_eq!(rec.failure, None);
    assert_eq!(rec.times_s.len(), 7);
    assert!(
        rec.assumptions.iter().any(|a| a.contains("suction stress")),
        "{:?}",
        rec.assumptions
    );
    assert!(rec.mass_balance.closure_relative <= 1e-9);
    assert_all_finite(&serde_json::to_value(&rec).unwrap(), "record");
}
