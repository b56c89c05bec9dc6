//! Initial water content and sensors.
//!
//! - **Zones** (the paper's §3.2 and its weakness (3)): each particle takes the initial
//!   θ of the sensor nearest to it in plan — a Voronoi partition around the sensors.
//! - **Interpolated**: inverse-distance weighting in plan,
//!   θᵢ = Σₖ wₖ θₖ / Σₖ wₖ with wₖ = 1/dₖᵖ (a particle on a sensor takes its value).
//! - **Uniform**: one θ.
//!
//! A sensor reads the volume-weighted mean θ of the particles whose centres lie
//! within its radius (3-D distance). A sensor that reads no particle is outside the
//! body: that is an error, not a NaN.

use crate::error::ScenarioError;
use crate::schema::{InitialMoisture, Sensor};
use glam::DVec3;
use terrain_import::height_field::PlanIndex;
use terrain_import::TriMesh;

/// Where a sensor sits and the particles it reads.
#[derive(Debug, Clone)]
pub struct PlacedSensor {
    /// Name.
    pub name: String,
    /// Position, m.
    pub position_m: DVec3,
    /// Reading radius, m.
    pub radius_m: f64,
    /// The particles read.
    pub particles: Vec<usize>,
}

/// Sensor positions, with `depth_below_surface_m` resolved against the ground surface.
pub fn sensor_positions(
    file: &str,
    sensors: &[Sensor],
    ground: &TriMesh,
) -> Result<Vec<DVec3>, ScenarioError> {
    let index = PlanIndex::new(ground, 2.0);
    sensors
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let (x, y, z) = s.position_m;
            match s.depth_below_surface_m {
                None => Ok(DVec3::new(x, y, z)),
                Some(d) => match index.top_surface(x, y) {
                    Some((top, _)) => Ok(DVec3::new(x, y, top - d)),
                    None => Err(ScenarioError::invalid(
                        file,
                        format!("sensors[{k}].position_m"),
                        format!("({x}, {y})"),
                        "is outside the ground surface in plan; move the sensor onto the slope",
                    )),
                },
            }
        })
        .collect()
}

/// Places sensors on the particles; errors for a sensor that reads no particle.
pub fn place_sensors(
    file: &str,
    sensors: &[Sensor],
    positions: &[DVec3],
    centers: &[DVec3],
) -> Result<Vec<PlacedSensor>, ScenarioError> {
    sensors
        .iter()
        .zip(positions)
        .enumerate()
        .map(|(k, (s, &p))| {
            let r2 = s.radius_m * s.radius_m;
            let particles: Vec<usize> = (0..centers.len())
                .filter(|&i| (centers[i] - p).length_squared() <= r2)
                .collect();
            if particles.is_empty() {
                return Err(ScenarioError::invalid(
                    file,
                    format!("sensors[{k}]"),
                    format!("{} at {p:.2}", s.name),
                    format!(
                        "no particle centre lies within radius_m = {} m: the sensor is outside the body; \
                         move it into the body or enlarge radius_m",
                        s.radius_m
                    ),
                ));
            }
            Ok(PlacedSensor {
                name: s.name.clone(),
                position_m: p,
                radius_m: s.radius_m,
                particles,
            })
        })
        .collect()
}

/// Volume-weighted mean θ of a sensor's particles.
pub fn read_sensor(s: &PlacedSensor, theta: &[f64], volume: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for &i in &s.particles {
        num += theta[i] * volume[i];
        den += volume[i];
    }
    num / den
}

/// The initial θ of every particle.
pub fn initial_theta(
    rule: &InitialMoisture,
    sensors: &[Sensor],
    sensor_pos: &[DVec3],
    centers: &[DVec3],
) -> Vec<f64> {
    let plan = |a: DVec3, b: DVec3| (a - b).truncate().length();
    centers
        .iter()
        .map(|&c| match *rule {
            InitialMoisture::Uniform { theta } => theta,
            InitialMoisture::Zones => {
                let mut best = (f64::INFINITY, 0.0);
                for (s, &p) in sensors.iter().zip(sensor_pos) {
                    let d = plan(c, p);
                    if d < best.0 {
                        best = (d, s.initial_theta);
                    }
                }
                best.1
            }
            InitialMoisture::Interpolated { power } => {
                let (mut num, mut den) = (0.0, 0.0);
                for (s, &p) in sensors.iter().zip(sensor_pos) {
                    let d = plan(c, p);
                    if d < 1e-9 {
                        return s.initial_theta;
                    }
                    let w = d.powf(-power);
                    num += w * s.initial_theta;
                    den += w;
                }
                num / den
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sensor(theta: f64, x: f64) -> Sensor {
        Sensor {
            name: format!("{x}"),
            position_m: (x, 0.0, 0.0),
            depth_below_surface_m: None,
            radius_m: 1.0,
            initial_theta: theta,
        }
    }

    #[test]
    fn zones_take_the_nearest_sensor_and_idw_lies_between() {
        let s = [sensor(0.1, 0.0), sensor(0.3, 10.0)];
        let pos = [DVec3::ZERO, DVec3::new(10.0, 0.0, 0.0)];
        let c = [
            DVec3::new(2.0, 1.0, 5.0),
            DVec3::new(7.0, 0.0, 0.0),
            DVec3::new(5.0, 0.0, 0.0),
        ];
        let z = initial_theta(&InitialMoisture::Zones, &s, &pos, &c);
        assert_eq!(&z[..2], &[0.1, 0.3]);
        let i = initial_theta(&InitialMoisture::Interpolated { power: 2.0 }, &s, &pos, &c);
        // Midpoint: equal weights.
        assert!((i[2] - 0.2).abs() < 1e-15);
        // At x = 7: w1 = 1/(49+0), w2 = 1/9 (plan distances 7 and 3).
        let expect = (0.1 / 49.0 + 0.3 / 9.0) / (1.0 / 49.0 + 1.0 / 9.0);
        assert!((i[1] - expect).abs() < 1e-15);
    }

    #[test]
    fn a_sensor_outside_the_body_is_an_error() {
        let s = [sensor(0.1, 100.0)];
        let e =
            place_sensors("f.ron", &s, &[DVec3::new(100.0, 0.0, 0.0)], &[DVec3::ZERO]).unwrap_err();
        assert!(e.to_string().contains("sensors[0]"), "{e}");
        assert!(e.to_string().contains("outside the body"), "{e}");
    }
}
