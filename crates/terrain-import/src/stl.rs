//! STL reading (binary and ASCII) and binary STL writing.
//!
//! ASCII STL is parsed by the `stl_io` crate. Binary STL is read and written by hand
//! here, because `stl_io` drops the 16-bit attribute word of each facet, which is the
//! only place binary STL can carry a facet group (the Nanping `bed.stl` keeps its
//! wall and road facets apart this way), and because a hand reader can name the facet
//! and byte offset of a bad record. The binary layout is fixed: an 80-byte header, a
//! little-endian `u32` facet count, then 50 bytes per facet (normal, three vertices as
//! 3 × `f32` each, the `u16` attribute word).
//!
//! Which of the two a file is: a file whose length is exactly 84 + 50 × (its count) is
//! binary even if its header starts with `solid` (several exporters write that); any
//! other file starting with `solid` is ASCII; the rest is a damaged binary file.
//!
//! STL is a triangle soup: vertices are welded when their coordinates are bit-for-bit
//! equal, which is what every exporter writes for a shared corner.
//!
//! Writing: `f32` holds about seven significant digits, so georeferenced coordinates
//! lose what a slope needs (at a UTM northing of 3 × 10⁶ m one `f32` step is 0.25 m).
//! [`write_binary_stl`] subtracts an offset from every vertex and first checks that the
//! `f32` round trip keeps the mesh ([`check_f32_round_trip`]): every coordinate finite
//! in `f32`, every vertex within [`F32_TOLERANCE_M`] (1 mm) of where it was, no two
//! vertices welded into one that were apart, no triangle made degenerate (as
//! [`crate::mesh_check`] judges it). It refuses to write a mesh that fails.
//! [`f32_offset`] chooses the offset: none when the coordinates fit as they are, else
//! the mesh's minimum corner rounded down to whole kilometres on each axis, so the
//! stored coordinates start within 1 km of zero and the offset is a round number to
//! write beside the file. Below 8 192 m an `f32` step is at most 2⁻¹⁰ m, so a
//! coordinate is stored to within 0.5 mm and a vertex to within 0.85 mm: a mesh up to
//! about 7 km across always fits once offset. A larger one fits only where its vertices
//! happen to round well, and is refused where one moves by more than 1 mm.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use glam::DVec3;

use crate::error::{passed_on, ImportError};
use crate::mesh::{ImportOptions, RawMesh, TriMesh};
use crate::mesh_check::is_flat;

const HEADER_LEN: usize = 80;
const FACET_LEN: usize = 50;

/// Welds equal positions into shared vertices, in first-seen order (deterministic).
#[derive(Default)]
pub(crate) struct Welder {
    index: BTreeMap<[u64; 3], u32>,
    pub vertices: Vec<DVec3>,
}

impl Welder {
    /// The index of the vertex at `p`, adding it if new. `-0.0` and `0.0` weld.
    pub fn vertex(&mut self, p: DVec3) -> u32 {
        let key = [
            (p.x + 0.0).to_bits(),
            (p.y + 0.0).to_bits(),
            (p.z + 0.0).to_bits(),
        ];
        let next = self.vertices.len() as u32;
        let idx = *self.index.entry(key).or_insert(next);
        if idx == next {
            self.vertices.push(p);
        }
        idx
    }
}

/// Reads a binary or ASCII STL held in `bytes`.
pub(crate) fn read_stl(
    bytes: &[u8],
    path: &Path,
    options: &ImportOptions,
) -> Result<RawMesh, ImportError> {
    if bytes.len() >= HEADER_LEN + 4 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        if (HEADER_LEN as u64 + 4) + FACET_LEN as u64 * count == bytes.len() as u64 {
            return read_binary(bytes, count as usize, path, options);
        }
    }
    let trimmed = bytes.trim_ascii_start();
    if trimmed.starts_with(b"solid") {
        return read_ascii(trimmed, path);
    }
    if bytes.len() < HEADER_LEN + 4 {
        return Err(ImportError::parse(
            path,
            "header",
            format!(
                "file is {} bytes, shorter than the 84-byte binary STL header and not ASCII STL \
                 (no leading `solid`); the file is truncated or not an STL",
                bytes.len()
            ),
        ));
    }
    let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    let need = 84 + 50 * count;
    let have = bytes.len() as u64;
    let message = if have < need {
        let whole = (have - 84) / 50;
        format!(
            "binary STL header announces {count} facets ({need} bytes) but the file has {have} bytes: \
             truncated after {whole} complete facets; export the mesh again"
        )
    } else {
        format!(
            "binary STL header announces {count} facets ({need} bytes) but the file has {have} bytes \
             ({} bytes too many); the facet count or the file is corrupt",
            have - need
        )
    };
    Err(ImportError::parse(
        path,
        "header (byte 80, facet count)",
        message,
    ))
}

fn read_binary(
    bytes: &[u8],
    count: usize,
    path: &Path,
    options: &ImportOptions,
) -> Result<RawMesh, ImportError> {
    let mut welder = Welder::default();
    let mut triangles = Vec::with_capacity(count);
    let mut groups = options
        .stl_attribute_is_group
        .then(|| Vec::with_capacity(count));
    for facet in 0..count {
        let base = HEADER_LEN + 4 + facet * FACET_LEN;
        let rec = &bytes[base..base + FACET_LEN];
        let f = |k: usize| -> f32 {
            let o = 12 + 4 * k;
            f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]])
        };
        let mut tri = [0u32; 3];
        for (corner, slot) in tri.iter_mut().enumerate() {
            let p = [f(3 * corner), f(3 * corner + 1), f(3 * corner + 2)];
            for (axis, &c) in p.iter().enumerate() {
                if !c.is_finite() {
                    return Err(ImportError::NonFinite {
                        path: path.to_path_buf(),
                        location: format!(
                            "facet {facet} (byte {}), vertex {corner}, {}",
                            base + 12 + 12 * corner + 4 * axis,
                            ["x", "y", "z"][axis]
                        ),
                        value: c as f64,
                    });
                }
            }
            *slot = welder.vertex(DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
        }
        triangles.push(tri);
        if let Some(g) = groups.as_mut() {
            g.push(u16::from_le_bytes([rec[48], rec[49]]) as u32);
        }
    }
    Ok(RawMesh {
        vertices: welder.vertices,
        triangles,
        groups,
    })
}

fn read_ascii(text: &[u8], path: &Path) -> Result<RawMesh, ImportError> {
    // The first line is `solid` and an optional name. stl_io takes only `solid ` and
    // reads anything else as binary, so another first line (`solid` alone, a tab after
    // it) is replaced by one it takes.
    let owned;
    let input: &[u8] = if text.starts_with(b"solid ") {
        text
    } else {
        let line_end = text.iter().position(|&b| b == b'\n').unwrap_or(text.len());
        let mut v = b"solid unnamed".to_vec();
        v.extend_from_slice(&text[line_end..]);
        owned = v;
        &owned
    };
    let mut cursor = std::io::Cursor::new(input);
    let reader = stl_io::create_stl_reader(&mut cursor).map_err(|e| {
        ImportError::parse(
            path,
            "line 1",
            format!("not a readable ASCII STL: {}", passed_on(&e)),
        )
    })?;
    let mut welder = Welder::default();
    let mut triangles = Vec::new();
    for (facet, t) in reader.enumerate() {
        let t = t.map_err(|e| {
            ImportError::parse(
                path,
                format!("ASCII facet {facet} (after {facet} complete facets)"),
                format!(
                    "{}; each facet must read `facet normal nx ny nz`, `outer loop`, three \
                     `vertex x y z` lines, `endloop`, `endfacet`, and the file must end with `endsolid`",
                    passed_on(&e)
                ),
            )
        })?;
        let mut tri = [0u32; 3];
        for (slot, v) in tri.iter_mut().zip(t.vertices.iter()) {
            // stl_io already refuses non-finite ASCII numbers.
            *slot = welder.vertex(DVec3::new(v.0[0] as f64, v.0[1] as f64, v.0[2] as f64));
        }
        triangles.push(tri);
    }
    Ok(RawMesh {
        vertices: welder.vertices,
        triangles,
        groups: None,
    })
}

/// The most the `f32` of binary STL may move a vertex (the distance between where it
/// was and where it is read back), in metres: 1 mm, far below a particle's radius and a
/// survey's accuracy.
pub const F32_TOLERANCE_M: f64 = 1e-3;

/// The offsets [`f32_offset`] chooses are whole multiples of this, in metres: 1 km.
pub const OFFSET_STEP_M: f64 = 1000.0;

/// What storing a mesh's coordinates as `f32` would break (see the module doc).
/// Vertex and triangle numbers are indices into the mesh written.
#[derive(Clone, Debug, PartialEq)]
pub enum F32Loss {
    /// A coordinate, offset subtracted, is too large for `f32`.
    NotFinite {
        /// The vertex.
        vertex: u32,
        /// Its position minus the offset, metres.
        stored_m: [f64; 3],
    },
    /// A vertex moves by more than [`F32_TOLERANCE_M`].
    Moved {
        /// The vertex.
        vertex: u32,
        /// Its position minus the offset, metres.
        stored_m: [f64; 3],
        /// How far the `f32` moves it, metres.
        by_m: f64,
    },
    /// Two vertices at different positions get the same `f32` position, and a reader
    /// would weld them into one.
    Merged {
        /// One vertex.
        a: u32,
        /// The other.
        b: u32,
        /// Their distance apart, metres.
        apart_m: f64,
    },
    /// A triangle's `f32` corners are degenerate.
    Degenerate {
        /// The triangle.
        triangle: usize,
    },
}

impl std::fmt::Display for F32Loss {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            F32Loss::NotFinite { vertex, stored_m } => write!(
                f,
                "vertex {vertex} at {stored_m:?} m is beyond the range of f32"
            ),
            F32Loss::Moved {
                vertex,
                stored_m,
                by_m,
            } => write!(
                f,
                "vertex {vertex} at {stored_m:?} m would move by {by_m:.4} m, more than the \
                 {F32_TOLERANCE_M} m allowed"
            ),
            F32Loss::Merged { a, b, apart_m } => write!(
                f,
                "vertices {a} and {b}, {apart_m:.2e} m apart, would become one"
            ),
            F32Loss::Degenerate { triangle } => write!(
                f,
                "triangle {triangle} would become degenerate (its corners too close together \
                 for f32 at that distance from the origin)"
            ),
        }
    }
}

/// Checks what storing `mesh` as binary STL, with `offset_m` subtracted from every
/// vertex, would do to it: `Ok` when the file read back (offset added again) is the
/// same mesh to within [`F32_TOLERANCE_M`], the first loss found otherwise. Only
/// vertices that triangles use are written, so only they are checked.
pub fn check_f32_round_trip(mesh: &TriMesh, offset_m: DVec3) -> Result<(), F32Loss> {
    let mut used = vec![false; mesh.vertices.len()];
    for &i in mesh.triangles.iter().flatten() {
        used[i as usize] = true;
    }
    let stored = |v: DVec3| {
        let w = v - offset_m;
        let r = w.to_array().map(|c| c as f32);
        (w, r)
    };
    let mut keys: Vec<([u32; 3], u32)> = Vec::new();
    for (i, &v) in mesh.vertices.iter().enumerate() {
        if !used[i] {
            continue;
        }
        let (w, r) = stored(v);
        let vertex = i as u32;
        if r.iter().any(|c| !c.is_finite()) {
            return Err(F32Loss::NotFinite {
                vertex,
                stored_m: w.to_array(),
            });
        }
        let by_m = (DVec3::from_array(r.map(f64::from)) - w).length();
        if by_m > F32_TOLERANCE_M {
            return Err(F32Loss::Moved {
                vertex,
                stored_m: w.to_array(),
                by_m,
            });
        }
        // As the reader welds: bit-equal coordinates, -0 and 0 alike.
        keys.push((r.map(|c| (c + 0.0).to_bits()), vertex));
    }
    keys.sort_unstable();
    for pair in keys.windows(2) {
        let ((ka, a), (kb, b)) = (pair[0], pair[1]);
        let apart_m = mesh.vertices[a as usize].distance(mesh.vertices[b as usize]);
        if ka == kb && apart_m > 0.0 {
            return Err(F32Loss::Merged { a, b, apart_m });
        }
    }
    let rounded = |v: DVec3| DVec3::from_array(stored(v).1.map(f64::from));
    for t in 0..mesh.triangles.len() {
        let corners = mesh.corners(t);
        if !is_flat(corners) && is_flat(corners.map(rounded)) {
            return Err(F32Loss::Degenerate { triangle: t });
        }
    }
    Ok(())
}

/// The offset to subtract when writing `mesh` as binary STL: zero when its coordinates
/// survive `f32` as they are, else its minimum corner (over the vertices triangles use)
/// rounded down to whole multiples of [`OFFSET_STEP_M`] on each axis. Refused, with
/// what would be lost, when even that offset leaves the mesh too large for `f32`.
pub fn f32_offset(mesh: &TriMesh) -> Result<DVec3, ImportError> {
    if check_f32_round_trip(mesh, DVec3::ZERO).is_ok() {
        return Ok(DVec3::ZERO);
    }
    let lo = mesh
        .triangles
        .iter()
        .flatten()
        .map(|&i| mesh.vertices[i as usize])
        .reduce(DVec3::min)
        .unwrap_or(DVec3::ZERO);
    let offset_m = (lo / OFFSET_STEP_M).floor() * OFFSET_STEP_M;
    check_f32_round_trip(mesh, offset_m).map_err(|loss| ImportError::SinglePrecision {
        offset_m: offset_m.to_array(),
        loss,
        no_offset_fits: true,
    })?;
    Ok(offset_m)
}

/// Writes `mesh` as binary STL with `offset_m` subtracted from every vertex (zero to
/// keep the coordinates as they are; [`f32_offset`] chooses one). Refused, before
/// anything is written, when the `f32` coordinates would not keep the mesh
/// ([`check_f32_round_trip`]). Each facet's attribute word holds its facet group (read
/// it back with [`ImportOptions::stl_attribute_is_group`]); groups above `u16::MAX`
/// are refused.
pub fn write_binary_stl<W: Write>(
    mesh: &TriMesh,
    header_text: &str,
    offset_m: DVec3,
    out: &mut W,
) -> Result<(), ImportError> {
    check_f32_round_trip(mesh, offset_m).map_err(|loss| ImportError::SinglePrecision {
        offset_m: offset_m.to_array(),
        loss,
        no_offset_fits: false,
    })?;
    let mut buf = Vec::with_capacity(84 + 50 * mesh.triangles.len());
    let mut header = [b' '; HEADER_LEN];
    for (h, b) in header.iter_mut().zip(header_text.bytes()) {
        *h = b;
    }
    // A binary header must not look like ASCII STL to naive readers.
    if header.starts_with(b"solid") {
        header[..5].copy_from_slice(b"SOLID");
    }
    buf.extend_from_slice(&header);
    let count = u32::try_from(mesh.triangles.len()).map_err(|_| {
        ImportError::param(
            "triangles",
            mesh.triangles.len(),
            "binary STL holds at most 2^32 - 1 facets",
        )
    })?;
    buf.extend_from_slice(&count.to_le_bytes());
    for t in 0..mesh.triangles.len() {
        let n = mesh.area_normal(t).normalize_or_zero();
        for c in n.to_array() {
            buf.extend_from_slice(&(c as f32).to_le_bytes());
        }
        for v in mesh.corners(t) {
            for c in (v - offset_m).to_array() {
                buf.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        let g = mesh.group(t);
        let g = u16::try_from(g).map_err(|_| {
            ImportError::param(
                "facet group",
                g,
                "binary STL attribute words hold groups 0..=65535",
            )
        })?;
        buf.extend_from_slice(&g.to_le_bytes());
    }
    out.write_all(&buf)
        .map_err(|source| ImportError::Write { source })
}
