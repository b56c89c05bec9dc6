//! `report.md`: what is reconstructed or assumed (first, before any number), then
//! Table 2 and Table 3 beside the paper's own simulated values, the water balance,
//! equilibrium, the timings per stage, the runs beside the tables as observations
//! ([`comparison_section`], also the page `raindem run --observed` writes), the charts
//! and the recordings.
//!
//! The errors are written as measured: this module formats the [`Summary`], it never
//! filters or rounds a comparison towards the paper.

use crate::comparison::Comparison;
use crate::summary::{EarthPressure, ModelPressure, Summary};
use crate::tables;
use scenario::body::MOVING_LOOSE_FRACTION;
use scenario::schema::ModelVariant;
use scenario::MOVING_SPEED_M_PER_S;

/// A file the report links to, by a path relative to `report.md`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Link {
    /// What it is.
    pub label: String,
    /// Relative path from the report's directory.
    pub path: String,
}

/// The files beside the report.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Artifacts {
    /// SVG charts, shown inline.
    pub charts: Vec<Link>,
    /// Recordings (MCAP for Foxglove, `.pvd` for ParaView).
    pub recordings: Vec<Link>,
}

/// What the data under `data/nanping/` say is reconstructed or assumed, one bullet
/// each (the files hold the reasoning).
pub const DATA_ASSUMPTIONS: [&str; 6] = [
    "**The terrain is reconstructed**, not surveyed: the paper did not publish its drone \
     mesh, so the slope, its gullies, the sliding bed, the wall and the body's thickness \
     are built from the paper's description (`data/nanping/README.md`).",
    "**The 12 May 2022 rain is assumed**: the paper gives that day's wall pressure (Table 3) \
     but not its rain; the May runs use the hyetograph of `data/nanping/rain_2022-05-12.csv` \
     (`data/nanping/rain.md`: the 27 April event's 21 mm in 4 h, uniform, taken unchanged).",
    "**The 27 April rain is uniform**: the paper gives 21 mm in 4 h and no time series \
     (`data/nanping/rain.md`).",
    "**Sensor positions and depths are inferred** from the geometry alone (three rows, \
     mirrored about the centre line, 0.6 m deep, 1.0 m reading radius), written down before \
     any comparison (`data/nanping/sensors.md`); the paper's Fig. 4 is not machine-readable.",
    "**The wall gauge is the whole soil-side face** of the reconstructed wall; the paper \
     gives neither the gauge's position nor its unit (`data/nanping/sensors.md`).",
    "**Table 1's printed α, m, n cannot be used as printed** (m = 4.53 is outside (0, 1)); \
     the runs use one of the two consistent readings A or B (`data/nanping/table1.md`); \
     which one is in the runs' assumptions below.",
];

/// The markdown of `report.md`.
pub fn report_markdown(summary: &Summary, artifacts: &Artifacts) -> String {
    let mut md = String::new();
    md.push_str("# Nanping validation: the runs beside Gu et al. (2022)\n\n");
    md.push_str(&format!(
        "{} particles (April run), {:.1} s wall time for the whole validation. \
         Equilibrium: **{}**.\n\n",
        summary.particles,
        summary.wall_seconds,
        if summary.equilibrium_reached {
            "reached in every run"
        } else {
            "NOT reached in at least one run: its numbers are not a converged quasi-static answer"
        }
    ));

    for r in summary.runs.iter() {
        if let Some(why) = &r.failure {
            md.push_str(&format!(
                "**The run {} / {} failed** at t = {} s: {why}. Its numbers below are those of \
                 its last good state, not of the end of the event.\n\n",
                r.scenario, r.model, r.duration_s
            ));
        }
    }
    for r in summary.runs.iter() {
        if let Some(f) = &r.slope_failure {
            let [x, y, z] = f.source_centroid_m;
            md.push_str(&format!(
                "**The slope failed under {} / {}** between t = {:.2} h and t = {:.2} h: \
                 {:.1} of its {:.1} m³ ({} of {} particles), beyond the scenario's \
                 `stability.failure` share, {} (the displacement is counted from the \
                 settled state before the rain), {:.2} m at most, from around \
                 ({x:.1}, {y:.1}, {z:.1}) m. That is what the model predicts, not an error \
                 of the run.\n\n",
                r.scenario,
                r.model,
                f.interval_start_s / 3600.0,
                f.time_s / 3600.0,
                f.slide_volume_m3,
                f.body_volume_m3,
                f.slide_particles,
                f.particles,
                f.by.words(),
                f.max_displacement_m
            ));
        }
    }
    md.push_str("## What is reconstructed or assumed\n\n");
    md.push_str(
        "Read this before the tables: the comparison is made on a reconstruction, so an \
         agreement or a disagreement with the field says as much about these assumptions as \
         about the model.\n\n",
    );
    for a in DATA_ASSUMPTIONS {
        md.push_str(&format!("- {a}\n"));
    }
    md.push_str("\nWhat each run assumed, as it recorded it:\n\n");
    // Unique assumptions in first-seen order, with the runs that state each.
    let mut seen: Vec<(String, Vec<String>)> = Vec::new();
    for r in &summary.runs {
        let who = format!("{} / {}", r.scenario, r.model);
        for a in &r.assumptions {
            match seen.iter_mut().find(|(s, _)| s == a) {
                Some((_, runs)) => runs.push(who.clone()),
                None => seen.push((a.clone(), vec![who.clone()])),
            }
        }
    }
    if seen.is_empty() {
        md.push_str("- (the runs recorded no assumptions)\n");
    }
    for (a, runs) in &seen {
        if runs.len() == summary.runs.len() {
            md.push_str(&format!("- {a} *(all runs)*\n"));
        } else {
            md.push_str(&format!("- {a} *({})*\n", runs.join("; ")));
        }
    }

    md.push_str("\n## Table 2: water content, 27 April 2022\n\n");
    md.push_str(
        "Water content at the end of the rain, %. Error = (simulated − field)/field × 100 %, \
         the paper's definition, signed. Beside it the paper's own simulated value and its \
         error recomputed the same way; the paper prints magnitudes (last column).\n\n",
    );
    md.push_str(&tables::table2(summary).to_markdown());

    md.push_str("\n## Table 3: retaining-wall earth pressure, 12 May 2022\n\n");
    md.push_str(&format!(
        "Note on units: {}\n\n",
        summary.earth_pressure.comparison
    ));
    md.push_str(&tables::table3(summary).to_markdown());
    let absolute: Vec<String> = summary
        .earth_pressure
        .models
        .iter()
        .filter_map(|m| Some(format!("{} {:.0} → {:.0} Pa", m.name, m.start?, m.peak?)))
        .collect();
    if !absolute.is_empty() {
        md.push_str(&format!(
            "\nIn the run's own unit: {}. The rise is compared as a fraction of the start \
             value, so it depends on how much the settled body leans on the wall before the \
             rain as much as on what the rain adds: a body that carries itself on its \
             cohesion loads the wall little, and a small start makes any rise a large \
             fraction (`data/nanping/cohesion.md`).\n",
            absolute.join("; ")
        ));
    }

    if let Some(text) = ranking_text(&summary.earth_pressure) {
        md.push_str(&format!("\n{text}\n"));
    }

    md.push_str("\n## Water balance\n\n");
    md.push_str(
        "m³; closure = |rain − storage change − runoff − boundary out| / max(rain, storage \
         change).\n\n",
    );
    md.push_str(&tables::mass_balance(summary).to_markdown());

    md.push_str("\n## Equilibrium\n\n");
    md.push_str(&format!(
        "The settle is judged on every particle; each relaxation during the rain on the \
         body: its mean unbalanced-force ratio must stay at or below the target over the \
         hold, and at most {} % of all particles may be loose grains (particles of a bonded \
         scenario not joined to the bed by a chain of intact bonds) still moving faster than \
         {} cm/s. The counts below are the most at the end of any relaxation.\n\n",
        MOVING_LOOSE_FRACTION * 100.0,
        MOVING_SPEED_M_PER_S * 100.0,
    ));
    md.push_str(&tables::equilibrium(summary).to_markdown());

    fs_section(&mut md, summary);

    if !summary.comparisons.is_empty() {
        md.push('\n');
        md.push_str(&comparison_section(&summary.comparisons, None));
    }

    md.push_str("\n## Timings per stage\n\n");
    md.push_str(
        "Wall-clock seconds. The dem stages (neighbours, contacts, forces, integration) are \
         parts of settle and mechanics.\n\n",
    );
    md.push_str(&tables::timings(summary).to_markdown());

    md.push_str("\n## Charts\n\n");
    if artifacts.charts.is_empty() {
        md.push_str("(none written)\n");
    }
    for c in &artifacts.charts {
        md.push_str(&format!(
            "### {}\n\n![{}]({})\n\n",
            c.label, c.label, c.path
        ));
    }

    md.push_str("## Recordings and run records\n\n");
    if artifacts.recordings.is_empty() {
        md.push_str("(none found beside this report)\n");
    } else {
        md.push_str(
            "MCAP files open in Foxglove (topic `/particles`, `foxglove.PointCloud`, coloured by \
             θ, and the bed and wall on `/scene`); `.pvd` series open in ParaView (point arrays \
             radius, theta, friction, seepage_force, velocity, pressure_head, suction_stress, \
             displacement; the bed and wall in a `.vtp` beside the series).\n\n",
        );
    }
    for r in &artifacts.recordings {
        md.push_str(&format!("- [{}]({})\n", r.label, r.path));
    }

    if !summary.notes.is_empty() {
        md.push_str("\n## Undefined values\n\n");
        for n in &summary.notes {
            md.push_str(&format!("- {n}\n"));
        }
    }
    md
}

/// The models ranked by how close their wall rise (as a fraction of the start) comes to
/// the field's, |error| smallest first, this run's beside the paper's; `None` when fewer
/// than two of this run's models have an error.
pub fn ranking_text(ep: &EarthPressure) -> Option<String> {
    let ranked = |error: &dyn Fn(&ModelPressure) -> Option<f64>| {
        let mut r: Vec<(ModelVariant, f64)> = ep
            .models
            .iter()
            .filter_map(|m| Some((m.name, error(m)?)))
            .collect();
        r.sort_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
        r
    };
    let ours = ranked(&|m| m.rise_relative_error_pct);
    if ours.len() < 2 {
        return None;
    }
    let paper = ranked(&|m| m.paper.and_then(|p| p.rise_relative_error_pct));
    let words = |r: &[(ModelVariant, f64)]| {
        r.iter()
            .map(|(m, e)| format!("{m} ({e:+.1} %)"))
            .collect::<Vec<_>>()
            .join(" < ")
    };
    let order = |r: &[(ModelVariant, f64)]| r.iter().map(|x| x.0).collect::<Vec<_>>();
    let mut text = format!(
        "Ranking by the error on the rise (closest to the field's first): this run {}",
        words(&ours)
    );
    if paper.len() >= 2 {
        let same = order(&ours) == order(&paper);
        text.push_str(&format!(
            "; the paper {}. {}",
            words(&paper),
            if same {
                "The same order."
            } else {
                "A different order: the errors above say by how much."
            }
        ));
    } else {
        text.push('.');
    }
    Some(text)
}

/// `## Factor of safety`: one row per assessed state of every run that computed it.
fn fs_section(md: &mut String, summary: &Summary) {
    let runs: Vec<_> = summary
        .runs
        .iter()
        .filter_map(|r| Some((r, r.stability.as_ref()?)))
        .collect();
    if runs.is_empty() {
        return;
    }
    md.push_str("\n## Factor of safety\n\n");
    md.push_str(&format!(
        "Strength reduction on the recorded equilibrium states: {}. Beside it the \
         smallest infinite-slope FS over the plan columns on the same terrain and water \
         field (FS = tan φ'/tan β + (c' − Se·ψ·γw·tan φ')/(γ·Z·sin β·cos β)).\n\n",
        runs[0].1.criteria
    ));
    md.push_str(
        "| run | t (h) | FS (strength reduction) | bracket | trials | search (s) | \
         infinite slope, min |\n|---|---|---|---|---|---|---|\n",
    );
    let num = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.3}"));
    for (r, st) in &runs {
        for p in &st.points {
            md.push_str(&format!(
                "| {} / {} | {:.2} | {} | {}{} | {} | {:.1} | {} |\n",
                r.scenario,
                r.model,
                p.time_s / 3600.0,
                num(p.factor_of_safety),
                p.bracket,
                p.note
                    .as_ref()
                    .map_or(String::new(), |n| format!(": {}", n.replace('|', "/"))),
                p.trials,
                p.wall_s,
                num(p.infinite_slope_min),
            ));
        }
    }
}

/// `## Observed against simulated`: the readings and gauge rises of each comparison,
/// what matched nothing and why, and the chart when one is given (a path relative to
/// the page).
pub fn comparison_section(comparisons: &[Comparison], chart: Option<&str>) -> String {
    let mut md = String::from("## Observed against simulated\n\n");
    let Some(first) = comparisons.first() else {
        md.push_str("(no observations were given)\n");
        return md;
    };
    md.push_str(&format!("How: {}.\n\n", first.method));
    let mut sources: Vec<&str> = Vec::new();
    for c in comparisons {
        if !sources.contains(&c.source.as_str()) {
            sources.push(&c.source);
        }
    }
    for s in sources {
        md.push_str(&format!("- Observations: {s}\n"));
    }
    md.push('\n');
    if comparisons.iter().any(|c| !c.series.is_empty()) {
        md.push_str("### Readings\n\n");
        md.push_str(&tables::comparison_readings(comparisons).to_markdown());
        md.push('\n');
        for c in comparisons {
            for s in &c.series {
                if let Some(m) = s.mean_abs_relative_error_pct {
                    md.push_str(&format!(
                        "- {} / {}, `{}`: mean |error| {m:.2} %\n",
                        c.scenario, c.model, s.name
                    ));
                }
            }
        }
        md.push('\n');
    }
    if comparisons.iter().any(|c| !c.rises.is_empty()) {
        md.push_str("### Gauge rises\n\n");
        md.push_str(&tables::comparison_rises(comparisons).to_markdown());
        md.push('\n');
        for c in comparisons {
            for r in &c.rises {
                if let Some(n) = &r.note {
                    md.push_str(&format!(
                        "- {} / {}, `{}`: {n}\n",
                        c.scenario, c.model, r.gauge
                    ));
                }
            }
        }
        md.push('\n');
    }
    let unmatched: Vec<String> = comparisons
        .iter()
        .flat_map(|c| {
            c.unmatched.iter().map(move |u| {
                format!(
                    "- `{}` ({}), in {} / {}: {}\n",
                    u.name,
                    u.quantity.label(),
                    c.scenario,
                    c.model,
                    u.reason
                )
            })
        })
        .collect();
    if !unmatched.is_empty() {
        md.push_str("### Observed but not compared\n\n");
        md.push_str(&unmatched.concat());
        md.push('\n');
    }
    if let Some(path) = chart {
        md.push_str(&format!("![Observed against simulated]({path})\n\n"));
    }
    md
}
