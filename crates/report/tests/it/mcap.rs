//! MCAP recording read back with the mcap crate's reader.

use report::mcap_sink::{
    base64_encode, group_colour, theta_colour, POINT_STRIDE, SCENE_SCHEMA_NAME, SCENE_TOPIC,
    SCHEMA_NAME, TOPIC,
};
use report::McapSink;
use scenario::record::{FrameSink, SceneMesh};

use crate::fixtures::{out_dir, particles};

/// An independent base64 decoder (standard alphabet, padded).
fn decode_base64(s: &str) -> Vec<u8> {
    let val = |c: u8| -> u32 {
        match c {
            b'A'..=b'Z' => u32::from(c - b'A'),
            b'a'..=b'z' => u32::from(c - b'a') + 26,
            b'0'..=b'9' => u32::from(c - b'0') + 52,
            b'+' => 62,
            b'/' => 63,
            _ => panic!("bad base64 byte {c}"),
        }
    };
    let mut out = Vec::new();
    for q in s.as_bytes().chunks(4) {
        let pad = q.iter().filter(|&&c| c == b'=').count();
        let n = q
            .iter()
            .map(|&c| if c == b'=' { 0 } else { val(c) })
            .fold(0u32, |acc, v| (acc << 6) | v);
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..3 - pad]);
    }
    out
}

/// Every message of an MCAP file's bytes, read with the mcap crate's reader.
fn messages_of(bytes: &[u8]) -> Vec<mcap::Message<'_>> {
    mcap::MessageStream::new(bytes)
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap()
}

#[test]
fn base64_matches_rfc_4648_vectors() {
    for (plain, enc) in [
        ("", ""),
        ("f", "Zg=="),
        ("fo", "Zm8="),
        ("foo", "Zm9v"),
        ("foob", "Zm9vYg=="),
        ("fooba", "Zm9vYmE="),
        ("foobar", "Zm9vYmFy"),
    ] {
        assert_eq!(base64_encode(plain.as_bytes()), enc);
    }
}

#[test]
fn colour_runs_from_dry_to_wet() {
    assert_eq!(theta_colour(0.0, 0.4), [194, 154, 108, 255]);
    assert_eq!(theta_colour(0.4, 0.4), [33, 102, 172, 255]);
    assert_eq!(theta_colour(1.0, 0.4), [33, 102, 172, 255]);
    // Half way: (194 + 33)/2 = 113.5 → 114, (154 + 102)/2 = 128, (108 + 172)/2 = 140.
    assert_eq!(theta_colour(0.2, 0.4), [114, 128, 140, 255]);
}

#[test]
fn mcap_reads_back_with_the_mcap_reader() {
    let dir = out_dir("mcap");
    let path = dir.join("run.mcap");
    let p = particles();
    let mut sink = McapSink::create(&path).unwrap();
    for t in [0.0, 1800.0, 3600.25] {
        sink.frame(&p.frame(t)).unwrap();
    }
    assert_eq!(sink.messages(), 3);
    sink.finish().unwrap();

    let bytes = std::fs::read(&path).unwrap();
    let messages = messages_of(&bytes);
    assert_eq!(messages.len(), 3);
    let m = &messages[2];
    assert_eq!(m.channel.topic, TOPIC);
    assert_eq!(m.channel.message_encoding, "json");
    let schema = m.channel.schema.as_ref().unwrap();
    assert_eq!(schema.name, SCHEMA_NAME);
    assert_eq!(schema.encoding, "jsonschema");
    let schema_json: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
    assert_eq!(schema_json["title"], "foxglove.PointCloud");
    assert_eq!(
        schema_json["properties"]["data"]["contentEncoding"],
        "base64"
    );
    assert_eq!(m.log_time, 3_600_250_000_000);
    assert_eq!(m.sequence, 2);

    let msg: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
    assert_eq!(msg["timestamp"]["sec"], 3600);
    assert_eq!(msg["timestamp"]["nsec"], 250_000_000);
    assert_eq!(msg["frame_id"], "slope");
    assert_eq!(msg["pose"]["orientation"]["w"], 1.0);
    assert_eq!(msg["point_stride"], 40);
    let fields = msg["fields"].as_array().unwrap();
    let names: Vec<&str> = fields.iter().map(|f| f["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "x",
            "y",
            "z",
            "theta",
            "radius",
            "friction",
            "pressure_head",
            "suction_stress",
            "displacement",
            "red",
            "green",
            "blue",
            "alpha"
        ]
    );
    let offset_of = |name: &str| {
        let f = fields.iter().find(|f| f["name"] == name).unwrap();
        f["offset"].as_u64().unwrap() as usize
    };
    assert_eq!(fields[0]["type"], 7); // FLOAT32
    assert_eq!(fields[9]["type"], 1); // UINT8
    let data = decode_base64(msg["data"].as_str().unwrap());
    assert_eq!(data.len(), 3 * POINT_STRIDE);
    // Particle 1: (24.5, 45.25, 30.125) m, θ = 0.3, r = 0.3 m.
    let f32_at = |point: usize, name: &str| {
        let o = point * POINT_STRIDE + offset_of(name);
        f32::from_le_bytes(data[o..o + 4].try_into().unwrap())
    };
    assert_eq!(f32_at(1, "x"), 24.5);
    assert_eq!(f32_at(1, "y"), 45.25);
    assert_eq!(f32_at(1, "z"), 30.125);
    assert_eq!(f32_at(1, "theta"), 0.3f32);
    assert_eq!(f32_at(1, "radius"), 0.3f32);
    assert_eq!(f32_at(2, "friction"), 0.4f32);
    assert_eq!(f32_at(0, "pressure_head"), -12.5);
    assert_eq!(f32_at(1, "suction_stress"), -3000.5);
    // |(0.5, 0, −0.25)| m.
    assert_eq!(f32_at(1, "displacement"), (0.3125f64).sqrt() as f32);
    // Particle 2 is at θ = 0.4 = θs: full blue.
    let o = 2 * POINT_STRIDE + offset_of("red");
    assert_eq!(&data[o..o + 4], &[33, 102, 172, 255]);
}

#[test]
fn a_negative_time_is_refused() {
    let dir = out_dir("mcap_bad");
    let p = particles();
    let mut sink = McapSink::create(&dir.join("bad.mcap")).unwrap();
    let e = sink.frame(&p.frame(-1.0)).unwrap_err();
    assert_eq!(e.to_string(), "MCAP frame: time -1 s is not a time ≥ 0 s");
    sink.finish().unwrap();
}

/// A bed of two triangles in group 0 and one in group 1 (a wall), on five vertices.
fn bed_mesh() -> (Vec<glam::DVec3>, Vec<[u32; 3]>, Vec<u32>) {
    use glam::DVec3;
    (
        vec![
            DVec3::ZERO,
            DVec3::new(4.0, 0.0, 0.0),
            DVec3::new(4.0, 3.0, 1.0),
            DVec3::new(0.0, 3.0, 1.0),
            DVec3::new(4.0, 0.0, 2.5),
        ],
        vec![[0, 1, 2], [0, 2, 3], [1, 4, 2]],
        vec![0, 0, 1],
    )
}

#[test]
fn the_bed_goes_into_the_mcap_as_a_scene_update_of_triangle_lists() {
    let dir = out_dir("mcap_scene");
    let path = dir.join("run.mcap");
    let (v, t, g) = bed_mesh();
    let mut sink = McapSink::create(&path).unwrap();
    let mesh = SceneMesh {
        name: "bed",
        vertices_m: &v,
        triangles: &t,
        groups: Some(&g),
    };
    sink.scene(&[mesh]).unwrap();
    sink.frame(&particles().frame(0.0)).unwrap();
    sink.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let messages = messages_of(&bytes);
    let scene: Vec<_> = messages
        .iter()
        .filter(|m| m.channel.topic == SCENE_TOPIC)
        .collect();
    assert_eq!(scene.len(), 1);
    let m = scene[0];
    assert_eq!(m.log_time, 0);
    assert_eq!(m.channel.schema.as_ref().unwrap().name, SCENE_SCHEMA_NAME);
    let msg: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
    let entities = msg["entities"].as_array().unwrap();
    assert_eq!(entities.len(), 1);
    assert_eq!(entities[0]["id"], "bed");
    assert_eq!(entities[0]["frame_id"], "slope");
    let lists = entities[0]["triangles"].as_array().unwrap();
    assert_eq!(lists.len(), 2, "one list per facet group");
    let points = |k: usize| lists[k]["points"].as_array().unwrap().clone();
    assert_eq!(points(0).len(), 6);
    assert_eq!(points(1).len(), 3);
    // The wall's triangle 1-4-2, in order, and its colour.
    assert_eq!(points(1)[1]["z"], 2.5);
    assert_eq!(points(1)[2]["y"], 3.0);
    assert_eq!(lists[1]["color"]["r"], group_colour(1)[0]);
    // The particles are on their own topic still.
    assert_eq!(
        messages.iter().filter(|m| m.channel.topic == TOPIC).count(),
        1
    );
    // A triangle on a vertex the mesh does not have is refused, naming it.
    let bad = [[0u32, 1, 9]];
    let e = McapSink::create(&dir.join("bad.mcap"))
        .unwrap()
        .scene(&[SceneMesh {
            name: "bed",
            vertices_m: &v,
            triangles: &bad,
            groups: None,
        }])
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("mesh `bed` triangle 0 names vertex 9"),
        "{e}"
    );
}
