//! ESRI ASCII grid (`.asc`) reading and writing, and its triangulation.
//!
//! Written by hand: the format is six header lines and a list of numbers, and the
//! crates that read it pull in a GDAL binding or a whole raster stack. The header keys
//! (case-insensitive, any order) are `ncols`, `nrows`, `xllcorner` or `xllcenter`,
//! `yllcorner` or `yllcenter`, `cellsize` and the optional `NODATA_value` (default
//! −9999). Then `nrows × ncols` values follow, row by row from the **north** (top)
//! row, separated by any whitespace.
//!
//! Each value is the height of the cell centre: with `xllcorner`, the centre of the
//! south-west cell is at (xllcorner + cellsize/2, yllcorner + cellsize/2); with
//! `xllcenter` it is (xllcenter, yllcenter). The surface is triangulated between
//! centres: every 2 × 2 block of neighbouring centres whose four values are all valid
//! (not NODATA) is one grid cell of the surface and becomes two triangles, split
//! along the south-west–north-east diagonal, counter-clockwise seen from above (normal
//! up). Blocks touching a NODATA value are left out, so holes and irregular outlines
//! stay holes.

use std::io::Write;
use std::path::Path;

use glam::DVec3;

use crate::error::{quoted, ImportError};
use crate::mesh::RawMesh;

/// An ESRI ASCII grid in its file units.
#[derive(Clone, Debug, PartialEq)]
pub struct EsriGrid {
    /// Number of columns (west to east).
    pub ncols: usize,
    /// Number of rows (north to south in `values`).
    pub nrows: usize,
    /// x of the centre of the south-west cell (file units, metres for our data).
    pub x_sw_center: f64,
    /// y of the centre of the south-west cell.
    pub y_sw_center: f64,
    /// Cell size (file units).
    pub cellsize: f64,
    /// The NODATA marker value.
    pub nodata: f64,
    /// Values row-major, the first row being the **north** row, as in the file.
    pub values: Vec<f64>,
}

impl EsriGrid {
    /// The value at column `col` (from west) and row `row_from_south`; `None` if
    /// NODATA or outside the grid.
    pub fn value(&self, col: usize, row_from_south: usize) -> Option<f64> {
        if col >= self.ncols || row_from_south >= self.nrows {
            return None;
        }
        let row = self.nrows - 1 - row_from_south;
        let v = *self.values.get(row * self.ncols + col)?;
        (v != self.nodata).then_some(v)
    }

    /// Plan position (x, y) of the centre of cell (`col`, `row_from_south`).
    pub fn center(&self, col: usize, row_from_south: usize) -> (f64, f64) {
        (
            self.x_sw_center + col as f64 * self.cellsize,
            self.y_sw_center + row_from_south as f64 * self.cellsize,
        )
    }

    /// Parses an ESRI ASCII grid; `path` names the source in errors.
    pub fn parse(bytes: &[u8], path: &Path) -> Result<EsriGrid, ImportError> {
        let text = std::str::from_utf8(bytes).map_err(|e| {
            let line = 1 + bytes[..e.valid_up_to()]
                .iter()
                .filter(|&&b| b == b'\n')
                .count();
            ImportError::parse(
                path,
                format!("line {line}"),
                "not valid UTF-8 text; an ESRI ASCII grid is a text file",
            )
        })?;
        let mut tokens = text
            .lines()
            .enumerate()
            .flat_map(|(k, l)| l.split_whitespace().map(move |w| (k + 1, w)))
            .peekable();

        let mut ncols = None;
        let mut nrows = None;
        let mut x = None;
        let mut y = None;
        let mut x_is_center = false;
        let mut y_is_center = false;
        let mut cellsize = None;
        let mut nodata = -9999.0;
        // Header: keyword-value pairs until the first token that is a number.
        while let Some(&(line, word)) = tokens.peek() {
            if word.parse::<f64>().is_ok() {
                break;
            }
            tokens.next();
            let key = word.to_ascii_lowercase();
            let (_, value) = tokens.next().ok_or_else(|| {
                ImportError::parse(
                    path,
                    format!("line {line}"),
                    format!("header key {} has no value", quoted(word)),
                )
            })?;
            let number = |what: &str| -> Result<f64, ImportError> {
                let v: f64 = value.parse().map_err(|_| {
                    ImportError::parse(
                        path,
                        format!("line {line}"),
                        format!("{what} value {} is not a number", quoted(value)),
                    )
                })?;
                if !v.is_finite() {
                    return Err(ImportError::NonFinite {
                        path: path.to_path_buf(),
                        location: format!("line {line}, {what}"),
                        value: v,
                    });
                }
                Ok(v)
            };
            let count = |what: &str| -> Result<usize, ImportError> {
                value
                    .parse::<usize>()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| {
                        ImportError::parse(
                            path,
                            format!("line {line}"),
                            format!("{what} must be a positive integer, got {}", quoted(value)),
                        )
                    })
            };
            match key.as_str() {
                "ncols" => ncols = Some(count("ncols")?),
                "nrows" => nrows = Some(count("nrows")?),
                "xllcorner" => x = Some(number("xllcorner")?),
                "xllcenter" => {
                    x = Some(number("xllcenter")?);
                    x_is_center = true;
                }
                "yllcorner" => y = Some(number("yllcorner")?),
                "yllcenter" => {
                    y = Some(number("yllcenter")?);
                    y_is_center = true;
                }
                "cellsize" => {
                    let c = number("cellsize")?;
                    if c <= 0.0 {
                        return Err(ImportError::parse(
                            path,
                            format!("line {line}"),
                            format!("cellsize must be > 0, got {c}"),
                        ));
                    }
                    cellsize = Some(c);
                }
                "nodata_value" => nodata = number("NODATA_value")?,
                _ => {
                    return Err(ImportError::parse(
                        path,
                        format!("line {line}"),
                        format!(
                            "unknown header key {}; an ESRI ASCII grid header has ncols, nrows, \
                             xllcorner|xllcenter, yllcorner|yllcenter, cellsize, NODATA_value",
                            quoted(word)
                        ),
                    ))
                }
            }
        }
        let missing =
            |what: &str| ImportError::parse(path, "header", format!("header has no {what}"));
        let ncols = ncols.ok_or_else(|| missing("ncols"))?;
        let nrows = nrows.ok_or_else(|| missing("nrows"))?;
        let x = x.ok_or_else(|| missing("xllcorner or xllcenter"))?;
        let y = y.ok_or_else(|| missing("yllcorner or yllcenter"))?;
        let cellsize = cellsize.ok_or_else(|| missing("cellsize"))?;
        let n = ncols.checked_mul(nrows).filter(|&n| n <= bytes.len()).ok_or_else(|| {
            ImportError::parse(
                path,
                "header",
                format!("ncols × nrows = {ncols} × {nrows} values cannot fit in a file of {} bytes: truncated or wrong header", bytes.len()),
            )
        })?;
        let mut values = Vec::with_capacity(n);
        for (line, word) in tokens.by_ref() {
            let v: f64 = word.parse().map_err(|_| {
                ImportError::parse(
                    path,
                    format!("line {line}"),
                    format!("grid value {} is not a number", quoted(word)),
                )
            })?;
            if !v.is_finite() {
                return Err(ImportError::NonFinite {
                    path: path.to_path_buf(),
                    location: format!("line {line}"),
                    value: v,
                });
            }
            if values.len() == n {
                return Err(ImportError::parse(
                    path,
                    format!("line {line}"),
                    format!("more than ncols × nrows = {n} values; check ncols and nrows"),
                ));
            }
            values.push(v);
        }
        if values.len() < n {
            return Err(ImportError::parse(
                path,
                "end of file",
                format!(
                    "{} values for ncols × nrows = {ncols} × {nrows} = {n}: the grid is truncated",
                    values.len()
                ),
            ));
        }
        let half = 0.5 * cellsize;
        Ok(EsriGrid {
            ncols,
            nrows,
            x_sw_center: if x_is_center { x } else { x + half },
            y_sw_center: if y_is_center { y } else { y + half },
            cellsize,
            nodata,
            values,
        })
    }

    /// The triangulated surface (see the module doc), in file units.
    pub(crate) fn to_raw_mesh(&self) -> RawMesh {
        let mut index = vec![u32::MAX; self.ncols * self.nrows];
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        let mut vid = |c: usize, r: usize, vertices: &mut Vec<DVec3>| -> u32 {
            let k = r * self.ncols + c;
            if index[k] == u32::MAX {
                index[k] = vertices.len() as u32;
                let (x, y) = self.center(c, r);
                vertices.push(DVec3::new(x, y, self.value(c, r).unwrap_or(0.0)));
            }
            index[k]
        };
        for r in 0..self.nrows.saturating_sub(1) {
            for c in 0..self.ncols.saturating_sub(1) {
                let valid = [(c, r), (c + 1, r), (c, r + 1), (c + 1, r + 1)]
                    .iter()
                    .all(|&(c, r)| self.value(c, r).is_some());
                if !valid {
                    continue;
                }
                let sw = vid(c, r, &mut vertices);
                let se = vid(c + 1, r, &mut vertices);
                let nw = vid(c, r + 1, &mut vertices);
                let ne = vid(c + 1, r + 1, &mut vertices);
                triangles.push([sw, se, ne]);
                triangles.push([sw, ne, nw]);
            }
        }
        RawMesh {
            vertices,
            triangles,
            groups: None,
        }
    }

    /// Writes the grid in ESRI ASCII format with `xllcenter`/`yllcenter` (so the
    /// centres are exactly the given positions) and values to `decimals` decimals.
    pub fn write<W: Write>(&self, out: &mut W, decimals: usize) -> std::io::Result<()> {
        let mut s = String::new();
        s.push_str(&format!("ncols {}\nnrows {}\n", self.ncols, self.nrows));
        s.push_str(&format!(
            "xllcenter {}\nyllcenter {}\n",
            self.x_sw_center, self.y_sw_center
        ));
        s.push_str(&format!(
            "cellsize {}\nNODATA_value {}\n",
            self.cellsize, self.nodata
        ));
        for r in 0..self.nrows {
            let row = &self.values[r * self.ncols..(r + 1) * self.ncols];
            let line: Vec<String> = row
                .iter()
                .map(|v| {
                    if *v == self.nodata {
                        format!("{}", self.nodata)
                    } else {
                        format!("{v:.decimals$}")
                    }
                })
                .collect();
            s.push_str(&line.join(" "));
            s.push('\n');
        }
        out.write_all(s.as_bytes())
    }
}
