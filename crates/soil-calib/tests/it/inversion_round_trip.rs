//! Round trip through the inversion with an analytic oracle standing in for the DEM:
//! strengths generated at known μ are inverted back to those μ, and μ(w) is refitted.

use soil_calib::friction_law::GU2022_EQ10_COEFFICIENTS;
use soil_calib::inversion::OutsideSide;
use soil_calib::TabulatedOracle;
use soil_calib::{
    calibrate, CalibrationError, CalibrationSettings, FrictionLaw, FrictionLawSpec, GroupTarget,
    InversionError, InversionSettings, LabTable, LabTest, ShearStrengthOracle,
};
use std::convert::Infallible;

/// τ_f = c + σ·tan(k·atan μ + φ₀): Mohr–Coulomb with a macroscopic friction angle that
/// rises monotonically with particle friction, as a DEM sample's does.
struct AnalyticBox {
    c_pa: f64,
    k: f64,
    phi0_rad: f64,
    calls: usize,
}

impl AnalyticBox {
    fn new() -> Self {
        AnalyticBox {
            c_pa: 2e3,
            k: 0.6,
            phi0_rad: 8f64.to_radians(),
            calls: 0,
        }
    }
    fn tau_pa(&self, mu: f64, sigma_pa: f64) -> f64 {
        self.c_pa + sigma_pa * (self.k * mu.atan() + self.phi0_rad).tan()
    }
}

impl ShearStrengthOracle for AnalyticBox {
    type Error = Infallible;
    fn peak_shear_strength_pa(&mut self, mu: f64, sigma_pa: f64) -> Result<f64, Infallible> {
        self.calls += 1;
        Ok(self.tau_pa(mu, sigma_pa))
    }
}

fn eq10(w: f64) -> f64 {
    let [c0, c1, c2] = GU2022_EQ10_COEFFICIENTS;
    c0 + c1 * w + c2 * w * w
}

const W_PCT: [f64; 7] = [5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0];
const SIGMA_PA: [f64; 3] = [50e3, 100e3, 200e3];

fn table_from_eq10() -> LabTable {
    let oracle = AnalyticBox::new();
    let mut tests = Vec::new();
    for &w in &W_PCT {
        for &s in &SIGMA_PA {
            tests.push(LabTest {
                line: tests.len() + 2,
                water_content_pct: w,
                normal_stress_pa: s,
                shear_strength_pa: oracle.tau_pa(eq10(w), s),
            });
        }
    }
    LabTable {
        source_name: "round-trip.csv".to_string(),
        tests,
    }
}

fn tight() -> CalibrationSettings {
    CalibrationSettings {
        inversion: InversionSettings {
            stress_tolerance_rel: 1e-12,
            mu_tolerance: 1e-13,
            max_evaluations: 100,
            ..Default::default()
        },
        ..Default::default()
    }
}

#[test]
fn strengths_from_known_mu_invert_back_to_them() {
    let mut oracle = AnalyticBox::new();
    let cal = calibrate(&table_from_eq10(), &mut oracle, &tight()).unwrap();
    assert_eq!(cal.groups.len(), 7);
    // Stated tolerance: stopping at |Δτ| ≤ 1e-12·τ with dτ/dμ ≥ σ·k/(1+μ²) ≈ 0.44σ and
    // τ/σ < 0.6 bounds |Δμ| by ~1.4e-12 (or by the 1e-13 bracket); assert 1e-10.
    for g in &cal.groups {
        let want = eq10(g.water_content_pct);
        for t in &g.tests {
            assert!(
                (t.inversion.mu - want).abs() < 1e-10,
                "w = {}: {t:?}",
                g.water_content_pct
            );
        }
        assert!((g.mu - want).abs() < 1e-10);
        assert!(g.mu_spread < 2e-10);
    }
    // The refit reproduces eq. 10 at the data: fitted values move by at most
    // ‖Δμ‖₂ ≤ √7·1e-10 (a least-squares fit is an orthogonal projection).
    let law = cal.law.validate().unwrap();
    for w in W_PCT {
        assert!(
            (law.mu_at(w / 100.0).mu - eq10(w)).abs() < 7f64.sqrt() * 1e-10,
            "w = {w}"
        );
    }
    assert_eq!(
        law.calibrated_range().map(|r| (r.min_pct, r.max_pct)),
        Some((5.0, 40.0))
    );
    assert!(cal.fit.r_squared > 1.0 - 1e-12);
    // The secant on a smooth monotonic τ_f converges in a handful of calls per test.
    assert!(oracle.calls <= 21 * 12, "{} oracle calls", oracle.calls);
}

#[test]
fn the_fitted_law_round_trips_through_ron_and_feeds_a_chart() {
    let cal = calibrate(&table_from_eq10(), &mut AnalyticBox::new(), &tight()).unwrap();
    let text = cal.law.to_ron_string().unwrap();
    let back = FrictionLawSpec::load_ron_str(&text, "fitted.ron").unwrap();
    assert_eq!(back.spec(), &cal.law);
    let commented = cal.law_ron_string("round-trip.csv").unwrap();
    assert!(commented.starts_with("// Friction law μ(w), w in %, fitted by soil-calib to round-trip.csv:\n// degree 2, R² = "), "{commented}");
    let back2 = FrictionLawSpec::load_ron_str(&commented, "fitted.ron").unwrap();
    assert_eq!(back2.spec(), &cal.law);
    for w in [5.0, 12.5, 22.5, 40.0] {
        assert_eq!(
            back.mu_at(w / 100.0).mu,
            cal.law.validate().unwrap().mu_at(w / 100.0).mu
        );
    }
    assert_eq!(cal.chart.group_points.len(), 7);
    assert_eq!(cal.chart.test_points.len(), 21);
    assert_eq!(cal.chart.fitted_curve.len(), 101);
    assert_eq!(cal.chart.fitted_curve[0][0], 5.0);
    assert_eq!(cal.chart.fitted_curve[100][0], 40.0);
    // Sample 50 sits at 22.5 %, eq. 10's peak.
    assert!((cal.chart.fitted_curve[50][1] - 0.6081).abs() < 1e-9);
}

#[test]
fn envelope_targets_give_the_same_mu_on_exact_data() {
    let settings = CalibrationSettings {
        target: GroupTarget::MohrCoulombEnvelope,
        ..tight()
    };
    let cal = calibrate(&table_from_eq10(), &mut AnalyticBox::new(), &settings).unwrap();
    for g in &cal.groups {
        let env = g.lab_envelope.as_ref().unwrap();
        assert!((env.c_pa - 2e3).abs() < 1e-6, "c = {}", env.c_pa);
        // Envelope targets differ from the raw ones by rounding only (~1e-11 Pa on 1e5 Pa).
        assert!((g.mu - eq10(g.water_content_pct)).abs() < 1e-9);
    }
}

#[test]
fn an_unreachable_lab_strength_names_the_file_line_and_water_content() {
    let mut table = table_from_eq10();
    // Line 5 is w = 10 %, σ = 50 kPa; 1 kPa is below even τ_f(μ_min) (c alone is 2 kPa).
    table.tests[3].shear_strength_pa = 1e3;
    let err = calibrate(&table, &mut AnalyticBox::new(), &tight()).unwrap_err();
    let CalibrationError::Inversion {
        lab_line,
        ref error,
        ..
    } = err
    else {
        panic!("{err}")
    };
    assert_eq!(lab_line, 5);
    assert!(matches!(
        error,
        InversionError::Unreachable {
            side: OutsideSide::BelowBoth,
            ..
        }
    ));
    let msg = err.to_string();
    assert!(
        msg.starts_with(
            "round-trip.csv:5: w = 10 %: the lab strength 1.0000 kPa at σ = 50.0000 kPa is not \
             reachable with μ in [0.05, 1.5]: τ_f(0.05) = "
        ),
        "{msg}"
    );
    assert!(
        msg.ends_with("are both above it; lower mu_min, or check the lab value"),
        "{msg}"
    );
}

#[test]
fn a_tabulated_oracle_inverts_within_its_interpolation_bound() {
    let h = 0.05;
    let grid: Vec<f64> = (1..=30).map(|j| h * j as f64).collect();
    let mut dem = AnalyticBox::new();
    let mut tab = TabulatedOracle::sample(&mut dem, &grid, &SIGMA_PA).unwrap();
    assert_eq!(dem.calls, 90);
    let (mu_min, mu_max) = tab.bracket();
    let settings = CalibrationSettings {
        inversion: InversionSettings {
            mu_min,
            mu_max,
            ..tight().inversion
        },
        ..tight()
    };
    let cal = calibrate(&table_from_eq10(), &mut tab, &settings).unwrap();
    // Bound: |Δμ| ≤ (h²/8)·max|τ''| / min τ' over the grid (mean value theorem on the
    // chord), with τ = c + σ·tan u, u = k·atan μ + φ₀; τ'/σ and τ''/σ are σ-free. The max
    // and min are taken on a 1e-4 grid and widened by 1 %.
    let b = AnalyticBox::new();
    let (mut d2_max, mut d1_min) = (0.0_f64, f64::INFINITY);
    let mut mu = mu_min;
    while mu <= mu_max {
        let u = b.k * mu.atan() + b.phi0_rad;
        let (du, d2u) = (
            b.k / (1.0 + mu * mu),
            -2.0 * b.k * mu / (1.0 + mu * mu).powi(2),
        );
        let sec2 = 1.0 / u.cos().powi(2);
        d1_min = d1_min.min(sec2 * du);
        d2_max = d2_max.max((2.0 * sec2 * u.tan() * du * du + sec2 * d2u).abs());
        mu += 1e-4;
    }
    let bound = 1.01 * h * h / 8.0 * d2_max / d1_min;
    let mut worst = 0.0_f64;
    for g in &cal.groups {
        for t in &g.tests {
            let err = (t.inversion.mu - eq10(g.water_content_pct)).abs();
            worst = worst.max(err);
            assert!(
                err <= bound,
                "w = {}: |Δμ| = {err} > {bound}",
                g.water_content_pct
            );
        }
    }
    // The bound is not vacuous: interpolation does move μ, by less than the bound.
    assert!(worst > 0.0 && bound < 1e-3, "worst {worst}, bound {bound}");
    assert!(tab.decreasing_segments().is_empty());
}
