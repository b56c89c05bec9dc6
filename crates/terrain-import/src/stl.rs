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

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use glam::DVec3;

use crate::error::ImportError;
use crate::mesh::{ImportOptions, RawMesh, TriMesh};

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
    // stl_io wants `solid ` followed by a name; `solid` alone on its line is valid STL
    // too, so give it a name before handing it over.
    let line_end = text.iter().position(|&b| b == b'\n').unwrap_or(text.len());
    let first = &text[..line_end];
    let owned;
    let input: &[u8] = if first.trim_ascii_end() == b"solid" {
        let mut v = b"solid unnamed".to_vec();
        v.extend_from_slice(&text[line_end..]);
        owned = v;
        &owned
    } else {
        text
    };
    let mut cursor = std::io::Cursor::new(input);
    let reader = stl_io::create_stl_reader(&mut cursor).map_err(|e| {
        ImportError::parse(path, "line 1", format!("not a readable ASCII STL: {e}"))
    })?;
    let mut welder = Welder::default();
    let mut triangles = Vec::new();
    for (facet, t) in reader.enumerate() {
        let t = t.map_err(|e| {
            ImportError::parse(
                path,
                format!("ASCII facet {facet} (after {facet} complete facets)"),
                format!(
                    "{e}; each facet must read `facet normal nx ny nz`, `outer loop`, three \
                     `vertex x y z` lines, `endloop`, `endfacet`, and the file must end with `endsolid`"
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

/// Writes `mesh` as binary STL. Each facet's attribute word holds its facet group
/// (read it back with [`ImportOptions::stl_attribute_is_group`]); groups above
/// `u16::MAX` are refused. Coordinates are stored as `f32`, as the format demands.
pub fn write_binary_stl<W: Write>(
    mesh: &TriMesh,
    header_text: &str,
    out: &mut W,
) -> Result<(), ImportError> {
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
            for c in v.to_array() {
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
