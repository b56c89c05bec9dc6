//! Small builders shared by the tests.

use dem_core::{
    ContactModel, DVec3, HertzMindlin, IntegrationParameters, ParticleSpec, TriMeshWall,
    WallMaterial, World,
};

pub const K: f64 = 1e6;

/// The Hertz–Mindlin constants of the tests: E = 10⁸ Pa, ν = 0.25, no damping.
pub const HERTZ: HertzMindlin = HertzMindlin {
    youngs_modulus_pa: 1e8,
    poisson_ratio: 0.25,
    restitution: 1.0,
};

/// The two contact laws, for tests whose analytic result does not depend on the law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// Linear springs of stiffness K.
    Linear,
    /// Hertz–Mindlin with [`HERTZ`].
    HertzMindlin,
}

/// Both laws.
pub const LAWS: [Law; 2] = [Law::Linear, Law::HertzMindlin];

impl Law {
    /// The contact model (no damping, no rolling resistance).
    pub fn model(self) -> ContactModel {
        match self {
            Law::Linear => ContactModel::linear(K, K),
            Law::HertzMindlin => ContactModel::hertz_mindlin(HERTZ),
        }
    }

    /// The overlap, m, at which a sphere of radius `r` (m) pressed on a wall by
    /// `load_n` (N) is in equilibrium: load/K, or Hertz's (3F/(4E*√r))^{2/3} with a
    /// rigid wall's E* = E/(1 − ν²).
    pub fn wall_overlap_m(self, load_n: f64, r: f64) -> f64 {
        match self {
            Law::Linear => load_n / K,
            Law::HertzMindlin => {
                let nu = HERTZ.poisson_ratio;
                let e_star = HERTZ.youngs_modulus_pa / (1.0 - nu * nu);
                (3.0 * load_n / (4.0 * e_star * r.sqrt())).powf(2.0 / 3.0)
            }
        }
    }
}

/// A world of this law without local damping, with gravity `g` (m/s²).
pub fn world_of_law(law: Law, g: DVec3) -> World {
    let p = IntegrationParameters {
        gravity_m_per_s2: g,
        local_damping: 0.0,
        ..IntegrationParameters::default()
    };
    World::new(law.model(), p).unwrap()
}

pub fn material(mu: f64, zeta: f64) -> WallMaterial {
    WallMaterial {
        kn_n_per_m: K,
        ks_n_per_m: K,
        friction: mu,
        normal_damping_ratio: zeta,
    }
}

/// A world without gravity or local damping (dynamics), stiffness K.
pub fn dynamic_world(zeta: f64) -> World {
    let m = ContactModel::linear_damped(K, K, zeta);
    let p = IntegrationParameters {
        gravity_m_per_s2: DVec3::ZERO,
        local_damping: 0.0,
        ..IntegrationParameters::default()
    };
    World::new(m, p).unwrap()
}

pub fn sphere(x: DVec3, r: f64, mu: f64) -> ParticleSpec {
    ParticleSpec {
        position_m: x,
        radius_m: r,
        density_kg_per_m3: 1000.0,
        friction: mu,
    }
}

/// A square floor of side 2·half centred on the origin at z = 0, of two triangles.
pub fn floor(half: f64, mat: WallMaterial) -> TriMeshWall {
    TriMeshWall::quad(
        "floor",
        DVec3::new(-half, -half, 0.0),
        DVec3::new(2.0 * half, 0.0, 0.0),
        DVec3::new(0.0, 2.0 * half, 0.0),
        mat,
    )
    .unwrap()
}

/// A square floor of side 2·half at z = 0 tessellated into n×n squares of two
/// triangles each (2n² facets), with its diagonals alternating.
pub fn grid_floor(half: f64, n: usize, mat: WallMaterial) -> TriMeshWall {
    let h = 2.0 * half / n as f64;
    let mut v = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            v.push(DVec3::new(-half + h * i as f64, -half + h * j as f64, 0.0));
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if (i + j) % 2 == 0 {
                t.push([a, b, c]);
                t.push([a, c, d]);
            } else {
                t.push([a, b, d]);
                t.push([b, c, d]);
            }
        }
    }
    TriMeshWall::new("grid floor", v, t, None, mat).unwrap()
}

/// Steps `w` in steps of `t_c`/2000 after giving particle `idx` the speed `v0` along −z,
/// until the contact it makes ends; returns (contact duration, velocity after), the
/// duration a whole number of steps.
pub fn bounce(mut w: World, idx: usize, t_c: f64, v0: f64) -> (f64, DVec3) {
    w.set_time_step(t_c / 2000.0).unwrap();
    w.set_velocity(idx, DVec3::new(0.0, 0.0, -v0)).unwrap();
    let (mut t_start, mut t_end) = (None, None);
    for _ in 0..200_000 {
        w.step().unwrap();
        let touching = w.contact_count() + w.wall_contact_count() > 0;
        if touching && t_start.is_none() {
            t_start = Some(w.time_s());
        }
        if !touching && t_start.is_some() {
            t_end = Some(w.time_s());
            break;
        }
    }
    let t_start = t_start.expect("the sphere reaches what it falls on");
    let t_end = t_end.expect("the contact ends within 200 000 steps");
    (t_end - t_start, w.particles().velocities()[idx])
}
