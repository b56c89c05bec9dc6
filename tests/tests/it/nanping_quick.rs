//! The quick Nanping validation end to end, as `cargo xtask validate-nanping --quick`
//! runs it but over the first two hours of each event: both events and the three
//! models on the reconstructed slope, one settle shared, the summary written and read
//! back. Checked: the summary's shape, the water balance closing to round-off, and
//! every number finite; an interval of the third and fourth hours runs the same code
//! as one of the first two, and the validation's numbers over the whole events are
//! the xtask's to report. Whether the slope reached equilibrium is reported, not
//! asserted: that is a result, not a property.

use report::{write_validation, PaperData, SUMMARY_JSON};
use scenario::schema::ModelVariant;
use std::path::PathBuf;

fn data_dir() -> PathBuf {
    crate::repo_root().join("data/nanping")
}

#[test]
fn the_quick_nanping_validation_runs_end_to_end_and_closes_its_water_balance() {
    let plan = [
        ("april27.ron", ModelVariant::Proposed),
        ("may12.ron", ModelVariant::Proposed),
        ("may12.ron", ModelVariant::SaturatedWaterContent),
        ("may12.ron", ModelVariant::SeepageForce),
    ];
    let mut cache = None;
    let mut runs = Vec::new();
    for (file, model) in plan {
        let mut l = scenario::load(&data_dir().join(file)).unwrap();
        l.scenario.make_quick();
        l.scenario.model = model;
        l.scenario.duration_s = 7200.0;
        // No recordings: the sinks have their own tests.
        l.scenario.outputs.mcap = false;
        l.scenario.outputs.vtk = false;
        let rec = scenario::run_cached(&l, &mut cache, &mut scenario::NoFrames, &mut |_| {
            std::ops::ControlFlow::Continue(())
        })
        .unwrap();
        assert!(!rec.stopped_early);
        assert_eq!(
            rec.times_s.len(),
            5,
            "2 h in 30 min intervals and the start"
        );
        runs.push(rec);
    }
    let paper = PaperData::load(&data_dir()).unwrap();
    let out = std::env::temp_dir().join(format!("raindem-nanping-quick-{}", std::process::id()));
    let april = runs.remove(0);
    write_validation(&out, &april, &runs, &paper, 1.0).unwrap();
    let text = std::fs::read_to_string(out.join(SUMMARY_JSON)).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    std::fs::remove_dir_all(&out).ok();

    assert!(v["particles"].as_u64().unwrap() > 1000);
    assert!(v["equilibrium_reached"].is_boolean());
    let points = v["water_content"].as_array().unwrap();
    assert_eq!(points.len(), 7);
    for (k, p) in points.iter().enumerate() {
        assert_eq!(p["point"].as_u64(), Some(k as u64 + 1));
        for key in [
            "initial_pct",
            "field_pct",
            "paper_pct",
            "simulated_pct",
            "relative_error_pct",
        ] {
            assert!(
                p[key].as_f64().is_some_and(f64::is_finite),
                "point {}: {key} = {}",
                k + 1,
                p[key]
            );
        }
    }
    let ep = &v["earth_pressure"];
    for key in ["start", "peak", "rise"] {
        assert!(ep["field"][key].as_f64().is_some_and(f64::is_finite));
    }
    let models: Vec<&str> = ep["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    for name in ModelVariant::ALL.map(ModelVariant::record_name) {
        assert!(models.contains(&name), "{name} missing from {models:?}");
    }
    for m in ep["models"].as_array().unwrap() {
        for key in ["start", "peak", "rise", "rise_relative_error_pct"] {
            assert!(
                m[key].as_f64().is_some_and(f64::is_finite),
                "{}: {key} = {}",
                m["name"],
                m[key]
            );
        }
    }
    let mb = &v["mass_balance"];
    for key in [
        "rain_in_m3",
        "storage_change_m3",
        "runoff_m3",
        "boundary_out_m3",
        "closure_relative",
    ] {
        assert!(mb[key].as_f64().is_some_and(f64::is_finite), "{key}");
    }
    assert!(mb["rain_in_m3"].as_f64().unwrap() > 0.0);
    assert!(
        mb["closure_relative"].as_f64().unwrap() <= 1e-9,
        "{}",
        mb["closure_relative"]
    );
    for r in std::iter::once(&april).chain(&runs) {
        if r.model != ModelVariant::SaturatedWaterContent {
            assert!(r.mass_balance.closure_relative <= 1e-9, "{}", r.model);
        }
        assert_all_finite(&serde_json::to_value(r).unwrap(), r.model.record_name());
    }
}

fn assert_all_finite(v: &serde_json::Value, path: &str) {
    match v {
        serde_json::Value::Number(n) => {
            assert!(n.as_f64().is_some_and(f64::is_finite), "{path} = {n}")
        }
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(k, x)| assert_all_finite(x, &format!("{path}[{k}]"))),
        serde_json::Value::Object(o) => o
            .iter()
            .for_each(|(k, x)| assert_all_finite(x, &format!("{path}.{k}"))),
        _ => {}
    }
}
