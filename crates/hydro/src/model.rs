//! The moisture model on a network: state, flux evaluation and the conservative update.
//!
//! State: θᵢ per node (struct-of-arrays with Vᵢ, zᵢ and the soil of each node). One
//! evaluation of the network computes, in this order:
//!
//! 1. per node (parallel): h(θᵢ), K(θᵢ), dh/dθ, dK/dθ and d_ic/D-weight of eq. 4;
//! 2. per edge (parallel): the flux Q_e from j into i ([`crate::flux_law`]) and its
//!    stability coefficient c_e ≥ 0 with `Q_e = c_e·(θⱼ − θᵢ)` for the diffusive part
//!    (`d_ij/L_ij` for the paper law, `K_ij·G_ij·(hⱼ−hᵢ)/(θⱼ−θᵢ)` for Richards);
//! 3. per node (parallel, fixed adjacency order): net inflow Σ ±Q_e and Σ c_e;
//! 4. boundary links and rain (sequential, few nodes), and the stability limit.
//!
//! Each stage is timed in [`StageTimers`] ([`HydroModel::timers`]).
//!
//! The update `θᵢ ← θᵢ + Δt·netᵢ/Vᵢ` applies each edge flux to both ends with opposite
//! signs, so water volume is conserved to round-off (eq. 6 and the conservation statement
//! below it). Two rare, conservative fixes keep θ in [θr, θs]:
//!
//! - **outflow limiter**: a node that would fall below θr has all its outflows scaled by
//!   `Vᵢ(θᵢ − θr)/(Δt·outᵢ)` (each scaled flux still leaves one node and enters the other);
//! - **overflow**: water that would push a node above θs becomes runoff
//!   ([`OverflowPolicy::Runoff`], the default) or passes to the lowest neighbour that is
//!   lower than the node and has room, repeatedly, the rest becoming runoff
//!   ([`OverflowPolicy::PassDownslope`]). Without specific storage
//!   ([`crate::VanGenuchten::with_specific_storage`]) the model has no positive pore
//!   pressure: a node at θs has h = 0. With it, a node holds water above θs at
//!   h = (θ − θs)/Ss > 0 (a perched water table over the impermeable bed, hydrostatic
//!   below its surface, flowing downslope along the bed), except a node open to the air
//!   (a rain node): there the pressure is atmospheric, and water that reaches it from
//!   below beyond θs leaves as runoff (a seepage face, exfiltration), as rain beyond what
//!   the soil takes does (ponding runs off). A closed rain node (rain through a gap)
//!   holds pressure only while its connected part of the network reaches an open one;
//!   in a part that does not, the rain nodes are open too. A closed node given the
//!   depth of its gap takes its rain only while its head (at the step's start) is below
//!   that depth: beyond it the gap is full to the surface and the rain runs off.
//!
//! Determinism: every per-node and per-edge value is computed independently and every sum
//! runs in a fixed order (adjacency lists sorted by edge index; sequential loops for the
//! mass balance), so results are **bitwise identical** whatever the rayon thread count.

use glam::DVec3;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use crate::boundary::{BoundaryKind, BoundaryLink};
use crate::error::HydroError;
use crate::flux_law::{harmonic_mean, FluxLaw};
use crate::hyetograph::Hyetograph;
use crate::mass_balance::MassBalance;
use crate::network::{Network, OwnedNetwork};
use crate::van_genuchten::VanGenuchten;

/// Arrays shorter than this are processed on the calling thread.
const PAR_MIN: usize = 8192;
/// Chunk length for parallel passes.
const CHUNK: usize = 2048;

/// Runs `f(offset, chunk)` over fixed-size chunks of `data`, in parallel for long arrays.
/// Each element is computed independently, so the result does not depend on the threads.
pub(crate) fn for_chunks<T: Send, F: Fn(usize, &mut [T]) + Sync + Send>(data: &mut [T], f: F) {
    if data.len() >= PAR_MIN {
        data.par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(c, chunk)| f(c * CHUNK, chunk));
    } else {
        for (c, chunk) in data.chunks_mut(CHUNK).enumerate() {
            f(c * CHUNK, chunk);
        }
    }
}

/// What happens to water that would push a node above θs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum OverflowPolicy {
    /// It leaves the network as runoff (booked in the mass balance).
    #[default]
    Runoff,
    /// It passes to the lowest lower neighbour with room, hop by hop (at most 64 hops); what
    /// finds no room becomes runoff.
    PassDownslope,
}

/// Settings of the explicit scheme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExplicitSettings {
    /// Fraction of the stability limit used by the automatic step. Default 0.8.
    pub safety: f64,
    /// Fraction of a node's pore capacity V(θs − θr) that rain may fill in one step.
    /// Default 0.5.
    pub rain_fill_fraction: f64,
    /// Sub-step budget per `advance` call. Default 10 000 000.
    pub max_substeps: usize,
    /// Largest change of θ at any node in one automatic explicit step (an accuracy
    /// limit; the stability limit alone can allow hundreds of seconds behind a sharp
    /// front in dry soil). Default 0.01.
    pub max_theta_change: f64,
}

impl Default for ExplicitSettings {
    fn default() -> Self {
        Self {
            safety: 0.8,
            rain_fill_fraction: 0.5,
            max_substeps: 10_000_000,
            max_theta_change: 0.01,
        }
    }
}

/// Settings of the implicit (backward Euler, modified Picard) scheme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImplicitSettings {
    /// First step tried, s. Default 60.
    pub initial_dt_s: f64,
    /// Largest step, s. Default 3600.
    pub max_dt_s: f64,
    /// Smallest step before giving up, s. Default 1e-3.
    pub min_dt_s: f64,
    /// Picard iterations per step before the step is halved. Default 40.
    pub max_iterations: usize,
    /// Convergence: max |Rᵢ|/Vᵢ (a water content). Default 1e-10.
    pub tolerance_theta: f64,
    /// The step grows by this factor after a step that converged in at most
    /// [`crate::implicit::GROW_BELOW_ITERATIONS`] iterations.
    /// Default 1.3.
    pub growth: f64,
    /// Most steps (accepted and rejected) of one [`HydroModel::advance`]; more is
    /// [`HydroError::ImplicitTooManySteps`], so a soil on which the solve crawls at its
    /// smallest steps (a van Genuchten n close to 1) stops with a diagnosis instead of
    /// running for hours. Default 200 000.
    pub max_steps: usize,
}

impl Default for ImplicitSettings {
    fn default() -> Self {
        Self {
            initial_dt_s: 60.0,
            max_dt_s: 3600.0,
            min_dt_s: 1e-3,
            max_iterations: 40,
            tolerance_theta: 1e-10,
            growth: 1.3,
            max_steps: 200_000,
        }
    }
}

/// Model-wide settings.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HydroConfig {
    /// Flux law on every edge (default `Richards` with the arithmetic mean).
    pub flux_law: FluxLaw,
    /// Fate of water above θs (default runoff).
    pub overflow: OverflowPolicy,
    /// Explicit scheme settings.
    pub explicit: ExplicitSettings,
    /// Implicit scheme settings.
    pub implicit: ImplicitSettings,
}

/// The time-stepping scheme of [`HydroModel::advance`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Scheme {
    /// Forward Euler (eq. 6) with the automatic stable step.
    Explicit,
    /// Backward Euler, modified Picard, mass-conservative.
    #[default]
    Implicit,
}

/// Derived hydraulic values of one node (array-of-structs: the edge pass loads both ends
/// of an edge, one cache line each).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct NodeHyd {
    pub h: f64,
    pub k: f64,
    pub dh: f64,
    pub dk: f64,
    /// D(θ)·w_i (the d_ic of eq. 4 without the contact's own share), m⁴/s.
    pub dw: f64,
}

/// Per-edge flux Q (m³/s, into i from j) and stability coefficient c (m³/s).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct EdgeFlux {
    pub q: f64,
    pub c: f64,
}

/// Per-node net inflow (m³/s) and Σ c (m³/s).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct NodeSum {
    pub net: f64,
    pub denom: f64,
}

/// Geometry and soils: fixed while the network is frozen.
#[derive(Debug, Clone)]
pub(crate) struct Geometry {
    pub soils: Vec<VanGenuchten>,
    pub soil_of_node: Vec<u16>,
    pub volume_m3: Vec<f64>,
    pub z_m: Vec<f64>,
    pub w_m2: Vec<f64>,
    pub theta_r: Vec<f64>,
    pub theta_s: Vec<f64>,
    /// Σ over incident edges of G_e·|Δz_e|, m² (gravity part of the step limit).
    pub grav_geo_m2: Vec<f64>,
    pub edge_i: Vec<u32>,
    pub edge_j: Vec<u32>,
    pub edge_len_m: Vec<f64>,
    pub edge_g_m: Vec<f64>,
    pub edge_dz_m: Vec<f64>,
    pub edge_offset_m: Vec<DVec3>,
    pub adj_start: Vec<u32>,
    pub adj_edge: Vec<u32>,
    pub adj_sign: Vec<f64>,
}

/// Reusable per-step buffers.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    pub node: Vec<NodeHyd>,
    pub edge: Vec<EdgeFlux>,
    pub sum: Vec<NodeSum>,
    pub link_q: Vec<f64>,
    pub rain_q: Vec<f64>,
    /// Rain on closed nodes whose gaps are full, passed on as runoff, m³/s.
    pub rain_shed_q: f64,
    pub theta_new: Vec<f64>,
}

/// Result of one evaluation: the stability limit and the node that sets it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepLimit {
    /// Diffusive stability limit min Vᵢ/Σc, s (∞ when nothing flows).
    pub stability_s: f64,
    /// The node setting it.
    pub stability_node: usize,
    /// Rain-fill limit min V(θs−θr)·fraction / rainᵢ, s (∞ without rain).
    pub rain_s: f64,
    /// Accuracy limit min `max_theta_change`·Vᵢ/|netᵢ|, s (∞ when nothing changes): no node's
    /// θ changes by more than `max_theta_change` in one explicit step.
    pub accuracy_s: f64,
}

/// Counters of one [`HydroModel::advance`] call.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct AdvanceReport {
    /// Steps taken.
    pub steps: usize,
    /// Smallest step, s.
    pub min_dt_s: f64,
    /// Largest step, s.
    pub max_dt_s: f64,
    /// Implicit: Picard iterations in all accepted steps.
    pub iterations: usize,
    /// Implicit: rejected (halved) steps.
    pub rejected_steps: usize,
    /// Runoff produced during the call, m³.
    pub runoff_m3: f64,
}

/// Moisture transfer on a frozen network.
#[derive(Debug, Clone)]
pub struct HydroModel {
    pub(crate) config: HydroConfig,
    pub(crate) geo: Geometry,
    pub(crate) theta: Vec<f64>,
    pub(crate) links: Vec<BoundaryLink>,
    pub(crate) rain_node: Vec<u32>,
    /// Per rain node: whether it is open to the air (the default) or an interior node
    /// the rain reaches through a gap ([`HydroModel::close_rain_nodes`]).
    pub(crate) rain_open: Vec<bool>,
    /// Per rain node: the depth of the gap the rain reaches a closed node through, m
    /// (infinite unless [`HydroModel::close_rain_nodes_below`] gave one). The rain of a
    /// closed node whose pressure head (at the start of the step) has reached that
    /// depth runs off: the gap above it is full of water up to the surface.
    pub(crate) rain_gap_m: Vec<f64>,
    /// The most water each node holds per volume: θs at a node open to the air (a rain
    /// node: its pressure is that of the atmosphere, so water beyond θs runs off, as
    /// ponding or from a seepage face) and at a node of a soil without specific storage;
    /// unbounded (positive pressure) at the other nodes.
    pub(crate) theta_cap: Vec<f64>,
    pub(crate) rain_area_m2: Vec<f64>,
    pub(crate) hyetograph: Hyetograph,
    pub(crate) scratch: Scratch,
    pub(crate) time_s: f64,
    pub(crate) balance: MassBalance,
    pub(crate) implicit_dt_s: f64,
    pub(crate) first_runoff_s: Option<f64>,
    pub(crate) timers: StageTimers,
    /// Set from outside (Ctrl-C) to end an [`HydroModel::advance`] between two steps.
    pub(crate) stop: Option<Arc<AtomicBool>>,
}

/// Wall-clock time spent in each stage since the model was built (or the timers reset), s.
/// Explains a slow step without a profiler.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct StageTimers {
    /// Network evaluations (nodes, edges, sums, boundaries, rain, limit).
    pub evaluations: usize,
    /// Stage 1: node hydraulics, s.
    pub nodes_s: f64,
    /// Stage 2: edge fluxes, s.
    pub edges_s: f64,
    /// Stage 3: per-node sums, s.
    pub sums_s: f64,
    /// Stages 4–5 and the limit: boundary links, rain, stability limit, s.
    pub boundary_rain_limit_s: f64,
    /// Conservative update, limiter, overflow and mass balance, s.
    pub apply_s: f64,
    /// Implicit: assembly and conjugate-gradient solves, s.
    pub linear_solve_s: f64,
}

impl HydroModel {
    /// Lets `flag` end an [`HydroModel::advance`] between two of its steps: once the flag
    /// is set, `advance` returns [`HydroError::Stopped`] with the time reached (the state
    /// is whole, at that time). `None` removes the flag.
    pub fn set_stop_flag(&mut self, flag: Option<Arc<AtomicBool>>) {
        self.stop = flag;
    }

    /// [`HydroError::Stopped`] at the time reached once the stop flag is set: each
    /// scheme's loop asks before every step.
    pub(crate) fn check_stop(&self) -> Result<(), HydroError> {
        if self
            .stop
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
        {
            return Err(HydroError::Stopped {
                time_s: self.time_s,
            });
        }
        Ok(())
    }

    /// A model on `net` with one soil everywhere and initial water contents `theta0`
    /// (one per node, each in [θr, θs]).
    pub fn new(
        net: &impl Network,
        soil: VanGenuchten,
        theta0: &[f64],
        config: HydroConfig,
    ) -> Result<Self, HydroError> {
        Self::with_soils(net, vec![soil], vec![0; net.node_count()], theta0, config)
    }

    /// A model with several soils: `soil_of_node[i]` indexes `soils`.
    pub fn with_soils(
        net: &impl Network,
        soils: Vec<VanGenuchten>,
        soil_of_node: Vec<u16>,
        theta0: &[f64],
        config: HydroConfig,
    ) -> Result<Self, HydroError> {
        validate_config(&config)?;
        if soils.is_empty() {
            return Err(HydroError::InvalidParameter {
                field: "soils",
                value: 0.0,
                reason: "give at least one soil".into(),
            });
        }
        if !matches!(config.flux_law, FluxLaw::Richards { .. }) {
            if let Some(ss) = soils.iter().find_map(VanGenuchten::specific_storage_per_m) {
                return Err(HydroError::InvalidParameter {
                    field: "specific_storage_per_m",
                    value: ss,
                    reason: "positive pore pressure needs the richards flux law (the diffusion \
                             laws carry no pressure head); drop the specific storage or use richards"
                        .into(),
                });
            }
        }
        let geo = build_geometry(net, soils, soil_of_node)?;
        let n = geo.volume_m3.len();
        if theta0.len() != n {
            return Err(HydroError::InvalidParameter {
                field: "theta0",
                value: theta0.len() as f64,
                reason: format!("one initial water content per node is needed ({n} nodes)"),
            });
        }
        for (i, &t) in theta0.iter().enumerate() {
            let cap = geo.soils[geo.soil_of_node[i] as usize].theta_cap();
            if !(t >= geo.theta_r[i] && t <= cap) {
                return Err(HydroError::InvalidParameter {
                    field: "theta0",
                    value: t,
                    reason: format!(
                        "node {i}: initial water content must lie in [theta_r, theta_s] = [{}, {}] \
                         (above theta_s only in a soil with specific storage)",
                        geo.theta_r[i], geo.theta_s[i]
                    ),
                });
            }
        }
        let mut model = Self {
            implicit_dt_s: config.implicit.initial_dt_s,
            stop: None,
            config,
            geo,
            theta: theta0.to_vec(),
            links: Vec::new(),
            rain_node: Vec::new(),
            rain_open: Vec::new(),
            rain_gap_m: Vec::new(),
            theta_cap: Vec::new(),
            rain_area_m2: Vec::new(),
            hyetograph: Hyetograph::dry(),
            scratch: Scratch::default(),
            time_s: 0.0,
            balance: MassBalance::default(),
            first_runoff_s: None,
            timers: StageTimers::default(),
        };
        model.refresh_derived();
        model.reset_mass_balance();
        Ok(model)
    }

    /// Sizes the scratch buffers to the network, the links and the rain, and derives
    /// each node's cap on θ from its soil and whether it is a rain node.
    fn refresh_derived(&mut self) {
        let n = self.geo.volume_m3.len();
        let s = &mut self.scratch;
        s.node.resize(n, NodeHyd::default());
        s.sum.resize(n, NodeSum::default());
        s.theta_new.resize(n, 0.0);
        s.edge.resize(self.geo.edge_i.len(), EdgeFlux::default());
        s.link_q.resize(self.links.len(), 0.0);
        s.rain_q.resize(self.rain_node.len(), 0.0);
        let mut cap: Vec<f64> = (0..n).map(|i| self.soil(i).theta_cap()).collect();
        let reaches_air = self.parts_open_to_the_air();
        for (&i, &open) in self.rain_node.iter().zip(&self.rain_open) {
            if open || !reaches_air[i as usize] {
                cap[i as usize] = self.geo.theta_s[i as usize];
            }
        }
        self.theta_cap = cap;
    }

    /// Per node, whether its connected part of the network holds an open rain node.
    ///
    /// A closed rain node is interior only while water can leave its part of the network
    /// through a node open to the air. A part with none (a few grains that rolled free of
    /// the body while marked interior, or a grain with no contact at all) still takes its
    /// rain, and under positive pressure would store it without bound: its head would
    /// rise by the rain depth over Ss·(pore volume) every step, a column of kilometres
    /// with no water above it. Such a part's rain nodes count as open: the rain that
    /// reached them came through the air, and what they cannot hold runs off.
    fn parts_open_to_the_air(&self) -> Vec<bool> {
        let n = self.geo.volume_m3.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn root(parent: &mut [u32], mut i: u32) -> u32 {
            while parent[i as usize] != i {
                let up = parent[parent[i as usize] as usize];
                parent[i as usize] = up;
                i = up;
            }
            i
        }
        for (&i, &j) in self.geo.edge_i.iter().zip(&self.geo.edge_j) {
            let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
            if ri != rj {
                parent[ri.max(rj) as usize] = ri.min(rj);
            }
        }
        let mut open_root = vec![false; n];
        for (&i, &open) in self.rain_node.iter().zip(&self.rain_open) {
            if open {
                let r = root(&mut parent, i);
                open_root[r as usize] = true;
            }
        }
        (0..n as u32)
            .map(|i| open_root[root(&mut parent, i) as usize])
            .collect()
    }

    /// Replaces the network (same node count, e.g. after the contacts changed), keeping θ,
    /// time, boundary links, rain and the mass balance.
    pub fn set_network(&mut self, net: &impl Network) -> Result<(), HydroError> {
        if net.node_count() != self.theta.len() {
            return Err(HydroError::InvalidNetwork {
                what: "node_count".into(),
                reason: format!(
                    "new network has {} nodes, the model {}; build a new model instead",
                    net.node_count(),
                    self.theta.len()
                ),
            });
        }
        let geo = build_geometry(net, self.geo.soils.clone(), self.geo.soil_of_node.clone())?;
        self.geo = geo;
        self.refresh_derived();
        Ok(())
    }

    /// Sets the rain: surface nodes with their plan catchment areas (m²) and the hyetograph.
    /// Replaces any earlier rain.
    pub fn set_rain(
        &mut self,
        surface: &[(usize, f64)],
        hyetograph: Hyetograph,
    ) -> Result<(), HydroError> {
        let n = self.theta.len();
        for &(i, a) in surface {
            if i >= n {
                return Err(HydroError::InvalidParameter {
                    field: "surface node",
                    value: i as f64,
                    reason: format!("node index must be below {n}"),
                });
            }
            if !(a >= 0.0 && a.is_finite()) {
                return Err(HydroError::InvalidParameter {
                    field: "catchment area_m2",
                    value: a,
                    reason: format!("node {i}: area must be finite and >= 0"),
                });
            }
        }
        self.rain_node = surface.iter().map(|s| s.0 as u32).collect();
        self.rain_open = vec![true; surface.len()];
        self.rain_gap_m = vec![f64::INFINITY; surface.len()];
        self.rain_area_m2 = surface.iter().map(|s| s.1).collect();
        self.hyetograph = hyetograph;
        self.refresh_derived();
        Ok(())
    }

    /// Marks rain nodes of [`HydroModel::set_rain`] as not open to the air: interior
    /// nodes that the rain reaches through a gap between the surface ones. They take
    /// their rain, and with specific storage hold water above θs under positive pressure
    /// as any interior node does (a water table rises past them); only the open rain
    /// nodes cap θ at θs and shed the excess as runoff. An index that is not a rain node
    /// is refused.
    pub fn close_rain_nodes(&mut self, nodes: &[usize]) -> Result<(), HydroError> {
        let deep: Vec<(usize, f64)> = nodes.iter().map(|&i| (i, f64::INFINITY)).collect();
        self.close_rain_nodes_below(&deep)
    }

    /// [`HydroModel::close_rain_nodes`], each node with the depth of its gap below the
    /// surface (m, > 0; infinite for a gap that never fills). The gap is part of the
    /// pore space: the rain goes on into the node while the water stands below the
    /// surface there, that is while the node's pressure head is below the depth; beyond
    /// it the gap is full and the node's rain runs off, so rain alone never pushes a
    /// closed node's head past the column of water the gap can hold. A depth that is not
    /// positive is refused.
    pub fn close_rain_nodes_below(&mut self, nodes: &[(usize, f64)]) -> Result<(), HydroError> {
        for &(i, d) in nodes {
            if d.is_nan() || d <= 0.0 {
                return Err(HydroError::InvalidParameter {
                    field: "closed rain node depth_m",
                    value: d,
                    reason: format!("node {i}: the gap's depth must be > 0"),
                });
            }
        }
        let mut is_rain = vec![false; self.theta.len()];
        for &r in &self.rain_node {
            is_rain[r as usize] = true;
        }
        let mut gap = vec![None; self.theta.len()];
        for &(i, d) in nodes {
            if !is_rain.get(i).copied().unwrap_or(false) {
                return Err(HydroError::InvalidParameter {
                    field: "closed rain node",
                    value: i as f64,
                    reason: "not a rain node: set the rain on it first".into(),
                });
            }
            gap[i] = Some(d);
        }
        for ((open, depth), &r) in self
            .rain_open
            .iter_mut()
            .zip(&mut self.rain_gap_m)
            .zip(&self.rain_node)
        {
            if let Some(d) = gap[r as usize] {
                *open = false;
                *depth = d;
            }
        }
        self.refresh_derived();
        Ok(())
    }

    /// Adds a boundary link (fixed head or free drainage face) to a node.
    pub fn add_boundary(&mut self, link: BoundaryLink) -> Result<(), HydroError> {
        if link.node >= self.theta.len() {
            return Err(HydroError::InvalidParameter {
                field: "boundary node",
                value: link.node as f64,
                reason: format!("node index must be below {}", self.theta.len()),
            });
        }
        for (field, v) in [
            ("boundary area_m2", link.area_m2),
            ("boundary distance_m", link.distance_m),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(HydroError::InvalidParameter {
                    field,
                    value: v,
                    reason: format!("node {}: must be finite and > 0", link.node),
                });
            }
        }
        if !link.face_height_m.is_finite() {
            return Err(HydroError::InvalidParameter {
                field: "boundary face_height_m",
                value: link.face_height_m,
                reason: "must be finite".into(),
            });
        }
        if let BoundaryKind::FixedHead { h_m } = link.kind {
            if !h_m.is_finite() {
                return Err(HydroError::InvalidParameter {
                    field: "boundary h_m",
                    value: h_m,
                    reason: "fixed head must be finite".into(),
                });
            }
        }
        self.links.push(link);
        self.refresh_derived();
        Ok(())
    }

    /// Water content per node.
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// Overwrites the water contents (each clamped into [θr, θs], or above θs at a node
    /// that holds positive pressure) and restarts the mass balance from the new storage.
    pub fn set_theta(&mut self, theta: &[f64]) -> Result<(), HydroError> {
        if theta.len() != self.theta.len() || theta.iter().any(|t| !t.is_finite()) {
            return Err(HydroError::InvalidParameter {
                field: "theta",
                value: theta.len() as f64,
                reason: format!("need {} finite water contents", self.theta.len()),
            });
        }
        for i in 0..theta.len() {
            self.theta[i] = theta[i].clamp(self.geo.theta_r[i], self.theta_cap[i]);
        }
        self.reset_mass_balance();
        Ok(())
    }

    /// Pressure head per node, m.
    pub fn head_m(&self) -> Vec<f64> {
        (0..self.theta.len())
            .map(|i| self.soil(i).head_m(self.theta[i]))
            .collect()
    }

    /// Total head H = z + h per node, m.
    pub fn total_head_m(&self) -> Vec<f64> {
        (0..self.theta.len())
            .map(|i| self.geo.z_m[i] + self.soil(i).head_m(self.theta[i]))
            .collect()
    }

    /// The soil of node i.
    pub fn soil(&self, i: usize) -> &VanGenuchten {
        &self.geo.soils[self.geo.soil_of_node[i] as usize]
    }

    /// Node volumes Vᵢ, m³.
    pub fn volume_m3(&self) -> &[f64] {
        &self.geo.volume_m3
    }

    /// Node heights zᵢ, m.
    pub fn height_m(&self) -> &[f64] {
        &self.geo.z_m
    }

    /// Model time, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The settings.
    pub fn config(&self) -> &HydroConfig {
        &self.config
    }

    /// Mutable settings (e.g. to change the flux law between intervals).
    pub fn config_mut(&mut self) -> &mut HydroConfig {
        &mut self.config
    }

    /// The cumulative mass balance.
    pub fn mass_balance(&self) -> MassBalance {
        self.balance
    }

    /// Time spent per stage so far.
    pub fn timers(&self) -> StageTimers {
        self.timers
    }

    /// Zeroes the stage timers.
    pub fn reset_timers(&mut self) {
        self.timers = StageTimers::default();
    }

    /// Time of the first runoff (ponding or overflow), s, if any.
    pub fn first_runoff_s(&self) -> Option<f64> {
        self.first_runoff_s
    }

    /// Σ Vᵢθᵢ, m³ (sequential sum, node order).
    pub fn storage_m3(&self) -> f64 {
        self.theta
            .iter()
            .zip(&self.geo.volume_m3)
            .map(|(t, v)| t * v)
            .sum()
    }

    /// Restarts the mass balance from the current storage.
    pub fn reset_mass_balance(&mut self) {
        let s = self.storage_m3();
        self.balance = MassBalance {
            initial_storage_m3: s,
            storage_m3: s,
            ..Default::default()
        };
    }

    /// Per-edge flux Q_e from j into i (m³/s) at the current state, in edge order.
    pub fn edge_fluxes_m3_per_s(&mut self) -> Vec<f64> {
        self.evaluate_current();
        self.scratch.edge.iter().map(|e| e.q).collect()
    }

    /// The stability limit of the current state (one evaluation of the network).
    pub fn step_limit(&mut self) -> StepLimit {
        self.evaluate_current()
    }

    pub(crate) fn evaluate_current(&mut self) -> StepLimit {
        let theta = std::mem::take(&mut self.theta);
        let lim = self.evaluate(&theta);
        self.theta = theta;
        lim
    }

    /// One evaluation of the network at water contents `theta`: fills the scratch buffers
    /// (node hydraulics, edge fluxes, node sums, link and rain fluxes) and returns the
    /// step limits.
    pub(crate) fn evaluate(&mut self, theta: &[f64]) -> StepLimit {
        let geo = &self.geo;
        let law = self.config.flux_law;
        let sc = &mut self.scratch;
        let t0 = std::time::Instant::now();
        // 1. nodes
        for_chunks(&mut sc.node, |off, chunk| {
            for (k, out) in chunk.iter_mut().enumerate() {
                let i = off + k;
                let soil = &geo.soils[geo.soil_of_node[i] as usize];
                let hy = soil.hydraulics(theta[i]);
                let d = match law {
                    FluxLaw::ConstantDiffusivity { d_m2_per_s } => d_m2_per_s,
                    FluxLaw::Paper => {
                        if theta[i] - soil.theta_r()
                            <= soil.se_min() * (soil.theta_s() - soil.theta_r())
                        {
                            0.0
                        } else {
                            hy.k_m_per_s * hy.dh_dtheta_m
                        }
                    }
                    FluxLaw::Richards { .. } => 0.0,
                };
                *out = NodeHyd {
                    h: hy.h_m,
                    k: hy.k_m_per_s,
                    dh: hy.dh_dtheta_m,
                    dk: hy.dk_dtheta_m_per_s,
                    dw: d * geo.w_m2[i],
                };
            }
        });
        let t1 = std::time::Instant::now();
        // 2. edges
        let node = &sc.node;
        for_chunks(&mut sc.edge, |off, chunk| {
            for (k, out) in chunk.iter_mut().enumerate() {
                let e = off + k;
                let i = geo.edge_i[e] as usize;
                let j = geo.edge_j[e] as usize;
                let (ni, nj) = (&node[i], &node[j]);
                let dtheta = theta[j] - theta[i];
                *out = match law {
                    FluxLaw::Paper | FluxLaw::ConstantDiffusivity { .. } => {
                        let c = harmonic_mean(ni.dw, nj.dw) / geo.edge_len_m[e];
                        EdgeFlux { q: c * dtheta, c }
                    }
                    FluxLaw::Richards { mean } => {
                        let dz = geo.edge_dz_m[e];
                        let dh = nj.h - ni.h;
                        let kij = mean.combine(ni.k, nj.k, ni.h, nj.h + dz);
                        let kg = kij * geo.edge_g_m[e];
                        let slope = if dtheta.abs() > 1e-9 {
                            (dh / dtheta).abs()
                        } else {
                            0.5 * (ni.dh + nj.dh)
                        };
                        EdgeFlux {
                            q: kg * (dh + dz),
                            c: kg * slope,
                        }
                    }
                };
            }
        });
        let t2 = std::time::Instant::now();
        // 3. node sums
        let edge = &sc.edge;
        let richards = matches!(law, FluxLaw::Richards { .. });
        for_chunks(&mut sc.sum, |off, chunk| {
            for (k, out) in chunk.iter_mut().enumerate() {
                let i = off + k;
                let (a, b) = (geo.adj_start[i] as usize, geo.adj_start[i + 1] as usize);
                let mut net = 0.0;
                let mut denom = 0.0;
                for p in a..b {
                    let ef = &edge[geo.adj_edge[p] as usize];
                    net += geo.adj_sign[p] * ef.q;
                    denom += ef.c;
                }
                if richards {
                    denom += node[i].dk * geo.grav_geo_m2[i];
                }
                *out = NodeSum { net, denom };
            }
        });
        let t3 = std::time::Instant::now();
        // 4. boundary links
        for (l, link) in self.links.iter().enumerate() {
            let i = link.node;
            let soil = &geo.soils[geo.soil_of_node[i] as usize];
            let ni = sc.node[i];
            let g = link.area_m2 / link.distance_m;
            let (q, c) = match (link.kind, law) {
                (BoundaryKind::FixedHead { h_m }, FluxLaw::Richards { mean }) => {
                    let tb = soil.theta_of_head(h_m);
                    let kb = soil.conductivity_m_per_s(tb);
                    let hb_total = h_m + link.face_height_m;
                    let hi_total = ni.h + geo.z_m[i];
                    let kib = mean.combine(ni.k, kb, hi_total, hb_total);
                    let dtheta = tb - theta[i];
                    let slope = if dtheta.abs() > 1e-9 {
                        ((h_m.min(0.0) - ni.h) / dtheta).abs()
                    } else {
                        ni.dh
                    };
                    (kib * g * (hb_total - hi_total), kib * g * slope)
                }
                (BoundaryKind::FixedHead { h_m }, _) => {
                    let tb = soil.theta_of_head(h_m);
                    let db = match law {
                        FluxLaw::ConstantDiffusivity { d_m2_per_s } => d_m2_per_s,
                        _ => soil.diffusivity_m2_per_s(tb),
                    };
                    let di = if geo.w_m2[i] > 0.0 {
                        ni.dw / geo.w_m2[i]
                    } else {
                        0.0
                    };
                    let c = harmonic_mean(db, di) * g;
                    (c * (tb - theta[i]), c)
                }
                (BoundaryKind::FreeDrainage, FluxLaw::Richards { .. }) => {
                    (-ni.k * link.area_m2, ni.dk * link.area_m2)
                }
                (BoundaryKind::FreeDrainage, _) => (0.0, 0.0),
            };
            sc.link_q[l] = q;
            sc.sum[i].net += q;
            sc.sum[i].denom += c;
        }
        // 5. rain
        let intensity = self.hyetograph.intensity_at(self.time_s);
        let mut rain_s = f64::INFINITY;
        let fill = self.config.explicit.rain_fill_fraction;
        sc.rain_shed_q = 0.0;
        for (r, (&i, &a)) in self.rain_node.iter().zip(&self.rain_area_m2).enumerate() {
            let i = i as usize;
            let mut q = intensity * a;
            // A closed node whose gap is full to the surface (its head at the step's
            // start at the gap's depth) passes its rain on as runoff.
            if !self.rain_open[r]
                && self.rain_gap_m[r].is_finite()
                && geo.soils[geo.soil_of_node[i] as usize].head_m(self.theta[i])
                    >= self.rain_gap_m[r]
            {
                sc.rain_shed_q += q;
                q = 0.0;
            }
            sc.rain_q[r] = q;
            sc.sum[i].net += q;
            if q > 0.0 {
                rain_s =
                    rain_s.min(fill * geo.volume_m3[i] * (geo.theta_s[i] - geo.theta_r[i]) / q);
            }
        }
        // limit
        let (stability_s, stability_node, accuracy_s) = min_limit(
            &sc.sum,
            &geo.volume_m3,
            self.config.explicit.max_theta_change,
        );
        let t4 = std::time::Instant::now();
        let tm = &mut self.timers;
        tm.evaluations += 1;
        tm.nodes_s += (t1 - t0).as_secs_f64();
        tm.edges_s += (t2 - t1).as_secs_f64();
        tm.sums_s += (t3 - t2).as_secs_f64();
        tm.boundary_rain_limit_s += (t4 - t3).as_secs_f64();
        StepLimit {
            stability_s,
            stability_node,
            rain_s,
            accuracy_s,
        }
    }

    /// Applies the fluxes of the last evaluation over `dt_s` with the outflow limiter and the
    /// overflow policy, books the mass balance and advances the clock.
    pub(crate) fn apply(&mut self, dt_s: f64) {
        let started = std::time::Instant::now();
        let geo = &self.geo;
        let sc = &mut self.scratch;
        let theta = &self.theta;
        let sums = &sc.sum;
        for_chunks(&mut sc.theta_new, |off, chunk| {
            for (k, out) in chunk.iter_mut().enumerate() {
                let i = off + k;
                *out = theta[i] + dt_s * sums[i].net / geo.volume_m3[i];
            }
        });
        let mut link_scale = vec![1.0; self.links.len()];
        if sc.theta_new.iter().zip(&geo.theta_r).any(|(t, r)| *t < *r) {
            limit_outflows(
                geo,
                theta,
                dt_s,
                sc,
                &self.links,
                &self.rain_node,
                &mut link_scale,
            );
        }
        // Mass balance of the boundary and rain terms.
        for (l, &q) in sc.link_q.iter().enumerate() {
            let v = dt_s * q * link_scale[l];
            if v >= 0.0 {
                self.balance.boundary_in_m3 += v;
            } else {
                self.balance.boundary_out_m3 -= v;
            }
        }
        for &q in &sc.rain_q {
            self.balance.rain_in_m3 += dt_s * q;
        }
        // Rain on closed nodes whose gaps are full: it fell, and it ran off.
        self.balance.rain_in_m3 += dt_s * sc.rain_shed_q;
        // Overflow above θs where the node cannot hold positive pressure.
        let mut runoff = dt_s * sc.rain_shed_q;
        for i in 0..sc.theta_new.len() {
            if sc.theta_new[i] > self.theta_cap[i] {
                let excess = geo.volume_m3[i] * (sc.theta_new[i] - geo.theta_s[i]);
                sc.theta_new[i] = geo.theta_s[i];
                runoff += match self.config.overflow {
                    OverflowPolicy::Runoff => excess,
                    OverflowPolicy::PassDownslope => {
                        pass_downslope(geo, &mut sc.theta_new, i, excess)
                    }
                };
            }
        }
        std::mem::swap(&mut self.theta, &mut sc.theta_new);
        if runoff > 0.0 && self.first_runoff_s.is_none() {
            self.first_runoff_s = Some(self.time_s);
        }
        self.balance.runoff_m3 += runoff;
        self.balance.storage_m3 = self.storage_m3();
        self.time_s += dt_s;
        self.timers.apply_s += started.elapsed().as_secs_f64();
    }
}

/// min over nodes of Vᵢ/denomᵢ (smallest index on ties) and of `max_dtheta`·Vᵢ/|netᵢ|.
fn min_limit(sum: &[NodeSum], volume: &[f64], max_dtheta: f64) -> (f64, usize, f64) {
    let f = |i: usize| {
        let s = &sum[i];
        let stab = if s.denom > 0.0 {
            volume[i] / s.denom
        } else {
            f64::INFINITY
        };
        let acc = if s.net != 0.0 {
            max_dtheta * volume[i] / s.net.abs()
        } else {
            f64::INFINITY
        };
        (stab, i, acc)
    };
    let pick = |a: (f64, usize, f64), b: (f64, usize, f64)| {
        let acc = a.2.min(b.2);
        if b.0 < a.0 || (b.0 == a.0 && b.1 < a.1) {
            (b.0, b.1, acc)
        } else {
            (a.0, a.1, acc)
        }
    };
    let none = (f64::INFINITY, usize::MAX, f64::INFINITY);
    if sum.len() >= PAR_MIN {
        (0..sum.len()).into_par_iter().map(f).reduce(|| none, pick)
    } else {
        (0..sum.len()).map(f).fold(none, pick)
    }
}

/// Scales the outflows of nodes that would drop below θr (sequential; rare).
fn limit_outflows(
    geo: &Geometry,
    theta: &[f64],
    dt: f64,
    sc: &mut Scratch,
    links: &[BoundaryLink],
    rain_node: &[u32],
    link_scale: &mut [f64],
) {
    let n = theta.len();
    let mut out = vec![0.0; n];
    for (e, ef) in sc.edge.iter().enumerate() {
        let (i, j) = (geo.edge_i[e] as usize, geo.edge_j[e] as usize);
        if ef.q > 0.0 {
            out[j] += ef.q;
        } else {
            out[i] -= ef.q;
        }
    }
    for (l, link) in links.iter().enumerate() {
        if sc.link_q[l] < 0.0 {
            out[link.node] -= sc.link_q[l];
        }
    }
    let mut scale = vec![1.0; n];
    for i in 0..n {
        if sc.theta_new[i] < geo.theta_r[i] && out[i] > 0.0 {
            let avail = (geo.volume_m3[i] * (theta[i] - geo.theta_r[i])).max(0.0);
            scale[i] = (avail / (dt * out[i])).min(1.0);
        }
    }
    for s in sc.sum.iter_mut() {
        s.net = 0.0;
    }
    for (e, ef) in sc.edge.iter_mut().enumerate() {
        let (i, j) = (geo.edge_i[e] as usize, geo.edge_j[e] as usize);
        let donor = if ef.q > 0.0 { j } else { i };
        ef.q *= scale[donor];
        sc.sum[i].net += ef.q;
        sc.sum[j].net -= ef.q;
    }
    for (l, link) in links.iter().enumerate() {
        if sc.link_q[l] < 0.0 {
            link_scale[l] = scale[link.node];
        }
        sc.sum[link.node].net += sc.link_q[l] * link_scale[l];
    }
    // Rain is never limited.
    for (&i, &q) in rain_node.iter().zip(&sc.rain_q) {
        sc.sum[i as usize].net += q;
    }
    for i in 0..n {
        sc.theta_new[i] = theta[i] + dt * sc.sum[i].net / geo.volume_m3[i];
    }
}

/// Passes `excess` (m³) from node `from` downslope; returns what becomes runoff.
fn pass_downslope(geo: &Geometry, theta: &mut [f64], from: usize, mut excess: f64) -> f64 {
    let mut at = from;
    for _hop in 0..64 {
        let (a, b) = (geo.adj_start[at] as usize, geo.adj_start[at + 1] as usize);
        let mut best: Option<usize> = None;
        for p in a..b {
            let e = geo.adj_edge[p] as usize;
            let other = if geo.edge_i[e] as usize == at {
                geo.edge_j[e] as usize
            } else {
                geo.edge_i[e] as usize
            };
            if geo.z_m[other] < geo.z_m[at] && theta[other] < geo.theta_s[other] {
                match best {
                    Some(bb) if geo.z_m[bb] <= geo.z_m[other] => {}
                    _ => best = Some(other),
                }
            }
        }
        let Some(next) = best else { break };
        let room = geo.volume_m3[next] * (geo.theta_s[next] - theta[next]);
        if excess <= room {
            theta[next] += excess / geo.volume_m3[next];
            return 0.0;
        }
        theta[next] = geo.theta_s[next];
        excess -= room;
        at = next;
    }
    excess
}

fn validate_config(c: &HydroConfig) -> Result<(), HydroError> {
    let p = |field: &'static str, value: f64, ok: bool, reason: &str| {
        if ok {
            Ok(())
        } else {
            Err(HydroError::InvalidParameter {
                field,
                value,
                reason: reason.into(),
            })
        }
    };
    let e = &c.explicit;
    p(
        "explicit.safety",
        e.safety,
        e.safety > 0.0 && e.safety <= 1.0,
        "must lie in (0, 1]; default 0.8",
    )?;
    p(
        "explicit.rain_fill_fraction",
        e.rain_fill_fraction,
        e.rain_fill_fraction > 0.0 && e.rain_fill_fraction <= 1.0,
        "must lie in (0, 1]; default 0.5",
    )?;
    p(
        "explicit.max_theta_change",
        e.max_theta_change,
        e.max_theta_change > 0.0 && e.max_theta_change.is_finite(),
        "must be finite and > 0; default 0.01",
    )?;
    let m = &c.implicit;
    p(
        "implicit.min_dt_s",
        m.min_dt_s,
        m.min_dt_s > 0.0 && m.min_dt_s.is_finite(),
        "must be finite and > 0; default 1e-3 s",
    )?;
    p(
        "implicit.max_dt_s",
        m.max_dt_s,
        m.max_dt_s >= m.min_dt_s && m.max_dt_s.is_finite(),
        "must be finite and >= min_dt_s; default 3600 s",
    )?;
    p(
        "implicit.initial_dt_s",
        m.initial_dt_s,
        m.initial_dt_s > 0.0 && m.initial_dt_s.is_finite(),
        "must be finite and > 0; default 60 s",
    )?;
    p(
        "implicit.tolerance_theta",
        m.tolerance_theta,
        m.tolerance_theta > 0.0,
        "must be > 0; default 1e-10",
    )?;
    if m.max_steps == 0 {
        return Err(HydroError::InvalidParameter {
            field: "implicit.max_steps",
            value: 0.0,
            reason: "must be at least 1; default 200000".into(),
        });
    }
    p(
        "implicit.growth",
        m.growth,
        m.growth >= 1.0 && m.growth.is_finite(),
        "must be >= 1; default 1.3",
    )?;
    p(
        "implicit.max_iterations",
        m.max_iterations as f64,
        m.max_iterations >= 1,
        "must be >= 1; default 40",
    )?;
    if let FluxLaw::ConstantDiffusivity { d_m2_per_s } = c.flux_law {
        p(
            "flux_law.d_m2_per_s",
            d_m2_per_s,
            d_m2_per_s > 0.0 && d_m2_per_s.is_finite(),
            "must be finite and > 0",
        )?;
    }
    Ok(())
}

pub(crate) fn build_geometry(
    net: &impl Network,
    soils: Vec<VanGenuchten>,
    soil_of_node: Vec<u16>,
) -> Result<Geometry, HydroError> {
    OwnedNetwork::validate(net)?;
    let n = net.node_count();
    if soil_of_node.len() != n {
        return Err(HydroError::InvalidParameter {
            field: "soil_of_node",
            value: soil_of_node.len() as f64,
            reason: format!("one soil index per node is needed ({n} nodes)"),
        });
    }
    if let Some((i, &s)) = soil_of_node
        .iter()
        .enumerate()
        .find(|(_, &s)| s as usize >= soils.len())
    {
        return Err(HydroError::InvalidParameter {
            field: "soil_of_node",
            value: s as f64,
            reason: format!("node {i}: soil index must be below {}", soils.len()),
        });
    }
    let k = net.dimension() as f64;
    let volume_m3: Vec<f64> = (0..n).map(|i| net.volume_m3(i)).collect();
    let z_m: Vec<f64> = (0..n).map(|i| net.height_m(i)).collect();
    // Σ L_ic of eq. 4: the wall contacts first, then the water-carrying edges.
    let mut lsum = vec![0.0; n];
    for (i, l) in net.wall_contacts() {
        lsum[i] += l;
    }
    let m = net.edge_count();
    let mut edge_i = Vec::with_capacity(m);
    let mut edge_j = Vec::with_capacity(m);
    let mut edge_len_m = Vec::with_capacity(m);
    let mut edge_dz_m = Vec::with_capacity(m);
    let mut edge_offset_m = Vec::with_capacity(m);
    let mut degree = vec![0u32; n];
    for ed in net.edges() {
        lsum[ed.i] += ed.l_ic_m;
        lsum[ed.j] += ed.l_jc_m;
        edge_i.push(ed.i as u32);
        edge_j.push(ed.j as u32);
        let len = ed.l_ic_m + ed.l_jc_m;
        edge_len_m.push(len);
        edge_dz_m.push(z_m[ed.j] - z_m[ed.i]);
        edge_offset_m.push(ed.branch * len);
        degree[ed.i] += 1;
        degree[ed.j] += 1;
    }
    let m = edge_i.len();
    // eq. 4 geometric weight w_i = k V_i / Σ_c L_ic (0 for an isolated node without walls).
    let w_m2: Vec<f64> = (0..n)
        .map(|i| {
            if lsum[i] > 0.0 {
                k * volume_m3[i] / lsum[i]
            } else {
                0.0
            }
        })
        .collect();
    let edge_g_m: Vec<f64> = (0..m)
        .map(|e| harmonic_mean(w_m2[edge_i[e] as usize], w_m2[edge_j[e] as usize]) / edge_len_m[e])
        .collect();
    let mut adj_start = vec![0u32; n + 1];
    for i in 0..n {
        adj_start[i + 1] = adj_start[i] + degree[i];
    }
    let mut fill = adj_start.clone();
    let mut adj_edge = vec![0u32; adj_start[n] as usize];
    let mut adj_sign = vec![0.0; adj_start[n] as usize];
    let mut grav_geo_m2 = vec![0.0; n];
    for e in 0..m {
        for (node, sign) in [(edge_i[e] as usize, 1.0), (edge_j[e] as usize, -1.0)] {
            let p = fill[node] as usize;
            adj_edge[p] = e as u32;
            adj_sign[p] = sign;
            fill[node] += 1;
            grav_geo_m2[node] += edge_g_m[e] * edge_dz_m[e].abs();
        }
    }
    let theta_r = soil_of_node
        .iter()
        .map(|&s| soils[s as usize].theta_r())
        .collect();
    let theta_s = soil_of_node
        .iter()
        .map(|&s| soils[s as usize].theta_s())
        .collect();
    Ok(Geometry {
        soils,
        soil_of_node,
        volume_m3,
        z_m,
        w_m2,
        theta_r,
        theta_s,
        grav_geo_m2,
        edge_i,
        edge_j,
        edge_len_m,
        edge_g_m,
        edge_dz_m,
        edge_offset_m,
        adj_start,
        adj_edge,
        adj_sign,
    })
}
