//! Observed readings from a plain CSV a user brings: [`CsvObservations`], the second
//! [`Observations`] of the project beside the Nanping tables.
//!
//! # Format
//!
//! The long format, one reading a row, under the header `sensor,time_s,value,unit`:
//!
//! ```text
//! # readings of the example basin
//! sensor,time_s,value,unit
//! a,0,15.2,percent
//! a,1800,0.181,fraction
//! south wall,0,1.25,kPa
//! south wall,1800,1.31,kPa
//! ```
//!
//! - `sensor`: the name of a moisture sensor or of the wall gauge, as the scenario names
//!   it (matched exactly). A name holding a comma is quoted (`"a,b"`, `""` for a quote).
//! - `time_s`: seconds from the start of the run (the start of the rain), a finite
//!   number; readings before 0 or after the run's end are kept and reported as outside
//!   the run.
//! - `value`: a finite number (`NaN` or `inf` is refused: leave out a reading that was
//!   not taken).
//! - `unit`: one of `fraction` (θ, 0..1), `percent` (θ, 0..100), `Pa`, `kPa`, or
//!   `pressure_unstated` (a gauge whose unit is not known: compared only as a fraction
//!   of its start). Water contents become fractions and kPa become Pa once, here. One
//!   sensor keeps one quantity (θ in fraction and percent may mix).
//!
//! Blank lines and lines starting with `#` are skipped; a UTF-8 byte-order mark at the
//! start (as spreadsheets export) is ignored; fields are trimmed. Rows may come in any
//! order; each sensor's readings are sorted by time, and two readings of one sensor at
//! the same time are refused. Every refusal names the file and the line
//! ([`ReportError::ObservedLine`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::error::{ObservedError, ReportError};
use crate::observations::{Observations, ObservedPoint, ObservedSeries, Unit};

/// The header of the long format.
pub const HEADER: [&str; 4] = ["sensor", "time_s", "value", "unit"];

/// Readings read from a CSV file in the long format.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvObservations {
    path: PathBuf,
    series: Vec<ObservedSeries>,
}

impl CsvObservations {
    /// Reads and checks `path`.
    pub fn load(path: &Path) -> Result<Self, ReportError> {
        let text = std::fs::read_to_string(path).map_err(|e| ReportError::io(path, e))?;
        Self::parse(&text, path)
    }

    /// Parses `text`; `path` names the file in errors and in [`Observations::source`].
    pub fn parse(text: &str, path: &Path) -> Result<Self, ReportError> {
        let at = |line: usize, kind: ObservedError| ReportError::ObservedLine {
            path: path.to_path_buf(),
            line,
            kind,
        };
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut seen_header = false;
        // Per sensor, in first-seen order: its series and (unit, line) of its first row.
        let mut series: Vec<(ObservedSeries, Unit, usize)> = Vec::new();
        let mut first_at: BTreeMap<(String, u64), usize> = BTreeMap::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let trimmed = raw.trim();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            let fields = split_fields(trimmed).map_err(|k| at(line, k))?;
            if !seen_header {
                if fields != HEADER {
                    return Err(at(
                        line,
                        ObservedError::Header {
                            found: trimmed.to_string(),
                        },
                    ));
                }
                seen_header = true;
                continue;
            }
            let [name, time, value, unit] = <[String; 4]>::try_from(fields)
                .map_err(|f| at(line, ObservedError::Fields { found: f.len() }))?;
            if name.is_empty() {
                return Err(at(line, ObservedError::EmptyName));
            }
            let time_s = number("time_s", &time).map_err(|k| at(line, k))?;
            let value = number("value", &value).map_err(|k| at(line, k))?;
            let unit = Unit::parse(&unit).ok_or_else(|| {
                at(
                    line,
                    ObservedError::Unit {
                        found: unit.clone(),
                        accepted: Unit::accepted(),
                    },
                )
            })?;
            check_range(value, unit).map_err(|k| at(line, k))?;
            // `+ 0.0` makes −0 and 0 the same key.
            let key = (name.clone(), (time_s + 0.0).to_bits());
            if let Some(&first_line) = first_at.get(&key) {
                return Err(at(
                    line,
                    ObservedError::Duplicate {
                        sensor: name,
                        time_s,
                        first_line,
                    },
                ));
            }
            first_at.insert(key, line);
            let point = ObservedPoint {
                time_s,
                value: unit.to_quantity(value),
            };
            match series.iter_mut().find(|(s, _, _)| s.name == name) {
                Some((s, first_unit, first_line)) => {
                    if first_unit.quantity() != unit.quantity() {
                        return Err(at(
                            line,
                            ObservedError::MixedQuantity {
                                sensor: name,
                                unit: unit.name(),
                                first_unit: first_unit.name(),
                                first_line: *first_line,
                            },
                        ));
                    }
                    s.points.push(point);
                }
                None => series.push((
                    ObservedSeries {
                        name,
                        quantity: unit.quantity(),
                        points: vec![point],
                    },
                    unit,
                    line,
                )),
            }
        }
        let whole = |kind| ReportError::ObservedFile {
            path: path.to_path_buf(),
            kind,
        };
        if !seen_header {
            return Err(whole(ObservedError::NoHeader));
        }
        if series.is_empty() {
            return Err(whole(ObservedError::NoReadings));
        }
        let series = series
            .into_iter()
            .map(|(mut s, _, _)| {
                s.points.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
                s
            })
            .collect();
        Ok(CsvObservations {
            path: path.to_path_buf(),
            series,
        })
    }

    /// The file read.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Observations for CsvObservations {
    fn source(&self) -> String {
        self.path.display().to_string()
    }

    fn series(&self) -> &[ObservedSeries] {
        &self.series
    }
}

/// The fields of one line, trimmed; a field may be quoted (`"a,b"`, `""` inside for a
/// quote).
fn split_fields(line: &str) -> Result<Vec<String>, ObservedError> {
    let mut fields = Vec::new();
    let mut chars = line.chars().peekable();
    loop {
        while chars.next_if(|c| *c == ' ' || *c == '\t').is_some() {}
        let mut field = String::new();
        if chars.next_if_eq(&'"').is_some() {
            loop {
                match chars.next() {
                    None => return Err(ObservedError::Quote),
                    Some('"') if chars.next_if_eq(&'"').is_some() => field.push('"'),
                    Some('"') => break,
                    Some(c) => field.push(c),
                }
            }
            while chars.next_if(|c| *c != ',').is_some() {}
        } else {
            while let Some(c) = chars.next_if(|c| *c != ',') {
                field.push(c);
            }
        }
        fields.push(field.trim().to_string());
        if chars.next().is_none() {
            return Ok(fields);
        }
    }
}

/// A finite number from a field named `column`.
fn number(column: &'static str, text: &str) -> Result<f64, ObservedError> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(ObservedError::NotFinite {
            column,
            text: text.to_string(),
        }),
        Err(_) => Err(ObservedError::NotANumber {
            column,
            text: text.to_string(),
        }),
    }
}

/// A water content must lie in its unit's range; pressures may take any sign.
fn check_range(value: f64, unit: Unit) -> Result<(), ObservedError> {
    let (max, range, hint) = match unit {
        Unit::Fraction => (
            1.0,
            "0..1",
            if (0.0..=100.0).contains(&value) {
                ": write the unit `percent` if the file is in %"
            } else {
                ""
            },
        ),
        Unit::Percent => (100.0, "0..100", ""),
        Unit::Pa | Unit::KPa | Unit::PressureUnstated => return Ok(()),
    };
    if (0.0..=max).contains(&value) {
        Ok(())
    } else {
        Err(ObservedError::OutOfRange {
            value,
            unit: unit.name(),
            range,
            hint,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observations::Quantity;

    fn parse(text: &str) -> Result<CsvObservations, ReportError> {
        CsvObservations::parse(text, Path::new("obs.csv"))
    }

    #[test]
    fn readings_are_grouped_sorted_and_converted() {
        let o = parse(
            "\u{feff}# a comment\n\nsensor,time_s,value,unit\r\n\
             a,600,20,percent\n\
             wall,0,1.5,kPa\n\
             a,0,0.15,fraction\n\
             \"x, \"\"y\"\"\",0,1000,Pa\n",
        )
        .unwrap();
        let s = o.series();
        assert_eq!(s.len(), 3);
        assert_eq!(s[0].name, "a");
        assert_eq!(s[0].quantity, Quantity::WaterContent);
        let a: Vec<(f64, f64)> = s[0].points.iter().map(|p| (p.time_s, p.value)).collect();
        assert_eq!(a, vec![(0.0, 0.15), (600.0, 0.2)]);
        assert_eq!(s[1].name, "wall");
        assert_eq!(s[1].quantity, Quantity::PressurePa);
        assert_eq!(s[1].points[0].value, 1500.0);
        assert_eq!(s[2].name, "x, \"y\"");
        assert_eq!(o.source(), "obs.csv");
    }

    #[test]
    fn bad_lines_are_named_with_what_to_write() {
        let h = "sensor,time_s,value,unit\n";
        let cases = [
            ("", "obs.csv: no header line: the file must start with `sensor,time_s,value,unit`"),
            (
                "sensor,time,value,unit\n",
                "obs.csv:1: header is `sensor,time,value,unit`, expected \
                 `sensor,time_s,value,unit` (one reading a row)",
            ),
            (
                h,
                "obs.csv: no readings after the header: write one row \
                 `sensor,time_s,value,unit` per reading",
            ),
            (
                "sensor,time_s,value,unit\na,0,1\n",
                "obs.csv:2: 3 fields, expected 4 (sensor,time_s,value,unit); quote a name \
                 that holds a comma",
            ),
            (
                "sensor,time_s,value,unit\n\"a,0,1,Pa\n",
                "obs.csv:2: unterminated quote: close the quoted field with `\"`",
            ),
            (
                "sensor,time_s,value,unit\n,0,1,Pa\n",
                "obs.csv:2: empty sensor name: name the sensor or gauge as the scenario does",
            ),
            (
                "sensor,time_s,value,unit\na,soon,1,Pa\n",
                "obs.csv:2: time_s `soon` is not a number",
            ),
            (
                "sensor,time_s,value,unit\na,0,NaN,Pa\n",
                "obs.csv:2: value `NaN` is not a finite number: leave out a reading that was \
                 not taken",
            ),
            (
                "sensor,time_s,value,unit\na,0,1,mV\n",
                "obs.csv:2: unit `mV` is not accepted: write one of fraction, percent, Pa, \
                 kPa, pressure_unstated",
            ),
            (
                "sensor,time_s,value,unit\na,0,35,fraction\n",
                "obs.csv:2: water content 35 fraction is outside 0..1: write the unit \
                 `percent` if the file is in %",
            ),
            (
                "sensor,time_s,value,unit\na,0,135,percent\n",
                "obs.csv:2: water content 135 percent is outside 0..100",
            ),
            (
                "sensor,time_s,value,unit\na,0,15,percent\n\na,60,1,kPa\n",
                "obs.csv:4: sensor `a` is in `kPa` here but in `percent` on line 2: one \
                 sensor measures one quantity (fraction or percent; Pa or kPa; \
                 pressure_unstated)",
            ),
            (
                "sensor,time_s,value,unit\na,600,15,percent\nb,600,15,percent\na,600.0,0.2,fraction\n",
                "obs.csv:4: sensor `a` has a second reading at t = 600 s (the first is on \
                 line 2): keep one reading per sensor and time",
            ),
        ];
        for (text, want) in cases {
            assert_eq!(parse(text).unwrap_err().to_string(), want, "{text:?}");
        }
    }

    #[test]
    fn fields_split_on_commas_outside_quotes() {
        assert_eq!(
            split_fields(" a , \"b,c\" ,d").unwrap(),
            vec!["a", "b,c", "d"]
        );
        assert_eq!(split_fields("a,,").unwrap(), vec!["a", "", ""]);
    }
}
