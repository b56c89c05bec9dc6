//! Errors of the scenario crate: every one names the scenario file, and the line and
//! column or the field, and says what to change.

use std::path::PathBuf;
use thiserror::Error;

/// Why a scenario could not be loaded, built or run.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The RON text does not parse, or names a field that does not exist.
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        /// The scenario file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// ron's message (it names the field or the expected token).
        message: String,
    },
    /// A value that parses but cannot be used.
    #[error("{file}: `{field}` = {value}: {message}")]
    Invalid {
        /// The scenario file.
        file: String,
        /// Path of the field, e.g. `particles.radius_min_m`.
        field: String,
        /// The value as written.
        value: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// A file the scenario names cannot be read.
    #[error("{file}: cannot read `{path}` ({field}): {source}")]
    Io {
        /// The scenario file.
        file: String,
        /// The field naming it.
        field: String,
        /// The path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A terrain file that does not import.
    #[error("{file}: terrain: {source}")]
    Terrain {
        /// The scenario file.
        file: String,
        /// The importer's error (it names the terrain file and the record).
        source: Box<terrain_import::ImportError>,
    },
    /// Soil or rain parameters refused by hydro.
    #[error("{file}: {field}: {source}")]
    Hydro {
        /// The scenario file.
        file: String,
        /// The field.
        field: String,
        /// hydro's error.
        source: hydro::HydroError,
    },
    /// A value refused by dem-core while building the world.
    #[error("{file}: {field}: {source}")]
    Dem {
        /// The scenario file.
        file: String,
        /// The field.
        field: String,
        /// dem-core's error.
        source: dem_core::DemError,
    },
    /// The mechanics became unstable while running.
    #[error("{file}: the mechanics became unstable during {phase}: {source}")]
    Unstable {
        /// The scenario file.
        file: String,
        /// Settling, or the interval at t = … s.
        phase: String,
        /// dem-core's diagnosis.
        source: dem_core::StepError,
    },
    /// A recording could not be written.
    #[error("writing the recording: {0}")]
    Output(#[from] std::io::Error),
}

impl ScenarioError {
    pub(crate) fn invalid(
        file: &str,
        field: impl Into<String>,
        value: impl std::fmt::Display,
        message: impl Into<String>,
    ) -> Self {
        ScenarioError::Invalid {
            file: file.to_string(),
            field: field.into(),
            value: value.to_string(),
            message: message.into(),
        }
    }
}
