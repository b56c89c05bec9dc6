//! Implicit stepping: backward Euler with the mass-conservative modified Picard iteration
//! of Celia, Bouloutas & Zarba (1990), on the network.
//!
//! Backward Euler of eqs. 2/6 in mixed form: find θ* with
//!
//! ```text
//! Rᵢ(θ*) = Vᵢ(θᵢ* − θᵢⁿ) − Δt·(Σⱼ Q_ij(θ*) + boundaryᵢ(θ*) + rainᵢ) = 0.
//! ```
//!
//! Each Picard iteration freezes the conductances at the iterate θᵏ and solves a
//! symmetric M-matrix system with preconditioned conjugate gradients:
//!
//! - `richards`: unknown δh, `(Vᵢ·Cᵢ)·δhᵢ + Δt·Σⱼ K_ij G_ij (δhᵢ − δhⱼ) + Δt·Σ_b K_b G_b δhᵢ = −Rᵢ`
//!   with Cᵢ = dθ/dh (regularised, [`crate::van_genuchten`]); then
//!   `θᵢᵏ⁺¹ = θᵢᵏ + θ(hᵢᵏ + δhᵢ) − θ(hᵢᵏ)`, the modified Picard update whose residual is
//!   the θ-form (hence mass-conservative);
//! - diffusion laws: unknown δθ, `Vᵢ·δθᵢ + Δt·Σⱼ c_ij (δθᵢ − δθⱼ) + Δt·c_b δθᵢ = −Rᵢ`.
//!
//! Near saturation (Se ≥ [`SWITCH_SE`]) the update switches to the water-content increment
//! `Cᵢ·δhᵢ` (Cᵢ regularised as in [`crate::van_genuchten`]): at θs the retention curve is
//! flat (C → 0), so the head increment would either overshoot or, for a small δh, round to
//! no change at all. Iterates are clamped to [θr, θs].
//!
//! Positive pressure: at a node that holds it (specific storage, not open to the air)
//! θ may pass θs, where C = Ss and the update is Ss·δh; no active set applies there.
//!
//! Active set at θs: a node that cannot hold positive pressure, on the saturated
//! segment (Se ≥ se_max), whose residual asks for more water counts as converged (the excess becomes overflow when the step is applied)
//! and is held at θs in the next linear solve, as a Dirichlet node at h = 0, so that it
//! neither pulls its neighbours nor flips in and out of saturation between iterates; it is
//! released as soon as its residual asks for less water. A node at θr asking for less
//! water is likewise converged (the outflow limiter catches the deficit).
//!
//! Globalisation by backtracking: each Picard direction δθ is first taken in full; an
//! iterate whose residual `maxᵢ |Rᵢ|/Vᵢ` is not below the last accepted one's is replaced
//! by θᵏ + λ·δθ with λ halved (down to [`MIN_RELAXATION`]) before a new direction is
//! solved for. The residual therefore falls at every accepted iterate, so the iteration
//! cannot cycle, and a direction that is good in full is not held back by an earlier
//! overshoot. Both failure modes were seen at the onset of ponding on a fine soil
//! (n = 1.1), where a node below the saturating top one sits at the switch Se =
//! [`SWITCH_SE`] between the head and the water-content update: a relaxation that went
//! back to the full step after every decrease cycled between two iterates, and one capped
//! at the smallest fraction that had once helped (1/8) converged by a factor 7/8 per
//! iteration, too slowly for the iteration limit, until the step could not be halved any
//! more. Convergence is `maxᵢ |Rᵢ|/Vᵢ ≤ tolerance_theta`.
//!
//! Exact conservation: once converged, the step is *applied* in flux form with the fluxes
//! evaluated at θ* (`θⁿ⁺¹ = θⁿ + Δt·net(θ*)/V`, the same conservative update as the explicit
//! scheme), so the mass balance closes to round-off however loose the tolerance; θⁿ⁺¹
//! differs from θ* by at most the tolerance.
//!
//! Step control: a step that does not converge in `max_iterations` is halved (down to
//! `min_dt_s`, then [`HydroError::ImplicitNotConverged`]); one that converges in at most
//! [`GROW_BELOW_ITERATIONS`] iterations lets the next grow by `growth` up to `max_dt_s`,
//! and, after a rejection, up to [`CEILING_MARGIN`] of the size that failed, a ceiling
//! that rises by [`CEILING_RISE`] per accepted step: without it, on a fine soil (n = 1.05)
//! the step grew straight back into the failing size every three or four steps, and the
//! rejections (each `max_iterations` solves) took most of the time. Steps are cut at
//! hyetograph changes. The linear solves run on one thread, so results are bitwise
//! independent of the thread count.

use crate::boundary::BoundaryKind;
use crate::error::HydroError;
use crate::explicit::check_dt;
use crate::flux_law::{harmonic_mean, FluxLaw};
use crate::model::{AdvanceReport, HydroModel};

/// Effective saturation above which the Picard update switches from the head increment
/// θ(h + δh) − θ(h) to the linear water-content increment C·δh (primary variable switching
/// in the manner of Forsyth, Wu & Pruess 1995): near θs, C = dθ/dh → 0 and the head update
/// overshoots or stalls.
pub const SWITCH_SE: f64 = 0.95;

/// The smallest fraction of a Picard direction the backtracking tries.
pub const MIN_RELAXATION: f64 = 1.0 / 16.0;

/// A step that converged in at most this many Picard iterations lets the next one grow.
pub const GROW_BELOW_ITERATIONS: usize = 8;
/// After a rejected step of size Δt_f, growth stops at this fraction of Δt_f …
pub const CEILING_MARGIN: f64 = 0.9;
/// … and that ceiling rises by this factor per accepted step, so the step returns to
/// Δt_f only after about ten accepted ones (ln(1/0.9)/ln 1.01 ≈ 10.6).
pub const CEILING_RISE: f64 = 1.01;

impl HydroModel {
    /// One backward-Euler step of `dt_s`; returns the Picard iterations used. On failure
    /// the state is unchanged.
    pub fn step_implicit(&mut self, dt_s: f64) -> Result<usize, HydroError> {
        check_dt(dt_s)?;
        let settings = self.config.implicit;
        let n = self.theta.len();
        let theta_n = self.theta.clone();
        let mut iterate = theta_n.clone();
        let mut residual = vec![0.0; n];
        let mut diag = vec![0.0; n];
        let mut coef = vec![0.0; self.geo.edge_i.len()];
        let mut x = vec![0.0; n];
        let mut pinned = vec![false; n];
        let mut worst = f64::INFINITY;
        let mut previous = f64::INFINITY;
        // The last Picard direction, from `base`, and the fraction of it taken.
        let mut base = theta_n.clone();
        let mut dtheta = vec![0.0; n];
        let mut last_dtheta = vec![0.0; n];
        let mut have_last = false;
        // Aitken's factor for the next direction, and the fraction of this one taken.
        let mut omega = 1.0f64;
        let mut relax = 1.0f64;
        let richards = matches!(self.config.flux_law, FluxLaw::Richards { .. });
        let mut worst_node = 0;
        for it in 0..settings.max_iterations {
            self.evaluate(&iterate);
            worst = 0.0;
            for i in 0..n {
                let mut r = self.geo.volume_m3[i] * (iterate[i] - theta_n[i])
                    - dt_s * self.scratch.sum[i].net;
                let sat_band =
                    (1.0 - self.soil(i).se_max()) * (self.geo.theta_s[i] - self.geo.theta_r[i]);
                pinned[i] = self.theta_cap[i].is_finite()
                    && iterate[i] >= self.geo.theta_s[i] - sat_band
                    && r < 0.0;
                if pinned[i] || (iterate[i] <= self.geo.theta_r[i] && r > 0.0) {
                    r = 0.0;
                }
                residual[i] = -r;
                let scaled = r.abs() / self.geo.volume_m3[i];
                if scaled > worst {
                    (worst, worst_node) = (scaled, i);
                }
            }
            if worst <= settings.tolerance_theta {
                // Fluxes in the scratch are those at θ*: apply them conservatively.
                self.apply(dt_s);
                return Ok(it + 1);
            }
            // Backtracking: a step along the last direction that did not lower the
            // residual is halved (down to MIN_RELAXATION) before a new direction is
            // solved for, so the residual falls at every accepted iterate and no cycle of
            // iterates can form; each new direction is tried in full first.
            if worst >= previous && relax > MIN_RELAXATION {
                relax *= 0.5;
                for i in 0..n {
                    iterate[i] = self.clamped(i, base[i] + relax * dtheta[i], base[i]);
                }
                continue;
            }
            previous = worst;
            let solve_started = std::time::Instant::now();
            self.assemble(dt_s, &mut diag, &mut coef);
            // Active set: a saturated node that wants more water is held at θs for this
            // linear solve (a Dirichlet node at h = 0), so it cannot pull its neighbours.
            for i in 0..n {
                if pinned[i] {
                    diag[i] = 1e30 * (1.0 + diag[i]);
                }
            }
            x.iter_mut().for_each(|v| *v = 0.0);
            pcg(
                &diag,
                &self.geo.edge_i,
                &self.geo.edge_j,
                &coef,
                &residual,
                &mut x,
                1e-12,
                4 * n + 100,
            );
            self.timers.linear_solve_s += solve_started.elapsed().as_secs_f64();
            base.copy_from_slice(&iterate);
            std::mem::swap(&mut dtheta, &mut last_dtheta);
            for i in 0..n {
                let soil = self.soil(i);
                dtheta[i] = if richards {
                    let nh = &self.scratch.node[i];
                    if soil.effective_saturation(iterate[i]) >= SWITCH_SE {
                        // Near saturation θ is the better primary variable: the linear step
                        // C·δh (the head curve is flat at θs, so θ(h + δh) − θ(h) stalls).
                        x[i] / nh.dh
                    } else {
                        soil.theta_of_head(nh.h + x[i]) - soil.theta_of_head(nh.h)
                    }
                } else {
                    x[i]
                };
                if !dtheta[i].is_finite() {
                    dtheta[i] = 0.0;
                }
            }
            if have_last {
                omega = aitken_factor(relax, &last_dtheta, &dtheta);
            }
            have_last = true;
            relax = omega;
            for i in 0..n {
                iterate[i] = self.clamped(i, base[i] + relax * dtheta[i], base[i]);
            }
        }
        Err(HydroError::ImplicitNotConverged {
            time_s: self.time_s,
            dt_s,
            residual: worst,
            node: worst_node,
            theta: iterate[worst_node],
        })
    }

    /// `t` clamped to node i's range [θr, cap], or `fallback` when it is not finite.
    fn clamped(&self, i: usize, t: f64, fallback: f64) -> f64 {
        if t.is_finite() {
            t.clamp(self.geo.theta_r[i], self.theta_cap[i])
        } else {
            fallback
        }
    }

    /// Diagonal and edge coefficients of the Picard system at the last evaluation.
    fn assemble(&self, dt: f64, diag: &mut [f64], coef: &mut [f64]) {
        let geo = &self.geo;
        let sc = &self.scratch;
        match self.config.flux_law {
            FluxLaw::Richards { mean } => {
                for i in 0..diag.len() {
                    diag[i] = geo.volume_m3[i] / sc.node[i].dh;
                }
                for e in 0..coef.len() {
                    let (i, j) = (geo.edge_i[e] as usize, geo.edge_j[e] as usize);
                    let (ni, nj) = (&sc.node[i], &sc.node[j]);
                    coef[e] = dt
                        * mean.combine(ni.k, nj.k, ni.h, nj.h + geo.edge_dz_m[e])
                        * geo.edge_g_m[e];
                }
                for link in &self.links {
                    if let BoundaryKind::FixedHead { h_m } = link.kind {
                        let i = link.node;
                        let soil = self.soil(i);
                        let kb = soil.conductivity_m_per_s(soil.theta_of_head(h_m));
                        let ni = &sc.node[i];
                        let k = mean.combine(ni.k, kb, ni.h + geo.z_m[i], h_m + link.face_height_m);
                        diag[i] += dt * k * link.area_m2 / link.distance_m;
                    }
                }
            }
            law => {
                diag.copy_from_slice(&geo.volume_m3);
                for e in 0..coef.len() {
                    coef[e] = dt * sc.edge[e].c;
                }
                for link in &self.links {
                    if let BoundaryKind::FixedHead { h_m } = link.kind {
                        let i = link.node;
                        let soil = self.soil(i);
                        let tb = soil.theta_of_head(h_m);
                        let db = match law {
                            FluxLaw::ConstantDiffusivity { d_m2_per_s } => d_m2_per_s,
                            _ => soil.diffusivity_m2_per_s(tb),
                        };
                        let di = if geo.w_m2[i] > 0.0 {
                            sc.node[i].dw / geo.w_m2[i]
                        } else {
                            0.0
                        };
                        diag[i] += dt * harmonic_mean(db, di) * link.area_m2 / link.distance_m;
                    }
                }
            }
        }
    }

    pub(crate) fn advance_implicit(
        &mut self,
        interval_s: f64,
    ) -> Result<AdvanceReport, HydroError> {
        let t_end = self.time_s + interval_s;
        let s = self.config.implicit;
        let mut rep = AdvanceReport {
            min_dt_s: f64::INFINITY,
            ..Default::default()
        };
        self.implicit_dt_s = self.implicit_dt_s.clamp(s.min_dt_s, s.max_dt_s);
        // The size of the last rejected step, lifted by CEILING_RISE per accepted step:
        // growth stops short of it, so the step does not climb straight back into the
        // size that failed (each failure costs `max_iterations` solves).
        let mut ceiling = f64::INFINITY;
        while self.time_s < t_end {
            self.check_stop()?;
            if rep.steps + rep.rejected_steps >= s.max_steps {
                return Err(HydroError::ImplicitTooManySteps {
                    interval_s,
                    max_steps: s.max_steps,
                    time_s: self.time_s,
                    dt_s: self.implicit_dt_s,
                });
            }
            let (dt, landing) = self.cut_step(self.implicit_dt_s, t_end);
            match self.step_implicit(dt) {
                Ok(iters) => {
                    if let Some(target) = landing {
                        self.time_s = target;
                    }
                    rep.steps += 1;
                    rep.iterations += iters;
                    rep.min_dt_s = rep.min_dt_s.min(dt);
                    rep.max_dt_s = rep.max_dt_s.max(dt);
                    if iters <= GROW_BELOW_ITERATIONS && dt >= self.implicit_dt_s * (1.0 - 1e-12) {
                        let grown = (self.implicit_dt_s * s.growth)
                            .min(s.max_dt_s)
                            .min(CEILING_MARGIN * ceiling);
                        self.implicit_dt_s = self.implicit_dt_s.max(grown);
                    }
                    ceiling *= CEILING_RISE;
                }
                Err(e) => {
                    if dt <= s.min_dt_s {
                        return Err(e);
                    }
                    rep.rejected_steps += 1;
                    ceiling = dt;
                    self.implicit_dt_s = (0.5 * dt).max(s.min_dt_s);
                }
            }
        }
        if rep.steps == 0 {
            rep.min_dt_s = 0.0;
        }
        Ok(rep)
    }
}

/// Aitken's dynamic relaxation factor (Irons & Tuck 1969, in the vector form of Küttler &
/// Wall 2008) for the next Picard increment `d1` after `d0` taken with factor `omega`:
///
/// ```text
/// ω₁ = −ω₀ · ⟨d₀, d₁ − d₀⟩ / ‖d₁ − d₀‖²
/// ```
///
/// For a fixed-point iteration that converges linearly with factor ρ (d₁ ≈ ρ·d₀) this is
/// 1/(1 − ρ): about ½ for the alternating overshoot ρ → −1 of a frozen-conductivity
/// iteration near saturation, where a full step barely converges. Kept in
/// [[`MIN_RELAXATION`], 1].
pub(crate) fn aitken_factor(omega: f64, d0: &[f64], d1: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (a, b) in d0.iter().zip(d1) {
        let diff = b - a;
        num += a * diff;
        den += diff * diff;
    }
    let w = -omega * num / den;
    if w.is_finite() {
        w.clamp(MIN_RELAXATION, 1.0)
    } else {
        omega
    }
}

/// Jacobi-preconditioned conjugate gradients for `A x = b` with
/// `(A x)ᵢ = diagᵢ xᵢ + Σ_e coef_e (xᵢ − x_other)` (symmetric positive definite when
/// diag > 0). Sequential; returns the iterations used.
#[allow(clippy::too_many_arguments)] // the matrix as assembled (diagonal, edges, coefficients), b, x, stop rule
pub(crate) fn pcg(
    diag: &[f64],
    ei: &[u32],
    ej: &[u32],
    coef: &[f64],
    b: &[f64],
    x: &mut [f64],
    rel_tol: f64,
    max_it: usize,
) -> usize {
    let n = diag.len();
    let apply = |v: &[f64], out: &mut [f64]| {
        for i in 0..n {
            out[i] = diag[i] * v[i];
        }
        for e in 0..coef.len() {
            let (i, j) = (ei[e] as usize, ej[e] as usize);
            let f = coef[e] * (v[i] - v[j]);
            out[i] += f;
            out[j] -= f;
        }
    };
    let mut pre = diag.to_vec();
    for e in 0..coef.len() {
        pre[ei[e] as usize] += coef[e];
        pre[ej[e] as usize] += coef[e];
    }
    for p in pre.iter_mut() {
        *p = if *p > 0.0 { 1.0 / *p } else { 1.0 };
    }
    let mut r = vec![0.0; n];
    apply(x, &mut r);
    for i in 0..n {
        r[i] = b[i] - r[i];
    }
    let bnorm = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    if bnorm == 0.0 {
        return 0;
    }
    let mut z: Vec<f64> = (0..n).map(|i| pre[i] * r[i]).collect();
    let mut p = z.clone();
    let mut ap = vec![0.0; n];
    let mut rz: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
    for it in 0..max_it {
        apply(&p, &mut ap);
        let pap: f64 = p.iter().zip(&ap).map(|(a, b)| a * b).sum();
        if pap.is_nan() || pap <= 0.0 {
            return it;
        }
        let alpha = rz / pap;
        for i in 0..n {
            x[i] += alpha * p[i];
            r[i] -= alpha * ap[i];
        }
        let rnorm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        if rnorm <= rel_tol * bnorm {
            return it + 1;
        }
        for i in 0..n {
            z[i] = pre[i] * r[i];
        }
        let rz_new: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
        let beta = rz_new / rz;
        rz = rz_new;
        for i in 0..n {
            p[i] = z[i] + beta * p[i];
        }
    }
    max_it
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aitken_gives_one_over_one_minus_the_contraction() {
        let d0 = [1.0, -2.0, 0.5];
        for (rho, want) in [
            (-1.0, 0.5),
            (-0.94, 1.0 / 1.94),
            (-0.5, 1.0 / 1.5),
            (0.5, 1.0),
        ] {
            let d1: Vec<f64> = d0.iter().map(|d| rho * d).collect();
            let w = aitken_factor(1.0, &d0, &d1);
            assert!((w - want).abs() < 1e-12, "ρ = {rho}: ω = {w}, want {want}");
        }
        // Taken at half, an alternating iteration asks for half of that.
        let d1: Vec<f64> = d0.iter().map(|d| -0.5 * d).collect();
        assert!((aitken_factor(0.5, &d0, &d1) - 0.5 / 1.5).abs() < 1e-12);
        // No change between increments: the factor stays.
        assert_eq!(aitken_factor(0.25, &d0, &d0), 0.25);
    }

    #[test]
    fn pcg_solves_a_small_laplacian() {
        // 3 nodes in a chain, diag 1, coefficients 2: A = [[3,-2,0],[-2,5,-2],[0,-2,3]].
        let diag = [1.0, 1.0, 1.0];
        let (ei, ej, c) = ([0u32, 1], [1u32, 2], [2.0, 2.0]);
        let b = [1.0, 2.0, 3.0];
        let mut x = [0.0; 3];
        pcg(&diag, &ei, &ej, &c, &b, &mut x, 1e-14, 50);
        let ax = [
            3.0 * x[0] - 2.0 * x[1],
            -2.0 * x[0] + 5.0 * x[1] - 2.0 * x[2],
            -2.0 * x[1] + 3.0 * x[2],
        ];
        for k in 0..3 {
            assert!((ax[k] - b[k]).abs() < 1e-12, "{ax:?}");
        }
    }
}
