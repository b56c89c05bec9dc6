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
    /// A line of an observed-readings CSV ([`crate::observed_csv`]) is refused.
    #[error("{path}:{line}: {kind}")]
    ObservedLine {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong and what to write instead.
        kind: ObservedError,
    },
    /// An observed-readings CSV is refused as a whole (no header, no readings).
    #[error("{path}: {kind}")]
    ObservedFile {
        /// The CSV file.
        path: PathBuf,
        /// What is wrong and what to write instead.
        kind: ObservedError,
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

/// Why a line (or the whole) of an observed-readings CSV is refused; each message says
/// what to write instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObservedError {
    /// The file has no header line.
    #[error("no header line: the file must start with `sensor,time_s,value,unit`")]
    NoHeader,
    /// The header is not the long format's.
    #[error("header is `{found}`, expected `sensor,time_s,value,unit` (one reading a row)")]
    Header {
        /// The header line as found.
        found: String,
    },
    /// No reading follows the header.
    #[error("no readings after the header: write one row `sensor,time_s,value,unit` per reading")]
    NoReadings,
    /// A row has the wrong number of fields.
    #[error(
        "{found} fields, expected 4 (sensor,time_s,value,unit); quote a name that holds a comma"
    )]
    Fields {
        /// Fields found.
        found: usize,
    },
    /// A quoted field is not closed.
    #[error("unterminated quote: close the quoted field with `\"`")]
    Quote,
    /// The sensor name is empty.
    #[error("empty sensor name: name the sensor or gauge as the scenario does")]
    EmptyName,
    /// A number does not parse.
    #[error("{column} `{text}` is not a number")]
    NotANumber {
        /// `time_s` or `value`.
        column: &'static str,
        /// The field as written.
        text: String,
    },
    /// A number is NaN or infinite.
    #[error("{column} `{text}` is not a finite number: leave out a reading that was not taken")]
    NotFinite {
        /// `time_s` or `value`.
        column: &'static str,
        /// The field as written.
        text: String,
    },
    /// The unit is not one of the accepted ones.
    #[error("unit `{found}` is not accepted: write one of {accepted}")]
    Unit {
        /// The unit as written.
        found: String,
        /// The accepted units, comma-separated.
        accepted: String,
    },
    /// A water content outside its unit's range.
    #[error("water content {value} {unit} is outside {range}{hint}")]
    OutOfRange {
        /// The value as read.
        value: f64,
        /// `fraction` or `percent`.
        unit: &'static str,
        /// `0..1` or `0..100`.
        range: &'static str,
        /// What to write instead, if there is an obvious fix.
        hint: &'static str,
    },
    /// One sensor given in units of two quantities.
    #[error(
        "sensor `{sensor}` is in `{unit}` here but in `{first_unit}` on line {first_line}: \
         one sensor measures one quantity (fraction or percent; Pa or kPa; pressure_unstated)"
    )]
    MixedQuantity {
        /// The sensor.
        sensor: String,
        /// The unit on this line.
        unit: &'static str,
        /// The unit of its first reading.
        first_unit: &'static str,
        /// The line of its first reading.
        first_line: usize,
    },
    /// Two readings of one sensor at one time.
    #[error(
        "sensor `{sensor}` has a second reading at t = {time_s} s (the first is on line \
         {first_line}): keep one reading per sensor and time"
    )]
    Duplicate {
        /// The sensor.
        sensor: String,
        /// The time, s.
        time_s: f64,
        /// The line of the first reading at that time.
        first_line: usize,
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
