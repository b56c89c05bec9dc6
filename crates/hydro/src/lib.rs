//! hydro: moisture transfer on a particle network (Gu et al. 2022, sections 2.1 and 2.3),
//! corrected and extended.
//!
//! Every node (particle) carries a volumetric water content θᵢ in its equivalent continuous
//! volume Vᵢ; water moves along edges (contacts). hydro sees the particles only through the
//! [`Network`] trait, so it runs on lattices in tests and on DEM contacts in scenarios.
//!
//! - [`van_genuchten`]: retention θ(h), h(θ), Mualem K(θ), D(θ) of eq. 3, Table 1 readings,
//!   regularisation of the singular ends;
//! - [`network`]: the [`Network`] trait and the owned [`OwnedNetwork`] (columns, lattices);
//! - [`flux_law`]: the `paper` law (eqs. 4–6, harmonic eq. 5) and the `richards` law;
//! - [`model`]: [`HydroModel`], state and the conservative update; [`explicit`] and
//!   [`implicit`] stepping;
//! - [`hyetograph`], [`boundary`], [`mass_balance`]: rain, boundary faces, bookkeeping;
//! - [`seepage`]: hydraulic gradient and seepage force (eqs. 7–8);
//! - [`suction_stress`]: the suction stress σˢ = γ_w·Se·h and the Bishop pressure field
//!   with its gradient, for a mechanics that carries effective stress;
//! - [`column`](mod@column): the 1-D column tool behind `examples/column.rs`.
//!
//! A coupling loop builds a [`HydroModel`] on the frozen contact network, calls
//! [`HydroModel::set_rain`] with the surface nodes and their catchment areas, then each
//! interval [`HydroModel::advance`], and reads [`HydroModel::theta`],
//! [`HydroModel::seepage_forces_n`] and [`HydroModel::mass_balance`]; after the contacts
//! change, [`HydroModel::set_network`] keeps θ and the balance.
//!
//! Determinism: results are bitwise identical for any rayon thread count (see [`model`]).
//!
//! # Known limits
//!
//! - Positive pore pressure only in soils with specific storage
//!   ([`van_genuchten::VanGenuchten::with_specific_storage`]): there a saturated node
//!   holds h > 0 and a perched water table builds over an impermeable bed. A soil
//!   without it keeps θ ≤ θs with h = 0 when saturated, and water a saturated node
//!   cannot take overflows ([`OverflowPolicy`]): ponding runoff at the surface, runoff
//!   or a pass downslope in the interior.
//! - The implicit scheme is a frozen-K Picard iteration with an active set at θs; it is
//!   first order in time and converges linearly (no Newton Jacobian).
//! - Both schemes are first order in time; the explicit automatic step adds an accuracy
//!   limit (`explicit.max_theta_change`, default 0.01) to the stability limit.
//! - The least-squares head gradient uses neighbouring nodes only (boundary links do not
//!   enter the fit).

pub mod boundary;
pub mod column;
pub mod error;
pub mod explicit;
pub mod flux_law;
pub mod hyetograph;
pub mod implicit;
pub mod mass_balance;
pub mod model;
pub mod network;
pub mod seepage;
pub mod suction_stress;
pub mod van_genuchten;

pub use boundary::{BoundaryKind, BoundaryLink};
pub use error::HydroError;
pub use flux_law::{ConductivityMean, FluxLaw};
pub use hyetograph::Hyetograph;
pub use mass_balance::MassBalance;
pub use model::{
    AdvanceReport, ExplicitSettings, HydroConfig, HydroModel, ImplicitSettings, OverflowPolicy,
    Scheme, StageTimers, StepLimit,
};
pub use network::{Edge, Network, OwnedNetwork};
pub use seepage::{SeepageDirection, GAMMA_W_N_PER_M3};
pub use van_genuchten::{Hydraulics, Table1Reading, VanGenuchten, VanGenuchtenParams};
