//! Friction laws from RON: good and bad fixtures with their exact messages, round trips,
//! and the table interpolation property.

use proptest::prelude::*;
use soil_calib::friction_law::TableLaw;
use soil_calib::{Clamp, FrictionLaw, FrictionLawSpec, TablePoint};
use std::path::Path;

fn load(name: &str) -> Result<soil_calib::AnyFrictionLaw, String> {
    FrictionLawSpec::load_ron_file(Path::new(&format!("tests/fixtures/laws/{name}")))
        .map_err(|e| e.to_string())
}

#[test]
fn good_laws_load_and_evaluate_to_hand_computed_values() {
    let eq10 = load("good_eq10.ron").unwrap();
    let poly = load("good_polynomial.ron").unwrap();
    for (w, mu) in [
        (5.0, 0.4856),
        (15.0, 0.5856),
        (25.0, 0.6056),
        (40.0, 0.4856),
    ] {
        assert!((eq10.mu_at(w / 100.0).mu - mu).abs() < 1e-12, "eq10 at {w}");
        assert!(
            (poly.mu_at(w / 100.0).mu - mu).abs() < 1e-12,
            "polynomial at {w}"
        );
    }
    let table = load("good_table.ron").unwrap();
    // Between (5, 0.60) and (20, 0.50): at 10 %, 0.60 − 0.10·5/15.
    assert!((table.mu_at(0.10).mu - (0.60 - 0.10 / 3.0)).abs() < 1e-15);
    // Between (20, 0.50) and (40, 0.30): at 30 %, 0.40.
    assert!((table.mu_at(0.30).mu - 0.40).abs() < 1e-15);
    assert_eq!(table.mu_at(0.45).clamp, Clamp::AboveRange);
    let constant = load("good_constant.ron").unwrap();
    assert_eq!(constant.mu_at(0.9).mu, 0.5);
    assert_eq!(constant.calibrated_range(), None);
}

#[test]
fn bad_laws_name_the_file_the_field_and_the_fix() {
    let cases = [
        (
            "bad_table_unsorted.ron",
            "tests/fixtures/laws/bad_table_unsorted.ron: field `Table.points[2].w_pct`: 15 % is \
             not greater than points[1].w_pct = 20 %; sort the points by increasing w_pct and \
             merge duplicates",
        ),
        (
            "bad_table_mu_zero.ron",
            "tests/fixtures/laws/bad_table_mu_zero.ron: field `Table.points[1].mu`: μ = 0 is not \
             positive; a friction coefficient must be > 0: correct the value",
        ),
        (
            "bad_constant_nan.ron",
            "tests/fixtures/laws/bad_constant_nan.ron: field `Constant.mu`: is NaN; write the \
             friction coefficient as a finite number",
        ),
        (
            "bad_polynomial_range_reversed.ron",
            "tests/fixtures/laws/bad_polynomial_range_reversed.ron: field `Polynomial.w_max_pct`: \
             5 % is not above w_min_pct = 40 %; give the calibrated range as w_min_pct < \
             w_max_pct",
        ),
        (
            "bad_polynomial_negative.ron",
            "tests/fixtures/laws/bad_polynomial_negative.ron: field `Polynomial.coefficients`: \
             μ(60 %) = 0 is not a positive finite friction coefficient (checked at 1001 evenly \
             spaced points of 0–100 %); correct the coefficients or narrow the range to where \
             μ > 0",
        ),
    ];
    for (file, expected) in cases {
        assert_eq!(load(file).unwrap_err(), expected, "{file}");
    }
}

#[test]
fn ron_syntax_errors_give_line_column_and_the_accepted_forms() {
    let forms = "the accepted forms are `Gu2022Eq10`, `Polynomial(coefficients: [..], w_min_pct: \
                 .., w_max_pct: ..)`, `Table(points: [(w_pct: .., mu: ..), ..])`, `Constant(mu: ..)`";
    // The middle part is ron 0.12's own message.
    assert_eq!(
        load("bad_unknown_variant.ron").unwrap_err(),
        format!(
            "tests/fixtures/laws/bad_unknown_variant.ron:1:1: not a friction law: Unexpected \
             variant named `Quadratic` in enum `FrictionLawSpec`, expected one of `Gu2022Eq10`, \
             `Polynomial`, `Table`, or `Constant` instead; {forms}"
        )
    );
    assert_eq!(
        load("bad_unknown_field.ron").unwrap_err(),
        format!(
            "tests/fixtures/laws/bad_unknown_field.ron:1:19: not a friction law: Unexpected field \
             named `w_pct` in `Constant`, expected `mu` instead; {forms}"
        )
    );
}

#[test]
fn every_law_kind_round_trips_through_ron() {
    let specs = [
        FrictionLawSpec::Gu2022Eq10,
        FrictionLawSpec::Polynomial {
            coefficients: vec![0.4056, 0.018, -0.0004, 1.0 / 3.0 * 1e-7],
            w_min_pct: 5.0,
            w_max_pct: 40.0,
        },
        FrictionLawSpec::Table {
            points: vec![
                TablePoint {
                    w_pct: 0.1,
                    mu: 0.7,
                },
                TablePoint {
                    w_pct: 33.3,
                    mu: 0.1 + 0.2,
                },
            ],
        },
        FrictionLawSpec::Constant {
            mu: std::f64::consts::FRAC_1_SQRT_2,
        },
    ];
    for spec in specs {
        let text = spec.to_ron_string().unwrap();
        let back = FrictionLawSpec::load_ron_str(&text, "round trip").unwrap();
        assert_eq!(back.spec(), &spec, "{text}");
    }
}

proptest! {
    /// A piecewise-linear table never leaves the μ bracket of the segment it is in.
    #[test]
    fn table_interpolation_stays_within_its_bracket(
        steps in prop::collection::vec((0.01f64..20.0, 0.01f64..2.0), 2..8),
        u in 0.0f64..1.0,
    ) {
        let mut w = 0.0;
        let points: Vec<TablePoint> = steps
            .iter()
            .map(|&(dw, mu)| { w += dw; TablePoint { w_pct: w.min(100.0), mu } })
            .collect();
        prop_assume!(points.windows(2).all(|p| p[1].w_pct > p[0].w_pct));
        let law = TableLaw::new(&points).unwrap();
        let (lo, hi) = (points[0].w_pct, points[points.len() - 1].w_pct);
        let wq = lo + u * (hi - lo);
        let v = law.mu_at(wq / 100.0);
        // The law sees w = 100·(wq/100), which may differ from wq by an ulp.
        let wl = (100.0 * (wq / 100.0)).clamp(lo, hi);
        let i = points.partition_point(|p| p.w_pct <= wl).clamp(1, points.len() - 1) - 1;
        let (m0, m1) = (points[i].mu, points[i + 1].mu);
        prop_assert!(v.mu >= m0.min(m1) && v.mu <= m0.max(m1),
            "μ({wq}) = {} outside [{m0}, {m1}]", v.mu);
        // θ = w/100 and back can move w by an ulp past a range end: clamped then, at the end.
        prop_assert!(v.clamp == Clamp::None || (wq - lo).abs() < 1e-12 || (wq - hi).abs() < 1e-12);
    }
}
