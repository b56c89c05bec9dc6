//! A [`FrameSink`] writing the run for ParaView: one VTK XML PolyData file (`.vtp`,
//! ASCII) per frame and a `.pvd` collection listing them with their times.
//!
//! Each `.vtp` holds the particle centres as points (m), one vertex cell per particle
//! (so ParaView draws them without a filter; a Glyph filter scaled by `radius` shows
//! spheres), and the point-data arrays, all `Float64`:
//!
//! | array | components | unit |
//! |---|---|---|
//! | `radius` | 1 | m |
//! | `theta` | 1 | volumetric water content θ (–) |
//! | `friction` | 1 | friction coefficient μ (–) |
//! | `seepage_force` | 3 | N |
//! | `velocity` | 3 | m/s |
//! | `pressure_head` | 1 | m (negative in suction, positive under a water table) |
//! | `suction_stress` | 1 | Pa (σˢ = γ_w·Se·h where h < 0, ≤ 0) |
//! | `displacement` | 3 | m, since the start of the rain |
//!
//! The fixed meshes of the scene ([`FrameSink::scene`]: the bed with its retaining wall
//! and road) go once into `<stem>_<name>.vtp` beside the series, as polygons with a cell
//! array `group` (the facet group: 0 bare bed, then wall and road), so the particles
//! are seen against the slope: open both in ParaView.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so a file read back
//! gives the same f64. A frame whose arrays differ in length, or that holds a
//! non-finite value, is refused with [`std::io::ErrorKind::InvalidData`] naming the
//! array and the particle: ParaView's ASCII reader cannot read `NaN`.
//!
//! The `.pvd` is rewritten after every frame, so an interrupted run still leaves a
//! series ParaView opens.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use glam::DVec3;
use scenario::record::{Frame, FrameSink, SceneMesh};

use crate::error::ReportError;

/// Writes `<stem>_NNNNN.vtp` per frame and `<stem>.pvd` into a directory.
#[derive(Debug)]
pub struct VtkSink {
    dir: PathBuf,
    stem: String,
    /// (time s, file name) of each frame written.
    frames: Vec<(f64, String)>,
}

fn invalid(msg: String) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidData, msg)
}

impl VtkSink {
    /// A sink writing into `dir` (created if missing), files named after `stem`.
    pub fn create(dir: &Path, stem: &str) -> Result<Self, ReportError> {
        if stem.is_empty() || stem.contains(['/', '\\']) {
            return Err(ReportError::Input {
                what: "VTK file stem".into(),
                message: format!("`{stem}` must be a non-empty file name without a directory"),
            });
        }
        std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
        Ok(VtkSink {
            dir: dir.to_path_buf(),
            stem: stem.to_string(),
            frames: Vec::new(),
        })
    }

    /// The `.pvd` collection's path.
    pub fn pvd_path(&self) -> PathBuf {
        self.dir.join(format!("{}.pvd", self.stem))
    }

    /// Frames written so far.
    pub fn frames(&self) -> usize {
        self.frames.len()
    }

    /// Writes the `.pvd` a last time and returns its path.
    pub fn finish(self) -> Result<PathBuf, ReportError> {
        let path = self.pvd_path();
        self.write_pvd().map_err(|e| ReportError::io(&path, e))?;
        Ok(path)
    }

    fn write_pvd(&self) -> std::io::Result<()> {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, file) in &self.frames {
            let _ = writeln!(
                s,
                "    <DataSet timestep=\"{t:?}\" group=\"\" part=\"0\" file=\"{file}\"/>"
            );
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        std::fs::write(self.pvd_path(), s)
    }
}

fn check_scalars(name: &str, v: &[f64], n: usize) -> std::io::Result<()> {
    check_array(name, v, n, |x| x.is_finite())
}

fn check_vectors(name: &str, v: &[DVec3], n: usize) -> std::io::Result<()> {
    check_array(name, v, n, |x| x.is_finite())
}

/// One value per particle, every one finite; the error names the array and particle.
fn check_array<T: std::fmt::Display>(
    name: &str,
    v: &[T],
    n: usize,
    finite: impl Fn(&T) -> bool,
) -> std::io::Result<()> {
    if v.len() != n {
        return Err(invalid(format!(
            "VTK frame: `{name}` has {} values for {n} particles",
            v.len()
        )));
    }
    if let Some(i) = v.iter().position(|x| !finite(x)) {
        return Err(invalid(format!(
            "VTK frame: `{name}` of particle {i} is {}",
            v[i]
        )));
    }
    Ok(())
}

fn scalar_array(out: &mut String, name: &str, v: &[f64]) {
    let _ = write!(
        out,
        "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"1\" format=\"ascii\">\n          "
    );
    for (i, x) in v.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        let _ = write!(out, "{x:?}");
    }
    out.push_str("\n        </DataArray>\n");
}

fn vector_array(out: &mut String, name: Option<&str>, v: &[DVec3]) {
    let name_attr = name.map(|n| format!(" Name=\"{n}\"")).unwrap_or_default();
    let _ = write!(
        out,
        "        <DataArray type=\"Float64\"{name_attr} NumberOfComponents=\"3\" format=\"ascii\">\n          "
    );
    for (i, p) in v.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        let _ = write!(out, "{:?} {:?} {:?}", p.x, p.y, p.z);
    }
    out.push_str("\n        </DataArray>\n");
}

/// The `.vtp` text of one frame (arrays already checked).
fn vtp_text(frame: &Frame<'_>) -> String {
    let n = frame.positions_m.len();
    let mut s = String::with_capacity(n * 200 + 1024);
    let _ = write!(
        s,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
    );
    s.push_str("      <PointData Scalars=\"theta\" Vectors=\"velocity\">\n");
    scalar_array(&mut s, "radius", frame.radii_m);
    scalar_array(&mut s, "theta", frame.theta);
    scalar_array(&mut s, "friction", frame.friction);
    vector_array(&mut s, Some("seepage_force"), frame.seepage_force_n);
    vector_array(&mut s, Some("velocity"), frame.velocity_m_per_s);
    scalar_array(&mut s, "pressure_head", frame.pressure_head_m);
    scalar_array(&mut s, "suction_stress", frame.suction_stress_pa);
    vector_array(&mut s, Some("displacement"), frame.displacement_m);
    s.push_str("      </PointData>\n      <Points>\n");
    vector_array(&mut s, None, frame.positions_m);
    s.push_str("      </Points>\n      <Verts>\n");
    s.push_str(
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n          ",
    );
    for i in 0..n {
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{i}");
    }
    s.push_str("\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n          ");
    for i in 0..n {
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{}", i + 1);
    }
    s.push_str("\n        </DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    s
}

/// The `.vtp` text of a fixed mesh: its vertices as points, its triangles as polygons,
/// the cell array `group` (0 without groups).
fn mesh_vtp_text(mesh: &SceneMesh<'_>) -> String {
    let (nv, nt) = (mesh.vertices_m.len(), mesh.triangles.len());
    let mut s = String::with_capacity((nv + nt) * 64 + 1024);
    let _ = write!(
        s,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n    <Piece NumberOfPoints=\"{nv}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"{nt}\">\n"
    );
    s.push_str("      <CellData Scalars=\"group\">\n");
    s.push_str("        <DataArray type=\"Int64\" Name=\"group\" format=\"ascii\">\n          ");
    for t in 0..nt {
        if t > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{}", mesh.groups.map_or(0, |g| g[t]));
    }
    s.push_str("\n        </DataArray>\n      </CellData>\n      <Points>\n");
    vector_array(&mut s, None, mesh.vertices_m);
    s.push_str("      </Points>\n      <Polys>\n");
    s.push_str(
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n          ",
    );
    for (k, t) in mesh.triangles.iter().enumerate() {
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{} {} {}", t[0], t[1], t[2]);
    }
    s.push_str("\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n          ");
    for k in 0..nt {
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{}", 3 * (k + 1));
    }
    s.push_str("\n        </DataArray>\n      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    s
}

/// A mesh that can be written: finite vertices, triangles on them, a group per triangle.
fn check_mesh(mesh: &SceneMesh<'_>) -> std::io::Result<()> {
    let name = mesh.name;
    if name.is_empty() || name.contains(['/', '\\']) {
        return Err(invalid(format!(
            "VTK scene: mesh name `{name}` must be a non-empty file name part"
        )));
    }
    if let Some(v) = mesh.vertices_m.iter().position(|v| !v.is_finite()) {
        return Err(invalid(format!(
            "VTK scene: mesh `{name}` vertex {v} is {}",
            mesh.vertices_m[v]
        )));
    }
    let nv = mesh.vertices_m.len();
    if let Some(t) = mesh
        .triangles
        .iter()
        .position(|t| t.iter().any(|&k| k as usize >= nv))
    {
        return Err(invalid(format!(
            "VTK scene: mesh `{name}` triangle {t} names a vertex past its {nv}"
        )));
    }
    if let Some(g) = mesh.groups {
        if g.len() != mesh.triangles.len() {
            return Err(invalid(format!(
                "VTK scene: mesh `{name}` has {} groups for {} triangles",
                g.len(),
                mesh.triangles.len()
            )));
        }
    }
    Ok(())
}

impl FrameSink for VtkSink {
    /// Writes each mesh once, as `<stem>_<name>.vtp`.
    fn scene(&mut self, meshes: &[SceneMesh<'_>]) -> std::io::Result<()> {
        for mesh in meshes {
            check_mesh(mesh)?;
            let path = self.dir.join(format!("{}_{}.vtp", self.stem, mesh.name));
            std::fs::write(path, mesh_vtp_text(mesh))?;
        }
        Ok(())
    }

    fn frame(&mut self, frame: &Frame<'_>) -> std::io::Result<()> {
        let n = frame.positions_m.len();
        if !frame.time_s.is_finite() {
            return Err(invalid(format!("VTK frame: time {} s", frame.time_s)));
        }
        check_vectors("positions_m", frame.positions_m, n)?;
        check_scalars("radius", frame.radii_m, n)?;
        check_scalars("theta", frame.theta, n)?;
        check_scalars("friction", frame.friction, n)?;
        check_vectors("seepage_force", frame.seepage_force_n, n)?;
        check_vectors("velocity", frame.velocity_m_per_s, n)?;
        check_scalars("pressure_head", frame.pressure_head_m, n)?;
        check_scalars("suction_stress", frame.suction_stress_pa, n)?;
        check_vectors("displacement", frame.displacement_m, n)?;
        let file = format!("{}_{:05}.vtp", self.stem, self.frames.len());
        let path = self.dir.join(&file);
        let mut w = std::io::BufWriter::new(std::fs::File::create(&path)?);
        w.write_all(vtp_text(frame).as_bytes())?;
        w.flush()?;
        self.frames.push((frame.time_s, file));
        self.write_pvd()
    }
}
