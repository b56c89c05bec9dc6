//! Piecewise-constant rainfall intensity over time (a hyetograph).
//!
//! A hyetograph is a list of steps (start time tₖ in s, intensity Iₖ in m/s): the
//! intensity is Iₖ on [tₖ, tₖ₊₁), zero before t₀ and I_last after the last start. A surface
//! node with plan catchment area Aᵢ (m², supplied by the caller, e.g. from ray casting)
//! receives the volume rate `I(t)·Aᵢ` (m³/s). The steppers cut their steps at the step
//! boundaries so each step sees one intensity.
//!
//! CSV form: a header line `time_s,intensity_m_per_s`, then one `start,intensity` pair per
//! line; blank lines and lines starting with `#` are ignored. 21 mm in 4 h is
//! `0,1.4583e-6` then `14400,0`.

use std::path::Path;

use crate::error::HydroError;

/// A piecewise-constant rainfall intensity.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Hyetograph {
    start_s: Vec<f64>,
    intensity_m_per_s: Vec<f64>,
}

impl Hyetograph {
    /// No rain.
    pub fn dry() -> Self {
        Self::default()
    }

    /// Constant intensity (m/s) from t = 0 on.
    pub fn constant(intensity_m_per_s: f64) -> Result<Self, HydroError> {
        Self::from_steps(&[(0.0, intensity_m_per_s)])
    }

    /// From (start_s, intensity_m_per_s) steps; starts must be finite and strictly
    /// increasing, intensities finite and ≥ 0.
    pub fn from_steps(steps: &[(f64, f64)]) -> Result<Self, HydroError> {
        Self::build(steps, "(in code)", None)
    }

    fn build(
        steps: &[(f64, f64)],
        source: &str,
        lines: Option<&[usize]>,
    ) -> Result<Self, HydroError> {
        let err = |k: usize, reason: String| HydroError::InvalidHyetograph {
            source_name: source.to_string(),
            line: lines.map(|l| l[k]),
            reason: if lines.is_some() {
                reason
            } else {
                format!("step {k}: {reason}")
            },
        };
        for (k, &(t, i)) in steps.iter().enumerate() {
            if !t.is_finite() {
                return Err(err(k, format!("start time {t} s must be finite")));
            }
            if !(i.is_finite() && i >= 0.0) {
                return Err(err(k, format!("intensity {i} m/s must be finite and >= 0")));
            }
            if k > 0 && t <= steps[k - 1].0 {
                return Err(err(
                    k,
                    format!(
                        "start time {t} s must be after the previous one, {} s",
                        steps[k - 1].0
                    ),
                ));
            }
        }
        Ok(Self {
            start_s: steps.iter().map(|s| s.0).collect(),
            intensity_m_per_s: steps.iter().map(|s| s.1).collect(),
        })
    }

    /// Parses the CSV form; `source_name` names the file in errors. A UTF-8 byte-order
    /// mark before the header is skipped, as the lab-table reader skips it.
    pub fn from_csv_str(text: &str, source_name: &str) -> Result<Self, HydroError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut steps = Vec::new();
        let mut lines = Vec::new();
        let mut header_seen = false;
        for (k, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let err = |reason: String| HydroError::InvalidHyetograph {
                source_name: source_name.to_string(),
                line: Some(k + 1),
                reason,
            };
            if !header_seen {
                let cols: Vec<&str> = line.split(',').map(str::trim).collect();
                if cols != ["time_s", "intensity_m_per_s"] {
                    return Err(err(format!(
                        "header must be `time_s,intensity_m_per_s`, found `{line}`"
                    )));
                }
                header_seen = true;
                continue;
            }
            let cols: Vec<&str> = line.split(',').map(str::trim).collect();
            if cols.len() != 2 {
                return Err(err(format!(
                    "expected 2 columns `time_s,intensity_m_per_s`, found {}",
                    cols.len()
                )));
            }
            let parse = |s: &str, what: &str| {
                s.parse::<f64>()
                    .map_err(|_| err(format!("{what} `{s}` is not a number")))
            };
            steps.push((
                parse(cols[0], "time_s")?,
                parse(cols[1], "intensity_m_per_s")?,
            ));
            lines.push(k + 1);
        }
        if !header_seen {
            return Err(HydroError::InvalidHyetograph {
                source_name: source_name.to_string(),
                line: None,
                reason: "empty file: expected the header `time_s,intensity_m_per_s` and at least one row".into(),
            });
        }
        if steps.is_empty() {
            return Err(HydroError::InvalidHyetograph {
                source_name: source_name.to_string(),
                line: None,
                reason: "the header but no row: add at least one row `time_s,intensity_m_per_s` \
                         (a dry record is `0,0`)"
                    .into(),
            });
        }
        Self::build(&steps, source_name, Some(&lines))
    }

    /// Reads the CSV form from a file.
    pub fn from_csv_path(path: &Path) -> Result<Self, HydroError> {
        let text = std::fs::read_to_string(path).map_err(|e| HydroError::Io {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// The steps (start_s, intensity_m_per_s).
    pub fn steps(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.start_s
            .iter()
            .copied()
            .zip(self.intensity_m_per_s.iter().copied())
    }

    /// Intensity at time t, m/s (right-continuous).
    pub fn intensity_at(&self, t_s: f64) -> f64 {
        let k = self.start_s.partition_point(|&s| s <= t_s);
        if k == 0 {
            0.0
        } else {
            self.intensity_m_per_s[k - 1]
        }
    }

    /// The first step start strictly after t, if any.
    pub fn next_change_after(&self, t_s: f64) -> Option<f64> {
        let k = self.start_s.partition_point(|&s| s <= t_s);
        self.start_s.get(k).copied()
    }

    /// Rain depth between t0 and t1 (m), the exact integral of the steps.
    pub fn depth_between_m(&self, t0_s: f64, t1_s: f64) -> f64 {
        let mut depth = 0.0;
        for k in 0..self.start_s.len() {
            let a = self.start_s[k].max(t0_s);
            let b = self
                .start_s
                .get(k + 1)
                .copied()
                .unwrap_or(f64::INFINITY)
                .min(t1_s);
            if b > a {
                depth += (b - a) * self.intensity_m_per_s[k];
            }
        }
        depth
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip_and_integral() {
        let h = Hyetograph::from_csv_str(
            "time_s,intensity_m_per_s\n# 21 mm in 4 h\n0,1.4583e-6\n14400,0\n",
            "rain.csv",
        )
        .unwrap();
        assert_eq!(h.intensity_at(-1.0), 0.0);
        assert_eq!(h.intensity_at(0.0), 1.4583e-6);
        assert_eq!(h.intensity_at(14400.0), 0.0);
        assert_eq!(h.next_change_after(0.0), Some(14400.0));
        assert_eq!(h.next_change_after(14400.0), None);
        assert!((h.depth_between_m(0.0, 1e6) - 1.4583e-6 * 14400.0).abs() < 1e-18);
    }

    #[test]
    fn a_byte_order_mark_before_the_header_is_skipped() {
        let plain = Hyetograph::from_csv_str("time_s,intensity_m_per_s\n0,1e-6\n3600,0\n", "r.csv")
            .unwrap();
        let bom = Hyetograph::from_csv_str(
            "\u{feff}time_s,intensity_m_per_s\n0,1e-6\n3600,0\n",
            "r.csv",
        )
        .unwrap();
        assert_eq!(plain, bom);
    }

    #[test]
    fn bad_csv_names_file_and_line() {
        let e = Hyetograph::from_csv_str("time_s,intensity_m_per_s\n0,1e-6\n10,x\n", "r.csv")
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "hyetograph r.csv line 3: intensity_m_per_s `x` is not a number"
        );
        let e = Hyetograph::from_csv_str("t,i\n", "r.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "hyetograph r.csv line 1: header must be `time_s,intensity_m_per_s`, found `t,i`"
        );
        let e = Hyetograph::from_csv_str("time_s,intensity_m_per_s\n10,1e-6\n5,0\n", "r.csv")
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "hyetograph r.csv line 3: start time 5 s must be after the previous one, 10 s"
        );
        let e =
            Hyetograph::from_csv_str("time_s,intensity_m_per_s\n# none\n", "r.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "hyetograph r.csv: the header but no row: add at least one row \
             `time_s,intensity_m_per_s` (a dry record is `0,0`)"
        );
        let e = Hyetograph::from_steps(&[(0.0, -1.0)]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "hyetograph (in code): step 0: intensity -1 m/s must be finite and >= 0"
        );
    }
}
