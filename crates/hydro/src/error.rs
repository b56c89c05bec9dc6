//! Errors at the crate boundary.
//!
//! Every error names the field, node or file at fault and says what to do about it. The
//! hot loops (flux evaluation, updates) return no `Result`: inputs are validated once when
//! a model is built, and a step that would break the stability limit is refused before any
//! state changes.

use std::path::PathBuf;

/// Everything that can go wrong when building or running a moisture model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HydroError {
    /// A soil parameter is outside its admissible range.
    #[error("soil field `{field}` = {value}: {reason}")]
    InvalidSoil {
        /// Name of the parameter (`theta_r`, `theta_s`, `alpha_per_m`, `n`, `m`, `ks_m_per_s`, ...).
        field: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is refused and what to use instead.
        reason: String,
    },
    /// The network handed to the model is malformed.
    #[error("network {what}: {reason}")]
    InvalidNetwork {
        /// Which node, edge or field (e.g. `node 3 volume_m3`, `edge 7 l_ic_m`).
        what: String,
        /// Why it is refused and what to do.
        reason: String,
    },
    /// A model setting or run input is outside its admissible range.
    #[error("parameter `{field}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the setting.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is refused and what to use instead.
        reason: String,
    },
    /// An explicit step longer than the network stability limit was requested.
    #[error(
        "explicit step of {requested_s:.6e} s exceeds the stability limit {limit_s:.6e} s set by node {node} \
         (V_i / sum_j c_ij); the step was not taken: use a step <= the limit, the automatic step of \
         `advance`, or the implicit scheme"
    )]
    UnstableStep {
        /// The step that was asked for, s.
        requested_s: f64,
        /// The stability limit of the current state, s.
        limit_s: f64,
        /// The node that sets the limit.
        node: usize,
    },
    /// The explicit scheme would need more sub-steps than allowed to cover an interval.
    #[error(
        "explicit scheme needs more than {max_substeps} sub-steps to cover {interval_s} s (stability limit \
         {limit_s:.3e} s at node {node}, usually a node near saturation where D(θ) is large, or a node \
         under positive pressure, whose small specific storage makes the step tiny): use the \
         implicit scheme or raise `max_substeps`"
    )]
    TooManySubsteps {
        /// The interval that was asked for, s.
        interval_s: f64,
        /// The sub-step budget.
        max_substeps: usize,
        /// The last stability limit seen, s.
        limit_s: f64,
        /// The node that set it.
        node: usize,
    },
    /// The implicit nonlinear solve did not converge even at the smallest allowed step.
    #[error(
        "implicit solve did not converge at t = {time_s} s with the minimum step {dt_s:.3e} s (max residual \
         {residual:.3e} in θ, at node {node} with θ = {theta:.6}): lower `min_dt_s`, raise \
         `max_iterations`, or check the boundary data; for a fine soil (n < 2) under ponding give \
         the soil an air-entry head (`air_entry_m: Some(-0.02)`)"
    )]
    ImplicitNotConverged {
        /// Model time at the start of the failed step, s.
        time_s: f64,
        /// The last step tried, s.
        dt_s: f64,
        /// Largest scaled residual |R_i| / V_i at the last iteration.
        residual: f64,
        /// The node where it is.
        node: usize,
        /// That node's water content at the last iterate.
        theta: f64,
    },
    /// The implicit solve used its whole step budget within one interval.
    #[error(
        "implicit solve took {max_steps} steps within one interval of {interval_s} s and reached \
         only t = {time_s} s (last step {dt_s:.3e} s): the soil makes the solve crawl; a van \
         Genuchten n close to 1 does (give n ≥ 1.05, or an air-entry head `air_entry_m: \
         Some(-0.02)`), as does rain far above Ks on a fine soil"
    )]
    ImplicitTooManySteps {
        /// The interval that was asked for, s.
        interval_s: f64,
        /// The step budget ([`crate::ImplicitSettings::max_steps`]).
        max_steps: usize,
        /// Model time reached, s.
        time_s: f64,
        /// The step size when the budget ran out, s.
        dt_s: f64,
    },
    /// The stop flag ([`crate::HydroModel::set_stop_flag`]) ended an advance.
    #[error("stopped at t = {time_s} s (the stop flag was set)")]
    Stopped {
        /// Model time reached, s: the state is whole at this time.
        time_s: f64,
    },
    /// A hyetograph is malformed.
    #[error("hyetograph {source_name}{line}: {reason}", line = line.map(|l| format!(" line {l}")).unwrap_or_default())]
    InvalidHyetograph {
        /// File path or `"(in code)"`.
        source_name: String,
        /// 1-based line number in the CSV file, if any.
        line: Option<usize>,
        /// Why it is refused and what to do.
        reason: String,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        reason: String,
    },
    /// A column description (RON) could not be parsed or is inconsistent.
    #[error("column file {path}: {reason}")]
    InvalidColumn {
        /// The file (or `"(in code)"`).
        path: String,
        /// Why it is refused and what to do.
        reason: String,
    },
}
