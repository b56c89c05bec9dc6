//! Lab direct shear results: the CSV table that the calibration inverts.
//!
//! Gu et al. (2022), sect. 2.2 steps (1)–(2): samples at 5–10 water contents, each sheared
//! at normal stresses of 50, 100 and 200 kPa, giving the shear stress at failure. One test
//! per line:
//!
//! ```text
//! water_content_pct,normal_stress_kpa,shear_strength_kpa
//! 5,50,24.28
//! ```
//!
//! * the first non-comment line is exactly that header (spaces around fields allowed);
//! * then three plain decimal numbers per line, no quoting; blank lines and lines starting
//!   with `#` are skipped; a UTF-8 byte-order mark is ignored;
//! * water content in % (0–100, w = 100·θ), stresses in kPa, both > 0. They are converted
//!   to Pa once here: inside the crate every stress is in Pa.
//!
//! Errors name the file, the 1-based line, the column and what to do.
//!
//! [`LabTable::groups`] groups tests by water content (exactly equal values: `5` and `5.0`
//! are one group, `5.01` another), ordered by increasing water content, the tests of a
//! group by increasing normal stress then file order.

use crate::mohr_coulomb::{fit_mohr_coulomb, MohrCoulombError, MohrCoulombFit};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The required header, column by column.
pub const LAB_COLUMNS: [&str; 3] = [
    "water_content_pct",
    "normal_stress_kpa",
    "shear_strength_kpa",
];

/// One direct shear test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LabTest {
    /// 1-based line of the file it came from.
    pub line: usize,
    /// Water content, % (w = 100·θ).
    pub water_content_pct: f64,
    /// Normal stress, Pa.
    pub normal_stress_pa: f64,
    /// Peak shear strength, Pa.
    pub shear_strength_pa: f64,
}

impl LabTest {
    /// Volumetric water content θ = w/100.
    pub fn theta(&self) -> f64 {
        self.water_content_pct / 100.0
    }
}

/// A parsed lab table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LabTable {
    /// File name (or label) it was read from, for messages.
    pub source_name: String,
    /// The tests in file order.
    pub tests: Vec<LabTest>,
}

/// The tests at one water content.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LabGroup {
    /// Water content, %.
    pub water_content_pct: f64,
    /// Tests by increasing normal stress.
    pub tests: Vec<LabTest>,
}

impl LabGroup {
    /// Volumetric water content θ = w/100.
    pub fn theta(&self) -> f64 {
        self.water_content_pct / 100.0
    }

    /// Normal stresses, Pa.
    pub fn normal_stresses_pa(&self) -> Vec<f64> {
        self.tests.iter().map(|t| t.normal_stress_pa).collect()
    }

    /// Shear strengths, Pa.
    pub fn shear_strengths_pa(&self) -> Vec<f64> {
        self.tests.iter().map(|t| t.shear_strength_pa).collect()
    }

    /// The lab Mohr–Coulomb envelope of this group.
    pub fn mohr_coulomb(&self) -> Result<MohrCoulombFit, MohrCoulombError> {
        fit_mohr_coulomb(&self.normal_stresses_pa(), &self.shear_strengths_pa())
    }
}

/// Why a lab table could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LabTableError {
    /// The file could not be read.
    #[error("{path}: cannot read the lab table: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A line is malformed.
    #[error("{source_name}:{line}: {}{problem}; {fix}", column_prefix(.column))]
    Format {
        /// File name or label.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// 1-based column index and name, when one column is at fault.
        column: Option<(usize, &'static str)>,
        /// What is wrong.
        problem: String,
        /// What to do.
        fix: String,
    },
}

fn column_prefix(column: &Option<(usize, &'static str)>) -> String {
    match column {
        Some((i, name)) => format!("column {i} ({name}): "),
        None => String::new(),
    }
}

impl LabTable {
    /// Reads and parses a lab table file.
    pub fn read(path: &Path) -> Result<LabTable, LabTableError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| LabTableError::Io {
            path: name.clone(),
            message: e.to_string(),
        })?;
        Self::parse_str(&text, &name)
    }

    /// Parses lab table text; `source_name` prefixes every error message.
    pub fn parse_str(text: &str, source_name: &str) -> Result<LabTable, LabTableError> {
        let err =
            |line: usize, column: Option<(usize, &'static str)>, problem: String, fix: &str| {
                LabTableError::Format {
                    source_name: source_name.to_string(),
                    line,
                    column,
                    problem,
                    fix: fix.to_string(),
                }
            };
        let header_text = LAB_COLUMNS.join(",");
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut header_line = None;
        let mut tests = Vec::new();
        let mut last_line = 0;
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            last_line = line;
            let trimmed = raw.trim();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = trimmed.split(',').map(str::trim).collect();
            if header_line.is_none() {
                if fields != LAB_COLUMNS {
                    return Err(err(
                        line,
                        None,
                        format!("the header is `{trimmed}`"),
                        &format!("the first line that is not a comment must be `{header_text}`"),
                    ));
                }
                header_line = Some(line);
                continue;
            }
            if fields.len() != 3 {
                return Err(err(
                    line,
                    None,
                    format!("{} field(s), expected 3", fields.len()),
                    &format!(
                        "write one test per line as three comma-separated numbers: {header_text}"
                    ),
                ));
            }
            let mut values = [0.0; 3];
            for (k, field) in fields.iter().enumerate() {
                let column = Some((k + 1, LAB_COLUMNS[k]));
                let unit = if k == 0 { "%" } else { "kPa" };
                let value: f64 = field.parse().map_err(|_| {
                    err(
                        line,
                        column,
                        format!("`{field}` is not a number"),
                        &format!("write a plain decimal number in {unit}"),
                    )
                })?;
                if !value.is_finite() {
                    return Err(err(
                        line,
                        column,
                        format!("`{field}` is not finite"),
                        &format!("write a finite number in {unit}"),
                    ));
                }
                values[k] = value;
            }
            let [w, sigma_kpa, tau_kpa] = values;
            if !(0.0..=100.0).contains(&w) {
                return Err(err(
                    line,
                    Some((1, LAB_COLUMNS[0])),
                    format!("{w} % is outside 0–100 %"),
                    "give the water content in percent (w = 100·θ)",
                ));
            }
            if sigma_kpa <= 0.0 {
                return Err(err(
                    line,
                    Some((2, LAB_COLUMNS[1])),
                    format!("{sigma_kpa} kPa is not positive"),
                    "a direct shear test needs a compressive normal stress > 0 kPa",
                ));
            }
            if tau_kpa <= 0.0 {
                return Err(err(
                    line,
                    Some((3, LAB_COLUMNS[2])),
                    format!("{tau_kpa} kPa is not positive"),
                    "give the peak shear strength at failure, > 0 kPa",
                ));
            }
            tests.push(LabTest {
                line,
                water_content_pct: w,
                normal_stress_pa: sigma_kpa * 1e3,
                shear_strength_pa: tau_kpa * 1e3,
            });
        }
        match header_line {
            None => Err(err(
                last_line.max(1),
                None,
                "no header".to_string(),
                &format!("the first line that is not a comment must be `{header_text}`"),
            )),
            Some(h) if tests.is_empty() => Err(err(
                h,
                None,
                "no tests after the header".to_string(),
                "add one line per direct shear test",
            )),
            Some(_) => Ok(LabTable {
                source_name: source_name.to_string(),
                tests,
            }),
        }
    }

    /// Tests grouped by water content, by increasing water content.
    pub fn groups(&self) -> Vec<LabGroup> {
        let mut sorted = self.tests.clone();
        // Stable sort: equal (w, σ) keep file order.
        sorted.sort_by(|a, b| {
            a.water_content_pct
                .total_cmp(&b.water_content_pct)
                .then(a.normal_stress_pa.total_cmp(&b.normal_stress_pa))
        });
        let mut groups: Vec<LabGroup> = Vec::new();
        for t in sorted {
            match groups.last_mut() {
                Some(g) if g.water_content_pct == t.water_content_pct => g.tests.push(t),
                _ => groups.push(LabGroup {
                    water_content_pct: t.water_content_pct,
                    tests: vec![t],
                }),
            }
        }
        groups
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_converts_to_pa_and_groups() {
        let text = "# comment\n\n water_content_pct , normal_stress_kpa,shear_strength_kpa\n\
                    10,100,45.5\n5,200,80\n5.0,50,25\n10,50,30\n";
        let table = LabTable::parse_str(text, "t.csv").unwrap();
        assert_eq!(table.tests.len(), 4);
        assert_eq!(table.tests[0].line, 4);
        assert_eq!(table.tests[0].normal_stress_pa, 100e3);
        assert_eq!(table.tests[0].shear_strength_pa, 45.5e3);
        let groups = table.groups();
        assert_eq!(groups.len(), 2);
        assert_eq!(groups[0].water_content_pct, 5.0);
        assert_eq!(groups[0].normal_stresses_pa(), vec![50e3, 200e3]);
        assert_eq!(groups[1].normal_stresses_pa(), vec![50e3, 100e3]);
        assert_eq!(groups[1].tests[1].line, 4);
    }

    #[test]
    fn the_column_at_fault_is_named() {
        let text = "water_content_pct,normal_stress_kpa,shear_strength_kpa\n10,abc,3\n";
        assert_eq!(
            LabTable::parse_str(text, "t.csv").unwrap_err().to_string(),
            "t.csv:2: column 2 (normal_stress_kpa): `abc` is not a number; write a plain decimal \
             number in kPa"
        );
    }
}
