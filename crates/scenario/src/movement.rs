//! The mass that has moved since the rain began, and when the slope failed.
//!
//! At every recorded state a particle has *moved* when its centre is more than the
//! displacement threshold d from where it sat in the settled state before the rain:
//!
//! ```text
//! moved_i  ⇔  |x_i(t) − x_i(0)| > d,     d = stability.failure.displacement_m
//!                                          (default: one mean particle diameter)
//! ```
//!
//! The slope has *failed* at the first recorded state at which the moved particles'
//! soil volume ΣV_i (the equivalent volumes V = V_solid/(1 − n) the water model uses)
//! is more than the fraction f of the body's (`stability.failure.moved_fraction`,
//! default 0.05): it failed during the coupling interval that ends there. What is
//! reported is what a geotechnical engineer asks of a slide: when (that interval),
//! how much (the volume, the particles, the largest and the mean displacement) and
//! where (the source zone, the moved particles' settled positions: their centroid and
//! extent, and the centroid of where they are now, the run-out). A few grains rolling
//! off the face are a small share of the body and do not fail it; a body that slid by
//! more than d and came to rest again has failed (the record says it came to rest).
//!
//! Nothing here steps the world: it reads the positions the run records.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The failure criterion of a run: the displacement that counts as moved, m, and the
/// share of the body's volume that must have moved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Criterion {
    /// Displacement from the settled state beyond which a particle has moved, m.
    pub displacement_m: f64,
    /// Share of the body's soil volume that must have moved for the slope to have
    /// failed, in (0, 1].
    pub moved_fraction: f64,
}

/// The moved mass at one recorded state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MovementPoint {
    /// Record time, s from the start of the rain.
    pub time_s: f64,
    /// Particles that moved more than the threshold.
    pub moved_particles: usize,
    /// Their soil volume, m³.
    pub moved_volume_m3: f64,
    /// The largest displacement of any particle since the rain began, m.
    pub max_displacement_m: f64,
}

/// The slide: the first recorded state at which the moved share passed the criterion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlopeFailure {
    /// Start of the coupling interval in which the slope failed, s from the start of
    /// the rain.
    pub interval_start_s: f64,
    /// Its end, the record time at which the failure was seen, s.
    pub time_s: f64,
    /// Particles that had moved more than the threshold.
    pub moved_particles: usize,
    /// Particles of the body.
    pub particles: usize,
    /// Soil volume of the moved particles, m³.
    pub moved_volume_m3: f64,
    /// Soil volume of the body, m³.
    pub body_volume_m3: f64,
    /// The largest displacement since the rain began, m.
    pub max_displacement_m: f64,
    /// The moved particles' mean displacement, m.
    pub mean_displacement_m: f64,
    /// Centroid of the moved particles' settled positions (the source zone), m.
    pub source_centroid_m: [f64; 3],
    /// Lower corner of the box around those settled positions, m.
    pub source_min_m: [f64; 3],
    /// Upper corner of that box, m.
    pub source_max_m: [f64; 3],
    /// Centroid of the moved particles at the record time (the run-out), m.
    pub deposit_centroid_m: [f64; 3],
    /// Whether the relaxation that ended at the record time brought the body to rest
    /// (a slide that stopped) or not (a mass still moving).
    pub came_to_rest: bool,
}

/// The moved mass through the run and the failure, if any.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct MovementRecord {
    /// The displacement that counts as moved, m.
    pub displacement_threshold_m: f64,
    /// The share of the body's volume whose moving fails the slope.
    pub moved_fraction_threshold: f64,
    /// The criterion, in words.
    pub criterion: String,
    /// Soil volume of the body, m³.
    pub body_volume_m3: f64,
    /// One point per recorded state, in time order.
    pub points: Vec<MovementPoint>,
    /// The first state that passed the criterion, when one did.
    pub failure: Option<SlopeFailure>,
}

/// The criterion in words, for records and reports.
pub fn criterion_text(c: &Criterion) -> String {
    format!(
        "the slope has failed at the first recorded state at which the particles that moved \
         more than {:.3} m from their settled position since the rain began make up more \
         than {:.1} % of the body's soil volume; it failed during the coupling interval that \
         ends there",
        c.displacement_m,
        100.0 * c.moved_fraction
    )
}

impl MovementRecord {
    /// An empty record for `criterion`.
    pub fn new(criterion: Criterion) -> Self {
        Self {
            displacement_threshold_m: criterion.displacement_m,
            moved_fraction_threshold: criterion.moved_fraction,
            criterion: criterion_text(&criterion),
            body_volume_m3: 0.0,
            points: Vec::new(),
            failure: None,
        }
    }

    /// Adds the state at `time_s`: particles now at `positions_m` sat at `settled_m`
    /// before the rain, each of soil volume `volumes_m3`; `came_to_rest` says whether
    /// the relaxation that ended there reached equilibrium. The first state that
    /// passes the criterion becomes the failure.
    pub fn add(
        &mut self,
        time_s: f64,
        positions_m: &[DVec3],
        settled_m: &[DVec3],
        volumes_m3: &[f64],
        came_to_rest: bool,
    ) {
        let d = self.displacement_threshold_m;
        let mut moved = 0usize;
        let (mut moved_v, mut body_v, mut max_d, mut sum_d) = (0.0, 0.0, 0.0f64, 0.0);
        let (mut source, mut deposit) = (DVec3::ZERO, DVec3::ZERO);
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for ((x, x0), &v) in positions_m.iter().zip(settled_m).zip(volumes_m3) {
            let u = (*x - *x0).length();
            body_v += v;
            max_d = max_d.max(u);
            if u > d {
                moved += 1;
                moved_v += v;
                sum_d += u;
                source += *x0 * v;
                deposit += *x * v;
                lo = lo.min(*x0);
                hi = hi.max(*x0);
            }
        }
        self.body_volume_m3 = body_v;
        self.points.push(MovementPoint {
            time_s,
            moved_particles: moved,
            moved_volume_m3: moved_v,
            max_displacement_m: max_d,
        });
        let failed = body_v > 0.0 && moved_v > self.moved_fraction_threshold * body_v;
        if self.failure.is_none() && failed {
            let start = match self.points.len() {
                n if n >= 2 => self.points[n - 2].time_s,
                _ => time_s,
            };
            self.failure = Some(SlopeFailure {
                interval_start_s: start,
                time_s,
                moved_particles: moved,
                particles: positions_m.len(),
                moved_volume_m3: moved_v,
                body_volume_m3: body_v,
                max_displacement_m: max_d,
                mean_displacement_m: sum_d / moved as f64,
                source_centroid_m: (source / moved_v).to_array(),
                source_min_m: lo.to_array(),
                source_max_m: hi.to_array(),
                deposit_centroid_m: (deposit / moved_v).to_array(),
                came_to_rest,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record() -> MovementRecord {
        MovementRecord::new(Criterion {
            displacement_m: 0.5,
            moved_fraction: 0.25,
        })
    }

    #[test]
    fn grains_that_moved_less_than_the_share_do_not_fail_the_slope() {
        let settled: Vec<DVec3> = (0..8).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        let v = vec![1.0; 8];
        let mut r = record();
        r.add(0.0, &settled, &settled, &v, true);
        // Two of eight (25 %, not more) moved 3 m, one moved exactly the threshold.
        let mut now = settled.clone();
        now[0].z -= 3.0;
        now[1].z -= 3.0;
        now[2].z -= 0.5;
        r.add(600.0, &now, &settled, &v, true);
        assert_eq!(r.points[1].moved_particles, 2);
        assert_eq!(r.points[1].moved_volume_m3, 2.0);
        assert_eq!(r.points[1].max_displacement_m, 3.0);
        assert!(r.failure.is_none());
    }

    #[test]
    fn the_first_state_past_the_share_is_the_failure_with_its_source_and_run_out() {
        let settled: Vec<DVec3> = (0..4).map(|i| DVec3::new(i as f64, 0.0, 1.0)).collect();
        let v = [1.0, 3.0, 1.0, 1.0];
        let mut r = record();
        r.add(0.0, &settled, &settled, &v, true);
        let mut now = settled.clone();
        r.add(600.0, &now, &settled, &v, true);
        // Particle 1 (half the volume) slides 2 m down x, particle 2 moves 1 m up z.
        now[1].x -= 2.0;
        now[2].z += 1.0;
        r.add(1200.0, &now, &settled, &v, false);
        let f = r.failure.expect("4 of 6 m³ moved: failed");
        assert_eq!((f.interval_start_s, f.time_s), (600.0, 1200.0));
        assert_eq!((f.moved_particles, f.particles), (2, 4));
        assert_eq!((f.moved_volume_m3, f.body_volume_m3), (4.0, 6.0));
        assert_eq!(r.body_volume_m3, 6.0);
        assert_eq!(f.max_displacement_m, 2.0);
        assert_eq!(f.mean_displacement_m, 1.5);
        // Volume-weighted: (3·(1,0,1) + 1·(2,0,1)) / 4.
        assert_eq!(f.source_centroid_m, [1.25, 0.0, 1.0]);
        assert_eq!(f.source_min_m, [1.0, 0.0, 1.0]);
        assert_eq!(f.source_max_m, [2.0, 0.0, 1.0]);
        // Now: (3·(−1,0,1) + 1·(2,0,2)) / 4.
        assert_eq!(f.deposit_centroid_m, [-0.25, 0.0, 1.25]);
        assert!(!f.came_to_rest);
        // A later, larger state does not replace the first.
        now[0].x += 5.0;
        r.add(1800.0, &now, &settled, &v, true);
        assert_eq!(r.failure.unwrap().time_s, 1200.0);
        assert_eq!(r.points.len(), 4);
    }

    #[test]
    fn the_criterion_says_its_numbers() {
        let t = record().criterion;
        assert!(t.contains("0.500 m") && t.contains("25.0 %"), "{t}");
    }
}
