//! The contact network hydro sees: a view of dem-core's contacts where the world
//! stores them, implementing [`hydro::Network`] without copying them first.
//!
//! Node i: equivalent continuous volume Vᵢ = V_solid,i / (1 − n) (the paper's §2.1,
//! n the packing's porosity) and height zᵢ. Edge: a touching sphere pair with its
//! branch lengths L_ic, L_jc (eq. 4). Contacts with the bed carry no water (the bed is
//! impermeable) but count in Σ L_ic of eq. 4, with L = |x − q| (x the centre, q the
//! contact point).

use dem_core::World;
use hydro::{Edge, Network};

/// The network of a world's current contacts, read on demand.
#[derive(Debug, Clone, Copy)]
pub struct ContactNetwork<'w> {
    world: &'w World,
    porosity: f64,
}

impl<'w> ContactNetwork<'w> {
    /// The network of `world`'s contacts, its particles packed at `porosity` (0 ≤ n < 1).
    pub fn new(world: &'w World, porosity: f64) -> Self {
        Self { world, porosity }
    }
}

impl Network for ContactNetwork<'_> {
    fn node_count(&self) -> usize {
        self.world.len()
    }

    fn volume_m3(&self, i: usize) -> f64 {
        self.world.particles().volume(i) / (1.0 - self.porosity)
    }

    fn height_m(&self, i: usize) -> f64 {
        self.world.particles().positions()[i].z
    }

    fn edges(&self) -> impl Iterator<Item = Edge> + '_ {
        self.world.contacts().map(|c| Edge {
            i: c.i,
            j: c.j,
            l_ic_m: c.l_ic_m,
            l_jc_m: c.l_jc_m,
            branch: c.normal,
        })
    }

    fn wall_contacts(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        let x = self.world.particles().positions();
        self.world
            .wall_contacts()
            .map(move |c| (c.particle, (x[c.particle] - c.point_m).length()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_core::{
        ContactModel, DVec3, IntegrationParameters, ParticleSpec, TriMeshWall, WallMaterial,
    };
    use hydro::OwnedNetwork;

    /// Two spheres of radius 0.1 m overlapping each other by 0.01 m, the first also
    /// resting 0.01 m into a floor at z = 0, and a third alone in the air.
    fn world() -> World {
        let p = IntegrationParameters {
            gravity_m_per_s2: DVec3::ZERO,
            ..IntegrationParameters::default()
        };
        let mut w = World::new(ContactModel::linear(1e5, 5e4), p).unwrap();
        for x in [
            DVec3::new(0.0, 0.0, 0.09),
            DVec3::new(0.19, 0.0, 0.30),
            DVec3::new(2.0, 0.0, 2.0),
        ] {
            w.add_particle(ParticleSpec {
                position_m: x,
                radius_m: 0.1,
                density_kg_per_m3: 2000.0,
                friction: 0.5,
            })
            .unwrap();
        }
        // The second sphere sits on the first along the unit vector (0.6, 0, 0.8) at
        // centre distance 0.19 m.
        w.set_position(
            1,
            DVec3::new(0.0, 0.0, 0.09) + 0.19 * DVec3::new(0.6, 0.0, 0.8),
        )
        .unwrap();
        let mat = WallMaterial {
            kn_n_per_m: 1e5,
            ks_n_per_m: 5e4,
            friction: 0.5,
            normal_damping_ratio: 0.0,
        };
        w.add_wall(
            TriMeshWall::quad(
                "floor",
                DVec3::new(-1.0, -1.0, 0.0),
                DVec3::new(2.0, 0.0, 0.0),
                DVec3::new(0.0, 2.0, 0.0),
                mat,
            )
            .unwrap(),
        )
        .unwrap();
        w.set_time_step(1e-9).unwrap();
        w.run(1).unwrap();
        w
    }

    #[test]
    fn the_view_reads_volumes_heights_branches_and_wall_lengths_from_the_world() {
        let w = world();
        let n = 0.4;
        let net = ContactNetwork::new(&w, n);
        let x = w.particles().positions();
        let v_s = 4.0 / 3.0 * std::f64::consts::PI * 0.1f64.powi(3);
        assert_eq!(net.node_count(), 3);
        for i in 0..3 {
            assert!((net.volume_m3(i) - v_s / (1.0 - n)).abs() < 1e-15);
            assert_eq!(net.height_m(i), x[i].z);
        }
        // After one step of 1 ns the spheres have moved by less than 1e-12 m: the
        // overlap is 0.01 m and each branch is r − δ/2 = 0.095 m.
        let edges: Vec<Edge> = net.edges().collect();
        assert_eq!(edges.len(), 1);
        assert_eq!(net.edge_count(), 1);
        let e = edges[0];
        assert_eq!((e.i, e.j), (0, 1));
        assert!((e.l_ic_m - 0.095).abs() < 1e-9 && (e.l_jc_m - 0.095).abs() < 1e-9);
        assert!((e.branch - DVec3::new(0.6, 0.0, 0.8)).length() < 1e-9);
        // The floor contact: from the centre 0.09 m above the floor to the contact
        // point on it.
        let walls: Vec<(usize, f64)> = net.wall_contacts().collect();
        assert_eq!(walls.len(), 1);
        assert_eq!(walls[0].0, 0);
        assert!((walls[0].1 - 0.09).abs() < 1e-9);
        OwnedNetwork::validate(&net).unwrap();
    }

    #[test]
    fn hydro_builds_the_same_model_from_the_view_and_from_a_copy() {
        let w = world();
        let net = ContactNetwork::new(&w, 0.4);
        let copy = OwnedNetwork::from_network(&net);
        let soil = hydro::VanGenuchten::new(hydro::VanGenuchtenParams {
            theta_r: 0.05,
            theta_s: 0.45,
            alpha_per_m: 2.0,
            n: 1.8,
            m: None,
            ks_m_per_s: 1e-5,
            air_entry_m: None,
        })
        .unwrap();
        let theta = [0.1, 0.3, 0.2];
        let cfg = hydro::HydroConfig::default();
        let mut a = hydro::HydroModel::new(&net, soil, &theta, cfg).unwrap();
        let mut b = hydro::HydroModel::new(&copy, soil, &theta, cfg).unwrap();
        a.advance(60.0, hydro::Scheme::Explicit).unwrap();
        b.advance(60.0, hydro::Scheme::Explicit).unwrap();
        assert_eq!(a.theta(), b.theta());
        assert!(a.theta()[0] != 0.1, "water moved along the contact");
    }
}
