//! The contact network hydro sees, built from dem-core's read-only contact view.
//!
//! Node i: equivalent continuous volume Vᵢ = V_solid,i / (1 − n) (the paper's §2.1,
//! n the packing's porosity) and height zᵢ. Edge: a touching sphere pair with its
//! branch lengths L_ic, L_jc (eq. 4). Contacts with the bed carry no water (the bed is
//! impermeable) but count in Σ L_ic of eq. 4, with L = |x − q|.

use dem_core::World;
use hydro::OwnedNetwork;

/// The network of the world's current contacts.
pub fn contact_network(world: &World, porosity: f64) -> OwnedNetwork {
    let p = world.particles();
    let mut net = OwnedNetwork::new(3);
    for i in 0..world.len() {
        net.add_node(p.volume(i) / (1.0 - porosity), p.positions()[i].z);
    }
    for c in world.contacts() {
        net.add_edge(c.i, c.j, c.l_ic_m, c.l_jc_m, c.normal);
    }
    for c in world.wall_contacts() {
        let x = p.positions()[c.particle];
        net.wall_length_sum_m[c.particle] += (x - c.point_m).length();
    }
    net
}
