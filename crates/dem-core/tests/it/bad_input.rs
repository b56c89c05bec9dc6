//! Bad input gets a clear error naming the bad value, never a panic.

use crate::common::*;
use dem_core::{ContactModel, DVec3, IntegrationParameters, TriMeshWall, World};

#[test]
fn non_positive_stiffness_is_refused_by_name() {
    for (kn, ks, field) in [
        (0.0, 1.0, "kn_n_per_m"),
        (1.0, -1.0, "ks_n_per_m"),
        (f64::NAN, 1.0, "kn_n_per_m"),
    ] {
        let e = World::new(
            ContactModel::linear(kn, ks),
            IntegrationParameters::default(),
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with(&format!("contact parameter `{field}`")),
            "{e}"
        );
    }
    let p = IntegrationParameters {
        local_damping: 1.0,
        ..IntegrationParameters::default()
    };
    let e = World::new(ContactModel::linear(1.0, 1.0), p).unwrap_err();
    assert_eq!(
        e.to_string(),
        "integration parameter `local_damping` = 1 is invalid: a local damping coefficient in [0, 1)"
    );
}

#[test]
fn bad_particles_and_walls_are_refused() {
    let mut w = dynamic_world(0.0);
    let e = w.add_particle(sphere(DVec3::ZERO, -0.1, 0.5)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "particle 0: radius -0.1 m is not a finite positive number; give a radius > 0"
    );
    let e = w.set_mass(3, 1.0).unwrap_err();
    assert!(e.to_string().contains("out of range"), "{e}");
    w.add_particle(sphere(DVec3::ZERO, 0.1, 0.5)).unwrap();
    let e = w.set_mass(0, 0.0).unwrap_err();
    assert!(e.to_string().contains("mass (kg) 0"), "{e}");
    let e = TriMeshWall::new(
        "bed",
        vec![DVec3::ZERO, DVec3::X, DVec3::new(0.0, f64::NAN, 0.0)],
        vec![[0, 1, 2]],
        None,
        material(0.5, 0.0),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "wall `bed`: vertex 2 has a non-finite coordinate [0.0, NaN, 0.0]; fix or remove it"
    );
    let e = TriMeshWall::new(
        "bed",
        vec![DVec3::ZERO, DVec3::X, DVec3::Y],
        vec![],
        None,
        material(0.5, 0.0),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "wall `bed`: the mesh has no triangles; give at least one"
    );
    let e = w.set_friction(0, f64::NAN).unwrap_err();
    assert!(
        e.to_string()
            .contains("particle 0: friction coefficient NaN"),
        "{e}"
    );
}
