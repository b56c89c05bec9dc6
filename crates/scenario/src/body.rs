//! The slope's body and its loose grains, for judging equilibrium and stability.
//!
//! When a scenario bonds its particles, the **body** is the particles joined to the
//! bed through a chain of intact bonds (every particle holding a bond, when nothing
//! bonds to the bed); the rest are **loose grains**: single grains whose bonds have
//! all broken and fragments whose bonds to the body have, ravelling down the face or
//! lying on it; not the slope. Without bonds every particle is the body.
//!
//! Equilibrium (DESIGN.md section 3, step 4) is judged on the body: its mean
//! unbalanced-force ratio (dem-core `unbalanced_force_over`, the mean contact force of
//! all contacts as the scale) must be at or below the target, and at most
//! [`MOVING_LOOSE_FRACTION`] of all particles may be loose grains still moving faster
//! than [`MOVING_SPEED_M_PER_S`]. A handful of grains rolling down a 60° face keep the
//! ratio of the whole set above any target for as long as they roll, although the
//! slope stands; a slope that sheds more than 1 % of itself is failing, whether it
//! goes as a bonded mass or grain by grain. The 1 % is strength reduction's default
//! displaced fraction (dem-core `strength_reduction.rs`).

use crate::record::MOVING_SPEED_M_PER_S;
use dem_core::{UnbalancedForce, World};

/// The largest fraction of all particles that may be loose and still moving for the
/// slope to count as in equilibrium.
pub const MOVING_LOOSE_FRACTION: f64 = 0.01;

/// The body and loose grains of one state.
#[derive(Debug, Clone)]
pub struct BodyState {
    /// The body's particles (every particle when the world has no bonds).
    pub body: Vec<usize>,
    /// Particles not in the body.
    pub loose: usize,
    /// Of those, how many move faster than [`MOVING_SPEED_M_PER_S`].
    pub loose_moving: usize,
    /// All particles moving faster than [`MOVING_SPEED_M_PER_S`].
    pub moving: usize,
    /// The ratios over the body.
    pub ratio: UnbalancedForce,
    /// The ratios over every particle.
    pub ratio_all: UnbalancedForce,
}

impl BodyState {
    /// True when the body is at or below `target` and few enough loose grains move.
    pub fn in_equilibrium(&self, target: f64, particles: usize) -> bool {
        self.ratio.mean_ratio <= target
            && self.loose_moving as f64 <= MOVING_LOOSE_FRACTION * particles as f64
    }
}

/// The body of a bonded world: the particles joined to the bed through a chain of
/// intact bonds (sphere–sphere bonds to a particle that holds a bed bond, and so on),
/// or every particle holding a bond when nothing bonds to the bed; `None` when that is
/// no particle. A fragment whose bonds to the rest have broken, rolling down the face
/// as a bonded pair or clump, is not the slope, however many bonds it keeps inside it;
/// nor is a single grain with none.
pub fn body_particles(world: &World) -> Option<Vec<usize>> {
    let n = world.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut bonded = vec![false; n];
    for c in world.contacts().filter(|c| c.bonded) {
        bonded[c.i] = true;
        bonded[c.j] = true;
        let (a, b) = (root(&mut parent, c.i), root(&mut parent, c.j));
        if a != b {
            parent[a.max(b)] = a.min(b);
        }
    }
    let mut anchored = vec![false; n];
    let mut bed_bonds = false;
    for c in world.wall_contacts().filter(|c| c.bonded) {
        bed_bonds = true;
        bonded[c.particle] = true;
        let r = root(&mut parent, c.particle);
        anchored[r] = true;
    }
    let body: Vec<usize> = if bed_bonds {
        (0..n).filter(|&i| anchored[root(&mut parent, i)]).collect()
    } else {
        (0..n).filter(|&i| bonded[i]).collect()
    };
    (!body.is_empty()).then_some(body)
}

/// The body and loose grains of the world's current state. `bonds` says whether the
/// scenario bonds (a bonded scenario whose bonds have all broken has an empty body).
pub fn body_state(world: &World, bonds: bool) -> BodyState {
    let n = world.len();
    let v2 = MOVING_SPEED_M_PER_S * MOVING_SPEED_M_PER_S;
    let vel = world.particles().velocities();
    let moving = |i: usize| vel[i].length_squared() > v2;
    let body = if bonds {
        body_particles(world).unwrap_or_default()
    } else {
        (0..n).collect()
    };
    let mut in_body = vec![false; n];
    for &i in &body {
        in_body[i] = true;
    }
    let loose = n - body.len();
    let loose_moving = (0..n).filter(|&i| !in_body[i] && moving(i)).count();
    BodyState {
        ratio: world.unbalanced_force_over(&body),
        ratio_all: world.unbalanced_force(),
        moving: (0..n).filter(|&i| moving(i)).count(),
        body,
        loose,
        loose_moving,
    }
}
