//! Water volume bookkeeping of a run.
//!
//! ```text
//! storage − initial storage = rain in − runoff + boundary in − boundary out
//! ```
//!
//! with storage Σᵢ Vᵢθᵢ (m³). Every flux is applied antisymmetrically (what leaves i enters
//! j), so the residual of this balance is round-off; [`MassBalance::relative_residual`]
//! scales it by the largest term.

use serde::Serialize;

/// Cumulative water volumes of a run, m³.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct MassBalance {
    /// Σ Vᵢθᵢ when the model was built (or the balance reset), m³.
    pub initial_storage_m3: f64,
    /// Σ Vᵢθᵢ now, m³.
    pub storage_m3: f64,
    /// Rain that reached surface nodes (before runoff), m³.
    pub rain_in_m3: f64,
    /// Water that could not be stored (a node at θs): ponding rain and overflow, m³.
    pub runoff_m3: f64,
    /// Inflow through boundary links, m³.
    pub boundary_in_m3: f64,
    /// Outflow through boundary links, m³.
    pub boundary_out_m3: f64,
}

impl MassBalance {
    /// Storage change minus net input, m³ (zero up to round-off).
    pub fn residual_m3(&self) -> f64 {
        (self.storage_m3 - self.initial_storage_m3)
            - (self.rain_in_m3 - self.runoff_m3 + self.boundary_in_m3 - self.boundary_out_m3)
    }

    /// [`Self::residual_m3`] divided by the largest of the balance terms.
    pub fn relative_residual(&self) -> f64 {
        let scale = [
            self.initial_storage_m3,
            self.storage_m3,
            self.rain_in_m3,
            self.runoff_m3,
            self.boundary_in_m3,
            self.boundary_out_m3,
        ]
        .into_iter()
        .fold(f64::MIN_POSITIVE, f64::max);
        self.residual_m3() / scale
    }
}

impl std::fmt::Display for MassBalance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "storage {:.9e} m3 (initial {:.9e}, change {:.6e}), rain in {:.6e}, runoff {:.6e}, boundary in {:.6e}, \
             boundary out {:.6e}, residual {:.3e} m3 (relative {:.3e})",
            self.storage_m3,
            self.initial_storage_m3,
            self.storage_m3 - self.initial_storage_m3,
            self.rain_in_m3,
            self.runoff_m3,
            self.boundary_in_m3,
            self.boundary_out_m3,
            self.residual_m3(),
            self.relative_residual()
        )
    }
}
