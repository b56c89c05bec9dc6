//! How a command ends when it does not succeed, and the exit code that says so.
//!
//! | code | meaning |
//! | ---- | ------- |
//! | 0    | success |
//! | 1    | the run failed: the slope did not reach equilibrium, the mechanics became unstable, an output could not be written |
//! | 2    | bad input: a file that does not parse, a missing file, a value out of range, a sensor outside the body |
//! | 3    | the slope failed under the rain: the run did its job and its outputs say when, where and how much moved |
//! | 130  | stopped by Ctrl-C (the outputs hold what was done) |
//!
//! Every message names the file and says what to change; the libraries' errors already
//! do, so they are passed through whole and only classified here.

use scenario::ScenarioError;
use std::fmt;
use std::path::Path;

/// Why a command failed, with the message the user sees.
#[derive(Debug)]
pub enum Failure {
    /// Bad input (exit 2).
    BadInput(String),
    /// The work was attempted and failed (exit 1).
    RunFailed(String),
    /// Stopped by the user with Ctrl-C (exit 130).
    Interrupted(String),
    /// The run did its job and the slope failed (exit 3): a result, not an error.
    SlopeFailed(String),
}

impl Failure {
    /// The process exit code.
    pub fn exit_code(&self) -> u8 {
        match self {
            Failure::RunFailed(_) => 1,
            Failure::BadInput(_) => 2,
            Failure::Interrupted(_) => 130,
            Failure::SlopeFailed(_) => 3,
        }
    }

    /// A bad-input failure.
    pub fn bad(message: impl Into<String>) -> Self {
        Failure::BadInput(message.into())
    }

    /// A run failure.
    pub fn failed(message: impl Into<String>) -> Self {
        Failure::RunFailed(message.into())
    }

    /// Writing `path` failed: the run is lost, not the input (exit 1).
    pub fn write(path: &Path, e: impl fmt::Display) -> Self {
        Failure::RunFailed(format!(
            "{}: cannot write: {e}; check that the folder exists, is writable and has space",
            path.display()
        ))
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::BadInput(m)
            | Failure::RunFailed(m)
            | Failure::Interrupted(m)
            | Failure::SlopeFailed(m) => f.write_str(m),
        }
    }
}

/// Classifies a scenario error: the numerical ones (instability, a hydro solve that
/// fails while running, a recording that cannot be written) are run failures, the rest
/// are the scenario's fault and say which field to change.
impl From<ScenarioError> for Failure {
    fn from(e: ScenarioError) -> Self {
        let message = e.to_string();
        match &e {
            ScenarioError::Unstable { .. } | ScenarioError::Output(_) => {
                Failure::RunFailed(message)
            }
            // Raised while stepping the moisture (the scheme) or rebuilding its network;
            // the soil and rain fields are checked at load and stay bad input.
            ScenarioError::Hydro { field, .. }
                if field == "numerics.hydro_scheme" || field == "network" =>
            {
                Failure::RunFailed(message)
            }
            _ => Failure::BadInput(message),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_follow_the_table() {
        assert_eq!(Failure::bad("x").exit_code(), 2);
        assert_eq!(Failure::failed("x").exit_code(), 1);
        assert_eq!(Failure::Interrupted("x".into()).exit_code(), 130);
        assert_eq!(Failure::SlopeFailed("x".into()).exit_code(), 3);
        let e = ScenarioError::Syntax {
            file: "a.ron".into(),
            line: 3,
            column: 7,
            message: "expected `,`".into(),
        };
        let f = Failure::from(e);
        assert_eq!(f.exit_code(), 2);
        assert_eq!(f.to_string(), "a.ron:3:7: expected `,`");
    }
}
