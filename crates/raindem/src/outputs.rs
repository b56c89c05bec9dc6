//! The plain-text results of a run, written from its [`RunRecord`]:
//!
//! - `summary.json`: the whole record (serde), what `report` and scripts read;
//! - `sensors.csv`: `time_s,rain_depth_m,theta_<name>,…`, one row per record time, one
//!   θ column (volumetric, 0..1) per sensor;
//! - `wall.csv`: `time_s,pressure_pa,force_x_n,force_y_n,force_z_n`, when the scenario
//!   has a wall gauge (the soil's force on the gauge's facet group, N, and the earth
//!   pressure against its normal, Pa);
//! - with `--observed`, the run beside the site's readings (report's
//!   [`report::comparison`]): `comparison.json` (the [`report::Comparison`]),
//!   `comparison.md` (its tables) and `comparison.svg` (its chart).
//!
//! A run writes into a staging folder inside its output folder ([`Staging`], the
//! folder [`STAGING`]) and moves its files into place only when it has written them
//! all (also after a failed or stopped run, whose record it keeps): until then the
//! previous run's results stay whole, and a run killed outright leaves them untouched.
//! Opening the staging folder writes a file into it, so a folder the run cannot write
//! is refused before any work. The output folder's [`MANIFEST`] lists what the last run
//! wrote there; moving a new run's files into place removes those files, and only
//! those. Each file outside a run is written whole to a temporary name and then
//! renamed ([`write_atomically`]), so a reader never finds half a file.

use crate::failure::Failure;
use scenario::RunRecord;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Writes `text` to `path` through a temporary file in the same folder.
pub fn write_atomically(path: &Path, text: &str) -> Result<(), Failure> {
    write_atomically_bytes(path, text.as_bytes())
}

/// [`write_atomically`] for bytes.
pub fn write_atomically_bytes(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    let tmp = path.with_file_name(name);
    std::fs::write(&tmp, bytes).map_err(|e| Failure::write(path, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Failure::write(path, e))
}

/// Quotes a CSV field if it holds a comma, quote or line break (RFC 4180).
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The sensor table: time, rain so far and one θ column per sensor.
pub fn sensors_csv(rec: &RunRecord) -> String {
    let mut out = String::from("time_s,rain_depth_m");
    for s in &rec.sensors {
        out.push(',');
        out.push_str(&csv_field(&format!("theta_{}", s.name)));
    }
    out.push('\n');
    for (k, t) in rec.times_s.iter().enumerate() {
        let rain = rec.rain_depth_m.get(k).copied().unwrap_or(f64::NAN);
        let _ = write!(out, "{t},{rain}");
        for s in &rec.sensors {
            match s.theta.get(k) {
                Some(v) => {
                    let _ = write!(out, ",{v}");
                }
                None => out.push(','),
            }
        }
        out.push('\n');
    }
    out
}

/// The wall gauge table, if the record has a gauge.
pub fn wall_csv(rec: &RunRecord) -> Option<String> {
    let w = rec.wall.as_ref()?;
    let mut out = String::from("time_s,pressure_pa,force_x_n,force_y_n,force_z_n\n");
    for (k, t) in rec.times_s.iter().enumerate() {
        let (Some(p), Some(f)) = (w.pressure_pa.get(k), w.force_n.get(k)) else {
            continue;
        };
        let _ = writeln!(out, "{t},{p},{},{},{}", f[0], f[1], f[2]);
    }
    Some(out)
}

/// The files a run writes into its folder (besides `vtk/`).
pub const RUN_FILES: [&str; 9] = [
    "summary.json",
    "sensors.csv",
    "wall.csv",
    "water_content.svg",
    "wall_pressure.svg",
    "recording.mcap",
    COMPARISON_JSON,
    COMPARISON_MD,
    COMPARISON_SVG,
];

/// The comparison with the observed readings (`--observed`), JSON.
pub const COMPARISON_JSON: &str = "comparison.json";
/// The comparison's tables, markdown.
pub const COMPARISON_MD: &str = "comparison.md";
/// The comparison's chart, SVG.
pub const COMPARISON_SVG: &str = "comparison.svg";

/// The file in a run's folder that lists, one name per line relative to the folder,
/// the files the last run wrote there.
pub const MANIFEST: &str = ".raindem-outputs";

/// Removes what an earlier run wrote in `dir`: the files of [`RUN_FILES`] that its
/// [`MANIFEST`] lists, and the VTK frames of the same scenario, so no stale file — a
/// `wall.csv` of a scenario that has since lost its gauge, frames past the new run's
/// end — is taken for this run's. A file of the same name that no run wrote (no
/// manifest lists it) is the user's and is left alone, as are all other files.
pub fn remove_previous(dir: &Path, vtk_stem: &str) -> Result<(), Failure> {
    let remove = |p: &Path| match std::fs::remove_file(p) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Failure::bad(format!(
            "{}: cannot remove the result of an earlier run: {e}; remove it or choose another \
             folder with --out",
            p.display()
        ))),
        _ => Ok(()),
    };
    let manifest = dir.join(MANIFEST);
    let listed = std::fs::read_to_string(&manifest).unwrap_or_default();
    for f in RUN_FILES {
        if listed.lines().any(|l| l == f) {
            remove(&dir.join(f))?;
        }
    }
    remove(&manifest)?;
    let vtk = dir.join("vtk");
    if let Ok(entries) = std::fs::read_dir(&vtk) {
        let frame_prefix = format!("{vtk_stem}_");
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let ours = name == format!("{vtk_stem}.pvd")
                || (name.starts_with(&frame_prefix) && name.ends_with(".vtp"));
            if ours {
                remove(&e.path())?;
            }
        }
    }
    Ok(())
}

/// The folder, inside a run's output folder, that the run writes into.
pub const STAGING: &str = ".raindem-staging";

/// A run's staging folder: where its files are written before they are moved into the
/// output folder together ([`Staging::commit`]).
#[derive(Debug)]
pub struct Staging {
    out: PathBuf,
    dir: PathBuf,
}

impl Staging {
    /// Creates `out` and its staging folder (clearing a staging folder a killed run left)
    /// and writes a file there, so an output folder that cannot be written is bad input
    /// found before the run.
    pub fn open(out: &Path) -> Result<Self, Failure> {
        crate::create_out_dir(&out.to_path_buf())?;
        let dir = out.join(STAGING);
        let cannot = |e: std::io::Error| {
            Failure::bad(format!(
                "{}: cannot write into the output folder: {e}; choose another with --out",
                out.display()
            ))
        };
        match std::fs::remove_dir_all(&dir) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(cannot(e)),
            _ => {}
        }
        std::fs::create_dir(&dir).map_err(cannot)?;
        std::fs::write(dir.join(MANIFEST), b"").map_err(cannot)?;
        Ok(Self {
            out: out.to_path_buf(),
            dir,
        })
    }

    /// The folder to write into.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Removes the staging folder and what is in it, leaving the output folder as it
    /// was (best effort: a folder left behind is cleared by the next run).
    pub fn discard(self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }

    /// Moves every file of the staging folder into the output folder (the VTK frames
    /// too), after removing what the previous run there wrote ([`remove_previous`]),
    /// writes the [`MANIFEST`] and removes the staging folder. Returns the final paths
    /// of `written`, the files the run names in its summary.
    pub fn commit(self, written: &[PathBuf], vtk_stem: &str) -> Result<Vec<PathBuf>, Failure> {
        remove_previous(&self.out, vtk_stem)?;
        let probe = self.dir.join(MANIFEST);
        let mut staged = Vec::new();
        files_under(&self.dir, &mut staged).map_err(|e| Failure::write(&self.dir, e))?;
        let mut moved = Vec::with_capacity(staged.len());
        for p in staged.iter().filter(|p| **p != probe) {
            let Ok(rel) = p.strip_prefix(&self.dir) else {
                continue;
            };
            let to = self.out.join(rel);
            if let Some(parent) = to.parent() {
                std::fs::create_dir_all(parent).map_err(|e| Failure::write(&to, e))?;
            }
            std::fs::rename(p, &to).map_err(|e| Failure::write(&to, e))?;
            moved.push(to);
        }
        write_manifest(&self.out, &moved)?;
        std::fs::remove_dir_all(&self.dir).map_err(|e| Failure::write(&self.dir, e))?;
        Ok(written
            .iter()
            .map(|p| match p.strip_prefix(&self.dir) {
                Ok(rel) => self.out.join(rel),
                Err(_) => p.clone(),
            })
            .collect())
    }
}

/// Appends the files under `dir` (recursively) to `out`.
fn files_under(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        if e.file_type()?.is_dir() {
            files_under(&e.path(), out)?;
        } else {
            out.push(e.path());
        }
    }
    Ok(())
}

/// Writes the [`MANIFEST`] of `dir`: the names, relative to `dir`, of the files in
/// `written` that lie in it.
pub fn write_manifest(dir: &Path, written: &[PathBuf]) -> Result<(), Failure> {
    let mut text = String::new();
    for p in written {
        if let Ok(rel) = p.strip_prefix(dir) {
            let _ = writeln!(text, "{}", rel.display());
        }
    }
    write_atomically(&dir.join(MANIFEST), &text)
}

/// Writes `summary.json`, `sensors.csv` and (with a gauge) `wall.csv` into `dir`,
/// returning the paths written.
pub fn write_tables(rec: &RunRecord, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let mut written = Vec::new();
    let json = serde_json::to_string_pretty(rec)
        .map_err(|e| Failure::failed(format!("serialising the run record: {e}")))?;
    let path = dir.join("summary.json");
    write_atomically(&path, &json)?;
    written.push(path);
    let path = dir.join("sensors.csv");
    write_atomically(&path, &sensors_csv(rec))?;
    written.push(path);
    if let Some(csv) = wall_csv(rec) {
        let path = dir.join("wall.csv");
        write_atomically(&path, &csv)?;
        written.push(path);
    }
    Ok(written)
}

/// Writes `comparison.json`, `comparison.md` and `comparison.svg` into `dir`, returning
/// the paths written.
pub fn write_comparison(
    rec: &RunRecord,
    c: &report::Comparison,
    dir: &Path,
) -> Result<Vec<PathBuf>, Failure> {
    let json = dir.join(COMPARISON_JSON);
    write_atomically(&json, &(c.to_json() + "\n"))?;
    let svg = dir.join(COMPARISON_SVG);
    let partial = dir.join(format!("{COMPARISON_SVG}.partial"));
    report::charts::comparison_chart(&partial, &[(rec, c)])
        .map_err(|e| Failure::failed(e.to_string()))?;
    std::fs::rename(&partial, &svg).map_err(|e| Failure::write(&svg, e))?;
    let md = dir.join(COMPARISON_MD);
    let page = format!(
        "# {} / {}: observed against simulated\n\n{}",
        rec.scenario,
        rec.model,
        report::markdown::comparison_section(std::slice::from_ref(c), Some(COMPARISON_SVG))
    );
    write_atomically(&md, &page)?;
    Ok(vec![json, md, svg])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_with_commas_are_quoted() {
        assert_eq!(csv_field("a"), "a");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }
}
