//! Mesh walls: a sphere rolling across facet edges and vertices feels one contact,
//! with the normal force of one contact; facet groups report their own force.

use crate::common::*;
use dem_core::{DVec3, TriMeshWall};

/// Rolls a sphere at rest-overlap across the floor through shared edges and vertices;
/// at every step exactly one contact carries the weight, and rolling keeps its speed.
fn roll_across(wall: TriMeshWall, direction: DVec3) {
    let g = 9.81;
    let r = 0.1;
    let mut w = dynamic_world(0.0);
    w.set_gravity(DVec3::new(0.0, 0.0, -g)).unwrap();
    w.add_wall(wall).unwrap();
    let start = -0.8 * direction;
    let i = w
        .add_particle(sphere(start + DVec3::Z * r, r, 0.5))
        .unwrap();
    let m = w.particles().masses()[i];
    w.set_position(i, start + DVec3::Z * (r - m * g / K))
        .unwrap();
    let v0 = 1.0;
    w.set_velocity(i, direction * v0).unwrap();
    // Rolling without slip: ω = v × ẑ... for motion along d, ω = (ẑ × d)·v/r.
    w.set_angular_velocity(i, DVec3::Z.cross(direction) * (v0 / r))
        .unwrap();
    w.set_time_step(5e-5).unwrap();
    let mut max_count = 0;
    let mut min_count = usize::MAX;
    while w.time_s() < 1.5 {
        w.step().unwrap();
        let n = w.wall_contact_count();
        max_count = max_count.max(n);
        min_count = min_count.min(n);
        let fz = -w.walls()[0].force().z;
        assert!(
            (fz - m * g).abs() < 1e-3 * m * g,
            "t={}: floor force {fz} vs mg {}",
            w.time_s(),
            m * g
        );
    }
    assert_eq!((min_count, max_count), (1, 1));
    let v = w.particles().velocities()[i];
    assert!((v - direction * v0).length() < 1e-3, "rolled on at {v}");
}

#[test]
fn rolling_over_a_two_triangle_floor_feels_one_contact() {
    // Along the diagonal edge itself, and across it.
    roll_across(
        floor(1.0, material(0.5, 0.0)),
        DVec3::new(1.0, 1.0, 0.0).normalize(),
    );
    roll_across(
        floor(1.0, material(0.5, 0.0)),
        DVec3::new(1.0, -1.0, 0.0).normalize(),
    );
}

#[test]
fn rolling_over_a_3200_facet_mesh_feels_one_contact() {
    // Through vertices (along a grid diagonal) and along grid lines (edges).
    roll_across(
        grid_floor(1.0, 40, material(0.5, 0.0)),
        DVec3::new(1.0, 1.0, 0.0).normalize(),
    );
    roll_across(grid_floor(1.0, 40, material(0.5, 0.0)), DVec3::X);
}

#[test]
fn facet_groups_report_their_own_force() {
    let g = 9.81;
    let mat = material(0.5, 0.3);
    // Two squares side by side: group 0 for x < 0, group 1 for x > 0.
    let v = vec![
        DVec3::new(-1.0, -1.0, 0.0),
        DVec3::new(0.0, -1.0, 0.0),
        DVec3::new(1.0, -1.0, 0.0),
        DVec3::new(-1.0, 1.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
    ];
    let t = vec![[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]];
    let wall = TriMeshWall::new("split", v, t, Some(vec![0, 0, 1, 1]), mat).unwrap();
    assert!((wall.group_area(1) - 2.0).abs() < 1e-12);
    let mut w = dynamic_world(0.3);
    w.set_gravity(DVec3::new(0.0, 0.0, -g)).unwrap();
    w.add_wall(wall).unwrap();
    let r = 0.1;
    let a = w
        .add_particle(sphere(DVec3::new(-0.5, 0.0, r), r, 0.5))
        .unwrap();
    let b = w
        .add_particle(sphere(DVec3::new(0.5, 0.0, r), 2.0 * r, 0.5))
        .unwrap();
    w.set_position(b, DVec3::new(0.5, 0.0, 2.0 * r)).unwrap();
    w.set_time_step(5e-5).unwrap();
    w.run(20_000).unwrap();
    let (ma, mb) = (w.particles().masses()[a], w.particles().masses()[b]);
    let wall = &w.walls()[0];
    assert!(
        (wall.group_force(0).z + ma * g).abs() < 1e-6 * ma * g,
        "{:?}",
        wall.group_force(0)
    );
    assert!(
        (wall.group_force(1).z + mb * g).abs() < 1e-6 * mb * g,
        "{:?}",
        wall.group_force(1)
    );
    assert!((wall.force().z + (ma + mb) * g).abs() < 1e-6 * (ma + mb) * g);
}
