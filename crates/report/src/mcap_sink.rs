//! A [`FrameSink`] writing the run as an MCAP file that Foxglove opens: one message per
//! frame on topic [`TOPIC`] (`/particles`), schema `foxglove.PointCloud` (Foxglove's
//! published schema, schema encoding `jsonschema`, message encoding `json`), and the
//! fixed meshes of the scene (the bed with its wall and road) once, at time 0, on topic
//! [`SCENE_TOPIC`] (`/scene`) as a `foxglove.SceneUpdate`: one entity per mesh, one
//! triangle list per facet group ([`group_colour`]), so the particles are seen against
//! the slope in the 3D panel.
//!
//! Each message is a point cloud in frame [`FRAME_ID`] with an identity pose; its
//! `timestamp` and the MCAP log time are the frame's time from the start of the rain
//! (so playback starts at the Unix epoch). Each point is packed little-endian, stride
//! [`POINT_STRIDE`] = 40 bytes:
//!
//! | field | offset | type | meaning |
//! |---|---|---|---|
//! | `x`, `y`, `z` | 0, 4, 8 | FLOAT32 (7) | centre, m |
//! | `theta` | 12 | FLOAT32 | volumetric water content θ |
//! | `radius` | 16 | FLOAT32 | radius, m |
//! | `friction` | 20 | FLOAT32 | friction coefficient μ |
//! | `pressure_head` | 24 | FLOAT32 | pressure head h, m (negative in suction) |
//! | `suction_stress` | 28 | FLOAT32 | suction stress σˢ, Pa (≤ 0) |
//! | `displacement` | 32 | FLOAT32 | displacement since the rain began, m (its length) |
//! | `red`, `green`, `blue`, `alpha` | 36–39 | UINT8 (1) | colour by θ |
//!
//! The colour runs linearly from dry sand (194, 154, 108) at θ = 0 to blue
//! (33, 102, 172) at θ = `theta_colour_max` (default 0.4, θs of Table 1), clamped; in
//! Foxglove choose colour mode "RGBA (separate fields)", or colour by the `theta` field
//! with a colour map. `data` is base64 (the schema's `contentEncoding`). Chunks are
//! zstd-compressed (the mcap crate's default).
//!
//! The file is complete only after [`McapSink::finish`] (dropping the sink also finishes
//! it, but then a failure cannot be reported).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use scenario::record::{Frame, FrameSink, SceneMesh};
use serde_json::json;

use crate::error::ReportError;

/// The topic the particles are written on.
pub const TOPIC: &str = "/particles";
/// The schema's name (Foxglove's well-known point cloud).
pub const SCHEMA_NAME: &str = "foxglove.PointCloud";
/// The coordinate frame of the points.
pub const FRAME_ID: &str = "slope";
/// Bytes per point in `data`.
pub const POINT_STRIDE: usize = 40;
/// The topic the scene's fixed meshes are written on.
pub const SCENE_TOPIC: &str = "/scene";
/// The scene's schema name (Foxglove's well-known scene update).
pub const SCENE_SCHEMA_NAME: &str = "foxglove.SceneUpdate";

/// foxglove.NumericType codes used here.
const UINT8: u32 = 1;
const FLOAT32: u32 = 7;

/// The foxglove.PointCloud JSON schema (foxglove/schemas, `jsonschema/PointCloud.json`):
/// the same properties, types and numeric-type codes.
pub fn point_cloud_schema() -> serde_json::Value {
    let number = || json!({"type": "number"});
    let numeric_types = [
        "UNKNOWN", "UINT8", "INT8", "UINT16", "INT16", "UINT32", "INT32", "FLOAT32", "FLOAT64",
    ];
    json!({
        "title": "foxglove.PointCloud",
        "description": "A collection of N-dimensional points, which may contain additional fields with information like normals, intensity, etc.",
        "type": "object",
        "properties": {
            "timestamp": {
                "type": "object",
                "title": "time",
                "properties": {
                    "sec": {"type": "integer", "minimum": 0},
                    "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}
                },
                "description": "Timestamp of point cloud"
            },
            "frame_id": {"type": "string", "description": "Frame of reference"},
            "pose": {
                "title": "foxglove.Pose",
                "description": "The origin of the point cloud relative to the frame of reference",
                "type": "object",
                "properties": {
                    "position": {
                        "title": "foxglove.Vector3",
                        "type": "object",
                        "properties": {"x": number(), "y": number(), "z": number()}
                    },
                    "orientation": {
                        "title": "foxglove.Quaternion",
                        "type": "object",
                        "properties": {"x": number(), "y": number(), "z": number(), "w": number()}
                    }
                }
            },
            "point_stride": {
                "type": "integer",
                "minimum": 0,
                "description": "Number of bytes between points in the `data`"
            },
            "fields": {
                "type": "array",
                "items": {
                    "title": "foxglove.PackedElementField",
                    "type": "object",
                    "properties": {
                        "name": {"type": "string"},
                        "offset": {"type": "integer", "minimum": 0},
                        "type": {
                            "title": "foxglove.NumericType",
                            "oneOf": numeric_types
                                .iter()
                                .enumerate()
                                .map(|(i, t)| json!({"title": t, "const": i}))
                                .collect::<Vec<_>>()
                        }
                    }
                },
                "description": "Fields in `data`"
            },
            "data": {
                "type": "string",
                "contentEncoding": "base64",
                "description": "Point data, interpreted using `fields`"
            }
        }
    })
}

/// The part of the foxglove.SceneUpdate JSON schema (foxglove-sdk,
/// `schemas/jsonschema/SceneUpdate.json`) that the scene message uses: the entity
/// fields and the triangle-list primitive, with their names and types; the other
/// primitive lists are arrays, written empty.
pub fn scene_update_schema() -> serde_json::Value {
    let number = || json!({"type": "number"});
    let xyz =
        || json!({"type": "object", "properties": {"x": number(), "y": number(), "z": number()}});
    let time = || {
        json!({"type": "object", "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}
        }})
    };
    let color = || {
        json!({"title": "foxglove.Color", "type": "object", "properties": {
            "r": number(), "g": number(), "b": number(), "a": number()
        }})
    };
    let array = || json!({"type": "array"});
    let pose = json!({"title": "foxglove.Pose", "type": "object", "properties": {
        "position": xyz(),
        "orientation": {"type": "object", "properties": {
            "x": number(), "y": number(), "z": number(), "w": number()
        }}
    }});
    let triangle_list = json!({
        "title": "foxglove.TriangleListPrimitive",
        "type": "object",
        "properties": {
            "pose": pose,
            "points": {"type": "array", "items": xyz()},
            "color": color(),
            "colors": {"type": "array", "items": color()},
            "indices": {"type": "array", "items": {"type": "integer", "minimum": 0}}
        }
    });
    let mut properties = serde_json::Map::new();
    properties.insert("timestamp".into(), time());
    properties.insert("frame_id".into(), json!({"type": "string"}));
    properties.insert("id".into(), json!({"type": "string"}));
    properties.insert("lifetime".into(), time());
    properties.insert("frame_locked".into(), json!({"type": "boolean"}));
    for list in [
        "metadata",
        "arrows",
        "cubes",
        "spheres",
        "cylinders",
        "lines",
        "texts",
        "models",
    ] {
        properties.insert(list.into(), array());
    }
    properties.insert(
        "triangles".into(),
        json!({"type": "array", "items": triangle_list}),
    );
    let entity = json!({
        "title": "foxglove.SceneEntity",
        "type": "object",
        "properties": properties
    });
    json!({
        "title": "foxglove.SceneUpdate",
        "description": "An update to the entities displayed in a 3D scene",
        "type": "object",
        "properties": {
            "deletions": array(),
            "entities": {"type": "array", "items": entity}
        }
    })
}

/// The colour of a facet group, RGBA in [0, 1]: bare bed (0) brown-grey, the retaining
/// wall (1) concrete grey, any other group (the road) dark grey.
pub fn group_colour(group: u32) -> [f64; 4] {
    match group {
        0 => [0.55, 0.50, 0.45, 0.6],
        1 => [0.75, 0.75, 0.72, 1.0],
        _ => [0.35, 0.35, 0.38, 1.0],
    }
}

/// The scene message: one entity per mesh, a triangle list per facet group. A mesh
/// with a triangle on a vertex it does not have is refused, naming it.
pub fn scene_message(meshes: &[SceneMesh<'_>]) -> std::io::Result<serde_json::Value> {
    let mut entities = Vec::new();
    for mesh in meshes {
        let nv = mesh.vertices_m.len();
        let mut by_group: BTreeMap<u32, Vec<serde_json::Value>> = BTreeMap::new();
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let group = mesh.groups.and_then(|g| g.get(t).copied()).unwrap_or(0);
            for &k in tri {
                let v = mesh.vertices_m.get(k as usize).filter(|v| v.is_finite());
                let Some(v) = v else {
                    return Err(std::io::Error::new(
                        std::io::ErrorKind::InvalidData,
                        format!(
                            "MCAP scene: mesh `{}` triangle {t} names vertex {k} (of {nv}) that is missing or not finite",
                            mesh.name
                        ),
                    ));
                };
                by_group
                    .entry(group)
                    .or_default()
                    .push(json!({"x": v.x, "y": v.y, "z": v.z}));
            }
        }
        let triangles: Vec<serde_json::Value> = by_group
            .into_iter()
            .map(|(group, points)| {
                let [r, g, b, a] = group_colour(group);
                json!({
                    "pose": identity_pose(),
                    "points": points,
                    "color": {"r": r, "g": g, "b": b, "a": a},
                    "colors": [],
                    "indices": []
                })
            })
            .collect();
        entities.push(json!({
            "timestamp": {"sec": 0, "nsec": 0},
            "frame_id": FRAME_ID,
            "id": mesh.name,
            "lifetime": {"sec": 0, "nsec": 0},
            "frame_locked": false,
            "metadata": [],
            "arrows": [], "cubes": [], "spheres": [], "cylinders": [], "lines": [],
            "triangles": triangles,
            "texts": [], "models": []
        }));
    }
    Ok(json!({"deletions": [], "entities": entities}))
}

/// The identity pose at the origin, as Foxglove's `foxglove.Pose` JSON.
fn identity_pose() -> serde_json::Value {
    json!({
        "position": {"x": 0.0, "y": 0.0, "z": 0.0},
        "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
    })
}

/// Standard base64 (RFC 4648, with `=` padding).
pub fn base64_encode(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        out.push(ALPHABET[(n >> 18) as usize & 63] as char);
        out.push(ALPHABET[(n >> 12) as usize & 63] as char);
        out.push(if chunk.len() > 1 {
            ALPHABET[(n >> 6) as usize & 63] as char
        } else {
            '='
        });
        out.push(if chunk.len() > 2 {
            ALPHABET[n as usize & 63] as char
        } else {
            '='
        });
    }
    out
}

/// The colour of a water content, RGBA.
pub fn theta_colour(theta: f64, theta_max: f64) -> [u8; 4] {
    let s = if theta_max > 0.0 && theta.is_finite() {
        (theta / theta_max).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let dry = [194.0, 154.0, 108.0];
    let wet = [33.0, 102.0, 172.0];
    let c = |i: usize| (dry[i] + (wet[i] - dry[i]) * s).round() as u8;
    [c(0), c(1), c(2), 255]
}

/// Writes frames as `foxglove.PointCloud` messages into an MCAP file.
pub struct McapSink {
    path: PathBuf,
    writer: mcap::Writer<BufWriter<File>>,
    channel: u16,
    sequence: u32,
    /// The scene channel, once the scene was written.
    scene_channel: Option<u16>,
    theta_colour_max: f64,
}

impl std::fmt::Debug for McapSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapSink")
            .field("path", &self.path)
            .field("messages", &self.sequence)
            .finish()
    }
}

impl McapSink {
    /// Creates `path` (its directory too) and writes the header, the schema and the
    /// channel.
    pub fn create(path: &Path) -> Result<Self, ReportError> {
        let mcap_err = |e: mcap::McapError| ReportError::Mcap {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
        }
        let file = File::create(path).map_err(|e| ReportError::io(path, e))?;
        let mut writer = mcap::WriteOptions::new()
            .library("raindem report")
            .create(BufWriter::new(file))
            .map_err(mcap_err)?;
        let schema = serde_json::to_vec(&point_cloud_schema()).map_err(|e| ReportError::Mcap {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let schema_id = writer
            .add_schema(SCHEMA_NAME, "jsonschema", &schema)
            .map_err(mcap_err)?;
        let channel = writer
            .add_channel(schema_id, TOPIC, "json", &BTreeMap::new())
            .map_err(mcap_err)?;
        Ok(McapSink {
            path: path.to_path_buf(),
            writer,
            channel,
            sequence: 0,
            scene_channel: None,
            theta_colour_max: 0.4,
        })
    }

    /// Sets the θ shown in full blue (default 0.4, θs of Table 1).
    pub fn with_theta_colour_max(mut self, theta: f64) -> Self {
        self.theta_colour_max = theta;
        self
    }

    /// Messages written so far.
    pub fn messages(&self) -> u32 {
        self.sequence
    }

    /// Writes the summary section and the footer; the file is then complete.
    pub fn finish(mut self) -> Result<(), ReportError> {
        self.writer.finish().map_err(|e| ReportError::Mcap {
            path: self.path.clone(),
            message: e.to_string(),
        })?;
        Ok(())
    }

    /// The JSON message of one frame.
    fn message(&self, frame: &Frame<'_>) -> std::io::Result<Vec<u8>> {
        let n = frame.positions_m.len();
        let lens = [
            ("radii_m", frame.radii_m.len()),
            ("theta", frame.theta.len()),
            ("friction", frame.friction.len()),
            ("pressure_head_m", frame.pressure_head_m.len()),
            ("suction_stress_pa", frame.suction_stress_pa.len()),
            ("displacement_m", frame.displacement_m.len()),
        ];
        if let Some((name, len)) = lens.iter().find(|(_, l)| *l != n) {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("MCAP frame: `{name}` has {len} values for {n} particles"),
            ));
        }
        let mut data = Vec::with_capacity(n * POINT_STRIDE);
        for i in 0..n {
            let p = frame.positions_m[i];
            for v in [
                p.x,
                p.y,
                p.z,
                frame.theta[i],
                frame.radii_m[i],
                frame.friction[i],
                frame.pressure_head_m[i],
                frame.suction_stress_pa[i],
                frame.displacement_m[i].length(),
            ] {
                data.extend_from_slice(&(v as f32).to_le_bytes());
            }
            data.extend_from_slice(&theta_colour(frame.theta[i], self.theta_colour_max));
        }
        let (sec, nsec) = split_time(frame.time_s)?;
        let field = |name: &str, offset: usize, ty: u32| json!({"name": name, "offset": offset, "type": ty});
        let msg = json!({
            "timestamp": {"sec": sec, "nsec": nsec},
            "frame_id": FRAME_ID,
            "pose": identity_pose(),
            "point_stride": POINT_STRIDE,
            "fields": [
                field("x", 0, FLOAT32),
                field("y", 4, FLOAT32),
                field("z", 8, FLOAT32),
                field("theta", 12, FLOAT32),
                field("radius", 16, FLOAT32),
                field("friction", 20, FLOAT32),
                field("pressure_head", 24, FLOAT32),
                field("suction_stress", 28, FLOAT32),
                field("displacement", 32, FLOAT32),
                field("red", 36, UINT8),
                field("green", 37, UINT8),
                field("blue", 38, UINT8),
                field("alpha", 39, UINT8),
            ],
            "data": base64_encode(&data),
        });
        serde_json::to_vec(&msg).map_err(std::io::Error::other)
    }
}

/// Seconds and nanoseconds of a time ≥ 0 s.
fn split_time(time_s: f64) -> std::io::Result<(u64, u32)> {
    // 1.8e10 s keeps the nanoseconds inside u64.
    if !(0.0..=1.8e10).contains(&time_s) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("MCAP frame: time {time_s} s is not a time ≥ 0 s"),
        ));
    }
    let ns = (time_s * 1e9).round() as u64;
    Ok((ns / 1_000_000_000, (ns % 1_000_000_000) as u32))
}

impl FrameSink for McapSink {
    /// Writes the meshes as one `foxglove.SceneUpdate` at time 0 on [`SCENE_TOPIC`].
    fn scene(&mut self, meshes: &[SceneMesh<'_>]) -> std::io::Result<()> {
        let msg = serde_json::to_vec(&scene_message(meshes)?).map_err(std::io::Error::other)?;
        let channel = match self.scene_channel {
            Some(c) => c,
            None => {
                let schema =
                    serde_json::to_vec(&scene_update_schema()).map_err(std::io::Error::other)?;
                let id = self
                    .writer
                    .add_schema(SCENE_SCHEMA_NAME, "jsonschema", &schema)
                    .map_err(std::io::Error::other)?;
                let c = self
                    .writer
                    .add_channel(id, SCENE_TOPIC, "json", &BTreeMap::new())
                    .map_err(std::io::Error::other)?;
                self.scene_channel = Some(c);
                c
            }
        };
        self.writer
            .write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id: channel,
                    sequence: 0,
                    log_time: 0,
                    publish_time: 0,
                },
                &msg,
            )
            .map_err(std::io::Error::other)?;
        Ok(())
    }

    fn frame(&mut self, frame: &Frame<'_>) -> std::io::Result<()> {
        let data = self.message(frame)?;
        let (sec, nsec) = split_time(frame.time_s)?;
        let t = sec * 1_000_000_000 + u64::from(nsec);
        self.writer
            .write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id: self.channel,
                    sequence: self.sequence,
                    log_time: t,
                    publish_time: t,
                },
                &data,
            )
            .map_err(std::io::Error::other)?;
        self.sequence += 1;
        Ok(())
    }
}
