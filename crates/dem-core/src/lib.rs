//! dem-core: sphere discrete element engine with triangle-mesh walls.
//!
//! See `docs/ARCHITECTURE.md` for the place of this crate in raindem. In short: a
//! [`World`] holds a struct-of-arrays [`ParticleSet`], triangle-mesh walls
//! ([`TriMeshWall`]), the [`ContactModel`] (its [`ElasticLaw`] linear or
//! Hertz–Mindlin, evaluated through the [`ContactLaw`] seam) and the
//! [`IntegrationParameters`];
//! [`World::step`] runs the ordered pipeline of `pipeline.rs` (neighbours → contacts →
//! forces → integration), each stage timed in [`Counters`]. dem-core does no I/O and
//! knows nothing of water: per-particle friction, mass and external force are the
//! only hooks a coupled model needs, and [`World::contacts`] is the read-only view of
//! the contact network.
//! [`strength_reduction`] finds a factor of safety from a saved state; `snapshot.rs`
//! writes a world's state as plain numbers ([`WorldState`]) and reads it back, bit for
//! bit, so a caller can keep it on disk.

pub mod closest_point_triangle;
pub mod contact_hertz_mindlin;
pub mod contact_law;
mod contact_sphere_sphere;
mod contact_sphere_trimesh;
mod counters;
mod equilibrium;
mod error;
mod integrate;
mod neighbour_list;
mod params;
mod particles;
mod pipeline;
mod snapshot;
pub mod strength_reduction;
mod team;
mod view;
mod wall;
mod world;

pub use contact_hertz_mindlin::HertzMindlinLaw;
pub use contact_law::{ContactLaw, ContactResponse, LinearLaw, LinearWallLaw, PairLaw};
pub use counters::Counters;
pub use equilibrium::{
    EquilibriumJudge, MeanRatio, RelaxOutcome, RelaxPlan, RelaxStop, UnbalancedForce,
};
pub use error::{DemError, StepError};
pub use params::{
    BondStrength, ContactCohesion, ContactModel, ElasticLaw, FrictionRule, HertzMindlin,
    IntegrationParameters, LinearSprings, WallMaterial,
};
pub use particles::{Fixity, ParticleSet, ParticleSpec};
pub use snapshot::WorldState;
pub use strength_reduction::{
    factor_of_safety, factor_of_safety_near, Bracket, StrengthReductionError,
    StrengthReductionOutcome, StrengthReductionSettings, Trial, TrialVerdict,
};
pub use view::{ContactInfo, Energy, WallContactInfo};
pub use wall::{TriMeshWall, WallId};
pub use world::World;

pub use glam::DVec3;
