//! VTK recording: the `.vtp` files and the `.pvd` read back by a small parser.

use report::VtkSink;
use scenario::record::{FrameSink, SceneMesh};

use crate::fixtures::{out_dir, particles};

/// The text between `<DataArray … Name="name" …>` and `</DataArray>`.
fn array<'a>(xml: &'a str, name: &str) -> (&'a str, Vec<f64>) {
    let key = format!("Name=\"{name}\"");
    let at = xml.find(&key).unwrap_or_else(|| panic!("no array {name}"));
    let open_start = xml[..at].rfind("<DataArray").unwrap();
    let open_end = at + xml[at..].find('>').unwrap();
    let body_end = open_end + xml[open_end..].find("</DataArray>").unwrap();
    let values = xml[open_end + 1..body_end]
        .split_whitespace()
        .map(|v| v.parse::<f64>().unwrap())
        .collect();
    (&xml[open_start..=open_end], values)
}

fn attr(tag: &str, name: &str) -> String {
    let key = format!("{name}=\"");
    let i = tag.find(&key).unwrap() + key.len();
    tag[i..].split('"').next().unwrap().to_string()
}

#[test]
fn vtp_files_and_pvd_read_back() {
    let dir = out_dir("vtk");
    let p = particles();
    let mut sink = VtkSink::create(&dir, "april").unwrap();
    sink.frame(&p.frame(0.0)).unwrap();
    sink.frame(&p.frame(1800.5)).unwrap();
    assert_eq!(sink.frames(), 2);
    let pvd_path = sink.finish().unwrap();
    assert_eq!(pvd_path, dir.join("april.pvd"));

    let pvd = std::fs::read_to_string(&pvd_path).unwrap();
    assert!(pvd.contains("type=\"Collection\""));
    let sets: Vec<&str> = pvd.lines().filter(|l| l.contains("<DataSet")).collect();
    assert_eq!(sets.len(), 2);
    assert_eq!(attr(sets[0], "file"), "april_00000.vtp");
    assert_eq!(attr(sets[1], "file"), "april_00001.vtp");
    assert_eq!(attr(sets[1], "timestep").parse::<f64>().unwrap(), 1800.5);

    let vtp = std::fs::read_to_string(dir.join("april_00001.vtp")).unwrap();
    assert!(vtp.contains("type=\"PolyData\""));
    let piece = &vtp[vtp.find("<Piece").unwrap()..];
    let piece = &piece[..piece.find('>').unwrap()];
    assert_eq!(attr(piece, "NumberOfPoints"), "3");
    assert_eq!(attr(piece, "NumberOfVerts"), "3");
    for name in [
        "radius",
        "theta",
        "friction",
        "seepage_force",
        "velocity",
        "pressure_head",
        "suction_stress",
        "displacement",
    ] {
        let (tag, values) = array(&vtp, name);
        let comps: usize = attr(tag, "NumberOfComponents").parse().unwrap();
        assert_eq!(values.len(), 3 * comps, "{name}");
    }
    assert_eq!(array(&vtp, "theta").1, vec![0.0, 0.3, 0.4]);
    assert_eq!(array(&vtp, "radius").1, vec![0.25, 0.3, 0.4]);
    // Particle 1's seepage force (0.1, −2.5, 3.0) N.
    assert_eq!(&array(&vtp, "seepage_force").1[3..6], &[0.1, -2.5, 3.0]);
    assert_eq!(array(&vtp, "velocity").1[5], -1e-3);
    assert_eq!(array(&vtp, "pressure_head").1, vec![-12.5, -0.75, 0.25]);
    assert_eq!(array(&vtp, "suction_stress").1[1], -3000.5);
    assert_eq!(&array(&vtp, "displacement").1[3..6], &[0.5, 0.0, -0.25]);
    // Points: the unnamed array inside <Points>.
    let pts = &vtp[vtp.find("<Points>").unwrap()..vtp.find("</Points>").unwrap()];
    let open_end = pts.find("format=\"ascii\">").unwrap() + "format=\"ascii\">".len();
    let coords: Vec<f64> = pts[open_end..pts.find("</DataArray>").unwrap()]
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(
        coords,
        vec![1.0, 2.0, 3.0, 24.5, 45.25, 30.125, -0.1, 0.2, 1e-7]
    );
    assert_eq!(array(&vtp, "offsets").1, vec![1.0, 2.0, 3.0]);
}

#[test]
fn a_bad_frame_is_refused_with_the_array_and_particle() {
    let dir = out_dir("vtk_bad");
    let mut p = particles();
    p.theta[2] = f64::NAN;
    let mut sink = VtkSink::create(&dir, "bad").unwrap();
    let e = sink.frame(&p.frame(0.0)).unwrap_err();
    assert_eq!(e.to_string(), "VTK frame: `theta` of particle 2 is NaN");
    p.theta.pop();
    let e = sink.frame(&p.frame(0.0)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "VTK frame: `theta` has 2 values for 3 particles"
    );
    assert_eq!(sink.frames(), 0);
    assert!(VtkSink::create(&dir, "a/b").is_err());
}

#[test]
fn the_bed_goes_beside_the_series_as_polygons_with_their_groups() {
    use glam::DVec3;
    let dir = out_dir("vtk_scene");
    let v = vec![
        DVec3::ZERO,
        DVec3::new(4.0, 0.0, 0.0),
        DVec3::new(4.0, 3.0, 1.0),
        DVec3::new(0.0, 3.0, 1.0),
    ];
    let t = vec![[0u32, 1, 2], [0, 2, 3]];
    let g = vec![0u32, 1];
    let mut sink = VtkSink::create(&dir, "may").unwrap();
    let mesh = SceneMesh {
        name: "bed",
        vertices_m: &v,
        triangles: &t,
        groups: Some(&g),
    };
    sink.scene(&[mesh]).unwrap();
    let vtp = std::fs::read_to_string(dir.join("may_bed.vtp")).unwrap();
    let piece = &vtp[vtp.find("<Piece").unwrap()..];
    let piece = &piece[..piece.find('>').unwrap()];
    assert_eq!(attr(piece, "NumberOfPoints"), "4");
    assert_eq!(attr(piece, "NumberOfPolys"), "2");
    assert_eq!(array(&vtp, "group").1, vec![0.0, 1.0]);
    assert_eq!(
        array(&vtp, "connectivity").1,
        vec![0.0, 1.0, 2.0, 0.0, 2.0, 3.0]
    );
    assert_eq!(array(&vtp, "offsets").1, vec![3.0, 6.0]);
    // A triangle past the vertices, or groups that do not match, are refused.
    let bad = [[0u32, 1, 4]];
    let e = sink
        .scene(&[SceneMesh {
            triangles: &bad,
            groups: None,
            ..mesh
        }])
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("triangle 0 names a vertex past its 4"),
        "{e}"
    );
    let e = sink
        .scene(&[SceneMesh {
            groups: Some(&g[..1]),
            ..mesh
        }])
        .unwrap_err();
    assert!(e.to_string().contains("1 groups for 2 triangles"), "{e}");
}
