//! Mesh checks and safe repairs, run on every imported mesh.
//!
//! In order:
//! 1. every index refers to an existing vertex and every coordinate is finite
//!    (refused otherwise: nothing safe can be done with a NaN);
//! 2. **degenerate** triangles are removed: two equal corner indices, or a height
//!    below 1e-10 times its longest edge (|(b−a)×(c−a)| ≤ 1e-10·ℓ²_max). They have no
//!    area, carry no contact and no rain, so removal is safe;
//! 3. **duplicate** triangles (the same three vertices, in either orientation) are
//!    removed, keeping the first in file order: a doubled wall facet would double the
//!    contact force on a particle;
//! 4. **non-manifold** edges (shared by more than two triangles) are refused: which
//!    sheet is the real surface is a modelling decision;
//! 5. **orientation** is made consistent: across an edge shared by two triangles, the
//!    edge must run in opposite directions. Each connected piece is walked breadth-first
//!    from its first triangle; triangles that disagree are flipped, and if more than
//!    half of a piece would be flipped the piece is flipped the other way instead, so
//!    the majority orientation of the file is kept. A piece that cannot be made
//!    consistent (non-orientable) is refused.
//!
//! Triangle "records" are 0-based triangle numbers in file order (for OBJ and PLY,
//! after polygons are fanned into triangles). Every repair is listed in the returned
//! [`RepairReport`].

use std::collections::VecDeque;
use std::path::Path;

use glam::DVec3;

use crate::error::ImportError;
use crate::mesh::TriMesh;

/// Relative height below which a triangle counts as degenerate (see the module doc).
pub const DEGENERATE_RELATIVE_HEIGHT: f64 = 1e-10;

/// True when the triangle with corners `[p, q, r]` has no area to speak of: its height
/// is at most [`DEGENERATE_RELATIVE_HEIGHT`] times its longest edge (see the module doc).
pub fn is_flat([p, q, r]: [DVec3; 3]) -> bool {
    let l2 = (q - p)
        .length_squared()
        .max((r - q).length_squared())
        .max((p - r).length_squared());
    (q - p).cross(r - p).length() <= DEGENERATE_RELATIVE_HEIGHT * l2
}

/// How many records a message lists before it says how many there are in all.
pub const RECORDS_LISTED: usize = 8;

/// The first [`RECORDS_LISTED`] of `records`, comma separated, then `… (N in all)` when
/// there are more: a message stays one line however many records it is about.
pub fn list_records(records: &[usize]) -> String {
    let shown: Vec<String> = records
        .iter()
        .take(RECORDS_LISTED)
        .map(|r| r.to_string())
        .collect();
    let more = if records.len() > RECORDS_LISTED {
        format!(", … ({} in all)", records.len())
    } else {
        String::new()
    };
    format!("{}{more}", shown.join(", "))
}

/// What [`check_and_repair`] changed.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RepairReport {
    /// Records of the degenerate triangles removed.
    pub degenerate_removed: Vec<usize>,
    /// (record removed, record of the earlier copy kept) for duplicate triangles.
    pub duplicates_removed: Vec<(usize, usize)>,
    /// Records (in file order) of triangles whose orientation was flipped.
    pub flipped: Vec<usize>,
    /// Number of edge-connected pieces of the surface.
    pub pieces: usize,
    /// Number of boundary edges (used by one triangle only): an open terrain has some.
    pub boundary_edges: usize,
}

impl RepairReport {
    /// True when nothing was repaired.
    pub fn is_clean(&self) -> bool {
        self.degenerate_removed.is_empty()
            && self.duplicates_removed.is_empty()
            && self.flipped.is_empty()
    }

    /// One line per kind of repair made, for logs (empty when clean). Each line names
    /// at most [`RECORDS_LISTED`] records, so a file with a million repairs still gives
    /// three short lines.
    pub fn summary(&self) -> Vec<String> {
        let mut out = Vec::new();
        if !self.degenerate_removed.is_empty() {
            out.push(format!(
                "removed {} degenerate (zero-area) triangles: records {}",
                self.degenerate_removed.len(),
                list_records(&self.degenerate_removed)
            ));
        }
        if !self.duplicates_removed.is_empty() {
            let recs: Vec<usize> = self.duplicates_removed.iter().map(|d| d.0).collect();
            out.push(format!(
                "removed {} duplicate triangles: records {}",
                recs.len(),
                list_records(&recs)
            ));
        }
        if !self.flipped.is_empty() {
            out.push(format!(
                "flipped {} triangles to make the orientation consistent: records {}",
                self.flipped.len(),
                list_records(&self.flipped)
            ));
        }
        out
    }
}

/// Runs the checks of the module doc on `mesh` (read from `path`), returning the
/// repaired mesh and what was repaired.
pub fn check_and_repair(
    mesh: TriMesh,
    path: &Path,
) -> Result<(TriMesh, RepairReport), ImportError> {
    let mut report = RepairReport::default();
    let nv = mesh.vertices.len();
    for (i, v) in mesh.vertices.iter().enumerate() {
        for c in v.to_array() {
            if !c.is_finite() {
                return Err(ImportError::NonFinite {
                    path: path.to_path_buf(),
                    location: format!("vertex {i}"),
                    value: c,
                });
            }
        }
    }
    if let Some(g) = &mesh.groups {
        if g.len() != mesh.triangles.len() {
            return Err(ImportError::parse(
                path,
                "facet groups",
                format!(
                    "{} group ids for {} triangles",
                    g.len(),
                    mesh.triangles.len()
                ),
            ));
        }
    }
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if let Some(&i) = tri.iter().find(|&&i| i as usize >= nv) {
            return Err(ImportError::parse(
                path,
                format!("triangle record {t}"),
                format!("refers to vertex {i}, but the mesh has {nv} vertices"),
            ));
        }
    }

    // 2. Degenerate triangles.
    let mut keep: Vec<usize> = Vec::with_capacity(mesh.triangles.len());
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.triangles[t];
        let degenerate = a == b || b == c || a == c || is_flat(mesh.corners(t));
        if degenerate {
            report.degenerate_removed.push(t);
        } else {
            keep.push(t);
        }
    }

    // 3. Duplicates: sort by the sorted vertex triple, then by record.
    let mut keyed: Vec<([u32; 3], usize)> = keep
        .iter()
        .map(|&t| {
            let mut k = mesh.triangles[t];
            k.sort_unstable();
            (k, t)
        })
        .collect();
    keyed.sort_unstable();
    // One pass over the sorted keys: `first` is where the current run of equal keys
    // starts, its lowest record the one kept (linear in the triangles after the sort).
    let mut dup = vec![false; mesh.triangles.len()];
    let mut first = 0;
    for w in 1..keyed.len() {
        if keyed[w].0 == keyed[first].0 {
            report.duplicates_removed.push((keyed[w].1, keyed[first].1));
            dup[keyed[w].1] = true;
        } else {
            first = w;
        }
    }
    report.duplicates_removed.sort_unstable();
    keep.retain(|&t| !dup[t]);
    if keep.is_empty() {
        return Err(ImportError::Empty {
            path: path.to_path_buf(),
            detail: format!(
                "{} triangles read, {} degenerate, {} duplicate",
                mesh.triangles.len(),
                report.degenerate_removed.len(),
                report.duplicates_removed.len()
            ),
        });
    }

    // 4. Edges: (lo, hi, local triangle, forward?) sorted.
    let mut edges: Vec<(u32, u32, u32, bool)> = Vec::with_capacity(3 * keep.len());
    for (k, &t) in keep.iter().enumerate() {
        let tri = mesh.triangles[t];
        for e in 0..3 {
            let (a, b) = (tri[e], tri[(e + 1) % 3]);
            edges.push((a.min(b), a.max(b), k as u32, a < b));
        }
    }
    edges.sort_unstable();
    let mut adjacency: Vec<Vec<(u32, bool)>> = vec![Vec::new(); keep.len()];
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && edges[j].0 == edges[i].0 && edges[j].1 == edges[i].1 {
            j += 1;
        }
        match j - i {
            1 => report.boundary_edges += 1,
            2 => {
                let (e1, e2) = (edges[i], edges[i + 1]);
                // Consistent when the edge runs in opposite directions in the two.
                let same_direction = e1.3 == e2.3;
                adjacency[e1.2 as usize].push((e2.2, same_direction));
                adjacency[e2.2 as usize].push((e1.2, same_direction));
            }
            n => {
                let (a, b) = (edges[i].0, edges[i].1);
                let mut recs: Vec<usize> = edges[i..j].iter().map(|e| keep[e.2 as usize]).collect();
                recs.sort_unstable();
                return Err(ImportError::NonManifoldEdge {
                    path: path.to_path_buf(),
                    a,
                    b,
                    a_xyz_m: mesh.vertices[a as usize].to_array(),
                    b_xyz_m: mesh.vertices[b as usize].to_array(),
                    count: n,
                    records: list_records(&recs),
                });
            }
        }
        i = j;
    }

    // 5. Orientation, piece by piece.
    let mut flip: Vec<Option<bool>> = vec![None; keep.len()];
    let mut queue = VecDeque::new();
    for seed in 0..keep.len() {
        if flip[seed].is_some() {
            continue;
        }
        report.pieces += 1;
        let mut piece = vec![seed];
        flip[seed] = Some(false);
        queue.push_back(seed);
        while let Some(t) = queue.pop_front() {
            let ft = flip[t].unwrap_or(false);
            for &(n, same_direction) in &adjacency[t] {
                let want = ft ^ same_direction;
                match flip[n as usize] {
                    None => {
                        flip[n as usize] = Some(want);
                        piece.push(n as usize);
                        queue.push_back(n as usize);
                    }
                    Some(f) if f != want => {
                        return Err(ImportError::NonOrientable {
                            path: path.to_path_buf(),
                            record: keep[n as usize],
                        });
                    }
                    Some(_) => {}
                }
            }
        }
        let flipped = piece.iter().filter(|&&t| flip[t] == Some(true)).count();
        if 2 * flipped > piece.len() {
            for &t in &piece {
                flip[t] = flip[t].map(|f| !f);
            }
        }
    }

    let mut triangles = Vec::with_capacity(keep.len());
    let mut groups = mesh.groups.as_ref().map(|_| Vec::with_capacity(keep.len()));
    for (k, &t) in keep.iter().enumerate() {
        let mut tri = mesh.triangles[t];
        if flip[k] == Some(true) {
            tri.swap(1, 2);
            report.flipped.push(t);
        }
        triangles.push(tri);
        if let (Some(out), Some(g)) = (groups.as_mut(), mesh.groups.as_ref()) {
            out.push(g[t]);
        }
    }
    let repaired = TriMesh {
        vertices: mesh.vertices,
        triangles,
        groups,
    };
    Ok((repaired, report))
}
