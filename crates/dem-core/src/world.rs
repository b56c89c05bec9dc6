//! The world: particles, walls, parameters and the state the pipeline carries from
//! step to step (neighbour lists with shear histories, wall contacts).

use crate::contact_hertz_mindlin::HertzMindlinLaw;
use crate::contact_law::{ContactLaw, LinearLaw, PairLaw};
use crate::contact_sphere_trimesh::WallContact;
use crate::counters::Counters;
use crate::error::DemError;
use crate::neighbour_list::NeighbourList;
use crate::params::{ContactModel, ElasticLaw, IntegrationParameters};
use crate::particles::{check_friction, check_vector, Fixity, ParticleSet, ParticleSpec};
use crate::pipeline::Scratch;
use crate::view::{ContactInfo, Energy, WallContactInfo};
use crate::wall::{TriMeshWall, WallId};
use glam::DVec3;

/// Statistics of the last step.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct StepStats {
    pub unbalanced_sum: f64,
    pub unbalanced_max: f64,
    pub free_count: usize,
    pub contact_force_sum: f64,
    pub contact_count: usize,
    pub wall_contact_count: usize,
    pub bond_count: usize,
    pub wall_bond_count: usize,
}

/// A DEM world. Cloning it saves the full state (positions, velocities, contact
/// histories), so a trial can start again from the same point.
#[derive(Debug, Clone)]
pub struct World {
    pub(crate) particles: ParticleSet,
    pub(crate) walls: Vec<TriMeshWall>,
    pub(crate) model: ContactModel,
    pub(crate) params: IntegrationParameters,
    pub(crate) list: NeighbourList,
    pub(crate) wall_contacts: Vec<WallContact>,
    pub(crate) counters: Counters,
    pub(crate) stats: StepStats,
    pub(crate) time_s: f64,
    pub(crate) step_count: u64,
    pub(crate) dt_checked: bool,
    pub(crate) scratch: Scratch,
    /// Largest displacement² since the last neighbour build, from the last step, m².
    pub(crate) last_max_disp2: f64,
    /// Smallest radius, m (infinite when empty).
    pub(crate) r_min: f64,
    /// Strength-reduction factor F: μ and bond strengths are divided by it.
    pub(crate) strength_factor: f64,
    /// Whether touching contacts become bonded.
    pub(crate) bonding: bool,
}

impl World {
    /// An empty world with the given contact model and integration parameters; both
    /// are checked.
    pub fn new(model: ContactModel, params: IntegrationParameters) -> Result<Self, DemError> {
        model.validate()?;
        params.validate()?;
        Ok(Self {
            particles: ParticleSet::new(),
            walls: Vec::new(),
            model,
            params,
            list: NeighbourList::default(),
            wall_contacts: Vec::new(),
            counters: Counters::default(),
            stats: StepStats::default(),
            time_s: 0.0,
            step_count: 0,
            dt_checked: true,
            scratch: Scratch::default(),
            last_max_disp2: f64::INFINITY,
            r_min: f64::INFINITY,
            strength_factor: 1.0,
            bonding: false,
        })
    }

    /// Adds a sphere; returns its index.
    pub fn add_particle(&mut self, spec: ParticleSpec) -> Result<usize, DemError> {
        let i = self.particles.push(spec)?;
        self.r_min = self.r_min.min(spec.radius_m);
        self.list.valid = false;
        Ok(i)
    }

    /// Adds a wall; returns its handle.
    pub fn add_wall(&mut self, wall: TriMeshWall) -> Result<WallId, DemError> {
        if self.walls.len() >= u16::MAX as usize {
            return Err(DemError::InvalidWall {
                wall: wall.name,
                reason: "too many walls (at most 65535)".into(),
            });
        }
        self.walls.push(wall);
        self.list.valid = false;
        Ok(WallId(self.walls.len() as u16 - 1))
    }

    /// The particles (read only).
    pub fn particles(&self) -> &ParticleSet {
        &self.particles
    }
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.particles.len()
    }
    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }
    /// The walls.
    pub fn walls(&self) -> &[TriMeshWall] {
        &self.walls
    }
    /// One wall.
    pub fn wall(&self, id: WallId) -> &TriMeshWall {
        &self.walls[id.0 as usize]
    }
    /// Sets a wall's translation velocity, m/s (a servo does this between steps).
    pub fn set_wall_velocity(
        &mut self,
        id: WallId,
        velocity_m_per_s: DVec3,
    ) -> Result<(), DemError> {
        if !velocity_m_per_s.is_finite() {
            return Err(DemError::NonFiniteVector {
                owner: format!("wall `{}`", self.walls[id.0 as usize].name),
                what: "velocity",
                value: velocity_m_per_s.to_array(),
            });
        }
        self.walls[id.0 as usize].velocity = velocity_m_per_s;
        Ok(())
    }
    /// The contact model.
    pub fn contact_model(&self) -> &ContactModel {
        &self.model
    }
    /// The integration parameters.
    pub fn params(&self) -> &IntegrationParameters {
        &self.params
    }
    /// Sets the local damping coefficient α in [0, 1).
    pub fn set_local_damping(&mut self, alpha: f64) -> Result<(), DemError> {
        let p = IntegrationParameters {
            local_damping: alpha,
            ..self.params
        };
        p.validate()?;
        self.params = p;
        Ok(())
    }
    /// Sets gravity, m/s².
    pub fn set_gravity(&mut self, g_m_per_s2: DVec3) -> Result<(), DemError> {
        let p = IntegrationParameters {
            gravity_m_per_s2: g_m_per_s2,
            ..self.params
        };
        p.validate()?;
        self.params = p;
        Ok(())
    }
    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }
    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step_count
    }
    /// Stage timers and event counts.
    pub fn counters(&self) -> &Counters {
        &self.counters
    }
    /// Resets the stage timers.
    pub fn reset_counters(&mut self) {
        self.counters.reset();
    }

    /// The critical time step estimate, s. Linear law: min over particles of
    /// √(m/k_max) and √(I/(k_s r²)), over the sphere–sphere and every wall's
    /// stiffness. Hertz–Mindlin: the smallest Rayleigh time
    /// (`contact_hertz_mindlin.rs`). Infinite for an empty world.
    pub fn critical_time_step(&self) -> f64 {
        let s = match &self.model.law {
            ElasticLaw::Linear(s) => s,
            ElasticLaw::HertzMindlin(h) => {
                return HertzMindlinLaw::new(h).critical_time_step_s(&self.particles)
            }
        };
        let mut kn = s.kn_n_per_m;
        let mut ks = s.ks_n_per_m;
        for w in &self.walls {
            kn = kn.max(w.material.kn_n_per_m);
            ks = ks.max(w.material.ks_n_per_m);
        }
        let p = &self.particles;
        let mut dt = f64::INFINITY;
        for i in 0..p.len() {
            let r = p.radius[i];
            let t = (p.mass[i] / kn.max(ks)).sqrt();
            let rot = (p.inertia[i] / (ks * r * r)).sqrt();
            dt = dt.min(t).min(rot);
        }
        dt
    }

    /// The critical step times the safety factor of the integration parameters, s.
    pub fn recommended_time_step(&self) -> f64 {
        self.critical_time_step() * self.params.time_step_safety
    }

    /// Sets the time step, s, refusing one above the critical estimate.
    pub fn set_time_step(&mut self, dt_s: f64) -> Result<(), DemError> {
        let p = IntegrationParameters {
            dt_s,
            ..self.params
        };
        p.validate()?;
        let limit = self.critical_time_step();
        if dt_s > limit {
            return Err(DemError::TimeStepAboveLimit {
                dt_s,
                limit_s: limit,
                suggested_s: limit * self.params.time_step_safety,
            });
        }
        self.params = p;
        self.dt_checked = true;
        Ok(())
    }

    /// Sets the time step without the stability check (for tests of instability
    /// detection, and for users who know better). [`World::step`] then catches a
    /// blow-up as a [`crate::StepError`] instead of refusing the step up front.
    pub fn set_time_step_unchecked(&mut self, dt_s: f64) -> Result<(), DemError> {
        let p = IntegrationParameters {
            dt_s,
            ..self.params
        };
        p.validate()?;
        self.params = p;
        self.dt_checked = false;
        Ok(())
    }

    /// The time step, s.
    pub fn time_step(&self) -> f64 {
        self.params.dt_s
    }

    /// Friction coefficients, for the coupling to set (checked on the next step
    /// only by the physics: keep them finite and ≥ 0; use [`World::set_friction`]
    /// for a checked write).
    pub fn frictions_mut(&mut self) -> &mut [f64] {
        &mut self.particles.friction
    }

    /// Sets one particle's friction coefficient, checked.
    pub fn set_friction(&mut self, i: usize, mu: f64) -> Result<(), DemError> {
        self.check_index(i)?;
        check_friction(i, mu)?;
        self.particles.friction[i] = mu;
        Ok(())
    }

    /// External body forces, N: the hook for seepage forces. They stay until changed.
    pub fn external_forces_mut(&mut self) -> &mut [DVec3] {
        &mut self.particles.external_force
    }

    /// Sets one particle's mass, kg (e.g. its weight with water); the moment of
    /// inertia follows as (2/5) m r².
    pub fn set_mass(&mut self, i: usize, mass_kg: f64) -> Result<(), DemError> {
        self.check_index(i)?;
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(DemError::InvalidMass {
                index: i,
                what: "mass (kg)",
                value: mass_kg,
            });
        }
        let r = self.particles.radius[i];
        self.particles.mass[i] = mass_kg;
        self.particles.inertia[i] = 0.4 * mass_kg * r * r;
        Ok(())
    }

    /// Sets one particle's velocity, m/s.
    pub fn set_velocity(&mut self, i: usize, v_m_per_s: DVec3) -> Result<(), DemError> {
        self.check_index(i)?;
        check_vector(i, "velocity", v_m_per_s)?;
        self.particles.velocity[i] = v_m_per_s;
        Ok(())
    }

    /// Sets one particle's angular velocity, rad/s.
    pub fn set_angular_velocity(&mut self, i: usize, w_rad_per_s: DVec3) -> Result<(), DemError> {
        self.check_index(i)?;
        check_vector(i, "angular velocity", w_rad_per_s)?;
        self.particles.angular_velocity[i] = w_rad_per_s;
        Ok(())
    }

    /// Moves one particle, m (contact histories with it are kept; the neighbour
    /// lists are rebuilt on the next step).
    pub fn set_position(&mut self, i: usize, x_m: DVec3) -> Result<(), DemError> {
        self.check_index(i)?;
        check_vector(i, "position", x_m)?;
        self.particles.position[i] = x_m;
        self.list.valid = false;
        Ok(())
    }

    /// Sets which motions of a particle are held.
    pub fn set_fixity(&mut self, i: usize, fixity: Fixity) -> Result<(), DemError> {
        self.check_index(i)?;
        self.particles.fixity[i] = fixity;
        Ok(())
    }

    fn check_index(&self, i: usize) -> Result<(), DemError> {
        if i < self.particles.len() {
            Ok(())
        } else {
            Err(DemError::NoSuchParticle {
                index: i,
                len: self.particles.len(),
            })
        }
    }

    /// Switches bonding on or off. While it is on, every touching contact (sphere–sphere,
    /// and sphere–wall when [`crate::BondStrength::to_walls`]) is bonded at each step,
    /// so bonds broken meanwhile form again; switched off, bonds only break. A
    /// model without bond strengths refuses it.
    pub fn set_bonding(&mut self, on: bool) -> Result<(), DemError> {
        if on && !self.model.bond.any() {
            return Err(DemError::InvalidContactParameter {
                field: "bond",
                value: 0.0,
                expected: "a bond tensile or shear strength > 0 before bonding is switched on",
            });
        }
        self.bonding = on;
        Ok(())
    }

    /// Sets the contact bonds' strengths from the next step on: bonds already made
    /// keep their flag and take the new strengths (a virtual test that shears one
    /// prepared sample at several bond strengths). The model's checks apply: the
    /// Hertz–Mindlin law refuses any strength, a negative or non-finite one is refused.
    pub fn set_bond_strength(&mut self, bond: crate::BondStrength) -> Result<(), DemError> {
        let model = ContactModel { bond, ..self.model };
        model.validate()?;
        self.model = model;
        Ok(())
    }

    /// Sets the contact cohesion from the next step on (a virtual test that shears one
    /// prepared sample at several cohesions); a negative or non-finite stress is
    /// refused by name.
    pub fn set_contact_cohesion(
        &mut self,
        cohesion: crate::ContactCohesion,
    ) -> Result<(), DemError> {
        let model = ContactModel {
            cohesion,
            ..self.model
        };
        model.validate()?;
        self.model = model;
        Ok(())
    }

    /// Whether bonding is on.
    pub fn bonding(&self) -> bool {
        self.bonding
    }

    /// Sets the strength-reduction factor F (> 0, 1 = full strength): every contact's
    /// friction coefficient, both bond strengths and the contact cohesion are divided by F from the next
    /// step on (see `pipeline.rs`).
    pub fn set_strength_factor(&mut self, f: f64) -> Result<(), DemError> {
        if !(f.is_finite() && f > 0.0) {
            return Err(DemError::InvalidContactParameter {
                field: "strength_factor",
                value: f,
                expected: "a finite factor > 0 (1 = full strength)",
            });
        }
        self.strength_factor = f;
        Ok(())
    }

    /// The strength-reduction factor F.
    pub fn strength_factor(&self) -> f64 {
        self.strength_factor
    }

    /// Number of bonded sphere pairs after the last step.
    pub fn bond_count(&self) -> usize {
        self.stats.bond_count
    }

    /// Number of bonded sphere–wall contacts after the last step.
    pub fn wall_bond_count(&self) -> usize {
        self.stats.wall_bond_count
    }

    /// Number of touching sphere pairs after the last step.
    pub fn contact_count(&self) -> usize {
        self.stats.contact_count
    }

    /// Number of sphere–wall contacts after the last step.
    pub fn wall_contact_count(&self) -> usize {
        self.wall_contacts.len()
    }

    /// Every touching or bonded sphere pair, by i then j, from the current positions
    /// and the stored shear displacements (a bonded pair apart has δ < 0).
    pub fn contacts(&self) -> Box<dyn Iterator<Item = ContactInfo> + '_> {
        match self.model.law {
            ElasticLaw::Linear(s) => Box::new(self.contacts_with(LinearLaw::new(&s))),
            ElasticLaw::HertzMindlin(h) => Box::new(self.contacts_with(HertzMindlinLaw::new(&h))),
        }
    }

    fn contacts_with<L: ContactLaw>(&self, law: L) -> impl Iterator<Item = ContactInfo> + '_ {
        let p = &self.particles;
        let l = &self.list;
        let n = if l.valid && l.start.len() == p.len() + 1 {
            p.len()
        } else {
            0
        };
        (0..n).flat_map(move |i| {
            (l.start[i] as usize..l.start[i + 1] as usize).filter_map(move |e| {
                let j = l.j[e] as usize;
                let d = p.position[j] - p.position[i];
                let dist = d.length();
                let (ri, rj) = (p.radius[i], p.radius[j]);
                let delta = ri + rj - dist;
                let bonded = l.bond.get(e).copied().unwrap_or(false);
                if (delta <= 0.0 && !bonded) || dist == 0.0 {
                    return None;
                }
                let normal = d / dist;
                let l_ic = ri - 0.5 * delta;
                let (fn_el, kt) = law.elastic(delta, ri * rj / (ri + rj));
                Some(ContactInfo {
                    i,
                    j,
                    point_m: p.position[i] + l_ic * normal,
                    normal,
                    overlap_m: delta,
                    l_ic_m: l_ic,
                    l_jc_m: rj - 0.5 * delta,
                    force_on_i_n: kt * l.shear[e] - fn_el * normal,
                    shear_m: l.shear[e],
                    bonded,
                })
            })
        })
    }

    /// Every sphere–wall contact, by particle.
    pub fn wall_contacts(&self) -> impl Iterator<Item = WallContactInfo> + '_ {
        self.wall_contacts.iter().map(|c| WallContactInfo {
            particle: c.particle as usize,
            wall: WallId(c.wall),
            triangle: c.tri,
            point_m: c.point,
            normal: c.normal,
            overlap_m: c.overlap,
            force_on_particle_n: c.force,
            bonded: c.bonded,
        })
    }

    /// Kinetic, gravitational and elastic energy, J.
    pub fn energy(&self) -> Energy {
        match self.model.law {
            ElasticLaw::Linear(s) => self.energy_with(LinearLaw::new(&s)),
            ElasticLaw::HertzMindlin(h) => self.energy_with(HertzMindlinLaw::new(&h)),
        }
    }

    fn energy_with<L: PairLaw>(&self, law: L) -> Energy {
        let p = &self.particles;
        let g = self.params.gravity_m_per_s2;
        let mut e = Energy::default();
        for i in 0..p.len() {
            e.kinetic_j += 0.5 * p.mass[i] * p.velocity[i].length_squared()
                + 0.5 * p.inertia[i] * p.angular_velocity[i].length_squared();
            e.gravitational_j -= p.mass[i] * g.dot(p.position[i]);
        }
        // A listed pair that neither touches nor is bonded carries no shear
        // displacement (the force loop resets it), so the contacts hold all of the
        // springs' energy.
        for c in self.contacts_with(law) {
            let (ri, rj) = (p.radius[c.i], p.radius[c.j]);
            let r_eff = ri * rj / (ri + rj);
            let (_, kt) = law.elastic(c.overlap_m, r_eff);
            let u2 = c.shear_m.length_squared();
            e.elastic_j += law.normal_energy_j(c.overlap_m, r_eff) + 0.5 * kt * u2;
        }
        for c in &self.wall_contacts {
            // The overlap from the current positions, not the one stored at detection.
            let wall = &self.walls[c.wall as usize];
            let wl = law.for_wall(&wall.material);
            let i = c.particle as usize;
            let [a, b, t] = wall.corners(c.tri);
            let (q, _) =
                crate::closest_point_triangle::closest_point_on_triangle(p.position[i], a, b, t);
            let overlap = (p.radius[i] - (p.position[i] - q).length()).max(0.0);
            let (_, kt) = wl.elastic(overlap, p.radius[i]);
            e.elastic_j +=
                wl.normal_energy_j(overlap, p.radius[i]) + 0.5 * kt * c.shear.length_squared();
        }
        e
    }
}
