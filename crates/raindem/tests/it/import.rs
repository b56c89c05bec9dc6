//! `raindem import`: a grid is measured and written as binary STL that reads back the
//! same; unreadable meshes and bad options exit 2 naming the file.

use crate::*;

#[test]
fn import_measures_a_grid_and_writes_binary_stl_that_reads_back() {
    let dir = example("import-ok");
    let (out, _) = assert_code(&raindem([Path::new("import"), &dir.join("ground.asc")]), 0);
    for needle in [
        "ESRI ASCII grid, 81 vertices, 128 facets",
        "size: 8.000 × 8.000 × 0.400 m",
        "relief: 0.400 m (z 1.200 .. 1.600 m)",
        "area: 64.00 m² in plan",
        "gradient: ",
        "repairs: none",
    ] {
        assert!(out.contains(needle), "`{needle}` not in\n{out}");
    }
    let stl = dir.join("ground.stl");
    assert!(out.contains(&format!("wrote {}", stl.display())), "{out}");
    // 84-byte header and count, 50 bytes a facet.
    assert_eq!(std::fs::metadata(&stl).unwrap().len(), 84 + 50 * 128);
    let (again, _) = assert_code(&raindem([Path::new("import"), &stl]), 0);
    assert!(again.contains("STL, 81 vertices, 128 facets"), "{again}");
    assert!(again.contains("relief: 0.400 m"), "{again}");
    // Importing the STL itself does not overwrite it.
    assert!(dir.join("ground-imported.stl").is_file());
}

#[test]
fn unit_scale_and_y_up_are_applied() {
    let dir = example("import-options");
    let out_file = dir.join("mm.stl");
    let (out, _) = assert_code(
        &raindem([
            Path::new("import"),
            &dir.join("ground.asc"),
            Path::new("--unit-scale"),
            Path::new("0.001"),
            Path::new("--y-up"),
            Path::new("--out"),
            &out_file,
        ]),
        0,
    );
    // 8 m × 8 m × 0.4 m in file units → mm; the grid's y becomes z, its z becomes -y.
    assert!(out.contains("size: 0.008 × 0.000 × 0.008 m"), "{out}");
    assert!(out_file.is_file());
}

#[test]
fn an_unreadable_mesh_exits_2_naming_the_file() {
    let dir = scratch("import-bad");
    let bad = dir.join("broken.stl");
    std::fs::write(
        &bad,
        b"solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 nope\n",
    )
    .unwrap();
    let (_, err) = assert_code(&raindem([Path::new("import"), &bad]), 2);
    assert!(err.contains("broken.stl"), "{err}");
    assert!(!dir.join("broken-imported.stl").exists());

    let unknown = dir.join("terrain.xyz");
    std::fs::write(&unknown, "1 2 3\n").unwrap();
    let (_, err) = assert_code(&raindem([Path::new("import"), &unknown]), 2);
    assert!(err.contains("unknown terrain format"), "{err}");

    let (_, err) = assert_code(&raindem([Path::new("import"), &dir.join("missing.ply")]), 2);
    assert!(err.contains("missing.ply"), "{err}");

    let (_, err) = assert_code(
        &raindem([
            Path::new("import"),
            &bad,
            Path::new("--unit-scale"),
            Path::new("0"),
        ]),
        2,
    );
    assert!(err.contains("--unit-scale"), "{err}");
}

#[test]
fn an_out_that_is_a_folder_or_in_a_missing_folder_exits_2_before_reading() {
    let dir = example("import-out");
    let grid = dir.join("ground.asc");
    let (_, err) = assert_code(
        &raindem([Path::new("import"), &grid, Path::new("--out"), &dir]),
        2,
    );
    assert!(err.contains("is a folder; give the file to write"), "{err}");
    let missing = dir.join("no-such-folder/bed.stl");
    let (_, err) = assert_code(
        &raindem([Path::new("import"), &grid, Path::new("--out"), &missing]),
        2,
    );
    assert!(
        err.contains("no-such-folder does not exist; create it or write elsewhere"),
        "{err}"
    );
    assert!(!missing.exists());
}

#[test]
fn facet_groups_survive_the_round_trip_through_binary_stl() {
    let dir = example("import-groups");
    let (out, _) = assert_code(&raindem([Path::new("import"), &dir.join("bed.obj")]), 0);
    assert!(
        out.contains("facet groups: 0: 112 facets, 1: 16 facets"),
        "{out}"
    );
    assert!(out.contains("stl_groups: true"), "{out}");
    let stl = dir.join("bed.stl");
    let (again, _) = assert_code(
        &raindem([Path::new("import"), &stl, Path::new("--stl-groups")]),
        0,
    );
    assert!(
        again.contains("facet groups: 0: 112 facets, 1: 16 facets"),
        "{again}"
    );
    // Without --stl-groups the attribute words are ignored.
    let plain_out = dir.join("plain.stl");
    let (plain, _) = assert_code(
        &raindem([Path::new("import"), &stl, Path::new("--out"), &plain_out]),
        0,
    );
    assert!(!plain.contains("facet groups"), "{plain}");
}

#[test]
fn stl_groups_on_a_mesh_that_is_not_stl_exits_2_before_reading() {
    let dir = example("import-stl-groups-on-obj");
    let ply = dir.join("square.ply");
    std::fs::write(
        &ply,
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
         property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
         0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
    )
    .unwrap();
    for mesh in [dir.join("bed.obj"), ply, dir.join("ground.asc")] {
        let (_, err) = assert_code(
            &raindem([Path::new("import"), &mesh, Path::new("--stl-groups")]),
            2,
        );
        assert!(
            err.contains(&format!(
                "error: --stl-groups: {} is not an STL file; the flag reads the facet groups a \
                 binary STL keeps in its attribute words, and other formats carry their own \
                 (OBJ groups) or none: drop the flag",
                mesh.display()
            )),
            "{err}"
        );
    }
    let written = ["bed.stl", "square.stl", "ground.stl"];
    assert!(
        written.iter().all(|f| !dir.join(f).exists()),
        "nothing written"
    );
}

#[test]
fn a_mesh_with_many_facet_groups_lists_the_first_eight_and_their_number() {
    // An ASCII PLY strip of 20 unit squares, one triangle each in its own group.
    let dir = scratch("import-many-groups");
    let n = 20;
    let mut ply = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\nelement face {n}\nproperty list uchar int vertex_indices\n\
         property int group\nend_header\n",
        2 * (n + 1)
    );
    for i in 0..=n {
        ply.push_str(&format!("{i} 0 0\n{i} 1 0\n"));
    }
    for i in 0..n {
        ply.push_str(&format!("3 {} {} {} {i}\n", 2 * i, 2 * i + 2, 2 * i + 3));
    }
    let mesh = dir.join("strip.ply");
    std::fs::write(&mesh, ply).unwrap();
    let (out, _) = assert_code(&raindem([Path::new("import"), &mesh]), 0);
    assert!(
        out.contains(
            "facet groups: 0: 1 facets, 1: 1 facets, 2: 1 facets, 3: 1 facets, 4: 1 facets, \
             5: 1 facets, 6: 1 facets, 7: 1 facets, … (20 groups in all)\n"
        ),
        "{out}"
    );
}

#[test]
fn a_terrain_that_is_a_directory_or_a_link_loop_exits_2_saying_so() {
    let dir = scratch("import-not-a-file");
    let folder = dir.join("survey.ply");
    std::fs::create_dir(&folder).unwrap();
    let (_, err) = assert_code(&raindem([Path::new("import"), &folder]), 2);
    assert!(
        err.contains(&format!(
            "{}: is a directory, not a terrain file; name the .stl, .obj, .ply or .asc file in it",
            folder.display()
        )),
        "{err}"
    );
    #[cfg(unix)]
    {
        let (a, b) = (dir.join("a.stl"), dir.join("b.stl"));
        std::os::unix::fs::symlink(&b, &a).unwrap();
        std::os::unix::fs::symlink(&a, &b).unwrap();
        let (_, err) = assert_code(&raindem([Path::new("import"), &a]), 2);
        assert!(
            err.contains(&format!(
                "{}: is a symbolic link that cannot be resolved (",
                a.display()
            )) && err.contains("the links lead back to themselves"),
            "{err}"
        );
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        3,
        "nothing written"
    );
}

#[test]
fn a_unit_scale_that_throws_the_terrain_out_of_range_exits_2_naming_the_option() {
    let dir = example("import-unit-scale-1e40");
    let (_, err) = assert_code(
        &raindem([
            Path::new("import"),
            &dir.join("ground.asc"),
            Path::new("--unit-scale"),
            Path::new("1e40"),
        ]),
        2,
    );
    assert!(
        err.contains(&format!(
            "error: --unit-scale 1e40: {}: vertex 0, file z: 1.2 file units × 1e40 m per unit = \
             1.2e40 m, beyond the ±1e9 m any terrain lies within; check the unit scale and the \
             file's numbers",
            dir.join("ground.asc").display()
        )),
        "{err}"
    );
    assert!(!dir.join("ground.stl").exists(), "nothing written");
}

/// A 5 × 5 ESRI grid of 3 cm cells at UTM (500 000 m E, 3 000 000 m N): its minimum
/// corner is the south-west cell centre, (500 000.015, 3 000 000.015, 100) m, and it
/// rises to 100.12 m in the north-east.
fn utm_grid(dir: &Path) -> PathBuf {
    let mut s =
        String::from("ncols 5\nnrows 5\nxllcorner 500000\nyllcorner 3000000\ncellsize 0.03\n");
    for r in (0..5).rev() {
        let row: Vec<String> = (0..5)
            .map(|c| format!("{}", 100.0 + 0.01 * c as f64 + 0.02 * r as f64))
            .collect();
        s.push_str(&row.join(" "));
        s.push('\n');
    }
    let path = dir.join("utm.asc");
    std::fs::write(&path, s).unwrap();
    path
}

#[test]
fn utm_coordinates_are_written_offset_and_read_back_clean() {
    let dir = scratch("import-utm");
    let grid = utm_grid(&dir);
    let (out, _) = assert_code(&raindem([Path::new("import"), &grid]), 0);
    let offset_file = dir.join("utm.offset.txt");
    assert!(
        out.contains(&format!(
            "offset: subtracted 500000,3000000,0 m from every coordinate (f32 keeps them to 1 mm \
             that way); wrote {}. Import the scenario's other surface with --offset \
             500000,3000000,0 so the two meet",
            offset_file.display()
        )),
        "{out}"
    );
    // The minimum corner rounded down to whole kilometres.
    assert_eq!(
        std::fs::read_to_string(&offset_file).unwrap(),
        "# raindem import: utm.stl holds every coordinate minus this offset, in metres\n\
         # (x east, y north, z up): original = stored + offset.\n\
         x_m 500000\ny_m 3000000\nz_m 0\n"
    );
    let (again, _) = assert_code(&raindem([Path::new("import"), &dir.join("utm.stl")]), 0);
    for needle in [
        "STL, 25 vertices, 32 facets",
        "from (0.015, 0.015, 100.000) to (0.135, 0.135, 100.120) m",
        "repairs: none (the file was clean)",
    ] {
        assert!(again.contains(needle), "`{needle}` not in\n{again}");
    }
}

#[test]
fn an_offset_f32_cannot_hold_exits_2_naming_the_option_and_writes_nothing() {
    let dir = scratch("import-utm-no-offset");
    let grid = utm_grid(&dir);
    let (_, err) = assert_code(
        &raindem([
            Path::new("import"),
            &grid,
            Path::new("--offset"),
            Path::new("0,0,0"),
        ]),
        2,
    );
    assert!(
        err.contains(
            "error: --offset 0,0,0: binary STL stores coordinates as f32, about 7 significant \
             digits: with the offset [0.0, 0.0, 0.0] m subtracted, vertex 0 at"
        ) && err.contains(
            "more than the 0.001 m allowed; subtract an offset near the mesh's minimum corner, \
             or drop --offset and one that fits is chosen"
        ),
        "{err}"
    );
    assert!(!dir.join("utm.stl").exists() && !dir.join("utm.offset.txt").exists());
    let (_, err) = assert_code(
        &raindem([
            Path::new("import"),
            &grid,
            Path::new("--offset"),
            Path::new("1,2"),
        ]),
        2,
    );
    assert!(
        err.contains(
            "invalid value '1,2' for '--offset <X,Y,Z>': give three finite numbers of metres"
        ),
        "{err}"
    );
}

/// `raindem import MESH --out OUT`, with `--force` when `force`.
fn import_to(mesh: &Path, out: &Path, force: bool) -> std::process::Output {
    let mut args = vec![Path::new("import"), mesh, Path::new("--out"), out];
    if force {
        args.push(Path::new("--force"));
    }
    raindem(args)
}

#[test]
fn an_existing_output_is_kept_unless_force_and_the_input_is_never_overwritten() {
    let dir = example("import-overwrite");
    let grid = dir.join("ground.asc");
    let stl = dir.join("ground.stl");
    std::fs::write(&stl, "the user's own file").unwrap();
    let (_, err) = assert_code(&raindem([Path::new("import"), &grid]), 2);
    assert!(
        err.contains(&format!(
            "error: {} already exist(s); choose another --out, or pass --force to overwrite",
            stl.display()
        )),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&stl).unwrap(),
        "the user's own file"
    );
    let named = dir.join("bed-copy.stl");
    std::fs::write(&named, "another").unwrap();
    let (_, err) = assert_code(&import_to(&grid, &named, false), 2);
    assert!(err.contains("bed-copy.stl already exist(s)"), "{err}");
    assert_eq!(std::fs::read_to_string(&named).unwrap(), "another");

    assert_code(
        &raindem([Path::new("import"), &grid, Path::new("--force")]),
        0,
    );
    assert_eq!(std::fs::metadata(&stl).unwrap().len(), 84 + 50 * 128);

    // Not even --force writes over the terrain being read.
    let (_, err) = assert_code(&import_to(&stl, &stl, true), 2);
    assert!(
        err.contains(&format!(
            "--out {}: is the terrain being imported; write the STL to another file",
            stl.display()
        )),
        "{err}"
    );
    assert_eq!(std::fs::metadata(&stl).unwrap().len(), 84 + 50 * 128);
}

#[test]
fn an_offset_file_left_by_an_earlier_import_is_kept_unless_force_then_removed() {
    let dir = example("import-stale-offset");
    let out = dir.join("utm.stl");
    assert_code(&raindem([Path::new("import"), &utm_grid(&dir)]), 0);
    let offset = dir.join("utm.offset.txt");
    assert!(offset.is_file());
    // The init example's ground needs no offset: written over utm.stl, the offset
    // beside it would be wrong.
    let grid = dir.join("ground.asc");
    let (_, err) = assert_code(&import_to(&grid, &out, false), 2);
    assert!(
        err.contains(&format!(
            "{}, {} already exist(s); choose another --out, or pass --force to overwrite",
            out.display(),
            offset.display()
        )),
        "{err}"
    );
    let (stdout, _) = assert_code(&import_to(&grid, &out, true), 0);
    assert!(
        stdout.contains(&format!(
            "removed {} (an earlier import's offset; this STL has none)",
            offset.display()
        )),
        "{stdout}"
    );
    assert!(!offset.exists());
}
