//! A site's monitored readings, the field data a run is compared with
//! ([`crate::comparison`]): named moisture sensors and pressure gauges, each a series of
//! (time, value) readings in one [`Quantity`], and the rise of a gauge through an event
//! (its start and its peak).
//!
//! The [`Observations`] trait is the seam; the project uses two implementations:
//!
//! - [`NanpingObservations`]: the paper's tables for the reconstructed Nanping slope
//!   ([`crate::paper_data`]). [`NanpingObservations::table2`] is the 27 April 2022
//!   event: at each of the seven sensors (named `1`–`7`, as in
//!   `data/nanping/april27.ron`) the initial water content of the paper's Fig. 4 at
//!   t = 0 and the field value of Table 2 at the end of the rain,
//!   [`APRIL_27_RAIN_END_S`]. [`NanpingObservations::table3`] is the 12 May 2022 event:
//!   Table 3's monitored start and peak of the retaining-wall gauge (named
//!   [`NANPING_WALL_GAUGE`]), whose unit the paper does not state and whose peak it
//!   gives without a time: a rise over the whole run and no time series;
//! - [`crate::observed_csv::CsvObservations`]: a plain CSV a user brings, in the long
//!   format `sensor,time_s,value,unit` (one reading a row; the format and its checks are
//!   in [`crate::observed_csv`]).
//!
//! **Units.** Values are converted once on input ([`Unit::to_quantity`]) and held in the
//! quantity's own unit: volumetric water content θ as a fraction 0..1 (a file may write
//! percent), earth pressure in Pa (a file may write kPa), or a pressure in a unit the
//! source does not state, kept as read and compared only as a fraction of its start.
//!
//! **Rises.** A gauge's rise is its start value and its peak, the largest value after the
//! start, over a window of the event. By default ([`Observations::rises`]) every gauge
//! series gives one: the start is its first reading, the peak the largest later reading,
//! the window from the first to the last reading. A source that knows the peak but not
//! its time (the paper's Table 3) gives the rise directly.

use serde::{Deserialize, Serialize};

use crate::paper_data::PaperData;

/// What an observed series measures, and the unit its values are held in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Volumetric water content θ, a fraction 0..1; compared with a sensor of the run.
    WaterContent,
    /// Earth pressure, Pa; compared with the run's wall gauge.
    PressurePa,
    /// Earth pressure in a unit the source does not state; compared with the run's wall
    /// gauge only as a fraction of its start value.
    PressureUnstated,
}

impl Quantity {
    /// True for the pressures, which are compared with the run's wall gauge.
    pub fn is_pressure(self) -> bool {
        matches!(self, Quantity::PressurePa | Quantity::PressureUnstated)
    }

    /// The quantity and its unit in words, for tables and charts.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::WaterContent => "water content θ (fraction)",
            Quantity::PressurePa => "earth pressure (Pa)",
            Quantity::PressureUnstated => "earth pressure (unit not stated)",
        }
    }
}

/// The units an observed file may write, each converted once on input into its
/// [`Quantity`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// `fraction`: volumetric water content, 0..1.
    Fraction,
    /// `percent`: volumetric water content, 0..100 %, divided by 100 on input.
    Percent,
    /// `Pa`: earth pressure, pascals.
    Pa,
    /// `kPa`: earth pressure, kilopascals, multiplied by 1000 on input.
    KPa,
    /// `pressure_unstated`: an earth pressure in a unit the source does not state.
    PressureUnstated,
}

impl Unit {
    /// Every unit, in the order error messages list them.
    pub const ALL: [Unit; 5] = [
        Unit::Fraction,
        Unit::Percent,
        Unit::Pa,
        Unit::KPa,
        Unit::PressureUnstated,
    ];

    /// The name a file writes (case-sensitive).
    pub fn name(self) -> &'static str {
        match self {
            Unit::Fraction => "fraction",
            Unit::Percent => "percent",
            Unit::Pa => "Pa",
            Unit::KPa => "kPa",
            Unit::PressureUnstated => "pressure_unstated",
        }
    }

    /// The unit a file names, if it is one of [`Unit::ALL`].
    pub fn parse(name: &str) -> Option<Unit> {
        Unit::ALL.into_iter().find(|u| u.name() == name)
    }

    /// The accepted names, comma-separated, for error messages.
    pub fn accepted() -> String {
        Unit::ALL.map(Unit::name).join(", ")
    }

    /// What a value in this unit measures.
    pub fn quantity(self) -> Quantity {
        match self {
            Unit::Fraction | Unit::Percent => Quantity::WaterContent,
            Unit::Pa | Unit::KPa => Quantity::PressurePa,
            Unit::PressureUnstated => Quantity::PressureUnstated,
        }
    }

    /// A value in this unit expressed in its quantity's unit (fraction, Pa, or as read).
    pub fn to_quantity(self, value: f64) -> f64 {
        match self {
            Unit::Percent => value / 100.0,
            Unit::KPa => value * 1000.0,
            Unit::Fraction | Unit::Pa | Unit::PressureUnstated => value,
        }
    }
}

/// One reading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObservedPoint {
    /// Time, s from the start of the run (the start of the rain).
    pub time_s: f64,
    /// The value, in the series' [`Quantity`].
    pub value: f64,
}

/// A named monitored series: a moisture sensor's θ or a gauge's pressure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObservedSeries {
    /// The sensor's or gauge's name, matched with the run's names.
    pub name: String,
    /// What the values measure.
    pub quantity: Quantity,
    /// The readings in time order, no two at the same time.
    pub points: Vec<ObservedPoint>,
}

/// A gauge's rise through an event: its value at the start and its peak after it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObservedRise {
    /// The gauge's name, matched with the run's wall gauge.
    pub gauge: String,
    /// What the values measure ([`Quantity::PressurePa`] or
    /// [`Quantity::PressureUnstated`]).
    pub quantity: Quantity,
    /// Time of the start value, s from the start of the run.
    pub start_time_s: f64,
    /// End of the window the peak is taken over, s; `None` for the end of the run.
    pub end_time_s: Option<f64>,
    /// The value at the start.
    pub start: f64,
    /// The largest value after the start, within the window.
    pub peak: f64,
}

/// A site's monitored readings.
pub trait Observations {
    /// Where the readings come from, in words (a file, a paper's table).
    fn source(&self) -> String;

    /// The monitored series, sensors and gauges.
    fn series(&self) -> &[ObservedSeries];

    /// The gauges' rises. By default one per pressure series with at least two
    /// readings: the first reading is the start, the largest later one the peak, the
    /// window ends at the last reading.
    fn rises(&self) -> Vec<ObservedRise> {
        rises_of_series(self.series())
    }
}

/// The rises of the pressure series with at least two readings: the first reading is
/// the start, the largest later one the peak, the window ends at the last reading.
pub fn rises_of_series(series: &[ObservedSeries]) -> Vec<ObservedRise> {
    series
        .iter()
        .filter(|s| s.quantity.is_pressure())
        .filter_map(|s| {
            let (first, later) = s.points.split_first()?;
            let last = later.last()?;
            let peak = later.iter().map(|p| p.value).fold(f64::MIN, f64::max);
            Some(ObservedRise {
                gauge: s.name.clone(),
                quantity: s.quantity,
                start_time_s: first.time_s,
                end_time_s: Some(last.time_s),
                start: first.value,
                peak,
            })
        })
        .collect()
}

/// The end of the 27 April 2022 rain, s: the paper gives 21 mm in 4 h
/// (`data/nanping/rain.md`), and Table 2's field values are read at its end.
pub const APRIL_27_RAIN_END_S: f64 = 4.0 * 3600.0;

/// The name `data/nanping/april27.ron` and `may12.ron` give the retaining-wall gauge,
/// which Table 3 monitors.
pub const NANPING_WALL_GAUGE: &str = "retaining wall";

/// The paper's tables as observations of one Nanping event.
#[derive(Debug, Clone, PartialEq)]
pub struct NanpingObservations {
    source: String,
    series: Vec<ObservedSeries>,
    rises: Vec<ObservedRise>,
}

impl NanpingObservations {
    /// The 27 April 2022 event: per Table 2 point k a water-content series named `k`,
    /// the initial value (Fig. 4) at t = 0 and the field value at
    /// [`APRIL_27_RAIN_END_S`], converted from percent.
    pub fn table2(paper: &PaperData) -> Self {
        let series = paper
            .table2
            .iter()
            .map(|row| ObservedSeries {
                name: row.point.to_string(),
                quantity: Quantity::WaterContent,
                points: vec![
                    ObservedPoint {
                        time_s: 0.0,
                        value: Unit::Percent.to_quantity(row.initial_pct),
                    },
                    ObservedPoint {
                        time_s: APRIL_27_RAIN_END_S,
                        value: Unit::Percent.to_quantity(row.field_pct),
                    },
                ],
            })
            .collect();
        NanpingObservations {
            source: "Gu et al. (2022), Table 2 and Fig. 4: water content at the seven \
                     sensors at the start and at the end of the 27 April 2022 rain"
                .to_string(),
            series,
            rises: Vec::new(),
        }
    }

    /// The 12 May 2022 event: Table 3's monitored start and peak of the retaining wall
    /// (unit not stated), the start at t = 0 and the peak over the whole run.
    pub fn table3(paper: &PaperData) -> Self {
        let f = &paper.table3.field;
        NanpingObservations {
            source: "Gu et al. (2022), Table 3: the retaining wall's monitored earth \
                     pressure on 12 May 2022, start and peak (unit not stated)"
                .to_string(),
            series: Vec::new(),
            rises: vec![ObservedRise {
                gauge: NANPING_WALL_GAUGE.to_string(),
                quantity: Quantity::PressureUnstated,
                start_time_s: 0.0,
                end_time_s: None,
                start: f.start,
                peak: f.peak,
            }],
        }
    }
}

impl Observations for NanpingObservations {
    fn source(&self) -> String {
        self.source.clone()
    }

    fn series(&self) -> &[ObservedSeries] {
        &self.series
    }

    fn rises(&self) -> Vec<ObservedRise> {
        self.rises.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Observations given as a list, with the default rises.
    struct Listed(Vec<ObservedSeries>);

    impl Observations for Listed {
        fn source(&self) -> String {
            "listed".into()
        }
        fn series(&self) -> &[ObservedSeries] {
            &self.0
        }
    }

    fn pts(v: &[(f64, f64)]) -> Vec<ObservedPoint> {
        v.iter()
            .map(|&(time_s, value)| ObservedPoint { time_s, value })
            .collect()
    }

    #[test]
    fn units_convert_to_their_quantity() {
        assert_eq!(Unit::Percent.to_quantity(25.0), 0.25);
        assert_eq!(Unit::KPa.to_quantity(1.5), 1500.0);
        assert_eq!(Unit::Pa.to_quantity(1.5), 1.5);
        assert_eq!(Unit::parse("kPa"), Some(Unit::KPa));
        assert_eq!(Unit::parse("kpa"), None);
        assert_eq!(Unit::KPa.quantity(), Quantity::PressurePa);
        assert_eq!(
            Unit::accepted(),
            "fraction, percent, Pa, kPa, pressure_unstated"
        );
    }

    #[test]
    fn default_rise_is_first_reading_and_largest_later_one() {
        let obs = Listed(vec![
            ObservedSeries {
                name: "wall".into(),
                quantity: Quantity::PressurePa,
                points: pts(&[(60.0, 500.0), (120.0, 520.0), (180.0, 510.0)]),
            },
            ObservedSeries {
                name: "single".into(),
                quantity: Quantity::PressurePa,
                points: pts(&[(0.0, 1.0)]),
            },
            ObservedSeries {
                name: "a".into(),
                quantity: Quantity::WaterContent,
                points: pts(&[(0.0, 0.1), (60.0, 0.2)]),
            },
        ]);
        let r = obs.rises();
        assert_eq!(r.len(), 1, "{r:?}");
        assert_eq!(r[0].gauge, "wall");
        assert_eq!((r[0].start, r[0].peak), (500.0, 520.0));
        assert_eq!((r[0].start_time_s, r[0].end_time_s), (60.0, Some(180.0)));
    }
}
