//! The scenario's choice of contact law: Hertz–Mindlin reaches dem-core, runs the
//! tiny basin through the coupling loop, and its bad values name their field; the
//! contact cohesion reaches dem-core and the record.

use crate::fixture;
use scenario::load::parse_str;
use scenario::{run, NoFrames};

const HERTZ: &str = "mechanics: (rolling_resistance: 0.05, contact_law: HertzMindlin(youngs_modulus_pa: 5e7, poisson_ratio: 0.3, restitution: 0.5))";

fn tiny_with(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(fixture("tiny/tiny.ron")).unwrap();
    assert!(text.contains(from), "fixture lacks `{from}`");
    text.replacen(from, to, 1)
}

#[test]
fn a_hertz_mindlin_tiny_basin_settles_and_runs_its_rain() {
    let text = tiny_with("mechanics: (rolling_resistance: 0.05)", HERTZ);
    let l = parse_str(&text, "tiny.ron", &fixture("tiny")).unwrap();
    let built = scenario::world_build::build(&l).unwrap();
    assert!(matches!(
        built.world.contact_model().law,
        dem_core::ElasticLaw::HertzMindlin(h) if h.youngs_modulus_pa == 5e7
    ));
    // The step is a fraction of the Rayleigh time, not of √(m/k).
    let law = dem_core::HertzMindlinLaw::new(&dem_core::HertzMindlin {
        youngs_modulus_pa: 5e7,
        poisson_ratio: 0.3,
        restitution: 0.5,
    });
    let p = built.world.particles();
    let t_r = (0..p.len())
        .map(|i| law.rayleigh_time_s(p.radii()[i], p.masses()[i]))
        .fold(f64::INFINITY, f64::min);
    assert!((built.world.time_step() - 0.2 * t_r).abs() < 1e-12 * t_r);
    let rec = run(&l, &mut NoFrames, &mut |_| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    assert!(rec.settle.reached, "{:?}", rec.settle);
    assert_eq!(rec.relaxations.len(), 6);
    assert!(rec.mass_balance.closure_relative <= 1e-9);
}

#[test]
fn bad_hertz_mindlin_values_name_their_field() {
    let cases = [
        (
            "youngs_modulus_pa: 5e7",
            "youngs_modulus_pa: 0.0",
            "`mechanics.contact_law.youngs_modulus_pa` = 0: must be a finite number > 0",
        ),
        (
            "poisson_ratio: 0.3",
            "poisson_ratio: 0.5",
            "`mechanics.contact_law.poisson_ratio` = 0.5: must lie in [0, 0.5)",
        ),
        (
            "restitution: 0.5",
            "restitution: 1.5",
            "`mechanics.contact_law.restitution` = 1.5: must lie in (0, 1]",
        ),
        (
            "restitution: 0.5))",
            "restitution: 0.5), bond: Some((tensile_strength_pa: 1e5, shear_strength_pa: 1e5, to_bed: true)))",
            "`mechanics.bond` = Some(..): contact bonds belong to the linear law",
        ),
    ];
    let hertz = tiny_with("mechanics: (rolling_resistance: 0.05)", HERTZ);
    for (from, to, expect) in cases {
        assert!(hertz.contains(from), "{from}");
        let text = hertz.replacen(from, to, 1);
        let msg = parse_str(&text, "tiny.ron", &fixture("tiny"))
            .unwrap_err()
            .to_string();
        assert!(msg.contains(expect), "expected `{expect}` in: {msg}");
    }
}

#[test]
fn a_contact_cohesion_reaches_dem_core_and_the_record_states_it_in_kpa() {
    let text = tiny_with(
        "mechanics: (rolling_resistance: 0.05)",
        "mechanics: (rolling_resistance: 0.05, cohesion: Some(Contact(contact_pa: 5e3, to_bed: true)))",
    );
    let l = parse_str(&text, "tiny.ron", &fixture("tiny")).unwrap();
    let built = scenario::world_build::build(&l).unwrap();
    let c = built.world.contact_model().cohesion;
    assert_eq!((c.stress_pa, c.to_walls), (5e3, true));
    let rec = run(&l, &mut NoFrames, &mut |_| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    assert!(rec.settle.reached, "{:?}", rec.settle);
    assert!(
        rec.assumptions
            .iter()
            .any(|a| a.contains("contact cohesion of 5 kPa") && a.contains("and at the bed")),
        "{:?}",
        rec.assumptions
    );
}
