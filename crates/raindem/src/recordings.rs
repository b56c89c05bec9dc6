//! Recordings of a run, written while it runs: the MCAP recording for Foxglove
//! (`recording.mcap`, report's [`McapSink`]) and the VTK series for ParaView
//! (`vtk/<scenario stem>.pvd` with one `.vtp` per frame, report's [`VtkSink`]), as the
//! scenario's `outputs: (mcap: …, vtk: …)` asks. One frame per record time.
//!
//! `raindem run` calls [`open`] before the run, passes [`Recordings::sink`] to it, and
//! [`Recordings::finish`] after it — also after a failed or interrupted run, so what
//! was recorded stays readable (the `.pvd` is rewritten after every frame anyway; the
//! MCAP file is complete only once finished).

use crate::failure::Failure;
use report::{McapSink, VtkSink};
use scenario::{Frame, FrameSink, LoadedScenario};
use std::path::{Path, PathBuf};

/// The recording writers of one run.
#[derive(Debug, Default)]
pub struct Recordings {
    mcap: Option<(McapSink, PathBuf)>,
    vtk: Option<VtkSink>,
}

impl FrameSink for Recordings {
    fn frame(&mut self, frame: &Frame<'_>) -> std::io::Result<()> {
        if let Some((m, _)) = &mut self.mcap {
            m.frame(frame)?;
        }
        if let Some(v) = &mut self.vtk {
            v.frame(frame)?;
        }
        Ok(())
    }
}

impl Recordings {
    /// The sink the run sends its frames to.
    pub fn sink(&mut self) -> &mut dyn FrameSink {
        self
    }

    /// Completes the files, returning those written.
    pub fn finish(self) -> Result<Vec<PathBuf>, Failure> {
        let mut written = Vec::new();
        if let Some((m, path)) = self.mcap {
            m.finish().map_err(|e| Failure::failed(e.to_string()))?;
            written.push(path);
        }
        if let Some(v) = self.vtk {
            written.push(v.finish().map_err(|e| Failure::failed(e.to_string()))?);
        }
        Ok(written)
    }
}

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
    let mut recs = Recordings::default();
    if o.mcap {
        let path = dir.join("recording.mcap");
        // Full blue at the soil's θs (it is valid: the scenario was loaded).
        let theta_s = scenario::load::soil_params(&l.scenario)
            .build()
            .map(|s| s.theta_s())
            .unwrap_or(0.4);
        let sink = McapSink::create(&path)
            .map_err(|e| Failure::failed(e.to_string()))?
            .with_theta_colour_max(theta_s);
        recs.mcap = Some((sink, path));
    }
    if o.vtk {
        let stem = vtk_stem(scenario_path);
        recs.vtk = Some(
            VtkSink::create(&dir.join("vtk"), &stem).map_err(|e| Failure::failed(e.to_string()))?,
        );
    }
    Ok(recs)
}
