//! Small builders shared by the tests.

use dem_core::{
    ContactModel, DVec3, IntegrationParameters, ParticleSpec, TriMeshWall, WallMaterial, World,
};

pub const K: f64 = 1e6;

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
    let mut m = ContactModel::linear(K, K);
    m.normal_damping_ratio = zeta;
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
