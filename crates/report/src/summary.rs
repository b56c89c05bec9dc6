//! `summary.json`: the runs set beside the paper's Table 2 and Table 3.
//!
//! **Water content (Table 2).** For each monitoring point k the April run's sensor
//! named k (the digits of its name) gives `simulated_pct = 100 θ_k(t_end)`, θ at the
//! last record time. The relative error is the paper's (note under its Table 2):
//!
//! e = (simulated − field) / field × 100 %,
//!
//! signed (the paper prints magnitudes). The same formula applied to the paper's own
//! simulated value is `paper_relative_error_pct`, beside the printed one.
//!
//! **Earth pressure (Table 3).** The run's wall pressure is in Pa; the paper's is in an
//! unstated unit, so the rise is compared as a fraction of the start value:
//!
//! - start p₀ = the value at t = 0 (the first record, which must be at t = 0);
//! - peak p̂ = max p(t) over the records with t > 0;
//! - rise = p̂ − p₀, rise fraction f = (p̂ − p₀)/p₀;
//! - `rise_relative_error_pct` = (f_sim − f_field)/f_field × 100 %.
//!
//! The paper's own error is on the rise itself, (rise_sim − rise_field)/rise_field; for
//! its models it is given beside (`paper.difference_relative_error_pct`) with the same
//! fraction measure (`paper.rise_relative_error_pct`).
//!
//! **The same runs as observations.** [`Summary::comparisons`] sets the April run beside
//! Table 2 and Fig. 4 and each May run beside Table 3 through the generic comparison of
//! [`crate::comparison`] ([`NanpingObservations`]); its rise-fraction error of a May
//! run is the `rise_relative_error_pct` above, reached by the same formulas.
//!
//! **Undefined values.** A division by a zero (or non-finite) reference, an empty
//! series, a record with no wall, or a missing sensor gives `null` in the JSON and a line
//! in `notes` saying why; never NaN.

use scenario::movement::SlopeFailure;
use scenario::record::{MassBalanceRecord, RelaxRecord, RunRecord, Timings};
use scenario::schema::ModelVariant;
use serde::{Deserialize, Serialize};

use crate::comparison::{compare, Comparison};
use crate::error::{ReportError, StartPeakError};
use crate::observations::NanpingObservations;
use crate::paper_data::{table2_printed_error_pct, table3_printed_error_pct, PaperData};

/// The models of the paper's Table 3, in its order.
pub const MODELS: [ModelVariant; 3] = ModelVariant::ALL;

/// (simulated − reference)/reference × 100 %, `None` when the reference is zero or
/// either value is not finite.
pub fn relative_error_pct(simulated: f64, reference: f64) -> Option<f64> {
    if !simulated.is_finite() || !reference.is_finite() || reference == 0.0 {
        return None;
    }
    let e = (simulated - reference) / reference * 100.0;
    e.is_finite().then_some(e)
}

/// (peak − start)/start, `None` when start is zero or a value is not finite.
pub fn rise_fraction(start: f64, peak: f64) -> Option<f64> {
    if !start.is_finite() || !peak.is_finite() || start == 0.0 {
        return None;
    }
    let f = (peak - start) / start;
    f.is_finite().then_some(f)
}

/// Start (value at t = 0) and peak (max over t > 0) of a series, or why they are
/// undefined.
pub fn start_and_peak(times_s: &[f64], values: &[f64]) -> Result<(f64, f64), StartPeakError> {
    if times_s.len() != values.len() {
        return Err(StartPeakError::LengthMismatch {
            times: times_s.len(),
            values: values.len(),
        });
    }
    let (Some(&t0), Some(&p0)) = (times_s.first(), values.first()) else {
        return Err(StartPeakError::Empty);
    };
    if t0.abs() > 1e-9 {
        return Err(StartPeakError::FirstNotAtZero { time_s: t0 });
    }
    if !p0.is_finite() {
        return Err(StartPeakError::StartNotFinite { value: p0 });
    }
    let mut peak: Option<f64> = None;
    for (&t, &v) in times_s.iter().zip(values) {
        if t <= 0.0 {
            continue;
        }
        if !v.is_finite() {
            return Err(StartPeakError::NotFinite {
                time_s: t,
                value: v,
            });
        }
        peak = Some(peak.map_or(v, |p| p.max(v)));
    }
    let peak = peak.ok_or(StartPeakError::NoneAfterStart)?;
    Ok((p0, peak))
}

/// One monitoring point of Table 2, in percent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WaterContentPoint {
    /// Monitoring point, 1–7.
    pub point: u32,
    /// The run's sensor read for this point, if one matched.
    pub sensor: Option<String>,
    /// Initial water content (the paper's Fig. 4), %.
    pub initial_pct: f64,
    /// Field monitoring at the end of the rain, %.
    pub field_pct: f64,
    /// The paper's simulation at the end of the rain, %.
    pub paper_pct: f64,
    /// The run's sensor at t = 0, % (should be close to `initial_pct`).
    pub simulated_initial_pct: Option<f64>,
    /// The run's sensor at the last record, %.
    pub simulated_pct: Option<f64>,
    /// (simulated − field)/field × 100, %.
    pub relative_error_pct: Option<f64>,
    /// (paper − field)/field × 100, %, recomputed from the table.
    pub paper_relative_error_pct: Option<f64>,
    /// The paper's printed error (a magnitude), %.
    pub paper_printed_error_pct: Option<f64>,
}

/// The monitored wall pressure of Table 3 (the paper's unit, not stated).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FieldPressure {
    /// At the start of the rain.
    pub start: f64,
    /// Peak.
    pub peak: f64,
    /// peak − start, as printed.
    pub rise: f64,
    /// (peak − start)/start.
    pub rise_fraction: Option<f64>,
}

/// The paper's simulation of one model, from Table 3.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PaperModelPressure {
    /// Start value.
    pub start: f64,
    /// Peak value.
    pub peak: f64,
    /// peak − start, as printed.
    pub rise: f64,
    /// (peak − start)/start.
    pub rise_fraction: Option<f64>,
    /// (f_paper − f_field)/f_field × 100, % — the measure used for the runs.
    pub rise_relative_error_pct: Option<f64>,
    /// (rise_paper − rise_field)/rise_field × 100, % — the paper's own measure.
    pub difference_relative_error_pct: Option<f64>,
    /// The paper's printed error (a magnitude), %.
    pub printed_error_pct: Option<f64>,
}

/// One model's wall pressure from a May run, Pa, and the paper's beside it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelPressure {
    /// The record's `model`, written `proposed`, `saturated_water_content` or
    /// `seepage_force`.
    #[serde(with = "scenario::schema::model_record_name")]
    pub name: ModelVariant,
    /// The run's scenario name.
    pub scenario: String,
    /// Pressure at t = 0, Pa.
    pub start: Option<f64>,
    /// Largest pressure after t = 0, Pa.
    pub peak: Option<f64>,
    /// peak − start, Pa.
    pub rise: Option<f64>,
    /// (peak − start)/start.
    pub rise_fraction: Option<f64>,
    /// (f_sim − f_field)/f_field × 100, %.
    pub rise_relative_error_pct: Option<f64>,
    /// The paper's simulation of the same model, if Table 3 has it.
    pub paper: Option<PaperModelPressure>,
}

/// Table 3 beside the runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EarthPressure {
    /// How the runs are compared with the field (units and measure), in words.
    pub comparison: String,
    /// The monitored series.
    pub field: FieldPressure,
    /// One entry per May run, in the order given.
    pub models: Vec<ModelPressure>,
}

/// The water balance of the April run, m³.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassBalance {
    /// Rain that fell on the body, m³.
    pub rain_in_m3: f64,
    /// Change of the water stored in the body, m³.
    pub storage_change_m3: f64,
    /// Rain that could not infiltrate, m³.
    pub runoff_m3: f64,
    /// Water out through boundary nodes, m³.
    pub boundary_out_m3: f64,
    /// |rain − storage − runoff − out| / max(rain, storage).
    pub closure_relative: f64,
}

impl From<MassBalanceRecord> for MassBalance {
    fn from(m: MassBalanceRecord) -> Self {
        MassBalance {
            rain_in_m3: m.rain_in_m3,
            storage_change_m3: m.storage_change_m3,
            runoff_m3: m.runoff_m3,
            boundary_out_m3: m.boundary_out_m3,
            closure_relative: m.closure_relative,
        }
    }
}

/// What each run was and how it went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The scenario's name.
    pub scenario: String,
    /// The model variant, written as its record name.
    #[serde(with = "scenario::schema::model_record_name")]
    pub model: ModelVariant,
    /// Particles.
    pub particles: usize,
    /// Porosity of the packing.
    pub porosity: f64,
    /// Record times.
    pub records: usize,
    /// Last record time, s from the start of the rain.
    pub duration_s: f64,
    /// Settle and every relaxation reached the ratio target.
    pub equilibrium_reached: bool,
    /// The settle reached the ratio target.
    pub settle_reached: bool,
    /// Relaxations after the coupling intervals.
    pub relaxations: usize,
    /// Of those, how many did not reach the ratio target.
    pub relaxations_not_reached: usize,
    /// The most particles still moving faster than 1 cm/s at the end of any
    /// relaxation (scenario's `MOVING_SPEED_M_PER_S`).
    #[serde(default)]
    pub most_moving_particles: usize,
    /// The most loose grains (not joined to the bed by intact bonds) at the end of any
    /// relaxation.
    #[serde(default)]
    pub most_loose_particles: usize,
    /// The most loose grains still moving faster than 1 cm/s at the end of any
    /// relaxation.
    #[serde(default)]
    pub most_loose_moving: usize,
    /// Particles whose friction law was clamped at the last update.
    pub friction_clamped: usize,
    /// The caller stopped the run before the end of its event (the series stop there).
    pub stopped_early: bool,
    /// Why the run ended early when its mechanics became unstable (the series stop at
    /// the last good state); `None` for a run that reached its end.
    pub failure: Option<String>,
    /// The water balance, m³.
    pub mass_balance: MassBalanceRecord,
    /// Wall-clock time per stage, s.
    pub timings: Timings,
    /// What the run assumed, in words.
    pub assumptions: Vec<String>,
    /// The factor of safety on its recorded states, when the run computed it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stability: Option<StabilitySummary>,
    /// The slide, when the slope failed under the rain by the scenario's criterion
    /// (scenario `movement.rs`): when, how much moved and from where.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slope_failure: Option<SlopeFailure>,
}

/// The factor of safety of one recorded state, in brief.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FsSummaryPoint {
    /// Record time, s from the start of the rain.
    pub time_s: f64,
    /// The strength-reduction FS, `null` when the bracket did not hold it or the state
    /// was not in equilibrium (see `bracket` and `note`).
    pub factor_of_safety: Option<f64>,
    /// `held`, `fails_at_lowest`, `holds_at_highest`, `not_in_equilibrium`, `unstable`.
    pub bracket: String,
    /// The largest factor seen to hold.
    pub highest_holding: Option<f64>,
    /// The smallest factor seen to fail.
    pub lowest_failing: Option<f64>,
    /// Trials of the search.
    pub trials: usize,
    /// Wall-clock time of the search, s.
    pub wall_s: f64,
    /// The smallest infinite-slope FS over the columns.
    pub infinite_slope_min: Option<f64>,
    /// Why there is no FS, when there is none.
    pub note: Option<String>,
}

/// The factor of safety through one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilitySummary {
    /// `start_and_end` or `every_interval`.
    pub schedule: String,
    /// The failure criteria of the strength reduction, in words.
    pub criteria: String,
    /// The assessed states in time order (the first is the start of the event, the last
    /// its end unless the run stopped early).
    pub points: Vec<FsSummaryPoint>,
}

impl StabilitySummary {
    /// The summary of a run's stability record.
    pub fn of(s: &scenario::record::StabilityRecord) -> Self {
        StabilitySummary {
            schedule: s.schedule.clone(),
            criteria: s.criteria.clone(),
            points: s
                .points
                .iter()
                .map(|p| FsSummaryPoint {
                    time_s: p.time_s,
                    factor_of_safety: p.factor_of_safety,
                    bracket: p.bracket.clone(),
                    highest_holding: p.highest_holding,
                    lowest_failing: p.lowest_failing,
                    trials: p.trials.len(),
                    wall_s: p.wall_s,
                    infinite_slope_min: p.infinite_slope_min,
                    note: p.note.clone(),
                })
                .collect(),
        }
    }
}

impl RunSummary {
    /// The summary of one record.
    pub fn of(r: &RunRecord) -> Self {
        let most =
            |count: fn(&RelaxRecord) -> usize| r.relaxations.iter().map(count).max().unwrap_or(0);
        RunSummary {
            scenario: r.scenario.clone(),
            model: r.model,
            particles: r.particles,
            porosity: r.porosity,
            records: r.times_s.len(),
            duration_s: r.times_s.last().copied().unwrap_or(0.0),
            equilibrium_reached: r.equilibrium_reached,
            settle_reached: r.settle.reached,
            relaxations: r.relaxations.len(),
            relaxations_not_reached: r.relaxations.iter().filter(|x| !x.reached).count(),
            most_moving_particles: most(|x| x.moving_particles),
            most_loose_particles: most(|x| x.loose_particles),
            most_loose_moving: most(|x| x.loose_moving),
            friction_clamped: r.friction_clamped,
            stopped_early: r.stopped_early,
            failure: r.failure.clone(),
            mass_balance: r.mass_balance,
            timings: r.timings,
            assumptions: r.assumptions.clone(),
            stability: r.stability.as_ref().map(StabilitySummary::of),
            slope_failure: r.movement.failure,
        }
    }
}

/// The content of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Particles of the April run.
    pub particles: usize,
    /// Wall-clock seconds of the whole validation, s (given by the caller).
    pub wall_seconds: f64,
    /// Table 2 beside the April run.
    pub water_content: Vec<WaterContentPoint>,
    /// Table 3 beside the May runs.
    pub earth_pressure: EarthPressure,
    /// The April run's water balance, m³.
    pub mass_balance: MassBalance,
    /// True when every run (April and May) reached equilibrium at every step.
    pub equilibrium_reached: bool,
    /// Number of runs that ended in a mechanical failure ([`RunSummary::failure`]).
    pub failed_runs: usize,
    /// Every run: equilibrium, timings, water balance, assumptions.
    pub runs: Vec<RunSummary>,
    /// Why a value is `null`, one line each.
    pub notes: Vec<String>,
    /// The runs beside the paper's tables taken as observations
    /// ([`crate::comparison`]): the April run against Table 2 and Fig. 4
    /// ([`NanpingObservations::table2`]), each May run against Table 3
    /// ([`NanpingObservations::table3`]).
    #[serde(default)]
    pub comparisons: Vec<Comparison>,
}

/// The sensor of a record matching monitoring point `point`: the one whose name's
/// digits read as `point` ("1", "No. 1", "sensor 1").
fn sensor_for_point(r: &RunRecord, point: u32) -> Option<&scenario::record::SensorSeries> {
    r.sensors.iter().find(|s| {
        let digits: String = s.name.chars().filter(char::is_ascii_digit).collect();
        digits.parse::<u32>().ok() == Some(point)
    })
}

fn fraction_measure_note() -> String {
    "the run's wall pressure is in Pa and the paper's unit is not stated, so the rise is \
     compared as a fraction of the start value: f = (peak − start)/start, start = the value \
     at t = 0, peak = the largest value after t = 0; rise_relative_error_pct = \
     (f_sim − f_field)/f_field × 100. The paper's own error is on the rise itself, \
     (rise_sim − rise_field)/rise_field × 100, shown for its models beside."
        .to_string()
}

/// Builds the summary from the April run (proposed model; Table 2), the May runs (one
/// per model; Table 3), the paper's tables and the validation's wall time in seconds.
///
/// Fails only on a `wall_seconds` that is negative or not finite; missing or degenerate
/// data gives `null` values with a line in [`Summary::notes`].
pub fn build_summary(
    april: &RunRecord,
    may: &[RunRecord],
    paper: &PaperData,
    wall_seconds: f64,
) -> Result<Summary, ReportError> {
    if !wall_seconds.is_finite() || wall_seconds < 0.0 {
        return Err(ReportError::Input {
            what: "wall_seconds".into(),
            message: format!("{wall_seconds} is not a duration ≥ 0 s: pass the measured time"),
        });
    }
    let mut notes = Vec::new();

    let mut water_content = Vec::with_capacity(paper.table2.len());
    for row in &paper.table2 {
        let sensor = sensor_for_point(april, row.point);
        let (sim0, sim_end) = match sensor {
            None => {
                notes.push(format!(
                    "point {}: the April run `{}` has no sensor named {}; simulated value undefined",
                    row.point, april.scenario, row.point
                ));
                (None, None)
            }
            Some(s) => {
                let first = s.theta.first().copied().filter(|v| v.is_finite());
                let last = s.theta.last().copied().filter(|v| v.is_finite());
                if last.is_none() {
                    notes.push(format!(
                        "point {}: sensor `{}` has {}; simulated value undefined",
                        row.point,
                        s.name,
                        if s.theta.is_empty() {
                            "no readings".to_string()
                        } else {
                            "a non-finite last reading".to_string()
                        }
                    ));
                }
                (first.map(|v| 100.0 * v), last.map(|v| 100.0 * v))
            }
        };
        let err = sim_end.and_then(|s| relative_error_pct(s, row.field_pct));
        if sim_end.is_some() && err.is_none() {
            notes.push(format!(
                "point {}: field value {} % makes the relative error undefined",
                row.point, row.field_pct
            ));
        }
        water_content.push(WaterContentPoint {
            point: row.point,
            sensor: sensor.map(|s| s.name.clone()),
            initial_pct: row.initial_pct,
            field_pct: row.field_pct,
            paper_pct: row.paper_pct,
            simulated_initial_pct: sim0,
            simulated_pct: sim_end,
            relative_error_pct: err,
            paper_relative_error_pct: relative_error_pct(row.paper_pct, row.field_pct),
            paper_printed_error_pct: table2_printed_error_pct(row.point),
        });
    }

    let f = &paper.table3.field;
    let field = FieldPressure {
        start: f.start,
        peak: f.peak,
        rise: f.rise,
        rise_fraction: rise_fraction(f.start, f.peak),
    };
    if field.rise_fraction.is_none() {
        notes.push("Table 3 field start is 0: the rise fraction is undefined".into());
    }
    let field_frac = field.rise_fraction;
    if may.is_empty() {
        notes.push("no May runs were given: Table 3 has no simulated rows".into());
    }
    let mut models = Vec::with_capacity(may.len());
    for r in may {
        let (start, peak) = match &r.wall {
            None => {
                notes.push(format!(
                    "{} ({}): the record has no wall gauge; pressure undefined",
                    r.model, r.scenario
                ));
                (None, None)
            }
            Some(w) => match start_and_peak(&r.times_s, &w.pressure_pa) {
                Ok((s, p)) => (Some(s), Some(p)),
                Err(why) => {
                    notes.push(format!(
                        "{} ({}): wall `{}`: {why}; pressure undefined",
                        r.model, r.scenario, w.name
                    ));
                    (None, None)
                }
            },
        };
        let frac = start.zip(peak).and_then(|(s, p)| rise_fraction(s, p));
        if start.is_some() && frac.is_none() {
            notes.push(format!(
                "{} ({}): start pressure 0 Pa makes the rise fraction undefined",
                r.model, r.scenario
            ));
        }
        let err = frac
            .zip(field_frac)
            .and_then(|(s, fl)| relative_error_pct(s, fl));
        let paper_row = paper.table3.model(r.model).map(|p| {
            let pf = rise_fraction(p.start, p.peak);
            PaperModelPressure {
                start: p.start,
                peak: p.peak,
                rise: p.rise,
                rise_fraction: pf,
                rise_relative_error_pct: pf
                    .zip(field_frac)
                    .and_then(|(a, b)| relative_error_pct(a, b)),
                difference_relative_error_pct: relative_error_pct(p.rise, f.rise),
                printed_error_pct: table3_printed_error_pct(r.model),
            }
        });
        if paper_row.is_none() {
            notes.push(format!(
                "model `{}` is not in Table 3 (rows: {}): no paper values beside it",
                r.model,
                paper
                    .table3
                    .models
                    .iter()
                    .map(|(n, _)| n.record_name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        models.push(ModelPressure {
            name: r.model,
            scenario: r.scenario.clone(),
            start,
            peak,
            rise: start.zip(peak).map(|(s, p)| p - s),
            rise_fraction: frac,
            rise_relative_error_pct: err,
            paper: paper_row,
        });
    }

    let mut runs = vec![RunSummary::of(april)];
    runs.extend(may.iter().map(RunSummary::of));
    for r in &runs {
        if let Some(why) = &r.failure {
            notes.push(format!(
                "{} ({}): FAILED at t = {} s: {why}; its values are those of the last good state",
                r.model, r.scenario, r.duration_s
            ));
        }
    }
    for r in runs.iter().filter(|r| r.stopped_early) {
        notes.push(format!(
            "{} ({}): stopped before the end of its event, at t = {} s; its values are those of that time",
            r.model, r.scenario, r.duration_s
        ));
    }
    let equilibrium_reached = runs.iter().all(|r| r.equilibrium_reached);
    let failed_runs = runs.iter().filter(|r| r.failure.is_some()).count();

    let table3 = NanpingObservations::table3(paper);
    let mut comparisons = vec![compare(april, &NanpingObservations::table2(paper))];
    comparisons.extend(may.iter().map(|r| compare(r, &table3)));

    Ok(Summary {
        particles: april.particles,
        wall_seconds,
        water_content,
        earth_pressure: EarthPressure {
            comparison: fraction_measure_note(),
            field,
            models,
        },
        mass_balance: april.mass_balance.into(),
        equilibrium_reached,
        failed_runs,
        runs,
        notes,
        comparisons,
    })
}

impl Summary {
    /// The summary as pretty-printed JSON (`null` for undefined values).
    pub fn to_json(&self) -> String {
        // Serialising plain data with finite floats and string keys cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}
