//! The paper's numbers the report compares with: Table 2 (water content at the seven
//! sensors, 27 April 2022) and Table 3 (retaining-wall earth pressure, 12 May 2022) of
//! Gu et al. (2022), read from `data/nanping/table2.csv` and `table3.csv`.
//!
//! The files are small and fixed in shape, so they are read by a hand parser that
//! names the file and the line of anything it refuses:
//!
//! - `table2.csv`: header `point,initial_pct,field_pct,paper_pct`, one row per sensor
//!   (point numbers unique, values finite, in percent);
//! - `table3.csv`: header `series,start,peak,rise`, a `field` row and one row per model
//!   (`proposed`, `saturated_water_content`, `seepage_force`); `rise` must equal
//!   `peak − start` to the 5 printed decimals (within 2 × 10⁻⁵).
//!
//! Blank lines and lines starting with `#` are skipped. The errors the paper printed
//! beside its tables (magnitudes, rounded as printed) are kept here as constants so the
//! report can show them next to the errors recomputed from the tables.

use std::path::{Path, PathBuf};

use scenario::schema::ModelVariant;

use crate::error::ReportError;

/// Table 2 relative errors as printed by the paper, %, points 1–7. They are magnitudes:
/// the paper drops the sign (point 2 is (33.37 − 36.40)/36.40 = −8.32 %).
pub const TABLE2_PRINTED_ERROR_PCT: [f64; 7] = [4.17, 8.32, 2.04, 1.01, 1.98, 0.0, 9.8];

/// Table 3 errors on the pressure rise as printed by the paper, %, per model. Magnitudes
/// of (simulated rise − monitored rise)/monitored rise; the proposed model's −11.58 % is
/// printed as 11.5.
pub const TABLE3_PRINTED_ERROR_PCT: [(ModelVariant, f64); 3] = [
    (ModelVariant::Proposed, 11.5),
    (ModelVariant::SaturatedWaterContent, 17.82),
    (ModelVariant::SeepageForce, 38.99),
];

/// The printed Table 2 error of a point (1-based), if the paper has one.
pub fn table2_printed_error_pct(point: u32) -> Option<f64> {
    let i = usize::try_from(point).ok()?.checked_sub(1)?;
    TABLE2_PRINTED_ERROR_PCT.get(i).copied()
}

/// The printed Table 3 error of a model, if the paper has one.
pub fn table3_printed_error_pct(model: ModelVariant) -> Option<f64> {
    TABLE3_PRINTED_ERROR_PCT
        .iter()
        .find(|(m, _)| *m == model)
        .map(|(_, e)| *e)
}

/// One row of Table 2, water content in percent (volumetric θ × 100).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table2Row {
    /// Monitoring point, 1–7.
    pub point: u32,
    /// Initial water content (Fig. 4), %.
    pub initial_pct: f64,
    /// Field monitoring at the end of the 27 April rain, %.
    pub field_pct: f64,
    /// The paper's simulation at the end of the rain, %.
    pub paper_pct: f64,
}

/// Start, peak and rise of an earth-pressure series (the paper's unit is not stated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureRow {
    /// Value at the start of the rain.
    pub start: f64,
    /// Largest value during the event.
    pub peak: f64,
    /// `peak − start` as printed.
    pub rise: f64,
}

/// Table 3: the monitored series and the paper's three models.
#[derive(Debug, Clone, PartialEq)]
pub struct Table3 {
    /// The monitored wall pressure.
    pub field: PressureRow,
    /// The paper's simulations, by model, in file order.
    pub models: Vec<(ModelVariant, PressureRow)>,
}

impl Table3 {
    /// The paper's row for a model, if the table has it.
    pub fn model(&self, model: ModelVariant) -> Option<&PressureRow> {
        self.models
            .iter()
            .find(|(m, _)| *m == model)
            .map(|(_, r)| r)
    }
}

/// Both tables, and where they were read from.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperData {
    /// Table 2 rows, in file order.
    pub table2: Vec<Table2Row>,
    /// Table 3.
    pub table3: Table3,
    /// The directory the tables came from (for the report's links); empty when parsed
    /// from strings.
    pub source_dir: PathBuf,
}

impl PaperData {
    /// Reads `dir/table2.csv` and `dir/table3.csv` (normally `data/nanping`).
    pub fn load(dir: &Path) -> Result<Self, ReportError> {
        let p2 = dir.join("table2.csv");
        let p3 = dir.join("table3.csv");
        let t2 = std::fs::read_to_string(&p2).map_err(|e| ReportError::io(&p2, e))?;
        let t3 = std::fs::read_to_string(&p3).map_err(|e| ReportError::io(&p3, e))?;
        Ok(PaperData {
            table2: parse_table2(&t2, &p2)?,
            table3: parse_table3(&t3, &p3)?,
            source_dir: dir.to_path_buf(),
        })
    }

    /// The Table 2 row of a point.
    pub fn table2_point(&self, point: u32) -> Option<&Table2Row> {
        self.table2.iter().find(|r| r.point == point)
    }
}

/// The data lines of a CSV text: (1-based line number, trimmed fields), the header
/// checked against `header` and dropped.
fn data_lines<'a>(
    text: &'a str,
    path: &Path,
    header: &[&str],
) -> Result<Vec<(usize, Vec<&'a str>)>, ReportError> {
    let mut rows = Vec::new();
    let mut seen_header = false;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim_start_matches('\u{feff}').trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if !seen_header {
            if fields != header {
                return Err(ReportError::Parse {
                    path: path.to_path_buf(),
                    line: line_no,
                    message: format!("header is `{line}`, expected `{}`", header.join(",")),
                });
            }
            seen_header = true;
            continue;
        }
        if fields.len() != header.len() {
            return Err(ReportError::Parse {
                path: path.to_path_buf(),
                line: line_no,
                message: format!(
                    "{} fields, expected {} ({})",
                    fields.len(),
                    header.len(),
                    header.join(",")
                ),
            });
        }
        rows.push((line_no, fields));
    }
    if !seen_header {
        return Err(ReportError::Parse {
            path: path.to_path_buf(),
            line: 0,
            message: format!(
                "no header line: the file must start with `{}`",
                header.join(",")
            ),
        });
    }
    Ok(rows)
}

fn number(path: &Path, line: usize, column: &str, text: &str) -> Result<f64, ReportError> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(ReportError::Parse {
            path: path.to_path_buf(),
            line,
            message: format!("{column} `{text}` is not a finite number"),
        }),
    }
}

/// Parses Table 2 (`point,initial_pct,field_pct,paper_pct`); `path` names the file in
/// errors.
pub fn parse_table2(text: &str, path: &Path) -> Result<Vec<Table2Row>, ReportError> {
    let header = ["point", "initial_pct", "field_pct", "paper_pct"];
    let mut rows: Vec<Table2Row> = Vec::new();
    for (line, f) in data_lines(text, path, &header)? {
        let point = match f[0].parse::<u32>() {
            Ok(p) if p >= 1 => p,
            _ => {
                return Err(ReportError::Parse {
                    path: path.to_path_buf(),
                    line,
                    message: format!("point `{}` is not a whole number ≥ 1", f[0]),
                })
            }
        };
        if rows.iter().any(|r| r.point == point) {
            return Err(ReportError::Parse {
                path: path.to_path_buf(),
                line,
                message: format!("point {point} appears twice: keep one row per point"),
            });
        }
        rows.push(Table2Row {
            point,
            initial_pct: number(path, line, "initial_pct", f[1])?,
            field_pct: number(path, line, "field_pct", f[2])?,
            paper_pct: number(path, line, "paper_pct", f[3])?,
        });
    }
    if rows.is_empty() {
        return Err(ReportError::Parse {
            path: path.to_path_buf(),
            line: 0,
            message: "no data rows after the header".into(),
        });
    }
    Ok(rows)
}

/// Tolerance on `rise = peak − start` in Table 3 (values printed to 5 decimals).
const RISE_TOLERANCE: f64 = 2e-5;

/// Parses Table 3 (`series,start,peak,rise`, a `field` row and one row per model);
/// `path` names the file in errors.
pub fn parse_table3(text: &str, path: &Path) -> Result<Table3, ReportError> {
    let header = ["series", "start", "peak", "rise"];
    let mut field = None;
    let mut models: Vec<(ModelVariant, PressureRow)> = Vec::new();
    for (line, f) in data_lines(text, path, &header)? {
        let name = f[0];
        if name.is_empty() {
            return Err(ReportError::Parse {
                path: path.to_path_buf(),
                line,
                message: "empty series name".into(),
            });
        }
        let row = PressureRow {
            start: number(path, line, "start", f[1])?,
            peak: number(path, line, "peak", f[2])?,
            rise: number(path, line, "rise", f[3])?,
        };
        let diff = row.peak - row.start;
        if (diff - row.rise).abs() > RISE_TOLERANCE {
            return Err(ReportError::Parse {
                path: path.to_path_buf(),
                line,
                message: format!(
                    "rise {} is not peak − start = {diff:.5}: correct the row",
                    f[3]
                ),
            });
        }
        let model = match name {
            "field" => None,
            _ => Some(
                ModelVariant::from_record_name(name).ok_or_else(|| ReportError::Parse {
                    path: path.to_path_buf(),
                    line,
                    message: format!(
                        "series `{name}` is neither `field` nor a model: write one of field, {}",
                        ModelVariant::ALL.map(ModelVariant::record_name).join(", ")
                    ),
                })?,
            ),
        };
        let duplicate = match model {
            None => field.is_some(),
            Some(m) => models.iter().any(|(n, _)| *n == m),
        };
        if duplicate {
            return Err(ReportError::Parse {
                path: path.to_path_buf(),
                line,
                message: format!("series `{name}` appears twice: keep one row per series"),
            });
        }
        match model {
            None => field = Some(row),
            Some(m) => models.push((m, row)),
        }
    }
    let field = field.ok_or_else(|| ReportError::Parse {
        path: path.to_path_buf(),
        line: 0,
        message: "no `field` row: add the monitored start,peak,rise".into(),
    })?;
    Ok(Table3 { field, models })
}
