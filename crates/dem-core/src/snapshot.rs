//! A world's state as two flat arrays of numbers, and back: what a cache on disk needs
//! to continue a run exactly where it stopped.
//!
//! [`World::state`] writes everything a step reads or carries forward — the particles'
//! arrays (positions, velocities, spins, radii, masses, inertias, friction, external
//! forces, fixities, the last step's forces and moments), the neighbour list with every
//! contact's shear spring, rolling moment and bond flag, the wall contacts with theirs,
//! the walls' offsets, velocities and last forces, the clock, the time step and the
//! flags — into a [`WorldState`]: `reals` (f64, bit for bit) and `ints` (u64).
//! [`World::restore_state`] reads it back into a world built the same way (the same
//! particles added in the same order, the same walls and contact model): stepping the
//! restored world then gives the same numbers, to the bit, as stepping the original.
//! The geometry of the walls and the contact model are not in the state; a state read
//! into a world with another particle count or other walls is refused, naming what
//! differs. The layout is private to this module and carries its version.

use crate::contact_sphere_trimesh::WallContact;
use crate::error::DemError;
use crate::particles::Fixity;
use crate::world::World;
use geometry::TriangleFeature;
use glam::DVec3;

/// The layout's version: the first integer of every state.
const VERSION: u64 = 1;

/// A world's state as plain numbers ([`World::state`], [`World::restore_state`]).
#[derive(Debug, Clone, PartialEq)]
pub struct WorldState {
    /// Every real number, in the layout's order.
    pub reals: Vec<f64>,
    /// Every count, index and flag, in the layout's order.
    pub ints: Vec<u64>,
}

#[derive(Default)]
struct Writer {
    reals: Vec<f64>,
    ints: Vec<u64>,
}

impl Writer {
    fn real(&mut self, x: f64) {
        self.reals.push(x);
    }
    fn vec3(&mut self, v: DVec3) {
        self.reals.extend_from_slice(&v.to_array());
    }
    fn int(&mut self, n: u64) {
        self.ints.push(n);
    }
    fn reals(&mut self, xs: &[f64]) {
        self.int(xs.len() as u64);
        self.reals.extend_from_slice(xs);
    }
    fn vec3s(&mut self, vs: &[DVec3]) {
        self.int(vs.len() as u64);
        vs.iter().for_each(|&v| self.vec3(v));
    }
    fn ints<T: Copy + Into<u64>>(&mut self, ns: &[T]) {
        self.int(ns.len() as u64);
        self.ints.extend(ns.iter().map(|&n| n.into()));
    }
}

struct Reader<'a> {
    s: &'a WorldState,
    r: usize,
    i: usize,
}

fn bad(what: impl Into<String>) -> DemError {
    DemError::InvalidState(what.into())
}

impl Reader<'_> {
    fn real(&mut self) -> Result<f64, DemError> {
        let x = *self
            .s
            .reals
            .get(self.r)
            .ok_or_else(|| bad("the state ends early (reals)"))?;
        self.r += 1;
        Ok(x)
    }
    fn vec3(&mut self) -> Result<DVec3, DemError> {
        Ok(DVec3::new(self.real()?, self.real()?, self.real()?))
    }
    fn int(&mut self) -> Result<u64, DemError> {
        let n = *self
            .s
            .ints
            .get(self.i)
            .ok_or_else(|| bad("the state ends early (integers)"))?;
        self.i += 1;
        Ok(n)
    }
    fn len(&mut self, what: &str, expected: Option<usize>) -> Result<usize, DemError> {
        let n = self.int()?;
        let left = (self.s.reals.len() - self.r) + (self.s.ints.len() - self.i);
        if n as usize > left {
            return Err(bad(format!(
                "{what}: a length of {n} is longer than the state"
            )));
        }
        let n = n as usize;
        if let Some(e) = expected.filter(|&e| e != n) {
            return Err(bad(format!(
                "{what}: the state has {n} and the world {e}; it was saved from another world"
            )));
        }
        Ok(n)
    }
    fn reals(&mut self, what: &str, expected: Option<usize>) -> Result<Vec<f64>, DemError> {
        let n = self.len(what, expected)?;
        (0..n).map(|_| self.real()).collect()
    }
    fn vec3s(&mut self, what: &str, expected: Option<usize>) -> Result<Vec<DVec3>, DemError> {
        let n = self.len(what, expected)?;
        (0..n).map(|_| self.vec3()).collect()
    }
    fn ints<T: TryFrom<u64>>(
        &mut self,
        what: &str,
        expected: Option<usize>,
    ) -> Result<Vec<T>, DemError> {
        let n = self.len(what, expected)?;
        (0..n)
            .map(|_| {
                let v = self.int()?;
                T::try_from(v).map_err(|_| bad(format!("{what}: {v} is out of range")))
            })
            .collect()
    }
    fn flag(&mut self, what: &str) -> Result<bool, DemError> {
        match self.int()? {
            0 => Ok(false),
            1 => Ok(true),
            v => Err(bad(format!("{what}: {v} is not a flag (0 or 1)"))),
        }
    }
}

fn feature_code(f: TriangleFeature) -> u64 {
    match f {
        TriangleFeature::Face => 0,
        TriangleFeature::Edge(k) => 1 + k as u64,
        TriangleFeature::Vertex(k) => 4 + k as u64,
    }
}

fn feature_of(code: u64) -> Result<TriangleFeature, DemError> {
    match code {
        0 => Ok(TriangleFeature::Face),
        1..=3 => Ok(TriangleFeature::Edge(code as u8 - 1)),
        4..=6 => Ok(TriangleFeature::Vertex(code as u8 - 4)),
        _ => Err(bad(format!("wall contact feature {code} is not 0..=6"))),
    }
}

impl World {
    /// The world's state as plain numbers (see the module doc).
    pub fn state(&self) -> WorldState {
        let mut w = Writer::default();
        w.int(VERSION);
        let p = &self.particles;
        w.vec3s(&p.position);
        w.vec3s(&p.velocity);
        w.vec3s(&p.angular_velocity);
        w.reals(&p.radius);
        w.reals(&p.mass);
        w.reals(&p.inertia);
        w.reals(&p.friction);
        w.vec3s(&p.external_force);
        let fix: Vec<u64> = p
            .fixity
            .iter()
            .map(|f| f.translation as u64 | (f.rotation as u64) << 1)
            .collect();
        w.ints(&fix);
        w.vec3s(&p.force);
        w.vec3s(&p.torque);
        let l = &self.list;
        w.ints(&l.start);
        w.ints(&l.j);
        w.vec3s(&l.shear);
        w.vec3s(&l.roll);
        w.ints(&l.bond);
        w.vec3s(&l.ref_pos);
        w.vec3s(&l.ref_wall_offset);
        w.real(l.skin);
        w.ints(&l.wall_start);
        let cand: Vec<u64> = l
            .wall_cand
            .iter()
            .map(|&(wall, tri)| (wall as u64) << 32 | tri as u64)
            .collect();
        w.ints(&cand);
        w.ints(&l.bounds);
        w.ints(&l.chunk_of);
        w.int(l.valid as u64);
        w.int(self.wall_contacts.len() as u64);
        for c in &self.wall_contacts {
            w.int(c.particle as u64);
            w.int(c.wall as u64);
            w.int(c.tri as u64);
            w.int(feature_code(c.feature));
            w.int(c.bonded as u64);
            w.vec3(c.point);
            w.vec3(c.normal);
            w.real(c.overlap);
            w.vec3(c.shear);
            w.vec3(c.roll);
            w.vec3(c.force);
        }
        w.int(self.walls.len() as u64);
        for wall in &self.walls {
            w.vec3(wall.offset);
            w.vec3(wall.velocity);
            w.vec3(wall.force);
            w.vec3s(&wall.group_force);
        }
        let s = &self.stats;
        w.real(s.unbalanced_sum);
        w.real(s.unbalanced_max);
        w.real(s.contact_force_sum);
        for n in [
            s.free_count,
            s.contact_count,
            s.wall_contact_count,
            s.bond_count,
            s.wall_bond_count,
        ] {
            w.int(n as u64);
        }
        let q = &self.params;
        w.real(q.dt_s);
        w.vec3(q.gravity_m_per_s2);
        w.real(q.local_damping);
        w.real(q.skin_fraction_of_min_radius);
        w.real(q.time_step_safety);
        w.real(self.time_s);
        w.int(self.step_count);
        w.int(self.dt_checked as u64);
        w.real(self.last_max_disp2);
        w.real(self.r_min);
        w.real(self.strength_factor);
        w.int(self.bonding as u64);
        WorldState {
            reals: w.reals,
            ints: w.ints,
        }
    }

    /// Reads `state` (from [`World::state`]) into this world, which must have been
    /// built the same way: the same particle count and the same walls (their facet
    /// groups). Nothing is changed when the state is refused.
    pub fn restore_state(&mut self, state: &WorldState) -> Result<(), DemError> {
        let mut r = Reader {
            s: state,
            r: 0,
            i: 0,
        };
        let v = r.int()?;
        if v != VERSION {
            return Err(bad(format!(
                "layout version {v}, this build reads version {VERSION}"
            )));
        }
        let n = Some(self.particles.len());
        let mut p = self.particles.clone();
        p.position = r.vec3s("particle positions", n)?;
        p.velocity = r.vec3s("particle velocities", n)?;
        p.angular_velocity = r.vec3s("particle angular velocities", n)?;
        p.radius = r.reals("particle radii", n)?;
        p.mass = r.reals("particle masses", n)?;
        p.inertia = r.reals("particle inertias", n)?;
        p.friction = r.reals("particle friction", n)?;
        p.external_force = r.vec3s("external forces", n)?;
        p.fixity = r
            .ints::<u64>("fixities", n)?
            .into_iter()
            .map(|f| Fixity {
                translation: f & 1 != 0,
                rotation: f & 2 != 0,
            })
            .collect();
        p.force = r.vec3s("particle forces", n)?;
        p.torque = r.vec3s("particle moments", n)?;
        let mut l = self.list.clone();
        l.start = r.ints("neighbour rows", None)?;
        l.j = r.ints("neighbour entries", None)?;
        let pairs = Some(l.j.len());
        l.shear = r.vec3s("shear springs", pairs)?;
        l.roll = r.vec3s("rolling moments", None)?;
        l.bond = r
            .ints::<u64>("bond flags", None)?
            .into_iter()
            .map(|b| b != 0)
            .collect();
        l.ref_pos = r.vec3s("list reference positions", None)?;
        l.ref_wall_offset = r.vec3s("list wall offsets", Some(self.walls.len()))?;
        l.skin = r.real()?;
        l.wall_start = r.ints("wall candidate rows", None)?;
        l.wall_cand = r
            .ints::<u64>("wall candidates", None)?
            .into_iter()
            .map(|c| ((c >> 32) as u16, c as u32))
            .collect();
        l.bounds = r.ints("chunk bounds", None)?;
        l.chunk_of = r.ints("chunks", None)?;
        l.valid = r.flag("list valid")?;
        // Every index the step will follow must lie in range.
        let np = self.particles.len();
        let rows_ok = |start: &[u32], len: usize| {
            start.len() == np + 1
                && start.windows(2).all(|w| w[0] <= w[1])
                && start.last().is_some_and(|&e| e as usize == len)
        };
        if l.valid
            && !(rows_ok(&l.start, l.j.len())
                && rows_ok(&l.wall_start, l.wall_cand.len())
                && l.j.iter().all(|&j| (j as usize) < np)
                && l.wall_cand.iter().all(|&(w, t)| {
                    self.walls
                        .get(w as usize)
                        .is_some_and(|wall| (t as usize) < wall.triangles.len())
                })
                && l.chunk_of.len() == np
                && l.ref_pos.len() == np)
        {
            return Err(bad(
                "the neighbour list does not fit this world's particles and walls",
            ));
        }
        let contacts = r.len("wall contacts", None)?;
        let mut wc = Vec::with_capacity(contacts);
        for _ in 0..contacts {
            let (particle, wall, tri) = (r.int()?, r.int()?, r.int()?);
            let feature = feature_of(r.int()?)?;
            let bonded = r.flag("wall contact bonded")?;
            let ok = (particle as usize) < np
                && self
                    .walls
                    .get(wall as usize)
                    .is_some_and(|w| (tri as usize) < w.triangles.len());
            if !ok {
                return Err(bad(format!(
                    "wall contact of particle {particle} on wall {wall}, triangle {tri}: \
                     not in this world"
                )));
            }
            wc.push(WallContact {
                particle: particle as u32,
                wall: wall as u16,
                tri: tri as u32,
                feature,
                point: r.vec3()?,
                normal: r.vec3()?,
                overlap: r.real()?,
                shear: r.vec3()?,
                roll: r.vec3()?,
                force: r.vec3()?,
                bonded,
            });
        }
        r.len("walls", Some(self.walls.len()))?;
        let mut walls = Vec::with_capacity(self.walls.len());
        for wall in &self.walls {
            let offset = r.vec3()?;
            let velocity = r.vec3()?;
            let force = r.vec3()?;
            let groups = r.vec3s(
                &format!("facet groups of wall `{}`", wall.name),
                Some(wall.group_force.len()),
            )?;
            walls.push((offset, velocity, force, groups));
        }
        let mut stats = self.stats;
        stats.unbalanced_sum = r.real()?;
        stats.unbalanced_max = r.real()?;
        stats.contact_force_sum = r.real()?;
        stats.free_count = r.int()? as usize;
        stats.contact_count = r.int()? as usize;
        stats.wall_contact_count = r.int()? as usize;
        stats.bond_count = r.int()? as usize;
        stats.wall_bond_count = r.int()? as usize;
        let mut params = self.params;
        params.dt_s = r.real()?;
        params.gravity_m_per_s2 = r.vec3()?;
        params.local_damping = r.real()?;
        params.skin_fraction_of_min_radius = r.real()?;
        params.time_step_safety = r.real()?;
        params.validate()?;
        let time_s = r.real()?;
        let step_count = r.int()?;
        let dt_checked = r.flag("time step checked")?;
        let last_max_disp2 = r.real()?;
        let r_min = r.real()?;
        let strength_factor = r.real()?;
        let bonding = r.flag("bonding")?;
        if r.r != state.reals.len() || r.i != state.ints.len() {
            return Err(bad("the state has numbers left over after its last field"));
        }
        // Everything read and checked: now the world changes.
        self.particles = p;
        self.list = l;
        self.wall_contacts = wc;
        for (wall, (offset, velocity, force, groups)) in self.walls.iter_mut().zip(walls) {
            wall.offset = offset;
            wall.velocity = velocity;
            wall.force = force;
            wall.group_force = groups;
        }
        self.stats = stats;
        self.params = params;
        self.time_s = time_s;
        self.step_count = step_count;
        self.dt_checked = dt_checked;
        self.last_max_disp2 = last_max_disp2;
        self.r_min = r_min;
        self.strength_factor = strength_factor;
        self.bonding = bonding;
        self.scratch.fit(self.list.chunk_count());
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ContactModel, IntegrationParameters, ParticleSpec, TriMeshWall, WallMaterial};

    fn sphere(x: DVec3) -> ParticleSpec {
        ParticleSpec {
            position_m: x,
            radius_m: 0.1,
            density_kg_per_m3: 2000.0,
            friction: 0.5,
        }
    }

    /// Spheres dropped on a floor, stepped `steps`: rolling resistance, and bonds made
    /// in the first half of the steps, so that every history the state carries is
    /// there.
    fn world(n: usize, steps: u64) -> World {
        let mut model = ContactModel::linear(1e6, 1e6);
        model.rolling_resistance = 0.3;
        model.bond = crate::BondStrength {
            tensile_pa: 1e4,
            shear_pa: 1e4,
            to_walls: true,
        };
        let mut w = World::new(model, IntegrationParameters::default()).unwrap();
        let floor = TriMeshWall::quad(
            "floor",
            DVec3::new(-5.0, -5.0, 0.0),
            DVec3::X * 10.0,
            DVec3::Y * 10.0,
            WallMaterial {
                kn_n_per_m: 1e6,
                ks_n_per_m: 1e6,
                friction: 0.5,
                normal_damping_ratio: 0.0,
            },
        )
        .unwrap();
        w.add_wall(floor).unwrap();
        for k in 0..n {
            let x = DVec3::new(
                0.199 * (k % 5) as f64,
                0.199 * (k / 5 % 5) as f64,
                0.1 + 0.199 * (k / 25) as f64,
            );
            w.add_particle(sphere(x)).unwrap();
        }
        let dt = w.recommended_time_step();
        w.set_time_step(dt).unwrap();
        w.set_bonding(true).unwrap();
        w.run(steps / 2).unwrap();
        w.set_bonding(false).unwrap();
        w.run(steps - steps / 2).unwrap();
        w
    }

    #[test]
    fn a_restored_world_steps_as_the_original_to_the_bit() {
        let mut a = world(60, 300);
        let state = a.state();
        let mut b = world(60, 0);
        b.restore_state(&state).unwrap();
        assert_eq!(b.state(), state);
        a.run(500).unwrap();
        b.run(500).unwrap();
        same(&a.state(), &b.state());
        assert!(a.contact_count() > 0);
        assert!(a.bond_count() > 0, "no bond in the state");
        assert!(a.wall_bond_count() > 0, "no wall bond in the state");
    }

    /// Equal to the bit, or the first number that differs.
    fn same(a: &WorldState, b: &WorldState) {
        assert_eq!(a.ints.len(), b.ints.len());
        assert_eq!(a.reals.len(), b.reals.len());
        if let Some(k) = (0..a.ints.len()).find(|&k| a.ints[k] != b.ints[k]) {
            panic!("integer {k} differs: {} against {}", a.ints[k], b.ints[k]);
        }
        if let Some(k) = (0..a.reals.len()).find(|&k| a.reals[k].to_bits() != b.reals[k].to_bits())
        {
            panic!(
                "real {k} of {} differs: {:e} against {:e}",
                a.reals.len(),
                a.reals[k],
                b.reals[k]
            );
        }
    }

    #[test]
    fn a_state_of_another_world_or_cut_short_is_refused_and_changes_nothing() {
        let state = world(60, 100).state();
        let mut other = world(59, 0);
        let before = other.state();
        let e = other.restore_state(&state).unwrap_err().to_string();
        assert!(
            e.contains("particle positions: the state has 60 and the world 59"),
            "{e}"
        );
        assert_eq!(other.state(), before);
        let mut same = world(60, 0);
        let mut cut = state.clone();
        cut.reals.truncate(cut.reals.len() - 1);
        let e = same.restore_state(&cut).unwrap_err().to_string();
        assert!(e.contains("ends early"), "{e}");
        let mut newer = state;
        newer.ints[0] = VERSION + 1;
        let e = same.restore_state(&newer).unwrap_err().to_string();
        assert!(e.contains("layout version"), "{e}");
    }
}
