//! Boundary links: faces of a node through which water enters or leaves the network.
//!
//! By default every boundary is impermeable (the sliding bed): a node without a link
//! exchanges water with its neighbours only. A link is a face of area A (m²) at distance d
//! (m) from the node centre, at height z_f (m):
//!
//! - **fixed head** h_b (m): `Q = K_ib · (A/d) · (h_b + z_f − hᵢ − zᵢ)` into the node for the
//!   `richards` law, with K_ib the model's conductivity mean of K(θ(h_b)) and K(θᵢ); for the
//!   diffusion laws `Q = D_ib · (A/d) · (θ(h_b) − θᵢ)` with D_ib the harmonic mean (eq. 5);
//! - **free drainage** (unit downward gradient of total head): `Q = −K(θᵢ)·A` for
//!   `richards`; zero for the diffusion laws, whose free-drainage condition ∂θ/∂n = 0 carries
//!   no flux.
//!
//! Water through links is booked as boundary inflow or outflow in the mass balance.

use serde::{Deserialize, Serialize};

/// What a boundary link imposes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum BoundaryKind {
    /// Fixed pressure head at the face, m.
    FixedHead {
        /// Pressure head h_b at the face, m (≤ 0 unsaturated, > 0 ponded).
        h_m: f64,
    },
    /// Unit gradient of total head downward (gravity drainage).
    FreeDrainage,
}

/// One boundary face of one node.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BoundaryLink {
    /// The node the face belongs to.
    pub node: usize,
    /// The condition on the face.
    pub kind: BoundaryKind,
    /// Face area A, m².
    pub area_m2: f64,
    /// Distance d from the node centre to the face, m.
    pub distance_m: f64,
    /// Height of the face z_f, m.
    pub face_height_m: f64,
}
