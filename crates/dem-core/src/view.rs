//! Read-only views of the contact network and the energy of the system.
//!
//! The moisture model (hydro) needs, for every touching pair, the two particles, the
//! contact point, the branch lengths L_ic and L_jc from each centre to the contact
//! point (the paper's eq. 4), the normal and the overlap. [`ContactInfo`] is that
//! record; [`crate::World::contacts`] yields one per touching pair, in a fixed order
//! (by i, then j).

use glam::DVec3;

/// One touching sphere pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactInfo {
    /// The lower index.
    pub i: usize,
    /// The higher index.
    pub j: usize,
    /// Contact point, m (the middle of the overlap).
    pub point_m: DVec3,
    /// Unit normal from i to j.
    pub normal: DVec3,
    /// Overlap δ = rᵢ + rⱼ − |xⱼ − xᵢ|, m.
    pub overlap_m: f64,
    /// Distance from i's centre to the contact point, L_ic = rᵢ − δ/2, m.
    pub l_ic_m: f64,
    /// Distance from j's centre to the contact point, L_jc = rⱼ − δ/2, m.
    pub l_jc_m: f64,
    /// Force on i from j in the last step, N (the elastic part: the springs at the
    /// current overlap and stored shear displacement, without the dashpots).
    pub force_on_i_n: DVec3,
    /// The stored shear displacement u_s, m.
    pub shear_m: DVec3,
    /// Whether the pair is bonded.
    pub bonded: bool,
}

/// One touching sphere–wall pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallContactInfo {
    /// The particle.
    pub particle: usize,
    /// The wall.
    pub wall: crate::WallId,
    /// The facet the contact is on.
    pub triangle: u32,
    /// Contact point on the wall, m.
    pub point_m: DVec3,
    /// Unit normal from the wall to the particle's centre.
    pub normal: DVec3,
    /// Overlap, m.
    pub overlap_m: f64,
    /// Force on the particle in the last step, N.
    pub force_on_particle_n: DVec3,
    /// Whether the contact is bonded.
    pub bonded: bool,
}

/// Energies of the system, J.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energy {
    /// Translational and rotational kinetic energy, J (from the stored half-step
    /// velocities).
    pub kinetic_j: f64,
    /// Gravitational potential −Σ m g·x, J (zero at the origin).
    pub gravitational_j: f64,
    /// Elastic energy in the contact springs, Σ k_n δ²/2 + k_s|u_s|²/2, J.
    pub elastic_j: f64,
}

impl Energy {
    /// The sum of the three.
    pub fn total_j(&self) -> f64 {
        self.kinetic_j + self.gravitational_j + self.elastic_j
    }
}
