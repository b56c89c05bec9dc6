//! Integration of translation and rotation: the leapfrog (central-difference)
//! scheme with PFC-style local damping.
//!
//! For each free degree of freedom, with F the sum of contact, gravity and external
//! forces (m·g + F_ext + ΣF_c) and v the stored velocity at t − Δt/2:
//!
//! ```text
//! F_d  = F − α |F| sgn(v)            (component by component; sgn(0) = 0)
//! v   ← v + F_d/m · Δt               (now at t + Δt/2)
//! x   ← x + v Δt
//! ω   ← ω + (T − α |T| sgn(ω))/I · Δt
//! ```
//!
//! Local damping (Cundall's, PFC's default α = 0.7) removes energy in proportion to
//! the unbalanced force and vanishes at equilibrium, which is what a quasi-static run
//! wants; with α = 0 the scheme is the symplectic leapfrog and conserves energy to
//! O(Δt²) without drift. The unbalanced force |F| (before damping) of every particle
//! with free translation feeds the equilibrium ratio (`equilibrium.rs`).

use crate::particles::Fixity;
use glam::DVec3;

/// Sums and extremes of one block of particles (a chunk of the force stage's cut,
/// which depends on the data only), combined in block order, so the sums are the
/// same on any thread count.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct BlockStats {
    pub unbalanced_sum: f64,
    pub unbalanced_max: f64,
    pub free_count: usize,
    pub max_disp2_since_build: f64,
    pub max_step_disp2: f64,
    pub max_step_particle: usize,
    pub first_non_finite: Option<usize>,
}

impl BlockStats {
    pub fn combine(mut self, o: BlockStats) -> BlockStats {
        self.unbalanced_sum += o.unbalanced_sum;
        self.unbalanced_max = self.unbalanced_max.max(o.unbalanced_max);
        self.free_count += o.free_count;
        self.max_disp2_since_build = self.max_disp2_since_build.max(o.max_disp2_since_build);
        if o.max_step_disp2 > self.max_step_disp2 {
            self.max_step_disp2 = o.max_step_disp2;
            self.max_step_particle = o.max_step_particle;
        }
        self.first_non_finite = self.first_non_finite.or(o.first_non_finite);
        self
    }
}

/// Read-only inputs of the integration.
pub(crate) struct IntegrateInput<'a> {
    pub force: &'a [DVec3],
    pub torque: &'a [DVec3],
    pub external: &'a [DVec3],
    pub mass: &'a [f64],
    pub inertia: &'a [f64],
    pub fixity: &'a [Fixity],
    pub ref_pos: &'a [DVec3],
    pub gravity: DVec3,
    pub alpha: f64,
    pub dt: f64,
}

#[inline(always)]
fn sgn(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[inline(always)]
fn damp(f: DVec3, v: DVec3, alpha: f64) -> DVec3 {
    if alpha == 0.0 {
        return f;
    }
    DVec3::new(
        f.x - alpha * f.x.abs() * sgn(v.x),
        f.y - alpha * f.y.abs() * sgn(v.y),
        f.z - alpha * f.z.abs() * sgn(v.z),
    )
}

/// Integrates particles `start..start + x.len()`.
pub(crate) fn integrate_block(
    start: usize,
    input: &IntegrateInput<'_>,
    x: &mut [DVec3],
    v: &mut [DVec3],
    w: &mut [DVec3],
) -> BlockStats {
    let mut s = BlockStats::default();
    let dt = input.dt;
    for k in 0..x.len() {
        let i = start + k;
        let fix = input.fixity[i];
        let m = input.mass[i];
        if !fix.translation {
            let f = input.force[i] + input.external[i] + m * input.gravity;
            let fl = f.length();
            s.unbalanced_sum += fl;
            s.unbalanced_max = s.unbalanced_max.max(fl);
            s.free_count += 1;
            v[k] += damp(f, v[k], input.alpha) * (dt / m);
        }
        let step = v[k] * dt;
        x[k] += step;
        if !fix.rotation {
            let t = input.torque[i];
            w[k] += damp(t, w[k], input.alpha) * (dt / input.inertia[i]);
        }
        let d2 = step.length_squared();
        if d2 > s.max_step_disp2 {
            s.max_step_disp2 = d2;
            s.max_step_particle = i;
        }
        let moved = (x[k] - input.ref_pos[i]).length_squared();
        if !moved.is_finite() || !w[k].is_finite() {
            s.first_non_finite.get_or_insert(i);
        } else if moved > s.max_disp2_since_build {
            s.max_disp2_since_build = moved;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_damping_opposes_motion_and_vanishes_at_rest() {
        let f = DVec3::new(10.0, -10.0, 5.0);
        let d = damp(f, DVec3::new(1.0, 1.0, 0.0), 0.7);
        assert!((d.x - 3.0).abs() < 1e-12); // force along v: reduced
        assert!((d.y + 17.0).abs() < 1e-12); // force against v: increased
        assert_eq!(d.z, 5.0); // v = 0: untouched
    }
}
