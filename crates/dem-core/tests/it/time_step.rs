//! The time step: a step above the critical estimate is refused when set, and a
//! forced one is caught as an instability while stepping, never run on silently.

use crate::common::*;
use dem_core::{DVec3, DemError, StepError};

fn pile() -> dem_core::World {
    let mut w = dynamic_world(0.0);
    w.set_gravity(DVec3::new(0.0, 0.0, -9.81)).unwrap();
    w.add_wall(floor(2.0, material(0.5, 0.0))).unwrap();
    for k in 0..4 {
        w.add_particle(sphere(
            DVec3::new(0.0, 0.0, 0.1 + 0.195 * k as f64),
            0.1,
            0.5,
        ))
        .unwrap();
    }
    w
}

#[test]
fn step_above_the_limit_is_refused_with_the_limit_named() {
    let mut w = pile();
    let limit = w.critical_time_step();
    let m = w.particles().masses()[0];
    // Rotation is the binding limit for a sphere: √(I/(k r²)) = √(0.4 m / k).
    assert!((limit - (0.4 * m / K).sqrt()).abs() < 1e-12 * limit);
    match w.set_time_step(1.5 * limit) {
        Err(DemError::TimeStepAboveLimit { dt_s, limit_s, .. }) => {
            assert_eq!(dt_s, 1.5 * limit);
            assert_eq!(limit_s, limit);
        }
        other => panic!("not refused: {other:?}"),
    }
    assert!(w.set_time_step(0.9 * limit).is_ok());
}

#[test]
fn a_forced_unstable_step_is_caught_as_runaway_or_non_finite() {
    let mut w = pile();
    let limit = w.critical_time_step();
    w.set_time_step_unchecked(5.0 * limit).unwrap();
    let mut caught = None;
    for _ in 0..100_000 {
        if let Err(e) = w.step() {
            caught = Some(e);
            break;
        }
    }
    match caught {
        Some(StepError::Runaway { dt_crit_s, .. }) => assert_eq!(dt_crit_s, limit),
        Some(StepError::NonFinite { .. }) => {}
        other => panic!("instability not caught: {other:?}"),
    }
}

#[test]
fn a_step_made_unstable_by_adding_light_particles_is_refused() {
    let mut w = pile();
    let dt = 0.9 * w.critical_time_step();
    w.set_time_step(dt).unwrap();
    w.add_particle(sphere(DVec3::new(1.0, 1.0, 0.1), 0.01, 0.5))
        .unwrap();
    assert!(matches!(
        w.step(),
        Err(StepError::TimeStepAboveLimit { .. })
    ));
}
