//! Warnings for values that are legal but almost certainly a slip (of units, most
//! often): `raindem check` and `raindem run` print them and go on; [`crate::load`]
//! refuses only what cannot be used.
//!
//! The bounds, each with the slip it catches:
//! - rain above 0.1 m/h (2.78·10⁻⁵ m/s, a cloudburst): mm/h typed as m/s;
//! - rain above 100 times the soil's Ks: almost all of it runs off;
//! - `particles.fill_porosity` outside 0.25–0.70: a void ratio or a percentage;
//! - particle radii below 1 mm or above 5 m: millimetres for metres, or a boulder field;
//! - `numerics.coupling_interval_s` ≥ `duration_s`: one interval, so the rain and the
//!   mechanics meet once;
//! - `duration_s` above a year: seconds for minutes twice over;
//! - Ks above 10⁻² m/s (open gravel) or below 10⁻¹² m/s (an aquitard): cm/s or m/day;
//! - dry density outside 1 000–3 000 kg/m³: g/cm³ or the solid grains' 2 650;
//! - bed friction above 1.5: an angle in degrees where the coefficient tan φ belongs;
//! - a contact cohesion below 100 Pa or above 10 MPa: kPa typed as Pa, or Pa as kPa;
//!   a stated c′ above 1 000 kPa: Pa typed as kPa (soils' c′ are 0–100 kPa);
//! - an initial water content drier than the soil at the model's suction cap (a van
//!   Genuchten n close to 1 puts almost the whole range there): the head is held at the
//!   cap and the implicit solve crawls.

use crate::load::LoadedScenario;
use crate::schema::{Cohesion, InitialMoisture, Soil};

/// One warning: the field, its value and what is likely wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// The field's path, e.g. `particles.fill_porosity`.
    pub field: String,
    /// The value as shown.
    pub value: String,
    /// Why it is suspicious and what was probably meant.
    pub message: String,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "`{}` = {}: {}", self.field, self.value, self.message)
    }
}

/// Rain intensity above which a warning is given, m/s (0.1 m/h).
pub const MAX_PLAUSIBLE_RAIN_M_PER_S: f64 = 0.1 / 3600.0;

/// The warnings of a loaded scenario whose rain is `rain`.
pub fn warnings(l: &LoadedScenario, rain: &hydro::Hyetograph) -> Vec<Warning> {
    let s = &l.scenario;
    let mut out = Vec::new();
    let mut warn = |field: &str, value: String, message: String| {
        out.push(Warning {
            field: field.into(),
            value,
            message,
        })
    };
    let peak = rain.steps().map(|(_, i)| i).fold(0.0, f64::max);
    if peak > MAX_PLAUSIBLE_RAIN_M_PER_S {
        warn(
            "rainfall",
            format!("peak {peak:e} m/s"),
            format!(
                "that is {:.0} mm/h, above 100 mm/h (a cloudburst); intensities are in m/s \
                 (1 mm/h = 2.78e-7 m/s): was it mm/h?",
                peak * 3.6e6
            ),
        );
    }
    let soil = crate::load::soil_params(s);
    let ks = soil.ks_m_per_s;
    if peak > 100.0 * ks {
        warn(
            "rainfall",
            format!("peak {peak:e} m/s"),
            format!("more than 100 times the soil's Ks = {ks:e} m/s: almost all of it runs off"),
        );
    }
    if !(1e-12..=1e-2).contains(&ks) {
        let field = match s.soil {
            Soil::Custom(_) => "soil.ks_m_per_s",
            Soil::Table1(_) => "soil",
        };
        warn(
            field,
            format!("{ks:e} m/s"),
            "outside 1e-12 .. 1e-2 m/s (an aquitard to open gravel): was it cm/s or m/day?".into(),
        );
    }
    if let Ok(vg) = soil.build() {
        let cap = vg.suction_cap_m();
        let driest = vg.theta_of_head(-cap);
        let initial: Vec<(String, f64)> = match &s.initial_moisture {
            InitialMoisture::Uniform { theta } => {
                vec![("initial_moisture.theta".to_string(), *theta)]
            }
            _ => s
                .sensors
                .iter()
                .enumerate()
                .map(|(k, x)| (format!("sensors[{k}].initial_theta"), x.initial_theta))
                .collect(),
        };
        if let Some((field, theta)) = initial.into_iter().find(|(_, t)| *t < driest) {
            warn(
                &field,
                theta.to_string(),
                format!(
                    "drier than this soil is at the model's largest suction, {cap:e} m of water \
                     (θ = {driest:.4} there, with n = {}): its head is held at that suction, \
                     and the water solve may crawl; with n this close to 1, give a larger n \
                     (clays are 1.09 and above, Carsel & Parrish 1988) or a wetter start",
                    vg.n()
                ),
            );
        }
    }
    let p = &s.particles;
    if !(0.25..=0.70).contains(&p.fill_porosity) {
        warn(
            "particles.fill_porosity",
            p.fill_porosity.to_string(),
            "outside 0.25 .. 0.70, where packings of spheres lie (a random dense packing is \
             about 0.36); was it a void ratio or a percentage?"
                .into(),
        );
    }
    if p.radius_min_m < 1e-3 {
        warn(
            "particles.radius_min_m",
            format!("{} m", p.radius_min_m),
            "below 1 mm: radii are in metres (was it millimetres?)".into(),
        );
    }
    if p.radius_max_m > 5.0 {
        warn(
            "particles.radius_max_m",
            format!("{} m", p.radius_max_m),
            "above 5 m: radii are in metres; a body of such particles has few of them".into(),
        );
    }
    let nu = &s.numerics;
    if nu.coupling_interval_s >= s.duration_s {
        warn(
            "numerics.coupling_interval_s",
            format!("{} s", nu.coupling_interval_s),
            format!(
                "not shorter than duration_s = {} s: the water and the mechanics meet once; \
                 give an interval of a fraction of the duration",
                s.duration_s
            ),
        );
    }
    if s.duration_s > 365.25 * 86400.0 {
        warn(
            "duration_s",
            format!("{} s", s.duration_s),
            format!(
                "more than a year ({:.1} days): durations are in seconds",
                s.duration_s / 86400.0
            ),
        );
    }
    let m = &s.mechanics;
    if !(1000.0..=3000.0).contains(&m.density_kg_per_m3) {
        warn(
            "mechanics.density_kg_per_m3",
            format!("{} kg/m³", m.density_kg_per_m3),
            "outside 1000 .. 3000 kg/m³ (dry soils are 1200 .. 2000): was it g/cm³?".into(),
        );
    }
    match m.cohesion {
        Some(Cohesion::Contact { contact_pa, .. }) if !(100.0..=1e7).contains(&contact_pa) => warn(
            "mechanics.cohesion.contact_pa",
            format!("{contact_pa} Pa"),
            "outside 100 Pa .. 10 MPa (a slope's contact cohesion is kPa to tens of kPa): \
                 the stress is in Pa, was it kPa?"
                .into(),
        ),
        Some(Cohesion::Soil { c_prime_kpa, .. }) if c_prime_kpa > 1000.0 => warn(
            "mechanics.cohesion.c_prime_kpa",
            format!("{c_prime_kpa} kPa"),
            "above 1000 kPa (soils' c′ are 0 .. 100 kPa): c′ is in kPa, was it Pa?".into(),
        ),
        _ => {}
    }
    if m.wall_friction > 1.5 {
        warn(
            "mechanics.wall_friction",
            m.wall_friction.to_string(),
            format!(
                "a friction coefficient above 1.5 (an angle of {:.0}°): was it an angle in \
                 degrees? The coefficient is tan φ",
                m.wall_friction.atan().to_degrees()
            ),
        );
    }
    out
}
