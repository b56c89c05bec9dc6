//! `validate-nanping`: the paper's validation, end to end, on the reconstructed slope.
//!
//! Runs the 27 April event (Table 2: water content at the seven sensors) and the
//! 12 May event for the three models (Table 3: wall pressure), writes
//! `target/nanping/summary.json`, the report, the charts and the recordings, and prints
//! the two comparisons. `--quick` runs a coarser scene for CI. `--fos` asks for the
//! factor of safety at the start and the end (the full scenes ask for it themselves),
//! `--fos-every` at every recorded interval, charted beside the rain. The settled state
//! is kept in `target/settle-cache/` (scenario `settle_cache.rs`), so a second run of
//! the same build skips the settle; `--fresh` settles afresh and writes it again.

use crate::Opts;
use scenario::schema::ModelVariant;
use scenario::{LoadedScenario, NoFrames, RunRecord};
use std::path::PathBuf;

pub(crate) fn load(name: &str, quick: bool, model: ModelVariant) -> anyhow::Result<LoadedScenario> {
    let path = crate::tidy::root().join("data/nanping").join(name);
    let mut l = scenario::load(&path)?;
    if quick {
        l.scenario.make_quick();
    }
    l.scenario.model = model;
    Ok(l)
}

/// Runs a scenario, writing the recordings it asks for as `dir/stem.mcap` and
/// `dir/stem/stem.pvd` when `dir` is given.
pub(crate) fn run_recorded(
    l: &LoadedScenario,
    cache: &mut Option<scenario::SettleCache>,
    dir: Option<(&std::path::Path, &str)>,
    bar: Option<&indicatif::ProgressBar>,
) -> anyhow::Result<RunRecord> {
    let outputs = l.scenario.outputs;
    let mut recs = report::Recordings::new();
    if let Some((dir, stem)) = dir {
        if outputs.mcap {
            recs.record_mcap(&dir.join(format!("{stem}.mcap")), None)?;
        }
        if outputs.vtk {
            recs.record_vtk(&dir.join(stem), stem)?;
        }
    }
    let record = run_shown(l, cache, &mut recs, bar)?;
    recs.finish()?;
    Ok(record)
}

pub(crate) fn run_one(l: &LoadedScenario) -> anyhow::Result<RunRecord> {
    run_with(l, &mut None, &mut NoFrames)
}

fn run_with(
    l: &LoadedScenario,
    cache: &mut Option<scenario::SettleCache>,
    sink: &mut dyn scenario::FrameSink,
) -> anyhow::Result<RunRecord> {
    run_shown(l, cache, sink, None)
}

/// A run, shown on `bar` when given (a terminal), else as one line per report.
fn run_shown(
    l: &LoadedScenario,
    cache: &mut Option<scenario::SettleCache>,
    sink: &mut dyn scenario::FrameSink,
    bar: Option<&indicatif::ProgressBar>,
) -> anyhow::Result<RunRecord> {
    let rec = scenario::run_cached(l, cache, sink, &mut |p| {
        let line = format!(
            "t = {:>6.0} s  rain {:>5.1} mm  ratio {:.2e}  {} steps  {} particles  ({})",
            p.time_s,
            p.rain_depth_m * 1e3,
            p.ratio,
            p.steps,
            p.particles,
            p.phase.name()
        );
        match bar {
            Some(b) => {
                b.set_position(p.time_s.round() as u64);
                b.set_message(line);
            }
            None => eprintln!("  {line}"),
        }
        std::ops::ControlFlow::Continue(())
    })
    .map_err(|e| anyhow::anyhow!("running `{}`: {e}", l.scenario.name))?;
    Ok(rec)
}

/// `run-scenario FILE [--quick] [--out FILE.json]`: runs any scenario and writes its
/// record as JSON (a development aid until the `raindem` command line exists).
pub(crate) fn run_scenario(args: &[String]) -> anyhow::Result<()> {
    let (file, rest) = args.split_first().ok_or_else(|| {
        anyhow::anyhow!("usage: cargo xtask run-scenario FILE.ron [--quick] [--out FILE.json]")
    })?;
    let o = Opts::new_flags(rest, &["quick"])?;
    let mut l = scenario::load(std::path::Path::new(file))?;
    if o.flag("quick") {
        l.scenario.make_quick();
    }
    let rec = run_one(&l)?;
    let out = PathBuf::from(o.get("out").unwrap_or("target/run.json"));
    std::fs::write(&out, serde_json::to_string_pretty(&rec)?)?;
    eprintln!(
        "{} particles, equilibrium reached: {}, {:.1} s; record in {}",
        rec.particles,
        rec.equilibrium_reached,
        rec.timings.total_s,
        out.display()
    );
    Ok(())
}

pub(crate) fn run(args: &[String]) -> anyhow::Result<()> {
    let o = Opts::new_flags(args, &["quick", "fos", "fos-every", "fresh"])?;
    let quick = o.flag("quick");
    let out = PathBuf::from(o.get("out").unwrap_or("target/nanping"));
    std::fs::create_dir_all(&out)?;
    let t0 = std::time::Instant::now();
    let mut runs = Vec::new();
    // The four runs share one settled state (their settling inputs are the same).
    let mut cache = None;
    let plan = [
        ("april27.ron", ModelVariant::Proposed),
        ("may12.ron", ModelVariant::Proposed),
        ("may12.ron", ModelVariant::SaturatedWaterContent),
        ("may12.ron", ModelVariant::SeepageForce),
    ];
    use std::io::IsTerminal;
    let terminal = std::io::stderr().is_terminal();
    // And with the runs before: the settled state on disk, unless --fresh.
    let cache_dir = crate::tidy::root().join("target/settle-cache");
    let first = load(plan[0].0, quick, plan[0].1)?;
    let cache_path = scenario::settle_cache::cache_file(&cache_dir, &first);
    if o.flag("fresh") {
        eprintln!("--fresh: settling afresh, the settled state on disk is not read");
    } else {
        match scenario::settle_cache::load(&cache_path, &first)? {
            scenario::settle_cache::CacheLoad::Hit(c) => {
                eprintln!("the settled state is read from {}", cache_path.display());
                cache = Some(*c);
            }
            scenario::settle_cache::CacheLoad::Miss(why) => eprintln!("settling: {why}"),
        }
    }
    for (k, (file, model)) in plan.iter().enumerate() {
        let mut l = load(file, quick, *model)?;
        if o.flag("fos") {
            l.scenario.stability.factor_of_safety = scenario::schema::FsSchedule::StartAndEnd;
        }
        if o.flag("fos-every") {
            l.scenario.stability.factor_of_safety = scenario::schema::FsSchedule::EveryInterval;
        }
        let title = format!(
            "[{}/{}] {} — {}",
            k + 1,
            plan.len(),
            l.scenario.name,
            model.record_name()
        );
        let bar = terminal.then(|| {
            let b = indicatif::ProgressBar::new(l.scenario.duration_s.ceil().max(1.0) as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{prefix} {spinner} [{elapsed_precise}] {bar:25} {msg}",
                )
                .expect("the template is valid")
                .progress_chars("=> "),
            );
            b.set_prefix(title.clone());
            b.enable_steady_tick(std::time::Duration::from_millis(250));
            b
        });
        if bar.is_none() {
            eprintln!("{title}");
        }
        let stem = format!("{}-{}", file.trim_end_matches(".ron"), model.record_name());
        let rec = run_recorded(&l, &mut cache, Some((&out, &stem)), bar.as_ref())?;
        // Kept after every run (with the settled state's FS once assessed), so a
        // validation stopped midway leaves it too.
        if let Some(c) = &cache {
            scenario::settle_cache::save(c, &first, &cache_path)?;
            if k == 0 {
                eprintln!("  kept the settled state in {}", cache_path.display());
            }
        }
        if let Some(b) = bar {
            b.finish_with_message(format!(
                "done in {:.0} s, equilibrium {}",
                rec.timings.total_s,
                if rec.equilibrium_reached {
                    "reached"
                } else {
                    "NOT reached"
                }
            ));
        }
        std::fs::write(
            out.join(format!("{stem}.json")),
            serde_json::to_string_pretty(&rec)?,
        )?;
        if let Some(why) = &rec.failure {
            eprintln!("  the run failed: {why}");
        } else if let Some(f) = &rec.movement.failure {
            eprintln!(
                "  the slope failed between t = {:.2} h and {:.2} h: {:.1} of {:.1} m³ {}, \
                 {:.2} m at most (a result; report.md has it)",
                f.interval_start_s / 3600.0,
                f.time_s / 3600.0,
                f.slide_volume_m3,
                f.body_volume_m3,
                f.by.words(),
                f.max_displacement_m
            );
        } else if !rec.equilibrium_reached {
            eprintln!("  the slope did not reach equilibrium in every relaxation (see the record)");
        }
        runs.push(rec);
    }
    let paper = report::PaperData::load(&crate::tidy::root().join("data/nanping"))?;
    let april = runs.remove(0);
    let summary =
        report::write_validation(&out, &april, &runs, &paper, t0.elapsed().as_secs_f64())?;
    print!("{}", report::terminal_tables(&summary));
    eprintln!("wrote {}", out.join(report::SUMMARY_JSON).display());
    eprintln!("wrote {}", out.join(report::REPORT_MD).display());
    let failed = std::iter::once(&april)
        .chain(&runs)
        .filter(|r| r.failure.is_some())
        .count();
    if failed > 0 {
        anyhow::bail!("{failed} of 4 runs failed (mechanical instability); report.md says why");
    }
    // A slope that does not come to rest under a model is what the model predicts, a
    // result the report shows at its top; the command failed only if it could not run.
    let unsettled: Vec<String> = std::iter::once(&april)
        .chain(&runs)
        .filter(|r| !r.equilibrium_reached)
        .map(|r| format!("{}, {}", r.scenario, r.model.record_name()))
        .collect();
    if unsettled.is_empty() {
        eprintln!("every run reached equilibrium in every relaxation");
    } else {
        eprintln!(
            "result: {} of 4 runs did not reach equilibrium in every relaxation ({}): the \
             slope moves under them; report.md says in which intervals",
            unsettled.len(),
            unsettled.join("; ")
        );
    }
    Ok(())
}
