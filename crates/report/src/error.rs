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

/// Why a recorded series has no start and peak ([`crate::summary::start_and_peak`], the
/// window of a gauge rise in [`crate::comparison`]); each message is a note in the
/// summary or the comparison.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StartPeakError {
    /// The times and the values differ in length.
    #[error("{times} record times but {values} values")]
    LengthMismatch {
        /// Record times.
        times: usize,
        /// Values.
        values: usize,
    },
    /// The series has no records.
    #[error("the series is empty")]
    Empty,
    /// The first record is not at t = 0.
    #[error("the first record is at t = {time_s} s, not at t = 0")]
    FirstNotAtZero {
        /// The first record time, s.
        time_s: f64,
    },
    /// The value at t = 0 is NaN or infinite.
    #[error("the value at t = 0 is {value}")]
    StartNotFinite {
        /// The value.
        value: f64,
    },
    /// A value after t = 0 is NaN or infinite.
    #[error("the value at t = {time_s} s is {value}")]
    NotFinite {
        /// The record time, s.
        time_s: f64,
        /// The value.
        value: f64,
    },
    /// Nothing was recorded after t = 0.
    #[error("no record after t = 0")]
    NoneAfterStart,
    /// The run has no value at the start or the end of a window.
    #[error("{}", .sampled.why_not(*.time_s).unwrap_or_default())]
    NotSampled {
        /// The time asked for, s.
        time_s: f64,
        /// What the run's series gave there.
        sampled: crate::comparison::Sampled,
    },
    /// A window that does not end after its start.
    #[error("the window ends at t = {end_s} s, not after its start at t = {start_s} s")]
    EmptyWindow {
        /// Start of the window, s.
        start_s: f64,
        /// End of the window, s.
        end_s: f64,
    },
    /// A run's value inside a window is NaN or infinite.
    #[error("the run's value at t = {time_s} s is {value}")]
    RunValueNotFinite {
        /// The record time, s.
        time_s: f64,
        /// The value.
        value: f64,
    },
}

/// Why an observed name matches no series of a run
/// ([`crate::comparison::simulated_series`]); the message is the reason in
/// [`crate::comparison::Unmatched`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NoMatch {
    /// A pressure series named after a gauge the run does not have.
    #[error("no wall gauge named `{name}` in the run (its gauge is `{gauge}`)")]
    OtherGauge {
        /// The observed name.
        name: String,
        /// The run's gauge.
        gauge: String,
    },
    /// A pressure series, and the run has no wall gauge.
    #[error("no wall gauge named `{name}`: the run has no wall gauge")]
    NoGauge {
        /// The observed name.
        name: String,
    },
    /// A water-content series named after a sensor the run does not have.
    #[error("no sensor named `{name}` in the run (its sensors: {})", names_or_none(.sensors))]
    NoSensor {
        /// The observed name.
        name: String,
        /// The run's sensors.
        sensors: Vec<String>,
    },
}

/// `a, b, c`, or `none` for no names.
fn names_or_none(names: &[String]) -> String {
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}
