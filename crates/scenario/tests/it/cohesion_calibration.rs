//! A scenario that states its soil's c′ in kPa (`Soil(c_prime_kpa: …)`): the contact
//! cohesion is calibrated on the direct shear of its particles, reaches dem-core and the
//! record, and reproduces the c′ on packings it was not calibrated on.

use crate::fixture;
use scenario::cohesion_calibration::{contact_cohesion, initial_friction, shear_settings};
use scenario::load::parse_str;
use soil_calib::{MicroParameters, StrengthSamples};

fn tiny_stating(c_prime: &str) -> String {
    let text = std::fs::read_to_string(fixture("tiny/tiny.ron")).unwrap();
    text.replacen(
        "mechanics: (rolling_resistance: 0.05)",
        &format!(
            "mechanics: (rolling_resistance: 0.05, cohesion: Some(Soil(c_prime_kpa: {c_prime}, to_bed: true)))"
        ),
        1,
    )
    .replacen(
        "max_settle_steps: 40000)",
        "max_settle_steps: 40000, cohesion_calibration_particles: 150)",
        1,
    )
}

#[test]
fn a_stated_c_prime_is_calibrated_and_holds_on_fresh_packings() {
    let target_pa = 6e3;
    let l = parse_str(&tiny_stating("6.0"), "tiny.ron", &fixture("tiny")).unwrap();
    let (c, cal) = contact_cohesion(&l).unwrap().unwrap();
    let cal = cal.expect("a stated c′ is calibrated");
    assert!(c.to_walls);
    assert_eq!(c.stress_pa, cal.contact_pa);
    assert!(
        (cal.c_prime_pa - target_pa).abs() <= 0.1 * target_pa,
        "{cal:?}"
    );
    // The world is built with it, and a second ask in this process is the same answer.
    let built = scenario::world_build::build(&l).unwrap();
    assert_eq!(built.world.contact_model().cohesion, c);
    let rec = scenario::run(&l, &mut scenario::NoFrames, &mut |_| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    let said = rec
        .assumptions
        .iter()
        .find(|a| a.contains("c′ = 6.00 kPa as stated"))
        .unwrap_or_else(|| panic!("{:?}", rec.assumptions));
    assert!(
        said.contains(&format!("c_c = {:.2} kPa", c.stress_pa / 1e3)),
        "{said}"
    );
    // Three packings the calibration never saw: their pooled c′ is the target's, to
    // within 10 % or their own scatter, whichever is larger.
    let (_, mu) = initial_friction(&l).unwrap();
    let fresh = StrengthSamples::prepare(&shear_settings(&l, 150), &[10e3, 25e3, 50e3], &[4, 5, 6])
        .unwrap()
        .envelope(MicroParameters {
            contact_cohesion_pa: c.stress_pa,
            ..MicroParameters::frictional(mu)
        })
        .unwrap();
    let half = 0.5 * (fresh.c_spread_pa.1 - fresh.c_spread_pa.0);
    assert!(
        (fresh.pooled.c_pa - target_pa).abs() <= (0.1 * target_pa).max(half),
        "fresh packings: {}",
        fresh.summary()
    );
}

#[test]
fn a_bad_stated_c_prime_names_its_field() {
    for bad in ["0.0", "-2.0", "inf"] {
        let e = parse_str(&tiny_stating(bad), "tiny.ron", &fixture("tiny"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("`mechanics.cohesion.c_prime_kpa`"), "{e}");
    }
    let text = tiny_stating("6.0").replacen(
        "cohesion_calibration_particles: 150",
        "cohesion_calibration_particles: 5",
        1,
    );
    let e = parse_str(&text, "tiny.ron", &fixture("tiny"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("numerics.cohesion_calibration_particles"), "{e}");
}
