//! Observed readings beside a run: any [`Observations`] against any run's record.
//!
//! **Matching.** An observed water-content series is matched by name (exactly) with a
//! sensor of the run; an observed pressure series or rise with the run's wall gauge, by
//! its name. What matches nothing is listed in [`Comparison::unmatched`] with the
//! reason, never dropped.
//!
//! **The simulated value at an observed time** is read from the run's record times
//! t₀ < t₁ < … < tₙ: within [`TIME_TOLERANCE_S`] of a record time, that record's value;
//! between tₖ and tₖ₊₁, linear interpolation
//!
//! v(t) = vₖ + (t − tₖ)/(tₖ₊₁ − tₖ) · (vₖ₊₁ − vₖ);
//!
//! before t₀ or after tₙ (beyond the tolerance), none: the point is kept, with no
//! simulated value and a note saying it lies outside the run ([`Sampled`]). A run
//! stopped early therefore leaves its later readings uncompared, and says so.
//!
//! **Errors**, as the paper defines them (note under its Table 2), signed:
//!
//! - per reading, e = (simulated − observed)/observed × 100 %, in the quantity's unit
//!   (θ as a fraction, pressure in Pa); none for a pressure whose unit is not stated;
//! - per gauge rise (start s at the rise's start time, peak p̂ the largest value after
//!   it within its window, the window's end included; the simulated start and peak are
//!   taken from the run the same way, the peak over the record times in the window and
//!   the value at its end): the paper's error on the rise (Table 3),
//!   (rise_sim − rise_obs)/rise_obs × 100 % with rise = p̂ − s, when both are in Pa; and
//!   on the rise as a fraction of the start, f = (p̂ − s)/s,
//!   (f_sim − f_obs)/f_obs × 100 %, which needs no common unit.
//!
//! A zero or non-finite reference, or a simulated value that is not finite, gives no
//! error and a note; never NaN.

use scenario::record::RunRecord;
use scenario::schema::ModelVariant;
use serde::{Deserialize, Serialize};

use crate::error::{NoMatch, StartPeakError};
use crate::observations::{Observations, ObservedRise, ObservedSeries, Quantity};
use crate::summary::{relative_error_pct, rise_fraction};

/// Two times closer than this are the same time, s (observed times are written to far
/// fewer digits; record times are sums of intervals).
pub const TIME_TOLERANCE_S: f64 = 1e-6;

/// A recorded series read at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sampled {
    /// The value: a record's own, or interpolated between two.
    Value(f64),
    /// The time is before the first record (at `first_s`, s).
    BeforeRun {
        /// The first record time, s.
        first_s: f64,
    },
    /// The time is after the last record (at `last_s`, s).
    AfterRun {
        /// The last record time, s.
        last_s: f64,
    },
    /// A record used is NaN or infinite.
    NotFinite,
    /// The series has no records.
    NoRecords,
}

/// Reads the recorded series (`times_s` ascending, `values` beside them; the shorter
/// length counts) at `t_s`, as the module doc says.
pub fn sample(times_s: &[f64], values: &[f64], t_s: f64) -> Sampled {
    let n = times_s.len().min(values.len());
    if n == 0 {
        return Sampled::NoRecords;
    }
    let (times, values) = (&times_s[..n], &values[..n]);
    let finite = |v: f64| {
        if v.is_finite() {
            Sampled::Value(v)
        } else {
            Sampled::NotFinite
        }
    };
    if t_s < times[0] - TIME_TOLERANCE_S {
        return Sampled::BeforeRun { first_s: times[0] };
    }
    if t_s > times[n - 1] + TIME_TOLERANCE_S {
        return Sampled::AfterRun {
            last_s: times[n - 1],
        };
    }
    // The first record not before t − tolerance.
    let k = times.partition_point(|&t| t < t_s - TIME_TOLERANCE_S);
    if k < n && (times[k] - t_s).abs() <= TIME_TOLERANCE_S {
        return finite(values[k]);
    }
    if k == 0 || k >= n {
        // Unreachable after the range checks; kept total rather than panicking.
        return Sampled::NotFinite;
    }
    let (ta, tb, va, vb) = (times[k - 1], times[k], values[k - 1], values[k]);
    if !va.is_finite() || !vb.is_finite() {
        return Sampled::NotFinite;
    }
    finite(va + (t_s - ta) / (tb - ta) * (vb - va))
}

impl Sampled {
    /// The value, if there is one.
    pub fn value(self) -> Option<f64> {
        match self {
            Sampled::Value(v) => Some(v),
            _ => None,
        }
    }

    /// Why there is no value, in words, at `t_s`.
    pub(crate) fn why_not(self, t_s: f64) -> Option<String> {
        match self {
            Sampled::Value(_) => None,
            Sampled::BeforeRun { first_s } => Some(format!(
                "t = {t_s} s is before the run's first record (t = {first_s} s): outside the run"
            )),
            Sampled::AfterRun { last_s } => Some(format!(
                "t = {t_s} s is after the run's last record (t = {last_s} s): outside the run"
            )),
            Sampled::NotFinite => Some(format!("the run's value around t = {t_s} s is not finite")),
            Sampled::NoRecords => Some("the run recorded no values".to_string()),
        }
    }
}

/// What an observed name was matched with in the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MatchedTo {
    /// A moisture sensor (θ, fraction).
    Sensor,
    /// The wall gauge (earth pressure, Pa).
    WallGauge,
}

/// One observed reading beside the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointComparison {
    /// Time, s from the start of the run.
    pub time_s: f64,
    /// The observed value, in the series' quantity.
    pub observed: f64,
    /// The run's value at that time (θ as a fraction, pressure in Pa).
    pub simulated: Option<f64>,
    /// (simulated − observed)/observed × 100, %.
    pub relative_error_pct: Option<f64>,
    /// Why `simulated` or the error is missing, when one is.
    pub note: Option<String>,
}

/// One observed series beside the run's series of the same name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesComparison {
    /// The sensor's or gauge's name.
    pub name: String,
    /// What the observed values measure.
    pub quantity: Quantity,
    /// What it was matched with.
    pub matched_to: MatchedTo,
    /// Every observed reading, in time order.
    pub points: Vec<PointComparison>,
    /// Mean of |relative error| over the readings that have one, %.
    pub mean_abs_relative_error_pct: Option<f64>,
}

/// One gauge rise beside the run's wall gauge over the same window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RiseComparison {
    /// The gauge's name.
    pub gauge: String,
    /// What the observed values measure.
    pub quantity: Quantity,
    /// Time of the start, s.
    pub start_time_s: f64,
    /// End of the window, s (the run's last record when the observation gives none).
    pub end_time_s: f64,
    /// Observed start.
    pub observed_start: f64,
    /// Observed peak.
    pub observed_peak: f64,
    /// Observed peak − start.
    pub observed_rise: f64,
    /// Observed (peak − start)/start.
    pub observed_rise_fraction: Option<f64>,
    /// The run's start, Pa.
    pub simulated_start: Option<f64>,
    /// The run's peak in the window, Pa.
    pub simulated_peak: Option<f64>,
    /// The run's peak − start, Pa.
    pub simulated_rise: Option<f64>,
    /// The run's (peak − start)/start.
    pub simulated_rise_fraction: Option<f64>,
    /// The paper's error on the rise, (rise_sim − rise_obs)/rise_obs × 100, %; only when
    /// the observed unit is Pa.
    pub rise_relative_error_pct: Option<f64>,
    /// (f_sim − f_obs)/f_obs × 100, %.
    pub rise_fraction_relative_error_pct: Option<f64>,
    /// Why a value is missing, when one is.
    pub note: Option<String>,
}

/// An observed name that matches nothing in the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Unmatched {
    /// The observed name.
    pub name: String,
    /// What its values measure.
    pub quantity: Quantity,
    /// Why it matches nothing, and what the run has.
    pub reason: String,
}

/// A run beside a site's observations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// The run's scenario.
    pub scenario: String,
    /// The run's model variant, written as its record name.
    #[serde(with = "scenario::schema::model_record_name")]
    pub model: ModelVariant,
    /// Where the observations come from.
    pub source: String,
    /// How the values are compared, in words.
    pub method: String,
    /// The matched series.
    pub series: Vec<SeriesComparison>,
    /// The matched gauge rises.
    pub rises: Vec<RiseComparison>,
    /// What matched nothing.
    pub unmatched: Vec<Unmatched>,
}

impl Comparison {
    /// The comparison as pretty-printed JSON (`null` for undefined values).
    pub fn to_json(&self) -> String {
        // Plain data with finite floats and string keys: serialising cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}

/// The comparison method in words, for the JSON and the report.
pub const METHOD: &str = "simulated value at each observed time: linear between record \
    times, none outside the run; error = (simulated − observed)/observed × 100 % (θ as a \
    fraction, pressure in Pa; none for a pressure whose unit is not stated); for a gauge's \
    rise (peak − start over the observed window) the paper's error on the rise, \
    (rise_sim − rise_obs)/rise_obs × 100 %, and the error on the rise as a fraction of the \
    start, (f_sim − f_obs)/f_obs × 100 %";

/// The run's series that an observed name and quantity match: (what, record times,
/// values), or why there is none.
pub fn simulated_series<'a>(
    rec: &'a RunRecord,
    name: &str,
    quantity: Quantity,
) -> Result<(MatchedTo, &'a [f64], &'a [f64]), NoMatch> {
    if quantity.is_pressure() {
        return match &rec.wall {
            Some(w) if w.name == name => Ok((
                MatchedTo::WallGauge,
                rec.times_s.as_slice(),
                w.pressure_pa.as_slice(),
            )),
            Some(w) => Err(NoMatch::OtherGauge {
                name: name.to_string(),
                gauge: w.name.clone(),
            }),
            None => Err(NoMatch::NoGauge {
                name: name.to_string(),
            }),
        };
    }
    match rec.sensors.iter().find(|s| s.name == name) {
        Some(s) => Ok((
            MatchedTo::Sensor,
            rec.times_s.as_slice(),
            s.theta.as_slice(),
        )),
        None => Err(NoMatch::NoSensor {
            name: name.to_string(),
            sensors: rec.sensors.iter().map(|s| s.name.clone()).collect(),
        }),
    }
}

fn compare_series(
    s: &ObservedSeries,
    matched_to: MatchedTo,
    times: &[f64],
    values: &[f64],
) -> SeriesComparison {
    let points: Vec<PointComparison> = s
        .points
        .iter()
        .map(|p| {
            let sampled = sample(times, values, p.time_s);
            let simulated = sampled.value();
            let mut note = sampled.why_not(p.time_s);
            let relative_error_pct = match simulated {
                Some(_) if s.quantity == Quantity::PressureUnstated => {
                    note = Some(
                        "the observed unit is not stated: compared only through the rise as a \
                         fraction of its start"
                            .into(),
                    );
                    None
                }
                Some(v) => {
                    let e = relative_error_pct(v, p.value);
                    if e.is_none() {
                        note = Some(format!(
                            "observed value {} makes the relative error undefined",
                            p.value
                        ));
                    }
                    e
                }
                None => None,
            };
            PointComparison {
                time_s: p.time_s,
                observed: p.value,
                simulated,
                relative_error_pct,
                note,
            }
        })
        .collect();
    let errors: Vec<f64> = points.iter().filter_map(|p| p.relative_error_pct).collect();
    SeriesComparison {
        name: s.name.clone(),
        quantity: s.quantity,
        matched_to,
        mean_abs_relative_error_pct: (!errors.is_empty())
            .then(|| errors.iter().map(|e| e.abs()).sum::<f64>() / errors.len() as f64),
        points,
    }
}

/// The run's start and peak over a window, or why they are undefined.
fn simulated_start_and_peak(
    times: &[f64],
    values: &[f64],
    start_s: f64,
    end_s: f64,
) -> Result<(f64, f64), StartPeakError> {
    let value_at = |time_s: f64| match sample(times, values, time_s) {
        Sampled::Value(v) => Ok(v),
        sampled => Err(StartPeakError::NotSampled { time_s, sampled }),
    };
    let start = value_at(start_s)?;
    let at_end = value_at(end_s)?;
    if end_s <= start_s + TIME_TOLERANCE_S {
        return Err(StartPeakError::EmptyWindow { start_s, end_s });
    }
    let mut peak = at_end;
    for (&t, &v) in times.iter().zip(values) {
        if t > start_s + TIME_TOLERANCE_S && t <= end_s + TIME_TOLERANCE_S {
            if !v.is_finite() {
                return Err(StartPeakError::RunValueNotFinite {
                    time_s: t,
                    value: v,
                });
            }
            peak = peak.max(v);
        }
    }
    Ok((start, peak))
}

fn compare_rise(r: &ObservedRise, times: &[f64], values: &[f64]) -> RiseComparison {
    let last = times
        .len()
        .min(values.len())
        .checked_sub(1)
        .map(|k| times[k]);
    let end_time_s = r.end_time_s.or(last).unwrap_or(r.start_time_s);
    let mut notes = Vec::new();
    let (sim_start, sim_peak) =
        match simulated_start_and_peak(times, values, r.start_time_s, end_time_s) {
            Ok((s, p)) => (Some(s), Some(p)),
            Err(why) => {
                notes.push(why.to_string());
                (None, None)
            }
        };
    let observed_rise_fraction = rise_fraction(r.start, r.peak);
    let simulated_rise_fraction = sim_start
        .zip(sim_peak)
        .and_then(|(s, p)| rise_fraction(s, p));
    let simulated_rise = sim_start.zip(sim_peak).map(|(s, p)| p - s);
    let observed_rise = r.peak - r.start;
    let rise_relative_error_pct = match r.quantity {
        Quantity::PressurePa => simulated_rise.and_then(|s| relative_error_pct(s, observed_rise)),
        _ => None,
    };
    if r.quantity == Quantity::PressureUnstated {
        notes.push(
            "the observed unit is not stated: the rise is compared as a fraction of its start"
                .into(),
        );
    } else if simulated_rise.is_some() && rise_relative_error_pct.is_none() {
        notes.push(format!(
            "an observed rise of {observed_rise} makes the error on the rise undefined"
        ));
    }
    let rise_fraction_relative_error_pct = simulated_rise_fraction
        .zip(observed_rise_fraction)
        .and_then(|(s, o)| relative_error_pct(s, o));
    if sim_start.is_some() && rise_fraction_relative_error_pct.is_none() {
        notes.push(
            "a start of 0 or no observed rise makes the error on the rise fraction undefined"
                .into(),
        );
    }
    RiseComparison {
        gauge: r.gauge.clone(),
        quantity: r.quantity,
        start_time_s: r.start_time_s,
        end_time_s,
        observed_start: r.start,
        observed_peak: r.peak,
        observed_rise,
        observed_rise_fraction,
        simulated_start: sim_start,
        simulated_peak: sim_peak,
        simulated_rise,
        simulated_rise_fraction,
        rise_relative_error_pct,
        rise_fraction_relative_error_pct,
        note: (!notes.is_empty()).then(|| notes.join("; ")),
    }
}

/// Sets the observations beside the run, as the module doc says.
pub fn compare(rec: &RunRecord, obs: &dyn Observations) -> Comparison {
    let mut series = Vec::new();
    let mut unmatched: Vec<Unmatched> = Vec::new();
    let mut not_matched = |name: &str, quantity: Quantity, reason: String| {
        if !unmatched
            .iter()
            .any(|u| u.name == name && u.quantity == quantity)
        {
            unmatched.push(Unmatched {
                name: name.to_string(),
                quantity,
                reason,
            });
        }
    };
    for s in obs.series() {
        match simulated_series(rec, &s.name, s.quantity) {
            Ok((to, times, values)) => series.push(compare_series(s, to, times, values)),
            Err(why) => not_matched(&s.name, s.quantity, why.to_string()),
        }
    }
    let mut rises = Vec::new();
    for r in obs.rises() {
        match simulated_series(rec, &r.gauge, r.quantity) {
            Ok((_, times, values)) => rises.push(compare_rise(&r, times, values)),
            Err(why) => not_matched(&r.gauge, r.quantity, why.to_string()),
        }
    }
    Comparison {
        scenario: rec.scenario.clone(),
        model: rec.model,
        source: obs.source(),
        method: METHOD.to_string(),
        series,
        rises,
        unmatched,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observations::{ObservedPoint, ObservedRise, ObservedSeries};
    use scenario::record::{SensorSeries, WallSeries};

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    /// Records at 0, 600, 1200, 1800 s: sensor `a` θ 0.10, 0.16, 0.22, 0.19; the wall
    /// `w` 1000, 1030, 1060, 1045 Pa.
    fn record() -> RunRecord {
        let relax = serde_json::json!({"reached": true, "steps": 1, "mean_ratio": 0.0,
                                       "max_ratio": 0.0});
        let mut r: RunRecord = serde_json::from_value(serde_json::json!({
            "scenario": "made up", "model": "proposed", "assumptions": [],
            "particles": 1, "porosity": 0.4, "bed_facets": 1, "settle": relax,
            "times_s": [0.0, 600.0, 1200.0, 1800.0],
            "rain_depth_m": [0.0, 0.001, 0.002, 0.003],
            "sensors": [], "wall": null, "relaxations": [relax, relax, relax],
            "equilibrium_reached": true, "mean_theta": [0.1, 0.1, 0.1, 0.1],
            "friction_clamped": 0,
            "mass_balance": {"rain_in_m3": 0.0, "storage_change_m3": 0.0, "runoff_m3": 0.0,
                             "boundary_out_m3": 0.0, "closure_relative": 0.0},
            "timings": {"build_s": 0.0, "settle_s": 0.0, "hydro_s": 0.0, "mechanics_s": 0.0,
                        "dem_neighbours_s": 0.0, "dem_contacts_s": 0.0, "dem_forces_s": 0.0,
                        "dem_integration_s": 0.0, "total_s": 0.0},
        }))
        .unwrap();
        r.sensors.push(SensorSeries {
            name: "a".into(),
            position_m: [0.0; 3],
            radius_m: 1.0,
            particles: 3,
            theta: vec![0.10, 0.16, 0.22, 0.19],
        });
        r.wall = Some(WallSeries {
            name: "w".into(),
            area_m2: 1.0,
            normal: [0.0, 1.0, 0.0],
            force_n: vec![[0.0; 3]; 4],
            pressure_pa: vec![1000.0, 1030.0, 1060.0, 1045.0],
        });
        r
    }

    struct Given(Vec<ObservedSeries>, Option<Vec<ObservedRise>>);

    impl Observations for Given {
        fn source(&self) -> String {
            "given".into()
        }
        fn series(&self) -> &[ObservedSeries] {
            &self.0
        }
        fn rises(&self) -> Vec<ObservedRise> {
            match &self.1 {
                Some(r) => r.clone(),
                None => crate::observations::rises_of_series(&self.0),
            }
        }
    }

    fn series(name: &str, quantity: Quantity, pts: &[(f64, f64)]) -> ObservedSeries {
        ObservedSeries {
            name: name.into(),
            quantity,
            points: pts
                .iter()
                .map(|&(time_s, value)| ObservedPoint { time_s, value })
                .collect(),
        }
    }

    #[test]
    fn sampling_interpolates_between_records_and_refuses_outside() {
        let t = [0.0, 600.0, 1200.0];
        let v = [0.10, 0.16, 0.22];
        // 900 s is halfway from 600 to 1200: 0.16 + 0.5 × 0.06 = 0.19.
        assert!(close(sample(&t, &v, 900.0).value().unwrap(), 0.19));
        // 150 s is a quarter of the first interval: 0.10 + 0.25 × 0.06 = 0.115.
        assert!(close(sample(&t, &v, 150.0).value().unwrap(), 0.115));
        // A record time gives the record's own value exactly, also within the tolerance.
        assert_eq!(sample(&t, &v, 1200.0), Sampled::Value(0.22));
        assert_eq!(sample(&t, &v, 1200.0 + 5e-7), Sampled::Value(0.22));
        assert_eq!(sample(&t, &v, -5e-7), Sampled::Value(0.10));
        assert_eq!(sample(&t, &v, 1200.1), Sampled::AfterRun { last_s: 1200.0 });
        assert_eq!(sample(&t, &v, -1.0), Sampled::BeforeRun { first_s: 0.0 });
        assert_eq!(sample(&[], &[], 0.0), Sampled::NoRecords);
        assert_eq!(sample(&t, &[0.1, f64::NAN, 0.2], 300.0), Sampled::NotFinite);
    }

    #[test]
    fn readings_get_the_interpolated_value_and_the_papers_error() {
        let obs = Given(
            vec![
                // 900 s: simulated 0.19 against 0.20 observed: (0.19 − 0.20)/0.20 = −5 %.
                // 1800 s: 0.19 against 0.19: 0 %. 2400 s: after the run.
                series(
                    "a",
                    Quantity::WaterContent,
                    &[(900.0, 0.20), (1800.0, 0.19), (2400.0, 0.2)],
                ),
                series("c", Quantity::WaterContent, &[(0.0, 0.1)]),
            ],
            Some(vec![]),
        );
        let c = compare(&record(), &obs);
        assert_eq!(c.series.len(), 1);
        let a = &c.series[0];
        assert_eq!(a.matched_to, MatchedTo::Sensor);
        assert!(close(a.points[0].simulated.unwrap(), 0.19));
        assert!(close(a.points[0].relative_error_pct.unwrap(), -5.0));
        assert_eq!(a.points[1].simulated, Some(0.19));
        assert_eq!(a.points[1].relative_error_pct, Some(0.0));
        assert_eq!(a.points[2].simulated, None);
        assert_eq!(
            a.points[2].note.as_deref(),
            Some("t = 2400 s is after the run's last record (t = 1800 s): outside the run")
        );
        // Mean of |−5| and |0|.
        assert!(close(a.mean_abs_relative_error_pct.unwrap(), 2.5));
        assert_eq!(
            c.unmatched,
            vec![Unmatched {
                name: "c".into(),
                quantity: Quantity::WaterContent,
                reason: "no sensor named `c` in the run (its sensors: a)".into(),
            }]
        );
    }

    #[test]
    fn a_gauge_rise_gets_the_papers_error_on_the_rise() {
        // Observed 1000 → peak 1050 Pa between 300 and 1500 s (rise 50 Pa, 5 %).
        // Simulated: start at 300 s = 1000 + 0.5 × 30 = 1015 Pa; peak over the window =
        // max(1030 at 600, 1060 at 1200, v(1500) = 1060 − 0.5 × 15 = 1052.5) = 1060 Pa;
        // rise 45 Pa: error (45 − 50)/50 = −10 %; fraction 45/1015 against 0.05.
        let obs = Given(
            vec![series(
                "w",
                Quantity::PressurePa,
                &[(300.0, 1000.0), (900.0, 1050.0), (1500.0, 1020.0)],
            )],
            None,
        );
        let c = compare(&record(), &obs);
        assert_eq!(c.series[0].matched_to, MatchedTo::WallGauge);
        // 900 s: 1045 Pa simulated against 1050: −0.476 %.
        assert!(close(c.series[0].points[1].simulated.unwrap(), 1045.0));
        assert!(close(
            c.series[0].points[1].relative_error_pct.unwrap(),
            (1045.0 - 1050.0) / 1050.0 * 100.0
        ));
        let r = &c.rises[0];
        assert_eq!((r.observed_start, r.observed_peak), (1000.0, 1050.0));
        assert_eq!(r.end_time_s, 1500.0);
        assert!(close(r.simulated_start.unwrap(), 1015.0));
        assert_eq!(r.simulated_peak, Some(1060.0));
        assert!(close(r.simulated_rise.unwrap(), 45.0));
        assert!(close(r.rise_relative_error_pct.unwrap(), -10.0));
        let f_sim = 45.0 / 1015.0;
        assert!(close(
            r.rise_fraction_relative_error_pct.unwrap(),
            (f_sim - 0.05) / 0.05 * 100.0
        ));
        assert_eq!(r.note, None);
    }

    #[test]
    fn an_unstated_unit_is_compared_only_as_a_fraction_of_its_start() {
        // Table 3's shape: start at 0, peak over the whole run. Simulated: 1000 → 1060 Pa,
        // f = 0.06; observed 4.0 → 4.1, f = 0.025: error (0.06 − 0.025)/0.025 = 140 %.
        let obs = Given(
            vec![],
            Some(vec![ObservedRise {
                gauge: "w".into(),
                quantity: Quantity::PressureUnstated,
                start_time_s: 0.0,
                end_time_s: None,
                start: 4.0,
                peak: 4.1,
            }]),
        );
        let c = compare(&record(), &obs);
        let r = &c.rises[0];
        assert_eq!(r.end_time_s, 1800.0);
        assert_eq!(r.simulated_start, Some(1000.0));
        assert_eq!(r.simulated_peak, Some(1060.0));
        assert_eq!(r.rise_relative_error_pct, None);
        let f_obs = (4.1 - 4.0) / 4.0;
        assert!(close(
            r.rise_fraction_relative_error_pct.unwrap(),
            (0.06 - f_obs) / f_obs * 100.0
        ));
        assert!(r.note.as_deref().unwrap().contains("unit is not stated"));
    }

    #[test]
    fn a_gauge_the_run_does_not_have_is_reported_once() {
        let obs = Given(
            vec![series(
                "east",
                Quantity::PressurePa,
                &[(0.0, 1.0), (60.0, 2.0)],
            )],
            None,
        );
        let c = compare(&record(), &obs);
        assert!(c.series.is_empty() && c.rises.is_empty());
        assert_eq!(c.unmatched.len(), 1);
        assert_eq!(
            c.unmatched[0].reason,
            "no wall gauge named `east` in the run (its gauge is `w`)"
        );
    }

    #[test]
    fn a_window_without_a_start_or_peak_says_why() {
        let t = [0.0, 600.0, 1200.0];
        let v = [1.0, 2.0, 3.0];
        let cases = [
            (
                simulated_start_and_peak(&t, &v, -60.0, 600.0),
                "t = -60 s is before the run's first record (t = 0 s): outside the run",
            ),
            (
                simulated_start_and_peak(&t, &v, 0.0, 1800.0),
                "t = 1800 s is after the run's last record (t = 1200 s): outside the run",
            ),
            (
                simulated_start_and_peak(&t, &v, 600.0, 600.0),
                "the window ends at t = 600 s, not after its start at t = 600 s",
            ),
            (
                simulated_start_and_peak(&t, &[1.0, f64::NAN, 3.0], 0.0, 1200.0),
                "the run's value at t = 600 s is NaN",
            ),
            (
                simulated_start_and_peak(&[], &[], 0.0, 1200.0),
                "the run recorded no values",
            ),
        ];
        for (got, want) in cases {
            assert_eq!(got.unwrap_err().to_string(), want);
        }
        // The start is the value at 0 s, 1; the peak over (0, 1200] s is 3.
        assert_eq!(
            simulated_start_and_peak(&t, &v, 0.0, 1200.0),
            Ok((1.0, 3.0))
        );
    }

    #[test]
    fn a_pressure_series_with_no_gauge_in_the_run_is_named() {
        let mut rec = record();
        rec.wall = None;
        assert_eq!(
            simulated_series(&rec, "w", Quantity::PressurePa).unwrap_err(),
            NoMatch::NoGauge { name: "w".into() }
        );
        assert_eq!(
            simulated_series(&rec, "w", Quantity::PressurePa)
                .unwrap_err()
                .to_string(),
            "no wall gauge named `w`: the run has no wall gauge"
        );
        rec.sensors.clear();
        assert_eq!(
            simulated_series(&rec, "a", Quantity::WaterContent)
                .unwrap_err()
                .to_string(),
            "no sensor named `a` in the run (its sensors: none)"
        );
    }
}
