//! `raindem run`: the example runs and leaves its tables; a run out of equilibrium exits
//! 1 and says so plainly, after writing what it did; Ctrl-C stops cleanly.

use crate::*;
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

#[test]
fn run_writes_the_record_the_tables_the_charts_and_the_recordings() {
    let dir = example("run-ok");
    edit(
        &dir.join("scenario.ron"),
        "outputs: (mcap: false, vtk: false)",
        "outputs: (mcap: true, vtk: true)",
    );
    // The new user's path: `init` (in `example`), `check`, then `run`.
    assert_code(&raindem([Path::new("check"), &dir.join("scenario.ron")]), 0);
    let out_dir = dir.join("results");
    // Results of an earlier run under the same names are replaced, others kept.
    std::fs::create_dir_all(out_dir.join("vtk")).unwrap();
    std::fs::write(out_dir.join("vtk/scenario_00099.vtp"), "old").unwrap();
    std::fs::write(out_dir.join("notes.txt"), "mine").unwrap();
    let (out, _) = assert_code(
        &raindem([
            Path::new("run"),
            &dir.join("scenario.ron"),
            Path::new("--out"),
            &out_dir,
        ]),
        0,
    );
    assert!(out.contains("equilibrium: reached"), "{out}");
    let rec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(rec["equilibrium_reached"], true);
    assert_eq!(rec["stopped_early"], false);
    assert_eq!(rec["times_s"].as_array().unwrap().len(), 7);
    let csv = std::fs::read_to_string(out_dir.join("sensors.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "time_s,rain_depth_m,theta_a,theta_b");
    assert_eq!(lines.len(), 8, "{csv}");
    assert!(lines[7].starts_with("3600,0.009"), "{csv}");
    // The south wall's gauge: one row per record time, a pressure > 0 against the
    // wall (the soil pushes on it).
    let wall = std::fs::read_to_string(out_dir.join("wall.csv")).unwrap();
    let rows: Vec<&str> = wall.lines().collect();
    assert_eq!(rows[0], "time_s,pressure_pa,force_x_n,force_y_n,force_z_n");
    assert_eq!(rows.len(), 8, "{wall}");
    for row in &rows[1..] {
        let p: f64 = row.split(',').nth(1).unwrap().parse().unwrap();
        assert!(p > 0.0, "{wall}");
    }
    assert!(out.contains("wall south wall: earth pressure"), "{out}");
    assert!(out_dir.join("wall_pressure.svg").is_file());
    let svg = std::fs::read_to_string(out_dir.join("water_content.svg")).unwrap();
    assert!(svg.contains("sensor a") && svg.contains("sensor b"));
    // One VTK frame per record time, listed in the series.
    let pvd = std::fs::read_to_string(out_dir.join("vtk/scenario.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet ").count(), 7, "{pvd}");
    assert!(out_dir.join("vtk/scenario_00006.vtp").is_file());
    assert!(!out_dir.join("vtk/scenario_00099.vtp").exists());
    assert!(out_dir.join("notes.txt").is_file());
    // A complete MCAP file starts and ends with the magic bytes.
    let mcap = std::fs::read(out_dir.join("recording.mcap")).unwrap();
    assert!(mcap.starts_with(b"\x89MCAP0\r\n") && mcap.ends_with(b"\x89MCAP0\r\n"));
    for f in [
        "summary.json",
        "sensors.csv",
        "water_content.svg",
        "recording.mcap",
    ] {
        assert!(
            out.contains(&format!("wrote {}", out_dir.join(f).display())),
            "{out}"
        );
    }
}

#[test]
fn a_run_removes_only_the_files_a_run_wrote() {
    let dir = example("run-own-files");
    let scenario = dir.join("scenario.ron");
    let out_dir = dir.join("results");
    let run = || {
        assert_code(
            &raindem([Path::new("run"), &scenario, Path::new("--out"), &out_dir]),
            0,
        )
    };
    let gauge = "wall_gauge: Some((name: \"south wall\", group: 1)),";
    let no_gauge = "wall_gauge: None,";
    // The user's own wall.csv beside a scenario without a gauge: kept.
    std::fs::create_dir_all(&out_dir).unwrap();
    std::fs::write(out_dir.join("wall.csv"), "mine").unwrap();
    edit(&scenario, gauge, no_gauge);
    run();
    assert_eq!(
        std::fs::read_to_string(out_dir.join("wall.csv")).unwrap(),
        "mine"
    );
    // A run with the gauge writes its own; a later run without the gauge removes that
    // one, which no longer belongs to the results beside it.
    edit(&scenario, no_gauge, gauge);
    run();
    let wall = std::fs::read_to_string(out_dir.join("wall.csv")).unwrap();
    assert!(wall.starts_with("time_s,pressure_pa"), "{wall}");
    edit(&scenario, gauge, no_gauge);
    run();
    assert!(!out_dir.join("wall.csv").exists());
    assert!(out_dir.join("summary.json").is_file());
}

#[test]
fn a_run_that_does_not_settle_exits_1_and_says_so_plainly() {
    let dir = example("run-no-equilibrium");
    let file = dir.join("scenario.ron");
    edit(&file, "max_settle_steps: 50000", "max_settle_steps: 200");
    edit(&file, "duration_s: 3600.0", "duration_s: 600.0");
    let (_, err) = assert_code(&raindem([Path::new("run"), &file]), 1);
    assert!(
        err.contains(
            "error: the slope did not reach equilibrium: settling stopped after 200 steps"
        ),
        "{err}"
    );
    assert!(err.contains("numerics.max_settle_steps"), "{err}");
    // What was done is kept.
    let rec: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("scenario-out/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(rec["equilibrium_reached"], false);
}

#[test]
fn ctrl_c_stops_the_run_and_keeps_what_was_done() {
    let dir = example("run-ctrl-c");
    let file = dir.join("scenario.ron");
    // Many short intervals, so the run is still going when the signal comes.
    edit(&file, "duration_s: 3600.0", "duration_s: 360000.0");
    edit(
        &file,
        "coupling_interval_s: 600.0",
        "coupling_interval_s: 60.0",
    );
    let seen = interrupt_run(&file, "t = 120 /", std::time::Duration::ZERO);
    assert!(seen.contains("stopped by Ctrl-C at t = "), "{seen}");
    let rec: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("scenario-out/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(rec["stopped_early"], true);
    let n = rec["times_s"].as_array().unwrap().len();
    assert!((3..100).contains(&n), "{n} record times");
    let csv = std::fs::read_to_string(dir.join("scenario-out/sensors.csv")).unwrap();
    assert_eq!(csv.lines().count(), n + 1);
}

/// A soil on which the water solve crawls (n = 1.0001: most of a minute an hour) and one
/// interval as long as the run: Ctrl-C after the body has settled stops inside that
/// interval, so the record holds the settled state alone. Read only between intervals,
/// the signal would wait for the interval and the record would reach t = 3600 s.
#[test]
fn ctrl_c_inside_a_slow_interval_stops_it_without_waiting_for_its_end() {
    let dir = example("run-ctrl-c-interval");
    let file = dir.join("scenario.ron");
    edit(
        &file,
        "    soil: Table1(A),",
        "    soil: Custom((theta_r: 0.05, theta_s: 0.45, alpha_per_m: 1.76, n: 1.0001, \
         ks_m_per_s: 1e-5)),",
    );
    edit(
        &file,
        "coupling_interval_s: 600.0",
        "coupling_interval_s: 3600.0",
    );
    // The report at t = 0 marks the end of the settle; the interval takes most of a
    // minute here.
    let seen = interrupt_run(&file, "t = 0 / 3600 s", std::time::Duration::from_secs(1));
    assert!(
        seen.contains("stopped by Ctrl-C at t = 0 s of 3600 s"),
        "{seen}"
    );
    let rec: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("scenario-out/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(rec["settle"]["reached"], true, "{seen}");
    assert_eq!(rec["stopped_early"], true);
    assert_eq!(rec["times_s"], serde_json::json!([0.0]));
}

#[test]
fn an_output_folder_that_cannot_be_written_exits_2_before_any_work() {
    let dir = example("run-unwritable");
    // A folder that exists but takes no new entry, even for root.
    let (out, err) = assert_code(
        &raindem([
            Path::new("run"),
            &dir.join("scenario.ron"),
            Path::new("--out"),
            Path::new("/proc/self"),
        ]),
        2,
    );
    assert!(
        err.contains("/proc/self: cannot write into the output folder: "),
        "{err}"
    );
    assert!(err.contains("choose another with --out"), "{err}");
    assert!(!err.contains("settling"), "{err}");
    assert!(out.is_empty(), "{out}");
}

/// A run's files appear together: the staging folder is gone after the run, nothing
/// of the run is left in it, and the manifest lists the VTK frames with the tables.
#[test]
fn a_run_moves_its_files_into_place_together() {
    let dir = example("run-staging");
    let file = dir.join("scenario.ron");
    edit(
        &file,
        "outputs: (mcap: false, vtk: false)",
        "outputs: (mcap: true, vtk: true)",
    );
    let out = dir.join("scenario-out");
    // What a run killed outright leaves: a staging folder with half its files.
    std::fs::create_dir_all(out.join(".raindem-staging")).unwrap();
    std::fs::write(out.join(".raindem-staging/summary.json"), "{").unwrap();
    assert_code(&raindem([Path::new("run"), &file]), 0);
    assert!(!out.join(".raindem-staging").exists());
    let manifest = std::fs::read_to_string(out.join(".raindem-outputs")).unwrap();
    for f in [
        "summary.json",
        "sensors.csv",
        "recording.mcap",
        "vtk/scenario.pvd",
        "vtk/scenario_00000.vtp",
        "vtk/scenario_bed.vtp",
    ] {
        assert!(manifest.lines().any(|l| l == f), "`{f}` not in\n{manifest}");
        assert!(out.join(f).is_file(), "{f}");
    }
    let rec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(rec["times_s"].as_array().unwrap().len(), 7);
    // A run refused before its first frame (too many particles) leaves them whole.
    let before = std::fs::read_to_string(out.join("summary.json")).unwrap();
    edit(
        &file,
        "radius_min_m: 0.25, radius_max_m: 0.35",
        "radius_min_m: 0.003, radius_max_m: 0.004",
    );
    assert_code(&raindem([Path::new("run"), &file]), 2);
    assert_eq!(
        std::fs::read_to_string(out.join("summary.json")).unwrap(),
        before
    );
    assert_eq!(
        std::fs::read_to_string(out.join(".raindem-outputs")).unwrap(),
        manifest
    );
    assert!(out.join("vtk/scenario_00000.vtp").is_file());
    assert!(!out.join(".raindem-staging").exists());
}

/// Runs `raindem run FILE`, sends it SIGINT `wait` after the first stderr line holding
/// `marker`, and returns all it wrote to stderr once it has exited 130.
fn interrupt_run(file: &Path, marker: &str, wait: std::time::Duration) -> String {
    let mut child = Command::new(raindem_exe())
        .arg("run")
        .arg(file)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut seen = String::new();
    loop {
        let mut line = String::new();
        assert!(
            err.read_line(&mut line).unwrap() > 0,
            "ended early:\n{seen}"
        );
        seen.push_str(&line);
        if line.contains(marker) {
            break;
        }
    }
    std::thread::sleep(wait);
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut err, &mut rest).unwrap();
    let status = child.wait().unwrap();
    seen.push_str(&rest);
    assert_eq!(status.code(), Some(130), "{seen}");
    seen
}

#[test]
fn a_second_run_on_the_slope_starts_from_the_settled_state_and_gives_the_same_numbers() {
    let dir = example("run-cached");
    let scenario = dir.join("scenario.ron");
    let run = |out: &str, more: &[&str]| {
        let out_dir = dir.join(out);
        let mut args: Vec<&Path> = vec![Path::new("run"), &scenario, Path::new("--out"), &out_dir];
        args.extend(more.iter().map(Path::new));
        let (_, err) = assert_code(&raindem(args), 0);
        let rec: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
                .unwrap();
        (err, rec)
    };
    let check = || assert_code(&raindem([Path::new("check"), &scenario]), 0).0;
    assert!(!check().contains("settled state"));
    let (first, a) = run("first", &[]);
    assert!(first.contains("kept the settled state in"), "{first}");
    assert!(!first.contains("read from"), "{first}");
    // `check` says the next run starts from it.
    let said = check();
    assert!(
        said.contains("an earlier run kept this slope's settled state"),
        "{said}"
    );
    let (second, b) = run("second", &[]);
    assert!(
        second.contains("the settled state is read from"),
        "{second}"
    );
    let (fresh, c) = run("fresh", &["--fresh"]);
    assert!(fresh.contains("--fresh: settling afresh"), "{fresh}");
    for key in [
        "settle",
        "sensors",
        "wall",
        "mean_theta",
        "relaxations",
        "mass_balance",
    ] {
        assert_eq!(a[key], b[key], "{key}");
        assert_eq!(a[key], c[key], "{key}");
    }
    let reused = b["assumptions"].as_array().unwrap();
    assert!(reused
        .iter()
        .any(|n| n.as_str().unwrap().contains("settled state was reused")));
    // Another slope (another seed) settles afresh beside it.
    edit(&scenario, "seed: 3)", "seed: 4)");
    let (other, _) = run("other", &[]);
    assert!(!other.contains("read from"), "{other}");
}

/// A copy of the committed slab that slides when it wets (`fixtures/slide`).
fn slide(name: &str) -> PathBuf {
    fixture_copy(name, "slide")
}

/// A scratch copy of one of the slab fixtures.
fn fixture_copy(name: &str, fixture: &str) -> PathBuf {
    let dir = scratch(name);
    let src = repo_root().join("tests/tests/it/fixtures").join(fixture);
    for f in ["slide.ron", "bed.asc", "ground.asc"] {
        std::fs::copy(src.join(f), dir.join(f)).unwrap();
    }
    dir
}

#[test]
fn a_slope_that_fails_under_the_rain_exits_3_and_says_when_how_much_and_from_where() {
    let dir = slide("run-slide");
    let file = dir.join("slide.ron");
    let (_, err) = assert_code(&raindem([Path::new("run"), &file]), 3);
    let rec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("slide-out/summary.json")).unwrap())
            .unwrap();
    let m = &rec["movement"];
    let points = m["points"].as_array().unwrap();
    assert_eq!(points.len(), 5, "one point per record time: {m}");
    assert_eq!(points[0]["moved_particles"], 0);
    let f = &m["failure"];
    let (start, end) = (
        f["interval_start_s"].as_f64().unwrap(),
        f["time_s"].as_f64().unwrap(),
    );
    assert_eq!(end - start, 900.0, "{f}");
    // The failure is the first state past the share of the body's volume, and no
    // state before it passed.
    let share = |p: &serde_json::Value, what: &str| {
        p[what].as_f64().unwrap() / f["body_volume_m3"].as_f64().unwrap()
    };
    for p in points {
        let t = p["time_s"].as_f64().unwrap();
        let past = share(p, "moved_volume_m3") > 0.05 || share(p, "moving_volume_m3") > 0.05;
        assert_eq!(past, t == end, "t = {t}: {m}");
        if t >= end {
            break;
        }
    }
    assert!(f["came_to_rest"] == false, "{f}");
    // What the user reads: the interval in hours, the moved volume, where it came from.
    let hours = format!(
        "between t = {:.2} h and t = {:.2} h",
        start / 3600.0,
        end / 3600.0
    );
    let last = err.lines().last().unwrap_or_default();
    assert!(last.starts_with("result: the slope failed "), "{err}");
    assert!(err.contains(&hours), "{err}");
    assert!(err.contains(&format!(
        "{:.1} m³ of its",
        f["slide_volume_m3"].as_f64().unwrap()
    )));
    assert!(err.contains("came from around ("), "{err}");
    // The same slab without the friction that water takes away stays where it is.
    edit(
        &file,
        "friction_law: Table(points: [(w_pct: 10.0, mu: 0.9), (w_pct: 15.0, mu: 0.9), (w_pct: 25.0, mu: 0.1)]),",
        "friction_law: Constant(mu: 0.9),",
    );
    let (out, _) = assert_code(&raindem([Path::new("run"), &file]), 0);
    assert!(out.contains("equilibrium: reached"), "{out}");
    let rec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("slide-out/summary.json")).unwrap())
            .unwrap();
    assert!(rec["movement"]["failure"].is_null(), "{}", rec["movement"]);
}

#[test]
fn what_slides_off_the_bed_is_held_where_it_left_the_scene_not_left_to_fall_for_ever() {
    // The slab slides down its plane and over the mesh's lower edge at x = -2 m. A grain
    // past the edge has nothing under it: unheld it would fall through the rest of the
    // run (the slab's grains fell 1 km in a 72 h storm) and its displacement would say
    // nothing of the slide.
    let dir = fixture_copy("run-slide-off", "slide-off");
    let file = dir.join("slide.ron");
    edit(&file, "vtk: false", "vtk: true");
    let (out, _) = assert_code(&raindem([Path::new("run"), &file]), 3);
    let rec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("slide-out/summary.json")).unwrap())
            .unwrap();
    let lost = rec["lost_particles"].as_array().unwrap();
    assert!(!lost.is_empty(), "{}", rec["movement"]);
    // The scene's box: the bed's plan extent (x -2 to 4 m, y 0 to 2.5 m) widened by the
    // largest radius, and no lower than two largest radii below its lowest point.
    let (r, z_low) = (0.16, -1.1547);
    let mut seen = std::collections::HashSet::new();
    for p in lost {
        let x: Vec<f64> = p["position_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let outside = x[0] < -2.0 - r
            || x[0] > 4.0 + r
            || x[1] < -r
            || x[1] > 2.5 + r
            || x[2] < z_low - 2.0 * r;
        assert!(outside, "held inside the scene: {p}");
        assert!(seen.insert(p["index"].as_u64().unwrap()), "lost twice: {p}");
    }
    // Held, a grain goes no further than it went in the interval it left: the largest
    // displacement stops growing once the last grain has left.
    let points = rec["movement"]["points"].as_array().unwrap();
    let last_lost = lost.last().unwrap()["time_s"].as_f64().unwrap();
    let max_at = |t: f64| {
        points
            .iter()
            .find(|p| p["time_s"].as_f64() == Some(t))
            .map(|p| p["max_displacement_m"].as_f64().unwrap())
            .unwrap()
    };
    let end = points.last().unwrap()["time_s"].as_f64().unwrap();
    if last_lost < end {
        assert_eq!(max_at(last_lost), max_at(end), "{}", rec["movement"]);
    }
    assert!(max_at(end) < 15.0, "{}", rec["movement"]);
    // The rain follows the body as it moves, and stops falling on what left the scene:
    // a held grain out of touch with every other keeps the water it had when it left
    // (each VTK frame is a recorded state, 900 s apart).
    let assumptions = rec["assumptions"].to_string();
    assert!(
        assumptions.contains(
            "the rain's surface (and the free surface the suction loads) was picked again"
        ),
        "{assumptions}"
    );
    let theta_at = |frame: usize| -> Vec<f64> {
        let vtp = std::fs::read_to_string(dir.join(format!("slide-out/vtk/slide_{frame:05}.vtp")))
            .unwrap();
        let (_, after) = vtp.split_once("Name=\"theta\"").unwrap();
        let (_, values) = after.split_once('>').unwrap();
        let (values, _) = values.split_once('<').unwrap();
        values
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect()
    };
    let frames: Vec<Vec<f64>> = (0..points.len()).map(theta_at).collect();
    let at = |p: &serde_json::Value| -> Vec<f64> {
        p["position_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let mut checked = 0;
    for p in lost {
        let x = at(p);
        let alone = lost.iter().filter(|q| *q != p).all(|q| {
            let y = at(q);
            (0..3).map(|k| (x[k] - y[k]).powi(2)).sum::<f64>().sqrt() > 2.0 * r
        });
        if !alone {
            continue;
        }
        let (i, k) = (
            p["index"].as_u64().unwrap() as usize,
            (p["time_s"].as_f64().unwrap() / 900.0).round() as usize,
        );
        for later in &frames[k..] {
            assert_eq!(later[i], frames[k][i], "grain {i}, held from frame {k}");
        }
        checked += 1;
    }
    assert!(checked > 0, "no held grain out of touch: {lost:?}");
    assert!(
        out.contains(&format!(
            "left the scene (over a wall or off the bed's edge): {} particle",
            lost.len()
        )),
        "{out}"
    );
}
