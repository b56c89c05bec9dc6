//! The committed synthetic lab table (data/lab/synthetic_direct_shear.csv) follows its
//! stated forward relation, and inverting it with that relation gives back eq. 10.

use soil_calib::friction_law::GU2022_EQ10_COEFFICIENTS;
use soil_calib::{calibrate, CalibrationSettings, LabTable, ShearStrengthOracle};
use std::convert::Infallible;
use std::path::Path;

const PATH: &str = "../../data/lab/synthetic_direct_shear.csv";

fn eq10(w: f64) -> f64 {
    let [c0, c1, c2] = GU2022_EQ10_COEFFICIENTS;
    c0 + c1 * w + c2 * w * w
}

/// The README's forward relation: τ_f = 1 kPa + σ·μ (tan φ = particle μ).
struct Identity;
impl ShearStrengthOracle for Identity {
    type Error = Infallible;
    fn peak_shear_strength_pa(&mut self, mu: f64, sigma_pa: f64) -> Result<f64, Infallible> {
        Ok(1e3 + sigma_pa * mu)
    }
}

#[test]
fn every_row_follows_the_readme_relation() {
    let table = LabTable::read(Path::new(PATH)).unwrap();
    let groups = table.groups();
    let w: Vec<f64> = groups.iter().map(|g| g.water_content_pct).collect();
    assert_eq!(w, [5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0]);
    for g in &groups {
        assert_eq!(g.normal_stresses_pa(), [50e3, 100e3, 200e3]);
        for t in &g.tests {
            // Exact decimals in the file; only parsing rounds (~1e-11 Pa).
            let want = 1e3 + t.normal_stress_pa * eq10(t.water_content_pct);
            assert!((t.shear_strength_pa - want).abs() < 1e-6, "line {}", t.line);
        }
    }
}

#[test]
fn inverting_it_with_the_forward_relation_recovers_eq10() {
    let table = LabTable::read(Path::new(PATH)).unwrap();
    let cal = calibrate(&table, &mut Identity, &CalibrationSettings::default()).unwrap();
    for (got, want) in cal.fit.coefficients.iter().zip(GU2022_EQ10_COEFFICIENTS) {
        assert!((got - want).abs() < 1e-10, "{:?}", cal.fit.coefficients);
    }
    for g in &cal.groups {
        assert!(
            g.mu_spread < 1e-12,
            "w = {}: spread {}",
            g.water_content_pct,
            g.mu_spread
        );
    }
}
