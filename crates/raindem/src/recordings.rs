//! Recordings and charts of a run: the MCAP recording (Foxglove), the VTK series
//! (ParaView) and the SVG charts. These come from the `report` crate, which provides
//! the [`FrameSink`] writers and the chart drawing; this module is the one place the
//! command line wires them, so `raindem run` only calls [`open`] before the run and
//! [`Recordings::finish`] after it.
//!
//! Status: `report` does not provide the MCAP/VTK sinks and the charts yet, so
//! [`open`] returns a sink that keeps nothing and says so in its notes; the tables
//! (`summary.json`, `sensors.csv`, `wall.csv`) are written by [`crate::outputs`]
//! regardless.

use crate::failure::Failure;
use scenario::{FrameSink, LoadedScenario, NoFrames, RunRecord};
use std::path::{Path, PathBuf};

/// The recording writers of one run.
pub struct Recordings {
    sink: Box<dyn FrameSink>,
    /// What was asked for and could not be written, in words.
    pub notes: Vec<String>,
}

impl Recordings {
    /// The sink the run sends its frames to.
    pub fn sink(&mut self) -> &mut dyn FrameSink {
        self.sink.as_mut()
    }

    /// Closes the recordings and draws the charts of `rec` into `dir`, returning the
    /// files written.
    pub fn finish(self, _rec: &RunRecord, _dir: &Path) -> Result<Vec<PathBuf>, Failure> {
        Ok(Vec::new())
    }
}

/// Opens the recordings the scenario asks for (`outputs: (mcap: …, vtk: …)`) in `dir`.
pub fn open(l: &LoadedScenario, _dir: &Path) -> Result<Recordings, Failure> {
    let o = l.scenario.outputs;
    let mut notes = Vec::new();
    let asked: Vec<&str> = [(o.mcap, "MCAP"), (o.vtk, "VTK")]
        .into_iter()
        .filter_map(|(on, name)| on.then_some(name))
        .collect();
    if !asked.is_empty() {
        notes.push(format!(
            "{} recording not written: this build of raindem has no recording writer yet (the \
             `report` crate will provide it); set `outputs: (mcap: false, vtk: false)` in {} to \
             silence this",
            asked.join(" and "),
            l.file
        ));
    }
    notes.push("charts not drawn: this build of raindem has no chart writer yet".into());
    Ok(Recordings {
        sink: Box::new(NoFrames),
        notes,
    })
}
