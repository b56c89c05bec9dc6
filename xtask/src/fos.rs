//! `fos [--quick] [--cold] [--scenario FILE.ron] [--out FILE.json]`: the factor of
//! safety of a settled scene, and what it cost.
//!
//! Loads the scenario (default `data/nanping/april27.ron`; `--quick` as
//! `validate-nanping --quick`), asks for the FS at the start, and runs the coupling loop
//! only until the settled state has been assessed (the run is stopped at its first
//! interval). Prints one JSON object: the FS (or why there is none: a settled state not
//! in equilibrium gets no number), the bracket, the number of trials, the wall time of
//! the search and the thread count. `--cold` starts every trial from the settled state
//! (the strength reduction's `warm_start: false`), to compare with the warm search.

use crate::Opts;
use scenario::schema::FsSchedule;
use scenario::RunPhase;
use std::ops::ControlFlow;
use std::path::PathBuf;

pub(crate) fn run(args: &[String]) -> anyhow::Result<()> {
    let o = Opts::new_flags(args, &["quick", "cold"])?;
    let path = o
        .get("scenario")
        .map(PathBuf::from)
        .unwrap_or_else(|| crate::tidy::root().join("data/nanping/april27.ron"));
    let mut l = scenario::load(&path)?;
    if o.flag("quick") {
        l.scenario.make_quick();
    }
    l.scenario.stability.factor_of_safety = FsSchedule::StartAndEnd;
    if o.flag("cold") {
        l.scenario.stability.strength_reduction.warm_start = false;
    }
    let t0 = std::time::Instant::now();
    let rec = scenario::run(&l, &mut scenario::NoFrames, &mut |p| {
        if p.phase == RunPhase::Interval {
            return ControlFlow::Break(());
        }
        eprintln!(
            "  settling: {} steps, ratio {:.2e}, {} particles",
            p.steps, p.ratio, p.particles
        );
        ControlFlow::Continue(())
    })
    .map_err(|e| anyhow::anyhow!("running `{}`: {e}", l.scenario.name))?;
    let st = rec
        .stability
        .as_ref()
        .ok_or_else(|| anyhow::anyhow!("the run recorded no stability block"))?;
    let p = st
        .points
        .first()
        .ok_or_else(|| anyhow::anyhow!("the settled state was not assessed"))?;
    let out = serde_json::json!({
        "scenario": rec.scenario,
        "particles": rec.particles,
        "threads": rayon::current_num_threads(),
        "settled_in_equilibrium": rec.settle.reached,
        "settle": rec.settle,
        "settle_s": rec.timings.settle_s,
        "factor_of_safety": p.factor_of_safety,
        "bracket": p.bracket,
        "highest_holding": p.highest_holding,
        "lowest_failing": p.lowest_failing,
        "note": p.note,
        "warm_start": l.scenario.stability.strength_reduction.warm_start,
        "trials": p.trials.len(),
        "trial_steps": p.trials.iter().map(|t| t.steps).sum::<u64>(),
        "fos_wall_s": p.wall_s,
        "infinite_slope_min": p.infinite_slope_min,
        "infinite_slope_min_at_m": p.infinite_slope_min_at_m,
        "total_s": t0.elapsed().as_secs_f64(),
        "trial_log": p.trials,
    });
    let text = serde_json::to_string_pretty(&out)?;
    if let Some(file) = o.get("out") {
        std::fs::write(file, &text)?;
    }
    println!("{text}");
    if !rec.settle.reached {
        eprintln!(
            "the settled scene is NOT in equilibrium (ratio {:.2e}): no factor of safety is claimed",
            rec.settle.mean_ratio
        );
    }
    Ok(())
}
