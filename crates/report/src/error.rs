//! The crate's error type: every failure names the file (or the input) it concerns and
//! what to do about it.

use std::path::PathBuf;

/// What can go wrong while reading the paper's tables or writing the report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be read or written.
    #[error("{path}: {source} (check that the path exists and is writable/readable)")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A line of one of the paper's CSV tables is malformed.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line number (0 when the file as a whole is at fault).
        line: usize,
        /// What is wrong and what to write instead.
        message: String,
    },
    /// An argument cannot be reported (for example a negative wall time).
    #[error("{what}: {message}")]
    Input {
        /// The argument.
        what: String,
        /// What is wrong with it.
        message: String,
    },
    /// plotters could not draw a chart.
    #[error("{path}: chart not drawn: {message}")]
    Chart {
        /// The SVG file.
        path: PathBuf,
        /// plotters' message.
        message: String,
    },
    /// The MCAP writer refused a record.
    #[error("{path}: MCAP writer: {message}")]
    Mcap {
        /// The MCAP file.
        path: PathBuf,
        /// The mcap crate's message.
        message: String,
    },
}

impl ReportError {
    /// An [`ReportError::Io`] for `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        ReportError::Io {
            path: path.into(),
            source,
        }
    }
}
