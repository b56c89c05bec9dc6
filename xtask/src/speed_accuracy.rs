//! `speed-accuracy [--scenario FILE.ron] [--quick] [--out DIR]`: the same event at
//! several particle sizes, coupling intervals, equilibrium ratios and hydro schemes;
//! each run's wall time against its error, as a CSV and one chart with the Pareto
//! front marked.
//!
//! Variants are taken one at a time around the scenario as written (the base), plus
//! the finest run (smallest particles, shortest interval, tightest ratio, implicit
//! hydro). Errors:
//! - against the finest run: the root mean square, over the sensors, of the difference
//!   of their final water content, in percentage points of θ (×100);
//! - against the field: the mean |(simulated − field)/field| × 100 % over the sensors
//!   named 1–7, when `data/nanping/table2.csv` applies (Nanping scenarios only).
//!
//! Default scenario: the tiny basin of scenario's tests, which runs in seconds, so the
//! tool itself is exercised; `--scenario data/nanping/april27.ron --quick` runs the
//! study on the slope (minutes per run).

use crate::validate::run_one;
use crate::Opts;
use scenario::schema::HydroScheme;
use scenario::{LoadedScenario, RunRecord};
use std::io::Write;
use std::path::PathBuf;

struct Variant {
    label: String,
    scenario: LoadedScenario,
}

fn variants(base: &LoadedScenario) -> Vec<Variant> {
    let mut out = Vec::new();
    let mut add = |label: String, f: &dyn Fn(&mut LoadedScenario)| {
        let mut l = base.clone();
        f(&mut l);
        out.push(Variant { label, scenario: l });
    };
    add("base".into(), &|_| {});
    add("finest".into(), &|l| {
        let s = &mut l.scenario;
        s.particles.radius_min_m *= 0.8;
        s.particles.radius_max_m *= 0.8;
        s.numerics.coupling_interval_s *= 0.5;
        s.numerics.equilibrium_ratio *= 0.1;
        s.numerics.max_relax_steps *= 2;
        s.numerics.hydro_scheme = HydroScheme::Implicit;
    });
    for k in [0.8, 1.25] {
        add(format!("radius ×{k}"), &|l| {
            l.scenario.particles.radius_min_m *= k;
            l.scenario.particles.radius_max_m *= k;
        });
    }
    for k in [0.5, 2.0] {
        add(format!("interval ×{k}"), &|l| {
            l.scenario.numerics.coupling_interval_s *= k
        });
    }
    for k in [0.1, 10.0] {
        add(format!("ratio ×{k}"), &|l| {
            l.scenario.numerics.equilibrium_ratio *= k
        });
    }
    let other = match base.scenario.numerics.hydro_scheme {
        HydroScheme::Implicit => HydroScheme::Explicit,
        HydroScheme::Explicit => HydroScheme::Implicit,
    };
    add(format!("hydro {other:?}"), &|l| {
        l.scenario.numerics.hydro_scheme = other
    });
    out
}

fn final_theta(r: &RunRecord) -> Vec<(String, f64)> {
    r.sensors
        .iter()
        .filter_map(|s| s.theta.last().map(|t| (s.name.clone(), *t)))
        .collect()
}

/// RMS difference of the sensors' final θ, in percentage points.
fn error_vs(r: &RunRecord, reference: &RunRecord) -> f64 {
    let a = final_theta(r);
    let b = final_theta(reference);
    let diffs: Vec<f64> = a
        .iter()
        .filter_map(|(n, t)| b.iter().find(|(m, _)| m == n).map(|(_, u)| 100.0 * (t - u)))
        .collect();
    if diffs.is_empty() {
        return f64::NAN;
    }
    (diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64).sqrt()
}

/// Mean |relative error| against Table 2's field values, %, or NaN when no sensor
/// matches a Table 2 point.
fn error_vs_field(r: &RunRecord, paper: Option<&report::PaperData>) -> f64 {
    let Some(paper) = paper else { return f64::NAN };
    let errs: Vec<f64> = final_theta(r)
        .iter()
        .filter_map(|(n, t)| {
            let p: u32 = n.parse().ok()?;
            let row = paper.table2_point(p)?;
            Some((100.0 * t - row.field_pct).abs() / row.field_pct * 100.0)
        })
        .collect();
    if errs.is_empty() {
        f64::NAN
    } else {
        errs.iter().sum::<f64>() / errs.len() as f64
    }
}

pub(crate) fn run(args: &[String]) -> anyhow::Result<()> {
    let o = Opts::new_flags(args, &["quick"])?;
    let root = crate::tidy::root();
    let file = o
        .get("scenario")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("crates/scenario/tests/it/fixtures/tiny/tiny.ron"));
    let out = PathBuf::from(o.get("out").unwrap_or("target/speed-accuracy"));
    std::fs::create_dir_all(&out)?;
    let mut base = scenario::load(&file)?;
    if o.flag("quick") {
        base.scenario.make_quick();
    }
    let is_nanping = matches!(
        base.scenario.terrain,
        scenario::schema::Terrain::Nanping { .. }
    );
    let paper = if is_nanping {
        Some(report::PaperData::load(&root.join("data/nanping"))?)
    } else {
        None
    };
    let mut runs = Vec::new();
    // A variant that cannot be built (e.g. particles so large that a sensor's
    // neighbourhood holds none) is a result of the study: it is listed, not fatal.
    let mut refused: Vec<(String, String)> = Vec::new();
    let all = variants(&base);
    for (k, v) in all.iter().enumerate() {
        eprintln!("[{}/{}] {}", k + 1, all.len(), v.label);
        match run_one(&v.scenario) {
            Ok(rec) => runs.push((v.label.clone(), rec)),
            Err(e) if v.label != "finest" => {
                eprintln!("  not run: {e}");
                refused.push((v.label.clone(), e.to_string()));
            }
            Err(e) => return Err(e),
        }
    }
    let finest = runs
        .iter()
        .find(|(l, _)| l == "finest")
        .map(|(_, r)| r.clone())
        .expect("the finest variant is always run");
    let csv_path = out.join("speed_accuracy.csv");
    let mut csv = std::io::BufWriter::new(std::fs::File::create(&csv_path)?);
    writeln!(
        csv,
        "label,wall_seconds,particles,error_vs_finest_theta_pct_points,error_vs_field_pct,equilibrium_reached,failure"
    )?;
    let mut points = Vec::new();
    for (label, r) in &runs {
        let e = error_vs(r, &finest);
        let ef = error_vs_field(r, paper.as_ref());
        let cell = |x: f64| {
            if x.is_finite() {
                format!("{x:.6}")
            } else {
                String::new()
            }
        };
        writeln!(
            csv,
            "{label},{:.3},{},{},{},{},{}",
            r.timings.total_s,
            r.particles,
            cell(e),
            cell(ef),
            r.equilibrium_reached,
            r.failure.as_deref().unwrap_or("").replace(',', ";")
        )?;
        if label != "finest" {
            points.push((label.clone(), r.timings.total_s, e));
        }
    }
    for (label, why) in &refused {
        writeln!(
            csv,
            "{label},,,,,false,not run: {}",
            why.replace([',', '\n'], ";")
        )?;
    }
    csv.flush()?;
    let chart = out.join("speed_accuracy.svg");
    let front = report::charts::speed_accuracy_chart(
        &chart,
        &format!("speed against accuracy: {}", base.scenario.name),
        "RMS error of final sensor θ vs the finest run (percentage points)",
        &points,
    )?;
    for (label, r) in &runs {
        println!(
            "{label:>14}: {:>7.1} s  error vs finest {:>8.4} pp  equilibrium {}",
            r.timings.total_s,
            error_vs(r, &finest),
            r.equilibrium_reached
        );
    }
    for (label, why) in &refused {
        println!("{label:>14}: not run: {why}");
    }
    println!(
        "Pareto front: {}",
        front
            .iter()
            .map(|&i| points[i].0.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    eprintln!("wrote {} and {}", csv_path.display(), chart.display());
    Ok(())
}
