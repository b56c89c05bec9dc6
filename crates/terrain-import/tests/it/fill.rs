//! Sphere filling between a bed and a ground surface.

use glam::DVec3;
use terrain_import::sphere_fill::{fill_body, plan_fill, FillParams, SpherePacking};
use terrain_import::TriMesh;

/// A rectangle [0, a] × [0, b] as two triangles on the plane z = z0 + x·tan(tilt).
pub fn plane(a: f64, b: f64, z0: f64, slope: f64) -> TriMesh {
    let z = |x: f64| z0 + x * slope;
    TriMesh {
        vertices: vec![
            DVec3::new(0.0, 0.0, z(0.0)),
            DVec3::new(a, 0.0, z(a)),
            DVec3::new(a, b, z(a)),
            DVec3::new(0.0, b, z(0.0)),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        groups: None,
    }
}

fn assert_no_overlap(p: &SpherePacking) {
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let d = (p.centers[i] - p.centers[j]).length();
            assert!(
                d >= p.radii[i] + p.radii[j],
                "spheres {i} and {j} overlap by {}",
                p.radii[i] + p.radii[j] - d
            );
        }
    }
}

#[test]
fn flat_box_fill_is_inside_non_overlapping_and_its_porosity_is_its_volume_ratio() {
    let bed = plane(4.0, 4.0, 0.0, 0.0);
    let ground = plane(4.0, 4.0, 2.0, 0.0);
    let (p, r) = fill_body(&bed, &ground, &FillParams::default()).unwrap();
    // Body volume of a 4 x 4 x 2 box, exact for the midpoint rule on flat faces.
    assert!(
        (r.body_volume_m3 - 32.0).abs() < 1e-9,
        "{}",
        r.body_volume_m3
    );
    assert_eq!(r.count, p.len());
    assert!(r.count > 0);
    assert_eq!(r.count + r.pruned + r.removed, r.placed);
    let solid: f64 = p
        .radii
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    assert!((r.porosity - (1.0 - solid / 32.0)).abs() < 1e-12);
    for (c, &rad) in p.centers.iter().zip(&p.radii) {
        assert!((0.25..=0.40).contains(&rad));
        assert!(c.z - rad >= 0.0 && c.z + rad <= 2.0, "{c:?} r {rad}");
        assert!(
            c.x - rad >= 0.0 && c.x + rad <= 4.0 && c.y - rad >= 0.0 && c.y + rad <= 4.0,
            "{c:?} r {rad}"
        );
    }
    assert_no_overlap(&p);
}

#[test]
fn tilted_slab_fill_keeps_every_sphere_clear_of_both_planes() {
    // Bed z = 0.5 x, ground 1.6 m above it vertically: the normal thickness is
    // 1.6 cos(atan 0.5) = 1.431 m.
    let slope = 0.5;
    let bed = plane(5.0, 4.0, 0.0, slope);
    let ground = plane(5.0, 4.0, 1.6, slope);
    let (p, r) = fill_body(
        &bed,
        &ground,
        &FillParams {
            seed: 3,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.count > 0);
    assert!((r.body_volume_m3 - 5.0 * 4.0 * 1.6).abs() < 1e-9);
    let n = DVec3::new(-slope, 0.0, 1.0).normalize();
    for (c, &rad) in p.centers.iter().zip(&p.radii) {
        let above_bed = c.dot(n);
        let below_ground = (DVec3::new(0.0, 0.0, 1.6) - *c).dot(n);
        assert!(
            above_bed >= rad && below_ground >= rad,
            "{c:?} r {rad}: {above_bed} {below_ground}"
        );
    }
    assert_no_overlap(&p);
}

#[test]
fn a_seed_fixes_the_fill_whatever_the_thread_count() {
    let bed = plane(3.0, 3.0, 0.0, 0.2);
    let ground = plane(3.0, 3.0, 1.5, 0.2);
    let params = FillParams {
        seed: 11,
        ..Default::default()
    };
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| fill_body(&bed, &ground, &params).unwrap())
    };
    let (a, ra) = run(1);
    let (b, rb) = run(2);
    assert_eq!(a, b);
    assert_eq!(ra, rb);
    let (c, _) = fill_body(
        &bed,
        &ground,
        &FillParams {
            seed: 12,
            ..Default::default()
        },
    )
    .unwrap();
    assert_ne!(a, c);
}

#[test]
fn bad_parameters_are_refused() {
    let bed = plane(1.0, 1.0, 0.0, 0.0);
    let ground = plane(1.0, 1.0, 1.0, 0.0);
    let e = fill_body(
        &bed,
        &ground,
        &FillParams {
            radius_max_m: 0.1,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid parameter radius_max_m = 0.1: must be finite and ≥ radius_min_m (metres)"
    );
    let thin = plane(1.0, 1.0, 0.01, 0.0);
    let e = fill_body(&bed, &thin, &FillParams::default()).unwrap_err();
    assert!(e.to_string().contains("too thin to hold one sphere"), "{e}");
}

#[test]
fn a_top_lift_fills_above_the_ground_and_reports_both_volumes() {
    let bed = plane(3.0, 3.0, 0.0, 0.0);
    let ground = plane(3.0, 3.0, 1.0, 0.0);
    let params = FillParams {
        top_lift_m: 1.0,
        ..Default::default()
    };
    let (p, r) = fill_body(&bed, &ground, &params).unwrap();
    assert!((r.body_volume_m3 - 9.0).abs() < 1e-9);
    assert!((r.fill_volume_m3 - 18.0).abs() < 1e-9);
    assert!((r.porosity - (1.0 - p.solid_volume_m3() / 18.0)).abs() < 1e-12);
    assert!(p
        .centers
        .iter()
        .zip(&p.radii)
        .all(|(c, r)| c.z + r <= 2.0 && c.z - r >= 0.0));
    assert!(
        p.centers.iter().any(|c| c.z > 1.0),
        "some spheres sit in the lifted part"
    );
    assert_no_overlap(&p);
}

/// The plan's count is N = round((1 − n) V / V̄) with V̄ the mean sphere volume of radii
/// uniform on [a, b], (π/3)(b⁴ − a⁴)/(b − a), found without a sphere drawn; the fill starts
/// with exactly that many; more than `max_spheres` is refused before allocating, and a
/// ground beside the bed is named as such.
#[test]
fn the_plan_counts_the_spheres_before_the_fill_and_refuses_too_many() {
    let bed = plane(4.0, 4.0, 0.0, 0.0);
    let ground = plane(4.0, 4.0, 1.0, 0.0);
    let params = FillParams {
        radius_min_m: 0.2,
        radius_max_m: 0.3,
        ..FillParams::default()
    };
    let (a, b) = (0.2f64, 0.3f64);
    let vbar = std::f64::consts::PI / 3.0 * (b.powi(4) - a.powi(4)) / (b - a);
    let expect = (0.5 * 16.0 / vbar).round() as usize;
    let plan = plan_fill(&bed, &ground, &params).unwrap();
    assert_eq!(plan.sphere_count, expect);
    assert!((plan.body_volume_m3 - 16.0).abs() < 1e-9);
    let (_, report) = fill_body(&bed, &ground, &params).unwrap();
    assert_eq!(report.placed, expect);

    let capped = FillParams {
        max_spheres: expect - 1,
        ..params.clone()
    };
    let e = plan_fill(&bed, &ground, &capped).unwrap_err().to_string();
    assert!(
        e.contains(&format!("invalid parameter max_spheres = {}", expect - 1))
            && e.contains(&format!(
                "takes {:.4e} spheres of 0.2 .. 0.3 m",
                expect as f64
            )),
        "{e}"
    );
    // Radii of a millimetre in a 16 m³ body: 1.9·10⁹ spheres, refused at once.
    let e = plan_fill(
        &bed,
        &ground,
        &FillParams {
            radius_min_m: 0.001,
            radius_max_m: 0.001,
            gap_m: 0.0,
            ..FillParams::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("max_spheres = 10000000"), "{e}");

    let mut beside = ground.clone();
    for v in &mut beside.vertices {
        v.x += 100.0;
    }
    let e = plan_fill(&bed, &beside, &params).unwrap_err().to_string();
    assert!(
        e.contains("the ground and the bed do not overlap in plan"),
        "{e}"
    );
}
