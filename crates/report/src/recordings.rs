//! [`Recordings`]: the recordings of one run as one [`FrameSink`], the MCAP file for
//! Foxglove ([`McapSink`]) and the VTK series for ParaView ([`VtkSink`]), each frame
//! sent to both. The `raindem` command line and the xtask validation open it before a
//! run, pass it to the run, and [`Recordings::finish`] it after.

use std::path::{Path, PathBuf};

use scenario::record::SceneMesh;
use scenario::{Frame, FrameSink};

use crate::error::ReportError;
use crate::mcap_sink::McapSink;
use crate::vtk_sink::VtkSink;

/// The recording writers of one run; with none opened it keeps nothing.
#[derive(Debug, Default)]
pub struct Recordings {
    mcap: Option<(McapSink, PathBuf)>,
    vtk: Option<VtkSink>,
}

impl Recordings {
    /// A sink with no recording opened.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records into the MCAP file `path`, θ in full blue at `theta_colour_max` when
    /// given ([`McapSink::with_theta_colour_max`]).
    pub fn record_mcap(
        &mut self,
        path: &Path,
        theta_colour_max: Option<f64>,
    ) -> Result<(), ReportError> {
        let mut sink = McapSink::create(path)?;
        if let Some(theta) = theta_colour_max {
            sink = sink.with_theta_colour_max(theta);
        }
        self.mcap = Some((sink, path.to_path_buf()));
        Ok(())
    }

    /// Records a VTK series `dir/stem.pvd` with one `dir/stem_NNNNN.vtp` per frame.
    pub fn record_vtk(&mut self, dir: &Path, stem: &str) -> Result<(), ReportError> {
        self.vtk = Some(VtkSink::create(dir, stem)?);
        Ok(())
    }

    /// Completes the files; returns those written (the MCAP file, the `.pvd`).
    pub fn finish(self) -> Result<Vec<PathBuf>, ReportError> {
        let mut written = Vec::new();
        if let Some((m, path)) = self.mcap {
            m.finish()?;
            written.push(path);
        }
        if let Some(v) = self.vtk {
            written.push(v.finish()?);
        }
        Ok(written)
    }
}

impl FrameSink for Recordings {
    fn scene(&mut self, meshes: &[SceneMesh<'_>]) -> std::io::Result<()> {
        if let Some((m, _)) = &mut self.mcap {
            m.scene(meshes)?;
        }
        if let Some(v) = &mut self.vtk {
            v.scene(meshes)?;
        }
        Ok(())
    }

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
