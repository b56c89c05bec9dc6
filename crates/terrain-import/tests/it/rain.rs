//! The rain surface by vertical rays, and the paper's contact-count heuristic.

use glam::DVec3;
use std::f64::consts::PI;
use terrain_import::rain_surface::{
    contact_count_surface, exposed_particles, rain_catchment, ContactCountParams, RainParams,
};
use terrain_import::sphere_fill::{fill_body, FillParams};

use crate::fill::plane;

/// Columns of `layers` touching spheres of radius `r` on a square grid of pitch 2r,
/// nx × ny columns, the bottom sphere of column (i, j) resting on z = x·slope.
/// Returns centres, radii, and the index of each sphere's layer (0 = bottom).
fn columns(
    nx: usize,
    ny: usize,
    layers: usize,
    r: f64,
    slope: f64,
) -> (Vec<DVec3>, Vec<f64>, Vec<usize>) {
    let mut c = Vec::new();
    let mut layer = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = (r + 2.0 * r * i as f64, r + 2.0 * r * j as f64);
            for k in 0..layers {
                c.push(DVec3::new(x, y, x * slope + r + 2.0 * r * k as f64));
                layer.push(k);
            }
        }
    }
    let radii = vec![r; c.len()];
    (c, radii, layer)
}

/// Bound on the error of one disc's catchment area with cells of side h: only the
/// cells crossing the circle can be misassigned, and they lie in a band of width
/// √2·h around it.
fn disc_error_bound(r: f64, h: f64) -> f64 {
    2.0 * PI * r * 2f64.sqrt() * h
}

#[test]
fn on_a_flat_box_packing_only_the_top_layer_gets_rain_each_its_disc() {
    let r = 0.3;
    let (c, radii, layer) = columns(6, 5, 3, r, 0.0);
    let bed = plane(3.6, 3.0, 0.0, 0.0);
    let rain = rain_catchment(&c, &radii, &bed, &RainParams::default()).unwrap();
    let top: Vec<usize> = (0..c.len()).filter(|&i| layer[i] == 2).collect();
    assert_eq!(rain.surface_particles(), top);
    let h = rain.cell_m;
    assert!((h - 0.1 * r).abs() < 1e-15);
    for &i in &top {
        assert!(
            (rain.area_m2[i] - PI * r * r).abs() <= disc_error_bound(r, h),
            "{}",
            rain.area_m2[i]
        );
    }
    // Everything adds up to the plan rectangle: particle areas + bare bed + missed.
    let total: f64 = rain.area_m2.iter().sum::<f64>() + rain.bare_area_m2() + rain.missed_area_m2;
    assert!((total - rain.plan_area_m2()).abs() < 1e-9 * rain.plan_area_m2());
    // The bed is under everything here; the rest of the rectangle is bare bed.
    assert_eq!(rain.missed_area_m2, 0.0);
    let covered = 30.0 * PI * r * r;
    assert!((rain.area_m2.iter().sum::<f64>() - covered).abs() <= 30.0 * disc_error_bound(r, h));
}

#[test]
fn the_contact_count_heuristic_also_finds_the_top_layer_of_a_flat_box() {
    let (c, radii, layer) = columns(6, 5, 3, 0.3, 0.0);
    let s = contact_count_surface(&c, &radii, &ContactCountParams::default()).unwrap();
    let picked: Vec<usize> = (0..c.len()).filter(|&i| s[i]).collect();
    let top: Vec<usize> = (0..c.len()).filter(|&i| layer[i] == 2).collect();
    assert_eq!(picked, top);
}

#[test]
fn on_a_tilted_packing_no_buried_particle_gets_rain() {
    // Columns on a 25° bed: neighbouring columns step up by 2r·tan 25°, but their discs
    // do not overlap in plan, so each column's top takes its whole disc and the spheres
    // under it (buried) take nothing.
    let r = 0.35;
    let slope = 25f64.to_radians().tan();
    let (c, radii, layer) = columns(8, 6, 4, r, slope);
    let bed = plane(16.0 * r, 12.0 * r, 0.0, slope);
    let rain = rain_catchment(
        &c,
        &radii,
        &bed,
        &RainParams {
            cell_fraction: 0.05,
            plan_bounds: None,
        },
    )
    .unwrap();
    for i in 0..c.len() {
        if layer[i] < 3 {
            assert_eq!(rain.area_m2[i], 0.0, "buried sphere {i} got rain");
        } else {
            assert!((rain.area_m2[i] - PI * r * r).abs() <= disc_error_bound(r, rain.cell_m));
        }
    }
}

#[test]
fn on_a_random_packing_areas_add_up_and_no_particle_catches_more_than_its_disc() {
    let bed = plane(4.0, 3.0, 0.0, 0.3);
    let ground = plane(4.0, 3.0, 1.4, 0.3);
    let (p, _) = fill_body(
        &bed,
        &ground,
        &FillParams {
            seed: 5,
            ..Default::default()
        },
    )
    .unwrap();
    let rain = rain_catchment(&p.centers, &p.radii, &bed, &RainParams::default()).unwrap();
    let total: f64 = rain.area_m2.iter().sum::<f64>() + rain.bare_area_m2() + rain.missed_area_m2;
    assert!((total - rain.plan_area_m2()).abs() < 1e-9 * rain.plan_area_m2());
    for (a, &r) in rain.area_m2.iter().zip(&p.radii) {
        assert!(*a <= PI * r * r + disc_error_bound(r, rain.cell_m));
    }
    // Same answer on 1 and 2 threads.
    let on = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| rain_catchment(&p.centers, &p.radii, &bed, &RainParams::default()).unwrap())
    };
    assert_eq!(on(1), on(2));
}

#[test]
fn rain_parameters_and_spheres_are_checked() {
    let bed = plane(1.0, 1.0, 0.0, 0.0);
    let e = rain_catchment(
        &[DVec3::new(0.5, 0.5, f64::NAN)],
        &[0.3],
        &bed,
        &RainParams::default(),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("invalid parameter sphere = 0: centre"),
        "{e}"
    );
    let e = rain_catchment(
        &[],
        &[],
        &bed,
        &RainParams {
            cell_fraction: 0.0,
            plan_bounds: None,
        },
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("invalid parameter cell_fraction = 0"),
        "{e}"
    );
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// For any spheres over a flat bed, particle, bare and missed areas add up to the
        /// plan rectangle, and no particle catches more than its disc.
        #[test]
        fn areas_add_up_for_random_spheres(
            spheres in prop::collection::vec((0.0f64..3.0, 0.0f64..2.0, 0.0f64..2.0, 0.1f64..0.5), 1..40),
        ) {
            let c: Vec<DVec3> = spheres.iter().map(|s| DVec3::new(s.0, s.1, s.2)).collect();
            let r: Vec<f64> = spheres.iter().map(|s| s.3).collect();
            let bed = plane(3.0, 2.0, 0.0, 0.0);
            let rain = rain_catchment(&c, &r, &bed, &RainParams { cell_fraction: 0.2, plan_bounds: None }).unwrap();
            let total: f64 = rain.area_m2.iter().sum::<f64>() + rain.bare_area_m2() + rain.missed_area_m2;
            prop_assert!((total - rain.plan_area_m2()).abs() <= 1e-9 * rain.plan_area_m2());
            for (a, &ri) in rain.area_m2.iter().zip(&r) {
                prop_assert!(*a <= PI * ri * ri + disc_error_bound(ri, rain.cell_m));
            }
        }
    }
}

#[test]
fn a_grain_the_rain_reaches_through_a_gap_is_rained_on_but_not_exposed() {
    // Three layers of columns with the top sphere of one inner column taken out: the
    // rays over that column reach the sphere below it, which gets a whole disc of rain
    // but lies a diameter below the top of its neighbours: inside the body.
    let r = 0.3;
    let (mut c, mut radii, mut layer) = columns(5, 5, 3, r, 0.0);
    // Column (2, 2) is the 13th; its top sphere is index 12·3 + 2.
    let gone = 12 * 3 + 2;
    c.remove(gone);
    radii.remove(gone);
    layer.remove(gone);
    let below = gone - 1;
    let bed = plane(3.0, 3.0, 0.0, 0.0);
    let rain = rain_catchment(&c, &radii, &bed, &RainParams::default()).unwrap();
    let rained = rain.surface_particles();
    assert!(rained.contains(&below), "{rained:?}");
    assert!(
        (rain.area_m2[below] - PI * r * r).abs() <= disc_error_bound(r, rain.cell_m),
        "{}",
        rain.area_m2[below]
    );
    let exposed = exposed_particles(&c, &radii, &rained, r, 2.0 * r).unwrap();
    let top: Vec<usize> = (0..c.len()).filter(|&i| layer[i] == 2).collect();
    assert_eq!(exposed, top, "the top layer and nothing else");
    // Bad arguments name themselves.
    let e = exposed_particles(&c, &radii, &[c.len()], r, 2.0 * r).unwrap_err();
    assert!(e.to_string().contains("rained"), "{e}");
    let e = exposed_particles(&c, &radii, &rained, r, 0.0).unwrap_err();
    assert!(e.to_string().contains("plan_radius_m"), "{e}");
}
