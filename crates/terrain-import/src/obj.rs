//! Wavefront OBJ reading, through the `tobj` crate (f64 build).
//!
//! `tobj` assembles groups/objects and triangulates polygons, but its errors carry no
//! line number and some malformed index tokens overflow its arithmetic. So a short
//! line scan runs first and checks what a terrain needs: every `v` line has three
//! finite numbers, every `f` line has at least three vertex references, each an
//! integer that resolves (1-based, or negative = relative) to a vertex defined above
//! it. Anything it rejects is reported with its line number; `tobj` then reads only
//! input it can handle.
//!
//! Each `o`/`g` block becomes one facet group (numbered in file order); vertices shared
//! between blocks are welded again by exact position, because `tobj` gives each block
//! its own copy.

use std::path::Path;

use glam::DVec3;

use crate::error::{passed_on, quoted, ImportError};
use crate::mesh::RawMesh;
use crate::stl::Welder;

/// Reads an OBJ held in `bytes`.
pub(crate) fn read_obj(bytes: &[u8], path: &Path) -> Result<RawMesh, ImportError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count();
        ImportError::parse(
            path,
            format!("line {line}"),
            "not valid UTF-8 text; OBJ is a text format (is this a binary file with the wrong extension?)",
        )
    })?;
    prescan(text, path)?;
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::Cursor::new(bytes);
    let (models, _materials) = tobj::load_obj_buf(&mut reader, &options, |_| {
        // Materials are irrelevant to terrain geometry; never open side files.
        Ok((Vec::new(), Default::default()))
    })
    .map_err(|e| {
        ImportError::parse(
            path,
            "file",
            format!(
                "OBJ reader (tobj) failed: {}; check the file in a mesh editor",
                passed_on(&e)
            ),
        )
    })?;
    let mut welder = Welder::default();
    let mut triangles = Vec::new();
    let mut groups = Vec::new();
    for (g, model) in models.iter().enumerate() {
        let m = &model.mesh;
        for tri in m.indices.chunks_exact(3) {
            let mut t = [0u32; 3];
            for (slot, &i) in t.iter_mut().zip(tri) {
                let i = i as usize;
                let p = m.positions.get(3 * i..3 * i + 3).ok_or_else(|| {
                    ImportError::parse(
                        path,
                        format!("object/group {g} ({:?})", model.name),
                        "face refers to a missing vertex",
                    )
                })?;
                *slot = welder.vertex(DVec3::new(p[0], p[1], p[2]));
            }
            triangles.push(t);
            groups.push(g as u32);
        }
    }
    let groups = (models.len() > 1).then_some(groups);
    Ok(RawMesh {
        vertices: welder.vertices,
        triangles,
        groups,
    })
}

/// The line scan described in the module doc.
fn prescan(text: &str, path: &Path) -> Result<(), ImportError> {
    let mut n_vertices: i64 = 0;
    for (k, raw_line) in text.lines().enumerate() {
        let line_no = k + 1;
        let at = || format!("line {line_no}");
        let line = raw_line.split('#').next().unwrap_or("");
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let mut count = 0;
                for w in words.by_ref().take(3) {
                    let value: f64 = w.parse().map_err(|_| {
                        ImportError::parse(
                            path,
                            at(),
                            format!(
                                "vertex coordinate {} is not a number; a `v` line reads `v x y z`",
                                quoted(w)
                            ),
                        )
                    })?;
                    if !value.is_finite() {
                        return Err(ImportError::NonFinite {
                            path: path.to_path_buf(),
                            location: at(),
                            value,
                        });
                    }
                    count += 1;
                }
                if count < 3 {
                    return Err(ImportError::parse(
                        path,
                        at(),
                        format!("vertex has {count} coordinates, needs 3 (`v x y z`)"),
                    ));
                }
                n_vertices += 1;
            }
            Some("f") => {
                let mut refs = 0;
                for w in words {
                    let first = w.split('/').next().unwrap_or("");
                    let idx: i64 = first.parse().map_err(|_| {
                        ImportError::parse(
                            path,
                            at(),
                            format!(
                                "face vertex reference {} is not an integer index",
                                quoted(w)
                            ),
                        )
                    })?;
                    let ok = (idx >= 1 && idx <= n_vertices) || (idx < 0 && idx >= -n_vertices);
                    if !ok {
                        return Err(ImportError::parse(
                            path,
                            at(),
                            format!(
                                "face refers to vertex {idx}, but only {n_vertices} vertices are defined above this line \
                                 (indices are 1-based; negative ones count back from the last vertex)"
                            ),
                        ));
                    }
                    // Texture and normal references are not used, but `tobj` does
                    // arithmetic on them: refuse values that could overflow it.
                    for part in w.split('/').skip(1).filter(|p| !p.is_empty()) {
                        let ok = part
                            .parse::<i64>()
                            .is_ok_and(|x| x.unsigned_abs() < 1 << 40);
                        if !ok {
                            return Err(ImportError::parse(
                                path,
                                at(),
                                format!("face reference {} has a texture/normal index {} that is not a usable integer", quoted(w), quoted(part)),
                            ));
                        }
                    }
                    refs += 1;
                }
                if refs < 3 {
                    return Err(ImportError::parse(
                        path,
                        at(),
                        format!("face has {refs} vertices, a triangle needs 3"),
                    ));
                }
            }
            Some("l") | Some("p") => {
                // Lines and points are ignored, but `tobj` still does index arithmetic
                // on them.
                for w in words {
                    for part in w.split('/').filter(|p| !p.is_empty()) {
                        if !part
                            .parse::<i64>()
                            .is_ok_and(|x| x.unsigned_abs() < 1 << 40)
                        {
                            return Err(ImportError::parse(
                                path,
                                at(),
                                format!("index {} is not a usable integer", quoted(part)),
                            ));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}
