//! Recordings of a run, written while it runs: the MCAP recording for Foxglove
//! (`recording.mcap`) and the VTK series for ParaView (`vtk/<scenario stem>.pvd` with
//! one `.vtp` per frame), as the scenario's `outputs: (mcap: …, vtk: …)` asks, through
//! report's [`Recordings`] sink. One frame per record time.
//!
//! `raindem run` calls [`open`] before the run, passes the sink to it, and [`finish`]
//! after it — also after a failed or interrupted run, so what was recorded stays
//! readable (the `.pvd` is rewritten after every frame anyway; the MCAP file is
//! complete only once finished).

use crate::failure::Failure;
use report::Recordings;
use scenario::LoadedScenario;
use std::path::{Path, PathBuf};

/// The file stem of the VTK series: the scenario file's stem.
pub fn vtk_stem(scenario_path: &Path) -> String {
    scenario_path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "run".into())
}

/// Opens the recordings the scenario asks for in `dir`.
pub fn open(l: &LoadedScenario, scenario_path: &Path, dir: &Path) -> Result<Recordings, Failure> {
    let o = l.scenario.outputs;
    let mut recs = Recordings::new();
    let failed = |e: report::ReportError| Failure::failed(e.to_string());
    if o.mcap {
        // Full blue at the soil's θs (it is valid: the scenario was loaded).
        let theta_s = scenario::load::soil_params(&l.scenario)
            .build()
            .map(|s| s.theta_s())
            .unwrap_or(0.4);
        recs.record_mcap(&dir.join("recording.mcap"), Some(theta_s))
            .map_err(failed)?;
    }
    if o.vtk {
        recs.record_vtk(&dir.join("vtk"), &vtk_stem(scenario_path))
            .map_err(failed)?;
    }
    Ok(recs)
}

/// Completes the files, returning those written.
pub fn finish(recs: Recordings) -> Result<Vec<PathBuf>, Failure> {
    recs.finish().map_err(|e| Failure::failed(e.to_string()))
}
