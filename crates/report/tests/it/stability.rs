//! The factor of safety in the report: the chart beside the rain, the infinite-slope
//! map, the summary's points and the report's table, from a hand-built stability record.

use report::{write_validation, FACTOR_OF_SAFETY_SVG, INFINITE_SLOPE_SVG, REPORT_MD, SUMMARY_JSON};
use scenario::record::{FsMapRecord, FsPoint, StabilityRecord};

use crate::fixtures::{april, may_runs, out_dir, paper};

fn point(time_s: f64, fs: Option<f64>, bracket: &str, inf: f64) -> FsPoint {
    FsPoint {
        time_s,
        factor_of_safety: fs,
        bracket: bracket.into(),
        highest_holding: fs.map(|f| f - 0.01).or(Some(4.0)),
        lowest_failing: fs.map(|f| f + 0.01),
        trials: Vec::new(),
        wall_s: 12.5,
        note: fs
            .is_none()
            .then(|| "the body holds even at F = f_max = 4: FS > 4".into()),
        infinite_slope_min: Some(inf),
        infinite_slope_min_at_m: Some([10.0, 20.0]),
    }
}

#[test]
fn a_run_with_fs_gets_its_chart_map_and_table() {
    let dir = out_dir("stability");
    let mut a = april();
    a.stability = Some(StabilityRecord {
        schedule: "start_and_end".into(),
        criteria: scenario::stability::CRITERIA.into(),
        points: vec![
            point(0.0, Some(1.482), "held", 1.21),
            point(10800.0, None, "holds_at_highest", 0.93),
        ],
        maps: vec![FsMapRecord {
            time_s: 10800.0,
            origin_m: [0.0, 0.0],
            cell_m: 2.0,
            nx: 3,
            ny: 2,
            fs: vec![Some(0.93), Some(1.2), Some(1.4), Some(1.7), Some(2.5), None],
        }],
    });
    write_validation(&dir, &a, &may_runs(), &paper(), 1.0).unwrap();
    let svg = std::fs::read_to_string(dir.join(FACTOR_OF_SAFETY_SVG)).unwrap();
    for label in [
        "FS = 1",
        "strength reduction",
        "infinite slope, smallest column",
        "rain (mm)",
    ] {
        assert!(svg.contains(label), "missing `{label}`");
    }
    let map = std::fs::read_to_string(dir.join(INFINITE_SLOPE_SVG)).unwrap();
    // Five coloured cells (one class each), the sixth has no FS; the five legend boxes.
    assert_eq!(map.matches("<rect").count() - 1, 5 + 5, "{map}");
    assert!(map.contains("FS &lt; 1") || map.contains("FS < 1"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join(SUMMARY_JSON)).unwrap()).unwrap();
    let pts = &json["runs"][0]["stability"]["points"];
    assert_eq!(pts[0]["factor_of_safety"], 1.482);
    assert_eq!(pts[1]["factor_of_safety"], serde_json::Value::Null);
    assert_eq!(pts[1]["bracket"], "holds_at_highest");
    // The May runs computed no FS: no stability in their summaries.
    assert!(json["runs"][1].get("stability").is_none());
    let md = std::fs::read_to_string(dir.join(REPORT_MD)).unwrap();
    assert!(md.contains("## Factor of safety"));
    assert!(
        md.contains("| 0.00 | 1.482 | held | 0 | 12.5 | 1.210 |"),
        "{md}"
    );
    assert!(md.contains("| 3.00 | — | holds_at_highest: the body holds even at F = f_max = 4"));
    assert!(md.contains("(factor_of_safety.svg)"));
    assert!(md.contains("(infinite_slope_fs.svg)"));
}

#[test]
fn runs_without_fs_write_no_fs_chart() {
    let dir = out_dir("no_stability");
    write_validation(&dir, &april(), &may_runs(), &paper(), 1.0).unwrap();
    assert!(!dir.join(FACTOR_OF_SAFETY_SVG).exists());
    assert!(!dir.join(INFINITE_SLOPE_SVG).exists());
    let md = std::fs::read_to_string(dir.join(REPORT_MD)).unwrap();
    assert!(!md.contains("## Factor of safety"));
}
