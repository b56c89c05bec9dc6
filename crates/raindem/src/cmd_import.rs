//! `raindem import MESH|GRID [--out FILE.stl] [--unit-scale S] [--y-up] [--stl-groups]
//! [--offset X,Y,Z]`: reads a terrain through terrain-import (the same reader a scenario
//! uses), prints what it holds, and writes it in the project's mesh format: binary STL
//! with each facet's group in its attribute word (read it back with `stl_groups: true`).
//!
//! Printed: the size (x, y, z extent), the relief (z range), the facet count and groups
//! (the first eight, with their number), the plan and surface areas, the gradient range
//! (per facet, 0° flat to 90° vertical, and the area-weighted mean), and every repair
//! made.
//!
//! Binary STL stores coordinates as `f32`. When that would move a vertex by more than
//! 1 mm, weld two vertices or flatten a triangle (georeferenced data: at a UTM northing
//! of 3 × 10⁶ m one `f32` step is 0.25 m), the mesh is written with an offset
//! subtracted, its minimum corner rounded down to whole kilometres
//! (`terrain_import::stl::f32_offset`), or the one given with `--offset`. The offset is
//! printed and written beside the STL as `NAME.offset.txt`, three `key value` lines in
//! metres after two `#` comment lines:
//!
//! ```text
//! # raindem import: bed.stl holds every coordinate minus this offset, in metres
//! # (x east, y north, z up): original = stored + offset.
//! x_m 500000
//! y_m 3000000
//! z_m 0
//! ```
//!
//! A mesh that no offset fits into `f32` to 1 mm (wider than about 7 km) is refused
//! (exit 2) and nothing is written.
//!
//! An existing output STL or offset file is not overwritten without `--force` (with it,
//! an offset file the new STL does not need is removed); the terrain being imported is
//! never overwritten. Both are refused before the terrain is read.

use crate::failure::Failure;
use crate::shown;
use glam::DVec3;
use std::path::{Path, PathBuf};
use terrain_import::stl::{f32_offset, write_binary_stl};
use terrain_import::terrain_source::facet_groups_of;
use terrain_import::{
    import as import_mesh, ImportError, ImportOptions, Imported, MeshFormat, TriMesh, UpAxis,
};

/// How many facet groups the summary lists before it gives their number.
const GROUPS_LISTED: usize = 8;

/// Examples and exit codes for `raindem import --help`.
pub const AFTER_HELP: &str = concat!(
    "Examples:
  raindem import ground.asc
      writes ground.stl beside it
  raindem import survey.ply --unit-scale 0.001 --out bed.stl
      a PLY in millimetres
  raindem import cad-export.obj --y-up --out bed.stl
  raindem import bed.stl --stl-groups --out bed-checked.stl

Formats: .stl (binary or ASCII), .obj, .ply, .asc (ESRI ASCII grid). The output is
binary STL in metres, Z up, with facet groups in the attribute word: name it in a
scenario as Files(bed: \"bed.stl\", ground: …, stl_groups: true). An existing
output (or its offset file) is kept unless --force; the terrain being imported is
never overwritten.

Georeferenced coordinates: binary STL stores f32, about 7 significant digits. When
that would move a vertex by more than 1 mm (UTM eastings and northings), the mesh's
minimum corner rounded down to whole km is subtracted from every coordinate, printed,
and written beside the output as NAME.offset.txt:
  x_m 500000
  y_m 3000000
  z_m 0
(original = stored + offset, after two # comment lines). Import the scenario's other
surface with the same --offset X,Y,Z so bed and ground still meet; --offset 0,0,0
keeps the coordinates as they are. A mesh f32 cannot hold to 1 mm whatever the offset
(wider than about 7 km) is refused.

",
    exit_codes!()
);

/// Arguments of `raindem import`.
#[derive(Debug, clap::Args)]
pub struct ImportArgs {
    /// The terrain file: .stl, .obj, .ply or .asc.
    pub mesh: PathBuf,
    /// Where to write the binary STL [default: MESH with extension .stl beside it, or
    /// MESH-imported.stl when MESH is already that file]; an existing file is kept
    /// unless --force.
    #[arg(long, short, value_name = "FILE.stl")]
    pub out: Option<PathBuf>,
    /// Metres per file unit (0.001 for a file in millimetres).
    #[arg(long, value_name = "S", default_value_t = 1.0)]
    pub unit_scale: f64,
    /// The file's up axis is Y (rotated to Z: (x, y, z) -> (x, -z, y)).
    #[arg(long)]
    pub y_up: bool,
    /// Binary STL input: read each facet's attribute word as its facet group.
    #[arg(long)]
    pub stl_groups: bool,
    /// Overwrite the output STL and its offset file if they exist.
    #[arg(long)]
    pub force: bool,
    /// Subtract this offset (metres) from every coordinate instead of the one chosen
    /// for f32; 0,0,0 keeps the coordinates as they are.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_offset, allow_hyphen_values = true)]
    pub offset: Option<[f64; 3]>,
}

/// The default output path for `input`.
fn default_out(input: &Path) -> PathBuf {
    let same = input.with_extension("stl");
    if same == input {
        let stem = input
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "terrain".into());
        input.with_file_name(format!("{stem}-imported.stl"))
    } else {
        same
    }
}

/// Refuses an `--out` that cannot be written as a file, before any work: a folder, or a
/// file in a folder that does not exist (bad input, exit 2).
fn check_out_file(out: &Path) -> Result<(), Failure> {
    if out.is_dir() {
        return Err(Failure::bad(format!(
            "--out {}: is a folder; give the file to write, e.g. {}",
            out.display(),
            out.join("bed.stl").display()
        )));
    }
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(p) = parent.filter(|p| !p.is_dir()) {
        return Err(Failure::bad(format!(
            "--out {}: the folder {} does not exist; create it or write elsewhere",
            out.display(),
            p.display()
        )));
    }
    Ok(())
}

/// Refuses, before any work, to write over the terrain being imported (even with
/// `--force`: it would be lost if the import went wrong), and over an existing output
/// STL or its offset file without `--force` (bad input, exit 2).
fn check_overwrite(a: &ImportArgs, out: &Path) -> Result<(), Failure> {
    let canonical = |p: &Path| std::fs::canonicalize(p).ok();
    if canonical(out).is_some_and(|o| canonical(&a.mesh) == Some(o)) {
        return Err(Failure::bad(format!(
            "--out {}: is the terrain being imported; write the STL to another file",
            out.display()
        )));
    }
    if a.force {
        return Ok(());
    }
    let existing: Vec<String> = [out.to_path_buf(), offset_path(out)]
        .iter()
        .filter(|p| p.symlink_metadata().is_ok())
        .map(|p| p.display().to_string())
        .collect();
    if existing.is_empty() {
        return Ok(());
    }
    Err(Failure::bad(format!(
        "{} already exist(s); choose another --out, or pass --force to overwrite",
        existing.join(", ")
    )))
}

/// (min, max, area-weighted mean) gradient in degrees.
fn gradient_range_deg(mesh: &TriMesh) -> (f64, f64, f64) {
    let (mut lo, mut hi, mut sum, mut area) = (f64::INFINITY, 0.0_f64, 0.0, 0.0);
    for t in 0..mesh.triangles.len() {
        let g = mesh.gradient_deg(t);
        let a = mesh.triangle_area_m2(t);
        lo = lo.min(g);
        hi = hi.max(g);
        sum += g * a;
        area += a;
    }
    (lo, hi, if area > 0.0 { sum / area } else { 0.0 })
}

/// Runs `raindem import`.
pub fn import(a: &ImportArgs) -> Result<(), Failure> {
    let opts = ImportOptions {
        unit_scale_m: a.unit_scale,
        up_axis: if a.y_up { UpAxis::Y } else { UpAxis::Z },
        stl_attribute_is_group: a.stl_groups,
    };
    if let Some(out) = &a.out {
        check_out_file(out)?;
    }
    let out = a.out.clone().unwrap_or_else(|| default_out(&a.mesh));
    check_overwrite(a, &out)?;
    let format = MeshFormat::from_path(&a.mesh);
    if a.stl_groups && !matches!(format, Some(MeshFormat::Stl) | None) {
        return Err(Failure::bad(format!(
            "--stl-groups: {} is not an STL file; the flag reads the facet groups a binary \
             STL keeps in its attribute words, and other formats carry their own (OBJ groups) \
             or none: drop the flag",
            a.mesh.display()
        )));
    }
    if !(a.unit_scale.is_finite() && a.unit_scale > 0.0) {
        return Err(Failure::bad(format!(
            "--unit-scale {}: metres per file unit must be finite and > 0 (1 for metres, 0.001 \
             for millimetres)",
            a.unit_scale
        )));
    }
    let imported = import_mesh(&a.mesh, &opts).map_err(|e| match e {
        // A coordinate far out of range after a scale the user chose: name the option.
        ImportError::OutOfRange { .. } if a.unit_scale != 1.0 => {
            Failure::bad(format!("--unit-scale {:?}: {e}", a.unit_scale))
        }
        e => Failure::bad(e.to_string()),
    })?;
    print_summary(&a.mesh, format, &imported);
    write_stl(a, &imported.mesh, &out)
}

/// What the terrain holds, as the module doc lists it.
fn print_summary(input: &Path, format: Option<MeshFormat>, imported: &Imported) {
    let mesh = &imported.mesh;
    let report = &imported.report;
    let format = match format {
        Some(MeshFormat::Stl) => "STL",
        Some(MeshFormat::Obj) => "OBJ",
        Some(MeshFormat::Ply) => "PLY",
        Some(MeshFormat::EsriAsciiGrid) => "ESRI ASCII grid",
        None => "?",
    };
    println!(
        "{}: {format}, {} vertices, {} facets",
        shown(input),
        mesh.vertices.len(),
        mesh.triangles.len()
    );
    if let Some((lo, hi)) = mesh.bounds() {
        let d = hi - lo;
        println!(
            "size: {:.3} × {:.3} × {:.3} m (x × y × z), from ({:.3}, {:.3}, {:.3}) to ({:.3}, \
             {:.3}, {:.3}) m",
            d.x, d.y, d.z, lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
        );
        println!("relief: {:.3} m (z {:.3} .. {:.3} m)", d.z, lo.z, hi.z);
    }
    println!(
        "area: {:.2} m² in plan, {:.2} m² of surface",
        crate::cmd_check::plan_area_m2(mesh),
        mesh.area_m2()
    );
    let (lo, hi, mean) = gradient_range_deg(mesh);
    println!("gradient: {lo:.1}° .. {hi:.1}°, area-weighted mean {mean:.1}°");
    if mesh.groups.is_some() {
        let groups = facet_groups_of(mesh, |_| None);
        let list: Vec<String> = groups
            .iter()
            .take(GROUPS_LISTED)
            .map(|g| format!("{}: {} facets", g.id, g.facets))
            .collect();
        let more = if groups.len() > GROUPS_LISTED {
            format!(", … ({} groups in all)", groups.len())
        } else {
            String::new()
        };
        println!("facet groups: {}{more}", list.join(", "));
    }
    println!(
        "topology: {} piece(s), {} boundary edges",
        report.pieces, report.boundary_edges
    );
    let repairs = report.summary();
    if repairs.is_empty() {
        println!("repairs: none (the file was clean)");
    }
    for r in repairs {
        println!("repaired: {r}");
    }
}

/// Writes the binary STL to `out`, offset where f32 needs it, and the offset file
/// beside it.
fn write_stl(a: &ImportArgs, mesh: &TriMesh, out: &Path) -> Result<(), Failure> {
    let cannot = |e: ImportError| match a.offset {
        Some(o) => Failure::bad(format!(
            "--offset {}: {e}, or drop --offset and one that fits is chosen",
            offset_text(o)
        )),
        None => Failure::bad(format!(
            "{}: cannot be written as binary STL: {e}",
            shown(&a.mesh)
        )),
    };
    let offset_m = match a.offset {
        Some(o) => DVec3::from_array(o),
        None => f32_offset(mesh).map_err(cannot)?,
    };
    let mut bytes = Vec::new();
    let header = format!("raindem import of {}", shown(&a.mesh));
    write_binary_stl(mesh, &header, offset_m, &mut bytes).map_err(|e| match e {
        ImportError::SinglePrecision { .. } => cannot(e),
        e => Failure::bad(format!("{}: {e}", shown(&a.mesh))),
    })?;
    let path = offset_path(out);
    if offset_m == DVec3::ZERO {
        // Only there with --force: an offset left by an earlier import would be wrong.
        if path.symlink_metadata().is_ok() {
            std::fs::remove_file(&path).map_err(|e| Failure::write(&path, e))?;
            println!(
                "removed {} (an earlier import's offset; this STL has none)",
                path.display()
            );
        }
    } else {
        let o = offset_m.to_array();
        crate::outputs::write_atomically(&path, &offset_file_text(out, o))?;
        println!(
            "offset: subtracted {} m from every coordinate (f32 keeps them to 1 mm that way); \
             wrote {}. Import the scenario's other surface with --offset {0} so the two meet",
            offset_text(o),
            path.display()
        );
    }
    crate::outputs::write_atomically_bytes(out, &bytes)?;
    println!(
        "wrote {} (binary STL, metres, Z up{})",
        out.display(),
        if mesh.groups.is_some() {
            "; facet groups in the attribute word: read with stl_groups: true"
        } else {
            ""
        }
    );
    Ok(())
}

/// Where the offset of the STL `out` is written: `NAME.offset.txt` beside `NAME.stl`.
fn offset_path(out: &Path) -> PathBuf {
    out.with_extension("offset.txt")
}

/// An offset as `--offset` takes it: `X,Y,Z` in metres.
fn offset_text([x, y, z]: [f64; 3]) -> String {
    format!("{x},{y},{z}")
}

/// The offset file (its format is in the module doc).
fn offset_file_text(out: &Path, [x, y, z]: [f64; 3]) -> String {
    let name = out.file_name().map_or_else(
        || out.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    format!(
        "# raindem import: {name} holds every coordinate minus this offset, in metres\n\
         # (x east, y north, z up): original = stored + offset.\n\
         x_m {x}\ny_m {y}\nz_m {z}\n"
    )
}

/// Parses `--offset X,Y,Z`: three finite numbers of metres.
fn parse_offset(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let values: Vec<f64> = parts
        .iter()
        .filter_map(|p| p.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect();
    match (parts.len(), values.as_slice()) {
        (3, &[x, y, z]) => Ok([x, y, z]),
        _ => Err("give three finite numbers of metres, X,Y,Z (e.g. 500000,3000000,0)".into()),
    }
}
