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
//! The slope has *failed* at the first recorded state at which, of the body's soil
//! volume ΣV_i (the equivalent volumes V = V_solid/(1 − n) the water model uses), more
//! than the fraction f (`stability.failure.moved_fraction`, default 0.05)
//!
//! - has moved further than d since the rain began (`moved`: a slide that happened), or
//! - is still moving faster than [`MOVING_SPEED_M_PER_S`] at the end of a relaxation
//!   that did not bring the body to rest (`moving`: a slide under way, which the
//!   relaxation's step budget lets move only a little in each interval);
//!
//! it failed during the coupling interval that ends there (the settled state itself,
//! where no interval ends, never fails). What is
//! reported is what a geotechnical engineer asks of a slide: when (that interval),
//! how much (the volume, the particles, the largest and the mean displacement) and
//! where (the source zone, the moved particles' settled positions: their centroid and
//! extent, and the centroid of where they are now, the run-out). A few grains rolling
//! off the face are a small share of the body and do not fail it; a body that slid by
//! more than d and came to rest again has failed (the record says it came to rest).
//!
//! Nothing here steps the world: it reads the positions the run records.

use crate::record::MOVING_SPEED_M_PER_S;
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
    /// Soil volume of the particles faster than [`MOVING_SPEED_M_PER_S`] at the end of
    /// a relaxation that did not bring the body to rest (0 when it did), m³.
    #[serde(default)]
    pub moving_volume_m3: f64,
}

/// The slide: the first recorded state at which the moved share passed the criterion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlopeFailure {
    /// Start of the coupling interval in which the slope failed, s from the start of
    /// the rain.
    pub interval_start_s: f64,
    /// Its end, the record time at which the failure was seen, s.
    pub time_s: f64,
    /// Which clause failed it first.
    pub by: FailedBy,
    /// Soil volume still moving at that time, m³ (see [`MovementPoint`]).
    pub moving_volume_m3: f64,
    /// Particles that had moved more than the threshold.
    pub moved_particles: usize,
    /// Particles of the body.
    pub particles: usize,
    /// Soil volume of the moved particles, m³.
    pub moved_volume_m3: f64,
    /// Particles of the slide: moved, or still moving.
    pub slide_particles: usize,
    /// Their soil volume, m³.
    pub slide_volume_m3: f64,
    /// Soil volume of the body, m³.
    pub body_volume_m3: f64,
    /// The largest displacement since the rain began, m.
    pub max_displacement_m: f64,
    /// The slide's mean displacement since the rain began, m.
    pub mean_displacement_m: f64,
    /// Centroid of the slide's settled positions (the source zone), m.
    pub source_centroid_m: [f64; 3],
    /// Lower corner of the box around the slide's settled positions, m.
    pub source_min_m: [f64; 3],
    /// Upper corner of that box, m.
    pub source_max_m: [f64; 3],
    /// Centroid of the slide at the record time (the run-out), m.
    pub deposit_centroid_m: [f64; 3],
    /// Whether the relaxation that ended at the record time brought the body to rest
    /// (a slide that stopped) or not (a mass still moving).
    pub came_to_rest: bool,
}

/// The clause of the criterion that a failure met first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailedBy {
    /// The share moved further than the displacement threshold.
    Moved,
    /// The share was still moving at the end of a relaxation that did not come to rest.
    Moving,
}

impl FailedBy {
    /// The clause in words.
    pub fn words(self) -> &'static str {
        match self {
            FailedBy::Moved => "moved further than the threshold",
            FailedBy::Moving => "still moving when the relaxation ended",
        }
    }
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
        "the slope has failed at the first recorded state at which more than {:.1} % of the \
         body's soil volume has moved more than {:.3} m from its settled position since the \
         rain began, or is still moving faster than {} m/s at the end of a relaxation that \
         did not bring the body to rest; it failed during the coupling interval that ends \
         there",
        100.0 * c.moved_fraction,
        c.displacement_m,
        MOVING_SPEED_M_PER_S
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

    /// Adds the state at `time_s` (see [`BodyNow`]). The first state that passes the
    /// criterion becomes the failure.
    pub fn add(&mut self, time_s: f64, now: &BodyNow<'_>) {
        let d = self.displacement_threshold_m;
        let v2 = MOVING_SPEED_M_PER_S * MOVING_SPEED_M_PER_S;
        let (mut moved, mut in_slide) = (0usize, 0usize);
        let (mut moved_v, mut moving_v, mut slide_v, mut body_v) = (0.0, 0.0, 0.0, 0.0);
        let (mut max_d, mut sum_d) = (0.0f64, 0.0);
        let (mut source, mut deposit) = (DVec3::ZERO, DVec3::ZERO);
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        let particles = now
            .positions_m
            .iter()
            .zip(now.settled_m)
            .zip(now.velocities_m_per_s)
            .zip(now.volumes_m3);
        for (((x, x0), u), &v) in particles {
            let dist = (*x - *x0).length();
            body_v += v;
            max_d = max_d.max(dist);
            let is_moved = dist > d;
            let is_moving = !now.came_to_rest && u.length_squared() > v2;
            if is_moved {
                moved += 1;
                moved_v += v;
            }
            if is_moving {
                moving_v += v;
            }
            if is_moved || is_moving {
                in_slide += 1;
                slide_v += v;
                sum_d += dist;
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
            moving_volume_m3: moving_v,
        });
        let share = self.moved_fraction_threshold * body_v;
        let by = match (moved_v > share, moving_v > share) {
            // The first state is the settled one the displacements start from: no
            // interval of rain ends there, so nothing can have failed in it.
            _ if body_v <= 0.0 || self.failure.is_some() || self.points.len() < 2 => return,
            (true, _) => FailedBy::Moved,
            (false, true) => FailedBy::Moving,
            (false, false) => return,
        };
        let n = self.points.len();
        self.failure = Some(SlopeFailure {
            interval_start_s: self.points[n - 2].time_s,
            time_s,
            by,
            moving_volume_m3: moving_v,
            moved_particles: moved,
            particles: now.positions_m.len(),
            moved_volume_m3: moved_v,
            slide_particles: in_slide,
            slide_volume_m3: slide_v,
            body_volume_m3: body_v,
            max_displacement_m: max_d,
            mean_displacement_m: sum_d / in_slide as f64,
            source_centroid_m: (source / slide_v).to_array(),
            source_min_m: lo.to_array(),
            source_max_m: hi.to_array(),
            deposit_centroid_m: (deposit / slide_v).to_array(),
            came_to_rest: now.came_to_rest,
        });
    }
}

/// The body at one recorded state, as [`MovementRecord::add`] reads it.
#[derive(Debug, Clone, Copy)]
pub struct BodyNow<'a> {
    /// Centres now, m.
    pub positions_m: &'a [DVec3],
    /// Centres in the settled state before the rain, m.
    pub settled_m: &'a [DVec3],
    /// Velocities at the end of the relaxation, m/s.
    pub velocities_m_per_s: &'a [DVec3],
    /// Soil volume of each particle, m³.
    pub volumes_m3: &'a [f64],
    /// Whether the relaxation that ended here brought the body to rest.
    pub came_to_rest: bool,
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

    fn now<'a>(
        x: &'a [DVec3],
        x0: &'a [DVec3],
        u: &'a [DVec3],
        v: &'a [f64],
        rest: bool,
    ) -> BodyNow<'a> {
        BodyNow {
            positions_m: x,
            settled_m: x0,
            velocities_m_per_s: u,
            volumes_m3: v,
            came_to_rest: rest,
        }
    }

    #[test]
    fn grains_that_moved_less_than_the_share_do_not_fail_the_slope() {
        let settled: Vec<DVec3> = (0..8).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        let (v, still) = (vec![1.0; 8], vec![DVec3::ZERO; 8]);
        let mut r = record();
        r.add(0.0, &now(&settled, &settled, &still, &v, true));
        // Two of eight (25 %, not more) moved 3 m, one moved exactly the threshold.
        let mut x = settled.clone();
        x[0].z -= 3.0;
        x[1].z -= 3.0;
        x[2].z -= 0.5;
        // Two others still roll at the end of a relaxation that did not come to rest:
        // 25 %, not more, either.
        let mut u = still.clone();
        u[5].x = 0.02;
        u[6].x = 0.02;
        u[7].x = 0.5 * MOVING_SPEED_M_PER_S;
        r.add(600.0, &now(&x, &settled, &u, &v, false));
        let p = r.points[1];
        assert_eq!((p.moved_particles, p.moved_volume_m3), (2, 2.0));
        assert_eq!((p.max_displacement_m, p.moving_volume_m3), (3.0, 2.0));
        assert!(r.failure.is_none());
        assert_eq!(r.body_volume_m3, 8.0);
    }

    #[test]
    fn the_first_state_past_the_share_is_the_failure_with_its_source_and_run_out() {
        let settled: Vec<DVec3> = (0..4).map(|i| DVec3::new(i as f64, 0.0, 1.0)).collect();
        let (v, still) = ([1.0, 3.0, 1.0, 1.0], vec![DVec3::ZERO; 4]);
        let mut r = record();
        r.add(0.0, &now(&settled, &settled, &still, &v, true));
        let mut x = settled.clone();
        r.add(600.0, &now(&x, &settled, &still, &v, true));
        // Particle 1 (half the volume) slides 2 m down x, particle 2 moves 1 m up z.
        x[1].x -= 2.0;
        x[2].z += 1.0;
        r.add(1200.0, &now(&x, &settled, &still, &v, true));
        let f = r.failure.expect("4 of 6 m³ moved: failed");
        assert_eq!((f.interval_start_s, f.time_s), (600.0, 1200.0));
        assert_eq!(f.by, FailedBy::Moved);
        assert_eq!(
            (f.moved_particles, f.slide_particles, f.particles),
            (2, 2, 4)
        );
        assert_eq!((f.moved_volume_m3, f.body_volume_m3), (4.0, 6.0));
        assert_eq!(f.max_displacement_m, 2.0);
        assert_eq!(f.mean_displacement_m, 1.5);
        // Volume-weighted: (3·(1,0,1) + 1·(2,0,1)) / 4.
        assert_eq!(f.source_centroid_m, [1.25, 0.0, 1.0]);
        assert_eq!(f.source_min_m, [1.0, 0.0, 1.0]);
        assert_eq!(f.source_max_m, [2.0, 0.0, 1.0]);
        // Now: (3·(−1,0,1) + 1·(2,0,2)) / 4.
        assert_eq!(f.deposit_centroid_m, [-0.25, 0.0, 1.25]);
        assert!(f.came_to_rest, "a slide that stopped has still failed");
        // A later, larger state does not replace the first.
        x[0].x += 5.0;
        r.add(1800.0, &now(&x, &settled, &still, &v, true));
        assert_eq!(r.failure.unwrap().time_s, 1200.0);
        assert_eq!(r.points.len(), 4);
    }

    #[test]
    fn a_mass_still_moving_after_a_relaxation_that_did_not_come_to_rest_has_failed() {
        let settled: Vec<DVec3> = (0..4).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        let v = [1.0, 3.0, 1.0, 1.0];
        let mut u = vec![DVec3::ZERO; 4];
        // Particle 1, half the body, creeps at 2 cm/s but has not gone far.
        u[1].x = -0.02;
        let mut x = settled.clone();
        x[1].x -= 0.1;
        let mut r = record();
        r.add(0.0, &now(&settled, &settled, &u, &v, true));
        // At rest by the relaxation's judgement: the speed alone does not fail it.
        r.add(600.0, &now(&x, &settled, &u, &v, true));
        assert!(r.failure.is_none());
        assert_eq!(r.points[1].moving_volume_m3, 0.0);
        r.add(1200.0, &now(&x, &settled, &u, &v, false));
        let f = r.failure.expect("half the body still moving: failed");
        assert_eq!((f.by, f.time_s), (FailedBy::Moving, 1200.0));
        assert_eq!((f.moved_particles, f.slide_particles), (0, 1));
        assert_eq!((f.moving_volume_m3, f.slide_volume_m3), (3.0, 3.0));
        assert_eq!(f.source_centroid_m, [1.0, 0.0, 0.0]);
        assert!(!f.came_to_rest);
    }

    #[test]
    fn the_settled_state_cannot_fail_even_when_it_did_not_come_to_rest() {
        // A settle that ran out of steps leaves the body moving at t = 0: that is the
        // settle's movement, reported as such, not a failure under the rain (none has
        // fallen by then). The first interval's state may fail.
        let settled: Vec<DVec3> = (0..4).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        let (v, u) = ([1.0; 4], vec![DVec3::new(0.1, 0.0, 0.0); 4]);
        let mut r = record();
        r.add(0.0, &now(&settled, &settled, &u, &v, false));
        assert_eq!(r.points[0].moving_volume_m3, 4.0);
        assert!(r.failure.is_none());
        r.add(600.0, &now(&settled, &settled, &u, &v, false));
        let f = r
            .failure
            .expect("the whole body still moving after an interval");
        assert_eq!((f.interval_start_s, f.time_s), (0.0, 600.0));
    }

    #[test]
    fn the_criterion_says_its_numbers() {
        let t = record().criterion;
        assert!(t.contains("0.500 m") && t.contains("25.0 %"), "{t}");
    }
}
