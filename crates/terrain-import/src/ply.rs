//! PLY reading (ASCII, binary little- and big-endian) through the `ply-rs-bw` crate.
//!
//! The header is read first and checked against the file size before the payload is
//! parsed: every record takes at least one byte (ASCII: a line; binary: its scalar
//! properties and list counts), so a header announcing more records than the bytes
//! left can hold is a truncated file, reported as such instead of being looped over.
//! Elements `vertex` (properties `x`, `y`, `z`, any numeric type) and `face` (list
//! `vertex_indices` or `vertex_index`, any integer type; polygons fanned into
//! triangles) are used. An optional integer face property `group` becomes the facet
//! group.

use std::path::Path;

use glam::DVec3;
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{DefaultElement, Encoding, Property, PropertyType, ScalarType};

use crate::error::{passed_on, ImportError};
use crate::mesh::RawMesh;

fn scalar_size(t: &ScalarType) -> u64 {
    match t {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    }
}

fn as_f64(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(v) => v as f64,
        Property::UChar(v) => v as f64,
        Property::Short(v) => v as f64,
        Property::UShort(v) => v as f64,
        Property::Int(v) => v as f64,
        Property::UInt(v) => v as f64,
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        _ => return None,
    })
}

fn as_index_list(p: &Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUChar(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListShort(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUShort(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListInt(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUInt(v) => v.iter().map(|&x| x as i64).collect(),
        _ => return None,
    })
}

/// The first line of a ply-rs error (the rest is parser internals: token sets and
/// nested I/O errors).
fn first_line(e: &dyn std::fmt::Display) -> String {
    let text = e.to_string();
    let line = text
        .lines()
        .next()
        .unwrap_or("")
        .trim_end()
        .trim_end_matches('.');
    passed_on(&line)
}

/// Reads a PLY held in `bytes`.
pub(crate) fn read_ply(bytes: &[u8], path: &Path) -> Result<RawMesh, ImportError> {
    let parser = Parser::<DefaultElement>::new();
    let mut reader = Reader::new(std::io::Cursor::new(bytes));
    let header = parser.read_header(&mut reader).map_err(|e| {
        ImportError::parse(
            path,
            e.line()
                .map_or("header".to_string(), |l| format!("header line {l}")),
            format!(
                "not a readable PLY header: {}; a header reads `ply`, `format ...`, then \
                 `element`/`property` lines and `end_header`",
                first_line(&e)
            ),
        )
    })?;
    let consumed = reader.get_ref().position();
    let remaining = bytes.len() as u64 - consumed.min(bytes.len() as u64);
    let binary = header.encoding != Encoding::Ascii;
    let mut need: u64 = 0;
    for (name, el) in &header.elements {
        if el.count > 0 && el.properties.is_empty() {
            return Err(ImportError::parse(
                path,
                "header",
                format!(
                    "element {name:?} has {} records but no properties",
                    el.count
                ),
            ));
        }
        let per_record: u64 = if binary {
            el.properties
                .values()
                .map(|p| match &p.data_type {
                    PropertyType::Scalar(s) => scalar_size(s),
                    PropertyType::List(c, _) => scalar_size(c),
                })
                .sum()
        } else {
            1
        };
        need = need.saturating_add((el.count as u64).saturating_mul(per_record));
    }
    if need > remaining {
        return Err(ImportError::parse(
            path,
            "header",
            format!(
                "header announces records needing at least {need} bytes but only {remaining} bytes follow it: \
                 the file is truncated; export it again"
            ),
        ));
    }
    let payload = parser.read_payload(&mut reader, &header).map_err(|e| {
        let location = match (e.line(), binary) {
            (Some(l), false) => format!("line {l}"),
            (Some(l), true) => format!("binary payload, record {l} counting the header lines"),
            (None, _) => "payload".to_string(),
        };
        ImportError::parse(
            path,
            location,
            format!(
                "PLY payload unreadable: {}; the file is truncated or its header does not \
                 describe its data",
                first_line(&e)
            ),
        )
    })?;

    let empty = Vec::new();
    let verts = payload.get("vertex").unwrap_or(&empty);
    let mut vertices = Vec::with_capacity(verts.len());
    for (i, v) in verts.iter().enumerate() {
        let mut p = [0.0; 3];
        for (axis, key) in ["x", "y", "z"].into_iter().enumerate() {
            let value = v.get(key).and_then(as_f64).ok_or_else(|| {
                ImportError::parse(
                    path,
                    format!("vertex record {i}"),
                    format!("vertex has no numeric property {key:?}; PLY vertices need x, y, z"),
                )
            })?;
            if !value.is_finite() {
                return Err(ImportError::NonFinite {
                    path: path.to_path_buf(),
                    location: format!("vertex record {i}, {key}"),
                    value,
                });
            }
            p[axis] = value;
        }
        vertices.push(DVec3::from_array(p));
    }

    let faces = payload.get("face").unwrap_or(&empty);
    let mut triangles = Vec::with_capacity(faces.len());
    let mut groups = Vec::new();
    let mut any_group = false;
    for (f, face) in faces.iter().enumerate() {
        let list = face
            .get("vertex_indices")
            .or_else(|| face.get("vertex_index"))
            .and_then(as_index_list)
            .ok_or_else(|| {
                ImportError::parse(
                    path,
                    format!("face record {f}"),
                    "face has no integer list property \"vertex_indices\" (or \"vertex_index\")",
                )
            })?;
        if list.len() < 3 {
            return Err(ImportError::parse(
                path,
                format!("face record {f}"),
                format!("face has {} vertices, a triangle needs 3", list.len()),
            ));
        }
        for &i in &list {
            if i < 0 || i as usize >= vertices.len() {
                return Err(ImportError::parse(
                    path,
                    format!("face record {f}"),
                    format!(
                        "face refers to vertex {i}, but the file has {} vertices (0-based indices)",
                        vertices.len()
                    ),
                ));
            }
        }
        let group = face.get("group").and_then(as_f64);
        any_group |= group.is_some();
        let g = group
            .filter(|g| *g >= 0.0 && *g <= u32::MAX as f64)
            .unwrap_or(0.0) as u32;
        for k in 1..list.len() - 1 {
            triangles.push([list[0] as u32, list[k] as u32, list[k + 1] as u32]);
            groups.push(g);
        }
    }
    Ok(RawMesh {
        vertices,
        triangles,
        groups: any_group.then_some(groups),
    })
}
