//! The time step: an explicit, ordered pipeline of stages over explicit data.
//!
//! [`World::step`] runs, in this order:
//!
//! 1. **neighbours** — if any particle or wall has moved more than half the skin
//!    since the last build, rebuild the Verlet lists and the wall candidate lists
//!    (`neighbour_list.rs`), carrying contact histories over;
//! 2. **contacts** — detect sphere–wall contacts on the candidate facets with the
//!    one-touch-once feature rule and carry their histories
//!    (`contact_sphere_trimesh.rs`);
//! 3. **forces** — sphere–sphere forces over the half list
//!    (`contact_sphere_sphere.rs`; overlap detection is fused into this loop) and
//!    sphere–wall forces, with the world's contact law: one match on
//!    [`crate::ElasticLaw`] per step picks a loop monomorphised for the
//!    [`crate::PairLaw`] (`contact_law.rs`); wall resultants per wall and per facet
//!    group;
//! 4. **integration** — gravity, external forces, local damping, leapfrog update of
//!    velocities and positions (`integrate.rs`), wall translation, and the checks:
//!    a non-finite state or a particle that moved more than half the smallest radius
//!    in one step is an instability and ends the step with a [`StepError`].
//!
//! Each stage is timed into [`crate::Counters`].
//!
//! **Strength reduction.** The forces stage divides every contact's friction
//! coefficient (sphere–sphere and sphere–wall), both bond strengths and the contact
//! cohesion by the world's strength factor F ([`World::set_strength_factor`], 1 by default); rolling
//! resistance and stiffnesses are not reduced.
//!
//! **Parallelism and determinism.** [`World::run`] takes its steps in one team
//! session (`team.rs`): the current rayon pool's workers stay awake between the
//! stages and hand out each stage's chunks, every worker first taking its own share
//! so that a chunk's particles stay with one core from stage to stage. The
//! force loop is cut into chunks of the particle index range
//! (`neighbour_list.rs`, a cut that depends on the list only): a chunk adds the forces
//! of its pairs directly to its own particles and defers the reactions on particles of
//! later chunks to per-target buckets, which are then added by target chunk in chunk
//! order. Every sum is therefore taken in the same order whatever the number of
//! threads: results are **bitwise identical on 1 and on N threads**.

use crate::contact_hertz_mindlin::HertzMindlinLaw;
use crate::contact_law::{LinearLaw, PairLaw};
use crate::contact_sphere_sphere::{pair_force, pair_moment, PairStep};
use crate::contact_sphere_trimesh::{self, detect, Hit, WallContact, WallLaw};
use crate::error::StepError;
use crate::integrate::{integrate_block, BlockStats, IntegrateInput};
use crate::neighbour_list::chunks_for;
use crate::params::ElasticLaw;
use crate::team::{with_team, Team};
use crate::world::{StepStats, World};
use glam::DVec3;
use std::time::Instant;

/// Reaction deferred to a particle of a later chunk: (particle, force, moment).
type Deferred = (u32, DVec3, DVec3);

/// Per-chunk scratch buffers, kept between steps to avoid allocation.
#[derive(Debug, Clone, Default)]
pub(crate) struct ChunkScratch {
    /// Deferred reactions, bucketed by target chunk.
    deferred: Vec<Vec<Deferred>>,
    hits: Vec<Hit>,
    keep: Vec<bool>,
    wall_contacts: Vec<WallContact>,
    force_sum: f64,
    contacts: usize,
    bonds: usize,
}

/// One chunk's share of the force stage: its particles' force and torque, its
/// list entries' histories, its wall contacts and its scratch.
struct ForceChunk<'a> {
    f: &'a mut [DVec3],
    t: &'a mut [DVec3],
    shear: &'a mut [DVec3],
    wc: &'a mut [WallContact],
    roll: &'a mut [DVec3],
    bond_flag: &'a mut [bool],
    sc: &'a mut ChunkScratch,
}

/// Scratch owned by the pipeline; the state is in [`World`].
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    chunks: Vec<ChunkScratch>,
}

impl Scratch {
    /// One chunk's scratch per chunk of the neighbour list, each with a deferred list
    /// per chunk: after every rebuild, and after a state is restored.
    pub(crate) fn fit(&mut self, chunks: usize) {
        self.chunks.resize_with(chunks, ChunkScratch::default);
        for c in self.chunks.iter_mut() {
            c.deferred.resize_with(chunks, Vec::new);
        }
    }
}

/// Splits `data` into the consecutive pieces `bounds[c]..bounds[c+1]`.
fn split_by<'a, T>(mut data: &'a mut [T], bounds: &[usize]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(bounds.len().saturating_sub(1));
    for w in bounds.windows(2) {
        let (a, rest) = data.split_at_mut(w[1] - w[0]);
        out.push(a);
        data = rest;
    }
    out
}

impl World {
    /// Advances the world by one time step. Returns an error, and leaves the state as
    /// the failed step left it, when the step is unstable (or when the time step set
    /// with [`World::set_time_step`] has become larger than the critical estimate,
    /// e.g. after particles were added).
    pub fn step(&mut self) -> Result<(), StepError> {
        self.run(1)
    }

    /// Takes `n` steps, stopping at the first error. The steps run in one team
    /// session (`team.rs`): the pool's workers stay with this world until the call
    /// returns, so prefer one call of `run(n)` to `n` calls of [`World::step`]. The
    /// team has no more members than the force loop has chunks (one per 1 024
    /// particles): a world of fewer than 2 048 particles runs on the calling thread
    /// alone and leaves the other cores to other work.
    pub fn run(&mut self, n: u64) -> Result<(), StepError> {
        if n == 0 {
            return Ok(());
        }
        with_team(chunks_for(self.len()), |team| {
            for _ in 0..n {
                self.step_with(team)?;
            }
            Ok(())
        })
    }

    fn step_with(&mut self, team: &Team<'_>) -> Result<(), StepError> {
        if self.dt_checked && !self.list.valid {
            let limit = self.critical_time_step();
            if self.params.dt_s > limit {
                return Err(StepError::TimeStepAboveLimit {
                    dt_s: self.params.dt_s,
                    limit_s: limit,
                });
            }
        }
        let t0 = Instant::now();
        self.stage_neighbours(team);
        let t1 = Instant::now();
        self.stage_contacts(team);
        let t2 = Instant::now();
        self.stage_forces(team);
        let t3 = Instant::now();
        let result = self.stage_integration(team);
        let t4 = Instant::now();
        let c = &mut self.counters;
        c.neighbours += t1 - t0;
        c.contacts += t2 - t1;
        c.forces += t3 - t2;
        c.integration += t4 - t3;
        c.steps += 1;
        self.step_count += 1;
        self.time_s += self.params.dt_s;
        result
    }

    /// The skin, m.
    fn skin(&self) -> f64 {
        if self.r_min.is_finite() {
            self.params.skin_fraction_of_min_radius * self.r_min
        } else {
            0.0
        }
    }

    fn stage_neighbours(&mut self, team: &Team<'_>) {
        // The integration stage measured the largest displacement since the build.
        let max_disp2 = self.scratch_max_disp2();
        if self.list.needs_rebuild(max_disp2, &self.walls) {
            let skin = self.skin();
            let p = &self.particles;
            let bonds = self.model.bond.any();
            // Rolling moments are stored for rolling resistance and for bond bending.
            let rolling = self.model.rolling_resistance != 0.0 || bonds;
            self.list.rebuild(
                team,
                &p.position,
                &p.radius,
                &self.walls,
                skin,
                rolling,
                bonds,
            );
            self.counters.rebuilds += 1;
            self.scratch.fit(self.list.chunk_count());
        }
    }

    fn scratch_max_disp2(&self) -> f64 {
        if !self.list.valid || self.list.ref_pos.len() != self.particles.len() {
            return f64::INFINITY;
        }
        self.last_max_disp2
    }

    fn stage_contacts(&mut self, team: &Team<'_>) {
        let list = &self.list;
        if list.wall_cand.is_empty() {
            self.wall_contacts.clear();
            return;
        }
        let p = &self.particles;
        let walls = &self.walls;
        let prev = &self.wall_contacts;
        let bounds = &list.bounds;
        team.for_each_mut(&mut self.scratch.chunks, |c, sc| {
            sc.wall_contacts.clear();
            let (a, b) = (bounds[c] as usize, bounds[c + 1] as usize);
            if list.wall_start[a] == list.wall_start[b] {
                return;
            }
            let mut pk = prev.partition_point(|w| (w.particle as usize) < a);
            for i in a..b {
                let (w0, w1) = (list.wall_start[i] as usize, list.wall_start[i + 1] as usize);
                let p0 = pk;
                while pk < prev.len() && prev[pk].particle as usize == i {
                    pk += 1;
                }
                if w0 == w1 {
                    continue;
                }
                detect(
                    i,
                    p.position[i],
                    p.radius[i],
                    &list.wall_cand[w0..w1],
                    walls,
                    &prev[p0..pk],
                    &mut sc.hits,
                    &mut sc.keep,
                    &mut sc.wall_contacts,
                );
            }
        });
        self.wall_contacts.clear();
        for sc in &self.scratch.chunks {
            self.wall_contacts.extend_from_slice(&sc.wall_contacts);
        }
    }

    /// The forces stage with the world's contact law: one match per step, then a
    /// loop monomorphised for the law.
    fn stage_forces(&mut self, team: &Team<'_>) {
        match self.model.law {
            ElasticLaw::Linear(s) => self.stage_forces_with(team, LinearLaw::new(&s)),
            ElasticLaw::HertzMindlin(h) => self.stage_forces_with(team, HertzMindlinLaw::new(&h)),
        }
    }

    fn stage_forces_with<L: PairLaw>(&mut self, team: &Team<'_>, contact_law: L) {
        let scale = 1.0 / self.strength_factor;
        let bond = self.model.bond;
        let law = PairStep {
            dt: self.params.dt_s,
            bond_tensile_pa: bond.tensile_pa * scale,
            bond_shear_pa: bond.shear_pa * scale,
            auto_bond: self.bonding && bond.any(),
            cohesion_pa: self.model.cohesion.stress_pa * scale,
        };
        let rule = self.model.friction_rule;
        let mu_r = self.model.rolling_resistance;
        let dt = self.params.dt_s;
        let wall_law = WallLaw {
            rule,
            mu_r,
            dt,
            strength_scale: scale,
            bond_shear_pa: if bond.to_walls {
                bond.shear_pa * scale
            } else {
                0.0
            },
            bond_tensile_pa: if bond.to_walls {
                bond.tensile_pa * scale
            } else {
                0.0
            },
            auto_bond: self.bonding && bond.any() && bond.to_walls,
            cohesion_pa: if self.model.cohesion.to_walls {
                self.model.cohesion.stress_pa * scale
            } else {
                0.0
            },
        };
        let bonds = bond.any();
        let list = &mut self.list;
        let p = &mut self.particles;
        let walls = &self.walls;
        let wall_laws: Vec<L::Wall> = walls
            .iter()
            .map(|w| contact_law.for_wall(&w.material))
            .collect();
        let bounds: Vec<usize> = list.bounds.iter().map(|&b| b as usize).collect();
        let entry_bounds: Vec<usize> = bounds.iter().map(|&b| list.start[b] as usize).collect();
        let wall_bounds: Vec<usize> = bounds
            .iter()
            .map(|&b| {
                self.wall_contacts
                    .partition_point(|c| (c.particle as usize) < b)
            })
            .collect();
        let forces = split_by(&mut p.force, &bounds);
        let torques = split_by(&mut p.torque, &bounds);
        let shears = split_by(&mut list.shear, &entry_bounds);
        let rolling = mu_r != 0.0 || bonds;
        let mut rolls = if rolling {
            split_by(&mut list.roll, &entry_bounds)
        } else {
            Vec::new()
        };
        rolls.resize_with(bounds.len() - 1, || &mut []);
        let mut bond_flags = if bonds {
            split_by(&mut list.bond, &entry_bounds)
        } else {
            Vec::new()
        };
        bond_flags.resize_with(bounds.len() - 1, || &mut []);
        let wcs = split_by(&mut self.wall_contacts, &wall_bounds);
        let (pos, vel, ang, rad, mass, fric) = (
            &p.position,
            &p.velocity,
            &p.angular_velocity,
            &p.radius,
            &p.mass,
            &p.friction,
        );
        let (start, jj, chunk_of) = (&list.start, &list.j, &list.chunk_of);
        let mut views: Vec<ForceChunk<'_>> = forces
            .into_iter()
            .zip(torques)
            .zip(shears)
            .zip(wcs)
            .zip(rolls)
            .zip(bond_flags)
            .zip(self.scratch.chunks.iter_mut())
            .map(
                |((((((f, t), shear), wc), roll), bond_flag), sc)| ForceChunk {
                    f,
                    t,
                    shear,
                    wc,
                    roll,
                    bond_flag,
                    sc,
                },
            )
            .collect();
        team.for_each_mut(&mut views, |c, v| {
            let ForceChunk {
                f,
                t,
                shear,
                wc,
                roll,
                bond_flag,
                sc,
            } = v;
            let (a, b) = (bounds[c], bounds[c + 1]);
            f.fill(DVec3::ZERO);
            t.fill(DVec3::ZERO);
            for d in sc.deferred.iter_mut() {
                d.clear();
            }
            let mut force_sum = 0.0;
            let mut contacts = 0usize;
            let mut bonded_count = 0usize;
            // Sphere–wall.
            for contact in wc.iter_mut() {
                let i = contact.particle as usize;
                let (fw, tw) = contact_sphere_trimesh::wall_force(
                    contact,
                    pos[i],
                    vel[i],
                    ang[i],
                    mass[i],
                    fric[i],
                    &walls[contact.wall as usize],
                    &wall_laws[contact.wall as usize],
                    &wall_law,
                    rad[i],
                );
                f[i - a] += fw;
                t[i - a] += tw;
                force_sum += fw.length();
            }
            // Sphere–sphere.
            let e_base = start[a] as usize;
            for i in a..b {
                let (xi, vi, wi, ri, mui) = (pos[i], vel[i], ang[i], rad[i], fric[i]);
                let mut fi = DVec3::ZERO;
                let mut ti = DVec3::ZERO;
                for e in start[i] as usize..start[i + 1] as usize {
                    let j = jj[e] as usize;
                    let mut no_bond = false;
                    let bonded = if bonds {
                        &mut bond_flag[e - e_base]
                    } else {
                        &mut no_bond
                    };
                    let Some(pf) = pair_force(
                        &contact_law,
                        &law,
                        xi,
                        pos[j],
                        ri,
                        rad[j],
                        vi,
                        vel[j],
                        wi,
                        ang[j],
                        rule.combine(mui, fric[j]) * scale,
                        || mass[i] * mass[j] / (mass[i] + mass[j]),
                        &mut shear[e - e_base],
                        bonded,
                    ) else {
                        if rolling {
                            roll[e - e_base] = DVec3::ZERO;
                        }
                        continue;
                    };
                    let (mut t_i, mut t_j) = (pf.t_i, pf.t_j);
                    if rolling {
                        let m = pair_moment(
                            &law,
                            pf.kt,
                            mu_r,
                            ri,
                            rad[j],
                            pf.n,
                            pf.fn_mag,
                            ang[j] - wi,
                            &mut roll[e - e_base],
                            bonded,
                        );
                        t_i -= m;
                        t_j += m;
                    }
                    fi += pf.f_i;
                    ti += t_i;
                    force_sum += pf.f_i.length();
                    contacts += 1;
                    bonded_count += *bonded as usize;
                    if j < b {
                        f[j - a] -= pf.f_i;
                        t[j - a] += t_j;
                    } else {
                        sc.deferred[chunk_of[j] as usize].push((j as u32, -pf.f_i, t_j));
                    }
                }
                f[i - a] += fi;
                t[i - a] += ti;
            }
            sc.force_sum = force_sum;
            sc.contacts = contacts;
            sc.bonds = bonded_count;
        });
        // Deferred reactions, by target chunk, taken in source-chunk order.
        let forces = split_by(&mut p.force, &bounds);
        let torques = split_by(&mut p.torque, &bounds);
        let scratch = &self.scratch.chunks;
        let mut targets: Vec<_> = forces.into_iter().zip(torques).collect();
        team.for_each_mut(&mut targets, |k, (f, t)| {
            let a = bounds[k];
            for sc in scratch.iter().take(k) {
                for &(j, fj, tj) in &sc.deferred[k] {
                    f[j as usize - a] += fj;
                    t[j as usize - a] += tj;
                }
            }
        });
        // Wall resultants, in contact order.
        for w in self.walls.iter_mut() {
            w.force = DVec3::ZERO;
            w.group_force.iter_mut().for_each(|g| *g = DVec3::ZERO);
        }
        for c in &self.wall_contacts {
            let w = &mut self.walls[c.wall as usize];
            w.force -= c.force;
            let g = w.groups[c.tri as usize] as usize;
            w.group_force[g] -= c.force;
        }
        let mut stats = StepStats {
            wall_contact_count: self.wall_contacts.len(),
            wall_bond_count: self.wall_contacts.iter().filter(|c| c.bonded).count(),
            ..StepStats::default()
        };
        for sc in &self.scratch.chunks {
            stats.contact_force_sum += sc.force_sum;
            stats.contact_count += sc.contacts;
            stats.bond_count += sc.bonds;
        }
        self.stats = stats;
    }

    fn stage_integration(&mut self, team: &Team<'_>) -> Result<(), StepError> {
        let dt = self.params.dt_s;
        let p = &mut self.particles;
        let input = IntegrateInput {
            force: &p.force,
            torque: &p.torque,
            external: &p.external_force,
            mass: &p.mass,
            inertia: &p.inertia,
            fixity: &p.fixity,
            ref_pos: &self.list.ref_pos,
            gravity: self.params.gravity_m_per_s2,
            alpha: self.params.local_damping,
            dt,
        };
        // The force stage's chunks, so each core integrates the particles whose
        // forces it has just summed.
        let bounds: Vec<usize> = self.list.bounds.iter().map(|&b| b as usize).collect();
        let mut blocks: Vec<_> = split_by(&mut p.position, &bounds)
            .into_iter()
            .zip(split_by(&mut p.velocity, &bounds))
            .zip(split_by(&mut p.angular_velocity, &bounds))
            .map(|((x, v), w)| (x, v, w, BlockStats::default()))
            .collect();
        team.for_each_mut(&mut blocks, |b, (x, v, w, stats)| {
            *stats = integrate_block(bounds[b], &input, x, v, w);
        });
        let s = blocks
            .into_iter()
            .map(|b| b.3)
            .fold(BlockStats::default(), BlockStats::combine);
        for w in self.walls.iter_mut() {
            w.offset += w.velocity * dt;
        }
        self.last_max_disp2 = s.max_disp2_since_build;
        self.stats.unbalanced_sum = s.unbalanced_sum;
        self.stats.unbalanced_max = s.unbalanced_max;
        self.stats.free_count = s.free_count;
        if let Some(i) = s.first_non_finite {
            self.last_max_disp2 = f64::INFINITY;
            return Err(StepError::NonFinite {
                step: self.step_count,
                particle: i,
                what: if self.particles.position[i].is_finite() {
                    "angular velocity"
                } else {
                    "position"
                },
            });
        }
        let limit = 0.5 * self.r_min;
        if s.max_step_disp2 > limit * limit {
            let dt_crit = self.critical_time_step();
            return Err(StepError::Runaway {
                step: self.step_count,
                particle: s.max_step_particle,
                moved_m: s.max_step_disp2.sqrt(),
                limit_m: limit,
                dt_s: dt,
                dt_crit_s: dt_crit,
                likely_cause: if dt > dt_crit {
                    "the time step is above the stability limit; use a smaller one"
                } else {
                    "the step is stable, so a force is far too large for the particles \
                     (an external force, or a sudden change of mass or stiffness)"
                },
            });
        }
        Ok(())
    }
}
