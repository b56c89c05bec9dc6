//! `settle FILE [--quick]`: builds a scenario's body, settles it (bonding first when
//! the scenario bonds, then on the bonds alone) and prints one JSON line with the
//! particle count, the fill's porosity, whether the ratio target was reached, the
//! steps and the wall-clock times: the measure of how long a body takes to pack and
//! settle.

use crate::Opts;

pub(crate) fn run(args: &[String]) -> anyhow::Result<()> {
    let (file, rest) = args
        .split_first()
        .ok_or_else(|| anyhow::anyhow!("usage: cargo xtask settle FILE.ron [--quick]"))?;
    let o = Opts::new_flags(rest, &["quick"])?;
    let mut l = scenario::load(std::path::Path::new(file))?;
    if o.flag("quick") {
        l.scenario.make_quick();
    }
    // No rain: the run ends after settling.
    l.scenario.duration_s = 0.0;
    l.scenario.outputs.mcap = false;
    l.scenario.outputs.vtk = false;
    let threads = rayon::current_num_threads();
    let rec = scenario::run(&l, &mut scenario::NoFrames, &mut |p| {
        eprintln!(
            "  {:>7} steps  ratio {:.2e}  ({})",
            p.steps,
            p.ratio,
            p.phase.name()
        );
        std::ops::ControlFlow::Continue(())
    })?;
    let line = serde_json::json!({
        "scenario": rec.scenario,
        "particles": rec.particles,
        "fill_porosity": rec.porosity,
        "bed_facets": rec.bed_facets,
        "threads": threads,
        "settle_reached": rec.settle.reached,
        "settle_steps": rec.settle.steps,
        "settle_mean_ratio": rec.settle.mean_ratio,
        "settle_max_ratio": rec.settle.max_ratio,
        "bonds": rec.bonds.first(),
        "build_s": rec.timings.build_s,
        "settle_s": rec.timings.settle_s,
    });
    println!("{line}");
    Ok(())
}
