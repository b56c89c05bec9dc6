//! `raindem run SCENARIO.ron [--out DIR] [--observed FILE.csv] [--fresh]`: runs a
//! scenario (scenario's coupling loop) and writes its results.
//!
//! Outputs: `summary.json`, `sensors.csv`, `wall.csv` ([`crate::outputs`]), the charts
//! ([`crate::charts`]) and the recordings ([`crate::recordings`]); with `--observed`,
//! the run beside the site's readings (report's comparison: `comparison.json`,
//! `comparison.md`, `comparison.svg`). The observed file is read and checked before the
//! run starts, so a bad one costs no run (exit 2); an observed name the scenario does
//! not have is warned about then and listed as not compared.
//!
//! The outputs are written into a staging folder and moved into `DIR` together
//! ([`outputs::Staging`]), so the previous run's results stay whole until this run's are
//! all written. The run is judged after the outputs are written, so a failed run still
//! leaves its evidence: a slope that failed (`stability.failure`: a share of the body
//! moved) exits 3 with when, how much and from where; a slope that did not reach
//! equilibrium without failing exits 1 with the interval where it first missed; Ctrl-C
//! exits 130 with the record of what was done.
//!
//! The settled state is kept in `.raindem-cache/` beside the scenario, so the next run
//! on the same slope (another rain, the same run again) starts from it instead of
//! settling; a rebuilt raindem or any change to what the settle depends on settles
//! afresh, and so does `--fresh`.

use crate::failure::Failure;
use crate::progress::{ctrl_c_flag, human_duration, RunProgress};
use crate::{charts, outputs, recordings, shown};
use scenario::movement::SlopeFailure;
use scenario::{LoadedScenario, RunRecord};
use std::path::{Path, PathBuf};

/// Examples and exit codes for `raindem run --help`.
pub const AFTER_HELP: &str = concat!(
    "Examples:
  raindem run my-slope/scenario.ron
      writes my-slope/scenario-out/{summary.json,sensors.csv,wall.csv}
  raindem run april27.ron --out results/april27
  raindem run my-slope/scenario.ron --observed my-slope/readings.csv
      also sets the run beside the site's readings (comparison.*)

Outputs:
  summary.json  the run record: sensors' θ, wall pressure, equilibrium, water balance,
                the moved mass and the failure (movement), the water under positive
                pressure (pore_pressure), particles that left the scene, timings
  sensors.csv   time_s,rain_depth_m,theta_<sensor>,… (θ volumetric, 0..1)
  wall.csv      time_s,pressure_pa,force_x_n,force_y_n,force_z_n (with a wall_gauge)
  water_content.svg, wall_pressure.svg   charts of the same
  recording.mcap                         particles (/particles: θ, h, suction stress,
                                         displacement) and the bed and wall (/scene)
                                         for Foxglove (outputs: (mcap: true))
  vtk/<name>.pvd, vtk/<name>_NNNNN.vtp   particles for ParaView (outputs: (vtk: true)),
  vtk/<name>_bed.vtp                     with the bed and wall mesh beside them
  .raindem-cache/<hash>.settle           beside the scenario: the settled state, read by
                                         the next run on the same slope (--fresh: settle again)
  comparison.json, comparison.md, comparison.svg
                with --observed: each reading beside the run's value at its time
                (linear between records, none outside the run), the relative error
                (simulated − observed)/observed, gauge rises, names not matched

Observed readings (--observed): a CSV in the long format, one reading a row:
  sensor,time_s,value,unit
  a,1800,21.5,percent
  south wall,1800,1.31,kPa
  units: fraction, percent (θ), Pa, kPa, pressure_unstated (a gauge of unknown unit)

Ctrl-C stops the run within its interval (between two steps) and writes the
intervals done; a second Ctrl-C exits at once without writing.

",
    exit_codes!()
);

/// Arguments of `raindem run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scenario file (RON); paths inside it are relative to its folder.
    pub scenario: PathBuf,
    /// Folder for the results [default: SCENARIO's folder/<SCENARIO name>-out].
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// The site's readings to set the run beside (CSV `sensor,time_s,value,unit`).
    #[arg(long, value_name = "FILE.csv")]
    pub observed: Option<PathBuf>,
    /// Most particles the body may take [default: the scenario's
    /// numerics.max_particles, 1 000 000].
    #[arg(long, value_name = "N")]
    pub max_particles: Option<u64>,
    /// Settle afresh, not from the settled state an earlier run on the same slope kept
    /// in SCENARIO's folder/.raindem-cache (it is written again).
    #[arg(long)]
    pub fresh: bool,
}

/// Where `raindem run` keeps the settled state of scenario `l` (file `scenario`):
/// `.raindem-cache/` beside it.
pub fn settle_cache_path(l: &LoadedScenario, scenario: &Path) -> PathBuf {
    let dir = scenario
        .parent()
        .unwrap_or(Path::new(""))
        .join(".raindem-cache");
    scenario::settle_cache::cache_file(&dir, l)
}

/// The settled state an earlier run on the same slope kept beside the scenario
/// (scenario `settle_cache.rs`), unless `fresh`; and where this run keeps its own.
fn settled_state(
    l: &LoadedScenario,
    scenario: &Path,
    fresh: bool,
) -> Result<(Option<scenario::SettleCache>, PathBuf), Failure> {
    let path = settle_cache_path(l, scenario);
    if fresh {
        eprintln!("--fresh: settling afresh");
        return Ok((None, path));
    }
    match scenario::settle_cache::load(&path, l)? {
        scenario::settle_cache::CacheLoad::Hit(c) => {
            eprintln!("the settled state is read from {}", shown(&path));
            Ok((Some(*c), path))
        }
        scenario::settle_cache::CacheLoad::Miss(why) => {
            if path.exists() {
                eprintln!("settling: {why}");
            }
            Ok((None, path))
        }
    }
}

/// The default output folder: `<stem>-out` beside the scenario.
fn default_out(scenario: &Path) -> PathBuf {
    let stem = scenario
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scenario".into());
    scenario
        .parent()
        .unwrap_or(Path::new(""))
        .join(format!("{stem}-out"))
}

/// Runs `raindem run`.
pub fn run(a: &RunArgs) -> Result<(), Failure> {
    let l = crate::load_with_limit(&a.scenario, a.max_particles)?;
    crate::print_warnings(&l)?;
    let observed = match &a.observed {
        Some(path) => {
            let o = report::CsvObservations::load(path).map_err(|e| Failure::bad(e.to_string()))?;
            warn_unmatched(&l, &o);
            Some(o)
        }
        None => None,
    };
    let out = a.out.clone().unwrap_or_else(|| default_out(&a.scenario));
    let staging = outputs::Staging::open(&out)?;
    let s = &l.scenario;
    eprintln!(
        "raindem run: `{}` ({}): {} of simulated time in {} s intervals; results in {}",
        s.name,
        shown(&a.scenario),
        human_duration(s.duration_s),
        s.numerics.coupling_interval_s,
        shown(&out)
    );
    let vtk_stem = recordings::vtk_stem(&a.scenario);
    let mut recs = recordings::open(&l, &a.scenario, staging.dir())?;
    let stop = match ctrl_c_flag() {
        Ok(f) => Some(f),
        Err(e) => {
            eprintln!("warning: Ctrl-C will not stop the run cleanly: {e}");
            None
        }
    };
    let flag = stop.clone();
    let mut progress = RunProgress::new(
        s.duration_s,
        s.numerics.equilibrium_ratio,
        s.numerics.max_settle_steps,
        stop,
    );
    let (mut cache, cache_path) = settled_state(&l, &a.scenario, a.fresh)?;
    let result =
        scenario::run_stoppable(&l, &mut cache, &mut recs, &mut |p| progress.report(p), flag);
    progress.finish();
    if let Some(c) = &cache {
        // Kept for the next run on this slope; a cache that cannot be written costs
        // that run its settle, not this run its results.
        match scenario::settle_cache::save(c, &l, &cache_path) {
            Ok(()) => eprintln!("kept the settled state in {}", shown(&cache_path)),
            Err(e) => eprintln!("warning: the settled state is not kept: {e}"),
        }
    }
    // Complete the recordings whatever happened, so what was recorded stays readable.
    let recorded = recordings::finish(recs);
    let rec = match result {
        Ok(rec) => rec,
        Err(e) => {
            // A run that failed keeps what it recorded up to the error, its evidence, in
            // place of the last run's results; a scenario refused as bad input (found
            // while building, before any frame) leaves them as they were.
            let failure = Failure::from(e);
            match recorded {
                Ok(_) if failure.exit_code() == 2 => staging.discard(),
                Ok(files) => {
                    staging.commit(&files, &vtk_stem)?;
                }
                Err(f) => eprintln!("error: {f}"),
            }
            return Err(failure);
        }
    };
    let comparison = observed.as_ref().map(|o| report::compare(&rec, o));
    let mut written = Vec::new();
    let wrote = write_results(
        &rec,
        recorded,
        comparison.as_ref(),
        staging.dir(),
        &mut written,
    );
    let written = staging.commit(&written, &vtk_stem)?;
    wrote?;
    print_summary(&rec, &written);
    if let Some(c) = &comparison {
        print_comparison(c);
    }
    judge(&l, &rec, &out)
}

/// Warns, before the run, about observed names the scenario has no sensor or gauge for.
fn warn_unmatched(l: &LoadedScenario, o: &report::CsvObservations) {
    use report::Observations;
    let s = &l.scenario;
    for series in o.series() {
        let found = if series.quantity.is_pressure() {
            s.wall_gauge.as_ref().is_some_and(|g| g.name == series.name)
        } else {
            s.sensors.iter().any(|x| x.name == series.name)
        };
        if !found {
            let has = if series.quantity.is_pressure() {
                match &s.wall_gauge {
                    Some(g) => format!("its wall gauge is `{}`", g.name),
                    None => "it has no wall gauge".to_string(),
                }
            } else {
                format!(
                    "its sensors: {}",
                    s.sensors
                        .iter()
                        .map(|x| x.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            eprintln!(
                "warning: {}: `{}` ({}) is not in the scenario ({has}); it is listed as not \
                 compared",
                shown(o.path()),
                series.name,
                series.quantity.label()
            );
        }
    }
}

/// Prints the comparison in brief to stdout.
fn print_comparison(c: &report::Comparison) {
    for s in &c.series {
        let compared = s
            .points
            .iter()
            .filter(|p| p.relative_error_pct.is_some())
            .count();
        println!(
            "observed {:>8}: {compared} of {} readings compared, mean |error| {}",
            s.name,
            s.points.len(),
            s.mean_abs_relative_error_pct
                .map_or("—".to_string(), |m| format!("{m:.2} %"))
        );
    }
    for r in &c.rises {
        println!(
            "observed {}: rise error {}, rise/start error {}",
            r.gauge,
            r.rise_relative_error_pct
                .map_or("—".to_string(), |e| format!("{e:+.2} %")),
            r.rise_fraction_relative_error_pct
                .map_or("—".to_string(), |e| format!("{e:+.2} %"))
        );
    }
    for u in &c.unmatched {
        println!("observed {}: not compared: {}", u.name, u.reason);
    }
}

/// Prints the outcome to stdout.
/// Writes the tables and the charts into `out`, takes the finished recordings, then
/// writes the comparison, adding the files to `written` as they land (so the manifest
/// lists them even when a later step fails).
fn write_results(
    rec: &RunRecord,
    recorded: Result<Vec<PathBuf>, Failure>,
    comparison: Option<&report::Comparison>,
    out: &Path,
    written: &mut Vec<PathBuf>,
) -> Result<(), Failure> {
    written.extend(outputs::write_tables(rec, out)?);
    written.extend(charts::write_charts(rec, out)?);
    written.extend(recorded?);
    if let Some(c) = comparison {
        written.extend(outputs::write_comparison(rec, c, out)?);
    }
    Ok(())
}

fn print_summary(rec: &RunRecord, written: &[PathBuf]) {
    let last = rec.times_s.len().saturating_sub(1);
    println!(
        "{}: {} particles, {} record times to t = {} s, {} of wall time",
        rec.scenario,
        rec.particles,
        rec.times_s.len(),
        rec.times_s.last().copied().unwrap_or(0.0),
        human_duration(rec.timings.total_s)
    );
    println!(
        "rain: {:.1} mm; body mean θ {:.4} -> {:.4}",
        rec.rain_depth_m.last().copied().unwrap_or(0.0) * 1e3,
        rec.mean_theta.first().copied().unwrap_or(f64::NAN),
        rec.mean_theta.get(last).copied().unwrap_or(f64::NAN)
    );
    for s in &rec.sensors {
        println!(
            "sensor {:>8}: θ {:.4} -> {:.4} ({} particles read)",
            s.name,
            s.theta.first().copied().unwrap_or(f64::NAN),
            s.theta.last().copied().unwrap_or(f64::NAN),
            s.particles
        );
    }
    if let Some(w) = &rec.wall {
        println!(
            "wall {}: earth pressure {:.1} -> {:.1} kPa",
            w.name,
            w.pressure_pa.first().copied().unwrap_or(f64::NAN) / 1e3,
            w.pressure_pa.last().copied().unwrap_or(f64::NAN) / 1e3
        );
    }
    let mb = rec.mass_balance;
    println!(
        "water balance: rain in {:.4} m³, stored {:.4} m³, runoff {:.4} m³, out {:.4} m³, \
         closure {:.1e}",
        mb.rain_in_m3, mb.storage_change_m3, mb.runoff_m3, mb.boundary_out_m3, mb.closure_relative
    );
    if let Some(m) = rec.movement.points.last() {
        println!(
            "moved since the rain began: {} particles more than {:.3} m ({:.2} of {:.2} m³), at \
             most {:.2} m",
            m.moved_particles,
            rec.movement.displacement_threshold_m,
            m.moved_volume_m3,
            rec.movement.body_volume_m3,
            m.max_displacement_m
        );
    }
    if let (Some(first), Some(last)) = (rec.lost_particles.first(), rec.lost_particles.last()) {
        println!(
            "left the scene (over a wall or off the bed's edge): {} {}, from t = {:.2} h to \
             {:.2} h, held at rest where found outside (summary.json: lost_particles)",
            rec.lost_particles.len(),
            if rec.lost_particles.len() == 1 {
                "particle"
            } else {
                "particles"
            },
            first.time_s / 3600.0,
            last.time_s / 3600.0
        );
    }
    if let Some(line) = perched_water_text(rec) {
        println!("{line}");
    }
    if let Some(st) = &rec.stability {
        // A run of states without a factor for the same reason reads as one range.
        let mut series: Vec<String> = Vec::new();
        let mut k = 0;
        while k < st.points.len() {
            let q = &st.points[k];
            let h = q.time_s / 3600.0;
            if let Some(fs) = q.factor_of_safety {
                series.push(format!("{h:.2} h {fs:.3}"));
                k += 1;
                continue;
            }
            let same = st.points[k..]
                .iter()
                .take_while(|r| r.factor_of_safety.is_none() && r.bracket == q.bracket)
                .count();
            let last = &st.points[k + same - 1];
            series.push(if same > 1 {
                format!("{h:.2}–{:.2} h none ({})", last.time_s / 3600.0, q.bracket)
            } else {
                format!("{h:.2} h none ({})", q.bracket)
            });
            k += same;
        }
        println!(
            "factor of safety (strength reduction): {}",
            series.join(", ")
        );
    }
    println!(
        "equilibrium: {}",
        if rec.equilibrium_reached {
            "reached after settling and every interval"
        } else {
            "NOT reached (see below)"
        }
    );
    for p in written {
        println!("wrote {}", p.display());
    }
}

/// When water first stood under positive pressure and how far it rose: the first
/// state with h > 0, the state with the most of it and the highest head; `None` when
/// none did.
fn perched_water_text(rec: &RunRecord) -> Option<String> {
    let pp = &rec.pore_pressure;
    let first = pp.iter().find(|q| q.particles > 0)?;
    let most = pp
        .iter()
        .fold(first, |a, q| if q.volume_m3 > a.volume_m3 { q } else { a });
    let highest = pp.iter().fold(
        first,
        |a, q| if q.max_head_m > a.max_head_m { q } else { a },
    );
    Some(format!(
        "water under positive pressure (h > 0): from t = {:.2} h; most at {:.2} h, {} \
         particles ({:.2} m³); highest head {:.2} m at {:.2} h, at {} m",
        first.time_s / 3600.0,
        most.time_s / 3600.0,
        most.particles,
        most.volume_m3,
        highest.max_head_m,
        highest.time_s / 3600.0,
        point_m(highest.max_head_at_m)
    ))
}

/// A point in metres as the summaries print it: "(x, y, z)" to 0.1 m.
fn point_m(a: [f64; 3]) -> String {
    format!("({:.1}, {:.1}, {:.1})", a[0], a[1], a[2])
}

/// The water under positive pressure at the state where the slope failed, in words.
fn pressure_at_failure(rec: &RunRecord, time_s: f64) -> String {
    match rec.pore_pressure.iter().find(|q| q.time_s == time_s) {
        Some(q) if q.particles > 0 => format!(
            "; {} particles ({:.2} m³) were then under positive pore pressure, the head up to \
             {:.2} m at {} m",
            q.particles,
            q.volume_m3,
            q.max_head_m,
            point_m(q.max_head_at_m)
        ),
        _ => String::new(),
    }
}

/// What a user reads of a slide: when, how much, from where to where, and what the run
/// saw before it.
fn slope_failure_text(rec: &RunRecord, f: &SlopeFailure, out: &Path) -> String {
    let h = |t: f64| t / 3600.0;
    let fs = rec
        .stability
        .as_ref()
        .and_then(|s| {
            s.points
                .iter()
                .rev()
                .find(|q| q.time_s < f.time_s && q.factor_of_safety.is_some())
        })
        .map(|q| {
            format!(
                "; the last factor of safety before it was {:.3} at t = {:.2} h",
                q.factor_of_safety.unwrap_or(f64::NAN),
                h(q.time_s)
            )
        })
        .unwrap_or_default();
    let water = pressure_at_failure(rec, f.time_s);
    let m = &rec.movement;
    format!(
        "the slope failed between t = {:.2} h and t = {:.2} h: {:.1} m³ of its {:.1} m³ \
         ({} of {} particles), more than {:.0} % of it, {} ({:.1} m³ had moved more than \
         {:.3} m since the rain began, {:.1} m³ was still moving); {:.2} m on average and \
         {:.2} m at most; the slide came from around {} m (x {:.1}–{:.1}, y {:.1}–{:.1}, \
         z {:.1}–{:.1} m) and is now around {} m, {}{water}{fs}. {} holds the run to its end \
         (summary.json: movement)",
        h(f.interval_start_s),
        h(f.time_s),
        f.slide_volume_m3,
        f.body_volume_m3,
        f.slide_particles,
        f.particles,
        100.0 * m.moved_fraction_threshold,
        f.by.words(),
        f.moved_volume_m3,
        m.displacement_threshold_m,
        f.moving_volume_m3,
        f.mean_displacement_m,
        f.max_displacement_m,
        point_m(f.source_centroid_m),
        f.source_min_m[0],
        f.source_max_m[0],
        f.source_min_m[1],
        f.source_max_m[1],
        f.source_min_m[2],
        f.source_max_m[2],
        point_m(f.deposit_centroid_m),
        if f.came_to_rest {
            "at rest again at that time"
        } else {
            "still moving at that time"
        },
        out.display()
    )
}

/// The run's verdict: stopped early, unstable, failed, out of equilibrium, or fine.
fn judge(l: &LoadedScenario, rec: &RunRecord, out: &Path) -> Result<(), Failure> {
    let s = &l.scenario;
    if rec.stopped_early {
        return Err(Failure::Interrupted(format!(
            "stopped by Ctrl-C at t = {} s of {} s; {} holds the {} record times done",
            rec.times_s.last().copied().unwrap_or(0.0),
            s.duration_s,
            out.display(),
            rec.times_s.len()
        )));
    }
    if let Some(why) = &rec.failure {
        return Err(Failure::failed(format!(
            "the run stopped at t = {} s of {} s: {why}. {} holds the record up to the last \
             good state",
            rec.times_s.last().copied().unwrap_or(0.0),
            s.duration_s,
            out.display()
        )));
    }
    // A body that never came to rest before the rain cannot be said to have failed
    // under it: its movement is the settle's, reported below.
    if let Some(f) = rec.movement.failure.as_ref().filter(|_| rec.settle.reached) {
        return Err(Failure::SlopeFailed(slope_failure_text(rec, f, out)));
    }
    if rec.equilibrium_reached {
        return Ok(());
    }
    let nu = &s.numerics;
    let failed = rec.relaxations.iter().filter(|r| !r.reached).count();
    let first = if !rec.settle.reached {
        format!(
            "settling stopped after {} steps at a mean unbalanced-force ratio of {:.2e} (target \
             numerics.equilibrium_ratio = {:.0e}, budget numerics.max_settle_steps = {})",
            rec.settle.steps, rec.settle.mean_ratio, nu.equilibrium_ratio, nu.max_settle_steps
        )
    } else if let Some((k, r)) = rec.relaxations.iter().enumerate().find(|(_, r)| !r.reached) {
        format!(
            "the relaxation after the interval ending at t = {} s stopped after {} steps at a \
             mean unbalanced-force ratio of {:.2e} with {} particles still moving (target \
             numerics.equilibrium_ratio = {:.0e}, budget numerics.max_relax_steps = {}); \
             {failed} of {} intervals did not settle",
            rec.times_s.get(k + 1).copied().unwrap_or(f64::NAN),
            r.steps,
            r.mean_ratio,
            r.moving_particles,
            nu.equilibrium_ratio,
            nu.max_relax_steps,
            rec.relaxations.len()
        )
    } else {
        "the record says so without naming the step".to_string()
    };
    Err(Failure::failed(format!(
        "the slope did not reach equilibrium: {first}. Either the slope is failing under the rain \
         (look at the sensors and the wall pressure up to then), or the step budget is too small \
         for the scene: raise the budget or loosen the ratio in {} and run again. The \
         quasi-static results in {} are not converged.",
        l.file,
        out.display()
    )))
}
