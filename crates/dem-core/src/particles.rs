//! The particle set: struct-of-arrays, f64 throughout.
//!
//! Each particle is a sphere with radius r, mass m and moment of inertia
//! I = (2/5)·m·r² (a solid sphere). Its index is its handle: particles are never
//! reordered or removed, so an index given out stays valid, and other crates (the
//! moisture network, sensors) can key their own arrays by it.

use crate::error::DemError;
use glam::DVec3;

/// Which motions of a particle are held fixed. A fixed motion keeps its velocity
/// (zero unless set) whatever the forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Fixity {
    /// Translation held (velocity kept as set).
    pub translation: bool,
    /// Rotation held (angular velocity kept as set).
    pub rotation: bool,
}

impl Fixity {
    /// Nothing held.
    pub const FREE: Fixity = Fixity {
        translation: false,
        rotation: false,
    };
    /// Rotation held, translation free (a sliding block).
    pub const NO_ROTATION: Fixity = Fixity {
        translation: false,
        rotation: true,
    };
    /// Everything held.
    pub const FIXED: Fixity = Fixity {
        translation: true,
        rotation: true,
    };
}

/// What is needed to add one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleSpec {
    /// Centre, m.
    pub position_m: DVec3,
    /// Radius, m.
    pub radius_m: f64,
    /// Density of the sphere, kg/m³ (mass = density · 4/3 π r³).
    pub density_kg_per_m3: f64,
    /// Friction coefficient μ (dimensionless).
    pub friction: f64,
}

/// Struct-of-arrays particle data.
#[derive(Debug, Clone, Default)]
pub struct ParticleSet {
    pub(crate) position: Vec<DVec3>,
    pub(crate) velocity: Vec<DVec3>,
    pub(crate) angular_velocity: Vec<DVec3>,
    pub(crate) radius: Vec<f64>,
    pub(crate) mass: Vec<f64>,
    pub(crate) inertia: Vec<f64>,
    pub(crate) friction: Vec<f64>,
    pub(crate) external_force: Vec<DVec3>,
    pub(crate) fixity: Vec<Fixity>,
    /// Contact force accumulated in the current step, N.
    pub(crate) force: Vec<DVec3>,
    /// Contact moment accumulated in the current step, N·m.
    pub(crate) torque: Vec<DVec3>,
}

impl ParticleSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.radius.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }

    /// Adds a sphere, checking its values; returns its index.
    pub fn push(&mut self, spec: ParticleSpec) -> Result<usize, DemError> {
        let index = self.len();
        let r = spec.radius_m;
        if !(r.is_finite() && r > 0.0) {
            return Err(DemError::InvalidRadius { index, value: r });
        }
        let rho = spec.density_kg_per_m3;
        if !(rho.is_finite() && rho > 0.0) {
            return Err(DemError::InvalidMass {
                index,
                what: "density (kg/m^3)",
                value: rho,
            });
        }
        check_friction(index, spec.friction)?;
        check_vector(index, "position", spec.position_m)?;
        let mass = rho * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        self.position.push(spec.position_m);
        self.velocity.push(DVec3::ZERO);
        self.angular_velocity.push(DVec3::ZERO);
        self.radius.push(r);
        self.mass.push(mass);
        self.inertia.push(0.4 * mass * r * r);
        self.friction.push(spec.friction);
        self.external_force.push(DVec3::ZERO);
        self.fixity.push(Fixity::FREE);
        self.force.push(DVec3::ZERO);
        self.torque.push(DVec3::ZERO);
        Ok(index)
    }

    /// Centres, m.
    pub fn positions(&self) -> &[DVec3] {
        &self.position
    }
    /// Velocities, m/s (at the half step, as the leapfrog scheme keeps them).
    pub fn velocities(&self) -> &[DVec3] {
        &self.velocity
    }
    /// Angular velocities, rad/s.
    pub fn angular_velocities(&self) -> &[DVec3] {
        &self.angular_velocity
    }
    /// Radii, m.
    pub fn radii(&self) -> &[f64] {
        &self.radius
    }
    /// Masses, kg.
    pub fn masses(&self) -> &[f64] {
        &self.mass
    }
    /// Moments of inertia, kg·m².
    pub fn inertias(&self) -> &[f64] {
        &self.inertia
    }
    /// Friction coefficients μ.
    pub fn frictions(&self) -> &[f64] {
        &self.friction
    }
    /// External body forces (the seepage-force hook), N.
    pub fn external_forces(&self) -> &[DVec3] {
        &self.external_force
    }
    /// Fixity flags.
    pub fn fixities(&self) -> &[Fixity] {
        &self.fixity
    }
    /// Contact forces of the last step, N (sum over sphere and wall contacts).
    pub fn contact_forces(&self) -> &[DVec3] {
        &self.force
    }
    /// Contact moments of the last step, N·m.
    pub fn contact_torques(&self) -> &[DVec3] {
        &self.torque
    }

    /// Volume of particle `i`, m³.
    pub fn volume(&self, i: usize) -> f64 {
        let r = self.radius[i];
        4.0 / 3.0 * std::f64::consts::PI * r * r * r
    }
}

pub(crate) fn check_friction(index: usize, value: f64) -> Result<(), DemError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(DemError::InvalidFriction {
            owner: format!("particle {index}"),
            value,
        })
    }
}

pub(crate) fn check_vector(index: usize, what: &'static str, v: DVec3) -> Result<(), DemError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(DemError::NonFiniteVector {
            owner: format!("particle {index}"),
            what,
            value: v.to_array(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(r: f64) -> ParticleSpec {
        ParticleSpec {
            position_m: DVec3::ZERO,
            radius_m: r,
            density_kg_per_m3: 1600.0,
            friction: 0.5,
        }
    }

    #[test]
    fn mass_and_inertia_of_a_solid_sphere() {
        let mut p = ParticleSet::new();
        p.push(spec(0.5)).unwrap();
        let m = 1600.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.125;
        assert!((p.masses()[0] - m).abs() < 1e-9 * m);
        assert!((p.inertias()[0] - 0.4 * m * 0.25).abs() < 1e-9 * m);
    }

    #[test]
    fn bad_values_are_refused_with_the_value_named() {
        let mut p = ParticleSet::new();
        for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = p.push(spec(r)).unwrap_err();
            assert!(matches!(e, DemError::InvalidRadius { index: 0, .. }), "{e}");
        }
        let e = p
            .push(ParticleSpec {
                density_kg_per_m3: 0.0,
                ..spec(1.0)
            })
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "particle 0: density (kg/m^3) 0 is not a finite positive number; give a value > 0"
        );
        let e = p
            .push(ParticleSpec {
                friction: -0.1,
                ..spec(1.0)
            })
            .unwrap_err();
        assert!(e.to_string().contains("friction coefficient -0.1"), "{e}");
        let e = p
            .push(ParticleSpec {
                position_m: DVec3::new(0.0, f64::NAN, 0.0),
                ..spec(1.0)
            })
            .unwrap_err();
        assert!(e.to_string().contains("position has a non-finite"), "{e}");
        assert!(p.is_empty());
    }
}
