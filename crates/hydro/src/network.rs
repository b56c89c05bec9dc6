//! The network trait through which hydro sees particles, and an owned implementation.
//!
//! A node i is a particle with its equivalent continuous volume Vᵢ (the particle volume
//! divided by 1 − porosity, m³) and its height zᵢ (m, upward). An edge is a contact
//! c between nodes i and j with the distances L_ic, L_jc from each centre to the contact
//! point (m) and the unit branch vector n̂ from i to j. Water moves along edges only.
//!
//! The geometric part of eq. 4, `w_i = k·Vᵢ / Σ_c L_ic` (m², k the number of space
//! dimensions, 3 for a packing), sums L_ic over *all* contacts of i, including contacts with
//! walls, which carry no water ([`Network::wall_contacts`]). With wall contacts
//! counted, every node of a regular lattice has the same `w_i` and the network reproduces
//! continuum diffusion up to the boundary; without them a boundary node of eq. 4 conducts
//! more than an interior one.
//!
//! The edge length used by the flux laws is L_ij = L_ic + L_jc.

use glam::DVec3;

use crate::error::HydroError;

/// One contact between two nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// First node.
    pub i: usize,
    /// Second node.
    pub j: usize,
    /// Distance from the centre of i to the contact point, m.
    pub l_ic_m: f64,
    /// Distance from the centre of j to the contact point, m.
    pub l_jc_m: f64,
    /// Unit vector from i to j.
    pub branch: DVec3,
}

/// The view of a particle packing (or lattice) that hydro needs.
///
/// Implemented by [`OwnedNetwork`] (lattices, columns, the column tool) and by a view
/// that reads a DEM world's contacts where they are stored (scenario's
/// `ContactNetwork`), so the network is not copied before hydro builds its geometry.
pub trait Network {
    /// Number of nodes.
    fn node_count(&self) -> usize;
    /// Equivalent continuous volume Vᵢ of node i, m³.
    fn volume_m3(&self, i: usize) -> f64;
    /// Height zᵢ of the centre of node i, m (upward).
    fn height_m(&self, i: usize) -> f64;
    /// Every edge once, in the same order on every call.
    fn edges(&self) -> impl Iterator<Item = Edge> + '_;
    /// Number of edges [`Network::edges`] yields. Default: counts them.
    fn edge_count(&self) -> usize {
        self.edges().count()
    }
    /// The wall contacts, each as (node i, L_ic in m): contacts that carry no water but
    /// count in the Σ L_ic of eq. 4. A node may appear several times; its lengths add.
    /// Default: none.
    fn wall_contacts(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        std::iter::empty()
    }
    /// Number of space dimensions k, the factor of eq. 4. Default 3.
    fn dimension(&self) -> usize {
        3
    }
}

/// A simple owned network in struct-of-arrays form, for tests, lattices and the column tool.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OwnedNetwork {
    /// Node volumes Vᵢ, m³.
    pub volume_m3: Vec<f64>,
    /// Node heights zᵢ, m.
    pub height_m: Vec<f64>,
    /// Wall-contact Σ L_ic per node, m.
    pub wall_length_sum_m: Vec<f64>,
    /// First node of each edge.
    pub edge_i: Vec<u32>,
    /// Second node of each edge.
    pub edge_j: Vec<u32>,
    /// L_ic per edge, m.
    pub l_ic_m: Vec<f64>,
    /// L_jc per edge, m.
    pub l_jc_m: Vec<f64>,
    /// Unit branch vector per edge (i to j).
    pub branch: Vec<DVec3>,
    /// Space dimensions k of eq. 4.
    pub dimension: usize,
}

impl OwnedNetwork {
    /// An empty network of the given dimension.
    pub fn new(dimension: usize) -> Self {
        Self {
            dimension,
            ..Default::default()
        }
    }

    /// Adds a node and returns its index.
    pub fn add_node(&mut self, volume_m3: f64, height_m: f64) -> usize {
        self.volume_m3.push(volume_m3);
        self.height_m.push(height_m);
        self.wall_length_sum_m.push(0.0);
        self.volume_m3.len() - 1
    }

    /// Adds an edge between existing nodes.
    pub fn add_edge(&mut self, i: usize, j: usize, l_ic_m: f64, l_jc_m: f64, branch: DVec3) {
        self.edge_i.push(i as u32);
        self.edge_j.push(j as u32);
        self.l_ic_m.push(l_ic_m);
        self.l_jc_m.push(l_jc_m);
        self.branch.push(branch);
    }

    /// Copies any network into owned form.
    pub fn from_network(net: &impl Network) -> Self {
        let mut o = Self::new(net.dimension());
        for i in 0..net.node_count() {
            o.add_node(net.volume_m3(i), net.height_m(i));
        }
        for (i, l) in net.wall_contacts() {
            o.wall_length_sum_m[i] += l;
        }
        for ed in net.edges() {
            o.add_edge(ed.i, ed.j, ed.l_ic_m, ed.l_jc_m, ed.branch);
        }
        o
    }

    /// A vertical column of `count` equal nodes of height `spacing_m` and cross-section
    /// `area_m2`, node k centred at z = (k + ½)·spacing (k = 0 at the bottom). Dimension 1;
    /// the bottom and top faces count as wall contacts so every node has Σ L_ic = spacing.
    pub fn column(count: usize, spacing_m: f64, area_m2: f64) -> Self {
        let mut o = Self::new(1);
        for k in 0..count {
            o.add_node(area_m2 * spacing_m, (k as f64 + 0.5) * spacing_m);
        }
        for k in 1..count {
            o.add_edge(k - 1, k, 0.5 * spacing_m, 0.5 * spacing_m, DVec3::Z);
        }
        if count > 0 {
            o.wall_length_sum_m[0] += 0.5 * spacing_m;
            o.wall_length_sum_m[count - 1] += 0.5 * spacing_m;
        }
        o
    }

    /// A regular cubic lattice of nx × ny × nz nodes of spacing `a_m` (node (ix, iy, iz) at
    /// ((ix+½)a, (iy+½)a, (iz+½)a), index ix + nx·(iy + ny·iz), z upward). Faces on the outside
    /// count as wall contacts, so every node has Σ L_ic = 3a.
    pub fn cubic_lattice(nx: usize, ny: usize, nz: usize, a_m: f64) -> Self {
        let mut o = Self::new(3);
        let idx = |x: usize, y: usize, z: usize| x + nx * (y + ny * z);
        for iz in 0..nz {
            for _iy in 0..ny {
                for _ix in 0..nx {
                    o.add_node(a_m * a_m * a_m, (iz as f64 + 0.5) * a_m);
                }
            }
        }
        let h = 0.5 * a_m;
        for iz in 0..nz {
            for iy in 0..ny {
                for ix in 0..nx {
                    let i = idx(ix, iy, iz);
                    let mut walls = 0;
                    if ix + 1 < nx {
                        o.add_edge(i, idx(ix + 1, iy, iz), h, h, DVec3::X);
                    }
                    if iy + 1 < ny {
                        o.add_edge(i, idx(ix, iy + 1, iz), h, h, DVec3::Y);
                    }
                    if iz + 1 < nz {
                        o.add_edge(i, idx(ix, iy, iz + 1), h, h, DVec3::Z);
                    }
                    for (k, n) in [(ix, nx), (iy, ny), (iz, nz)] {
                        walls += usize::from(k == 0) + usize::from(k + 1 == n);
                    }
                    o.wall_length_sum_m[i] = walls as f64 * h;
                }
            }
        }
        o
    }

    /// Checks volumes, lengths, indices and branch vectors; errors name the node or edge.
    pub fn validate(net: &impl Network) -> Result<(), HydroError> {
        let n = net.node_count();
        if n == 0 {
            return Err(HydroError::InvalidNetwork {
                what: "node_count".into(),
                reason: "the network has no nodes".into(),
            });
        }
        if n > u32::MAX as usize {
            return Err(HydroError::InvalidNetwork {
                what: "node_count".into(),
                reason: "more than 2^32 - 1 nodes".into(),
            });
        }
        let k = net.dimension();
        if !(1..=3).contains(&k) {
            return Err(HydroError::InvalidNetwork {
                what: "dimension".into(),
                reason: format!("dimension {k} must be 1, 2 or 3"),
            });
        }
        for i in 0..n {
            let v = net.volume_m3(i);
            if !(v > 0.0 && v.is_finite()) {
                return Err(HydroError::InvalidNetwork {
                    what: format!("node {i} volume_m3"),
                    reason: format!("volume {v} must be finite and > 0"),
                });
            }
            let z = net.height_m(i);
            if !z.is_finite() {
                return Err(HydroError::InvalidNetwork {
                    what: format!("node {i} height_m"),
                    reason: format!("height {z} must be finite"),
                });
            }
        }
        for (c, (i, l)) in net.wall_contacts().enumerate() {
            if i >= n {
                return Err(HydroError::InvalidNetwork {
                    what: format!("wall contact {c}"),
                    reason: format!("node {i} must be below node_count {n}"),
                });
            }
            if !(l >= 0.0 && l.is_finite()) {
                return Err(HydroError::InvalidNetwork {
                    what: format!("wall contact {c} of node {i}"),
                    reason: format!("contact distance {l} must be finite and >= 0"),
                });
            }
        }
        for (e, ed) in net.edges().enumerate() {
            if ed.i >= n || ed.j >= n || ed.i == ed.j {
                return Err(HydroError::InvalidNetwork {
                    what: format!("edge {e}"),
                    reason: format!(
                        "nodes ({}, {}) must be distinct and below node_count {n}",
                        ed.i, ed.j
                    ),
                });
            }
            for (name, l) in [("l_ic_m", ed.l_ic_m), ("l_jc_m", ed.l_jc_m)] {
                if !(l > 0.0 && l.is_finite()) {
                    return Err(HydroError::InvalidNetwork {
                        what: format!("edge {e} {name}"),
                        reason: format!("contact distance {l} must be finite and > 0"),
                    });
                }
            }
            let len = ed.branch.length();
            if len.is_nan() || (len - 1.0).abs() >= 1e-6 {
                return Err(HydroError::InvalidNetwork {
                    what: format!("edge {e} branch"),
                    reason: format!(
                        "branch vector {:?} must be a unit vector (length {len})",
                        ed.branch
                    ),
                });
            }
        }
        Ok(())
    }
}

impl Network for OwnedNetwork {
    fn node_count(&self) -> usize {
        self.volume_m3.len()
    }
    fn edge_count(&self) -> usize {
        self.edge_i.len()
    }
    fn volume_m3(&self, i: usize) -> f64 {
        self.volume_m3[i]
    }
    fn height_m(&self, i: usize) -> f64 {
        self.height_m[i]
    }
    fn edges(&self) -> impl Iterator<Item = Edge> + '_ {
        (0..self.edge_i.len()).map(|e| Edge {
            i: self.edge_i[e] as usize,
            j: self.edge_j[e] as usize,
            l_ic_m: self.l_ic_m[e],
            l_jc_m: self.l_jc_m[e],
            branch: self.branch[e],
        })
    }
    /// One entry per node, its Σ L_ic over walls (zero sums skipped).
    fn wall_contacts(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.wall_length_sum_m
            .iter()
            .copied()
            .enumerate()
            .filter(|&(_, l)| l != 0.0)
    }
    fn dimension(&self) -> usize {
        self.dimension
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_nodes_all_have_full_coordination() {
        let net = OwnedNetwork::cubic_lattice(4, 3, 2, 0.1);
        assert_eq!(net.node_count(), 24);
        assert_eq!(net.edge_count(), 3 * 3 * 2 + 4 * 2 * 2 + 4 * 3);
        let mut sum = [0.0; 24];
        for ed in net.edges() {
            sum[ed.i] += ed.l_ic_m;
            sum[ed.j] += ed.l_jc_m;
        }
        for (i, l) in net.wall_contacts() {
            sum[i] += l;
        }
        for s in sum {
            assert!((s - 0.3).abs() < 1e-15);
        }
        OwnedNetwork::validate(&net).unwrap();
    }

    #[test]
    fn validation_names_the_bad_item() {
        let mut net = OwnedNetwork::column(3, 0.1, 1.0);
        net.volume_m3[1] = 0.0;
        assert!(OwnedNetwork::validate(&net)
            .unwrap_err()
            .to_string()
            .contains("node 1 volume_m3"));
        let mut net = OwnedNetwork::column(3, 0.1, 1.0);
        net.l_jc_m[1] = f64::NAN;
        assert!(OwnedNetwork::validate(&net)
            .unwrap_err()
            .to_string()
            .contains("edge 1 l_jc_m"));
        let mut net = OwnedNetwork::column(3, 0.1, 1.0);
        net.branch[0] = DVec3::new(0.0, 0.0, 2.0);
        assert!(OwnedNetwork::validate(&net)
            .unwrap_err()
            .to_string()
            .contains("edge 0 branch"));
    }
}
