//! Contact and integration parameters, with their defaults and units.
//!
//! One object ([`IntegrationParameters`]) owns the time step; the critical estimate
//! it is checked against is computed by [`crate::World::critical_time_step`]:
//!
//! ```text
//! dt_crit = min_i min( sqrt(m_i / k_max), sqrt(I_i / (k_s r_i^2)) ),   k_max = max(k_n, k_s)
//! ```
//!
//! i.e. the period of the stiffest contact spring on the lightest particle divided by
//! 2π, in translation and in rotation. A single linear contact is stable up to
//! `2·sqrt(m_eff/k)`; several contacts on one particle lower that, so `sqrt(m/k)` is
//! the limit and the recommended step is a safety factor times it.

use crate::error::DemError;
use glam::DVec3;

/// How the friction coefficient of a contact is formed from the two particles'.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FrictionRule {
    /// μ = min(μᵢ, μⱼ): PFC's rule, and the default. For a wall contact the wall's
    /// own coefficient takes the place of μⱼ.
    #[default]
    Minimum,
    /// μ = (μᵢ + μⱼ)/2.
    Mean,
}

impl FrictionRule {
    /// The contact coefficient for two particle (or particle and wall) coefficients.
    #[inline(always)]
    pub fn combine(self, a: f64, b: f64) -> f64 {
        match self {
            FrictionRule::Minimum => a.min(b),
            FrictionRule::Mean => 0.5 * (a + b),
        }
    }
}

/// The contact model of a world: its elastic law (linear or Hertz–Mindlin, see
/// [`ElasticLaw`]), how the friction of a contact is formed, rolling resistance,
/// contact bonds and contact cohesion. The force loop evaluates the law through the
/// [`crate::ContactLaw`] trait (`contact_law.rs`), monomorphised per law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModel {
    /// The elastic and damping law of every sphere–sphere and sphere–wall contact.
    pub law: ElasticLaw,
    /// How μ of a contact is formed. Default [`FrictionRule::Minimum`].
    pub friction_rule: FrictionRule,
    /// Rolling resistance coefficient μ_r (dimensionless, ≥ 0). Default 0: none.
    /// As PFC's `rrlinear`: a moment M_r ← R(M_r) − k_r Δθ_b with k_r = k_t R̄²,
    /// k_t the contact's tangential stiffness (k_s for the linear law),
    /// R̄ = rᵢrⱼ/(rᵢ + rⱼ) (r for a wall contact), Δθ_b the relative bend rotation of
    /// the step, and |M_r| ≤ μ_r R̄ max(F_n, 0). Spheres without it roll down any
    /// slope; geomechanical slopes of spheres need it.
    pub rolling_resistance: f64,
    /// Contact bonds (cohesion), part of the linear law only. Default: none (both
    /// strengths 0).
    pub bond: BondStrength,
    /// Contact cohesion (a Mohr–Coulomb contact that does not break), either law.
    /// Default: none.
    pub cohesion: ContactCohesion,
}

/// Which elastic law a contact follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ElasticLaw {
    /// The linear spring–dashpot of PFC's linear model and LAMMPS' `hooke/history`
    /// (`contact_sphere_sphere.rs`); walls use their own [`WallMaterial`] springs.
    Linear(LinearSprings),
    /// Hertz–Mindlin with no slip (LIGGGHTS' `hertz` with tangential damping, EDEM's
    /// default; `contact_hertz_mindlin.rs`); walls are rigid.
    HertzMindlin(HertzMindlin),
}

/// The linear law's springs (the paper's section 2.2 names kn, ks and μ as the
/// micro-parameters).
///
/// ```text
/// F_n = k_n δ − c_n v_n,      c_n = 2 ζ sqrt(m_eff k_n),  m_eff = mᵢmⱼ/(mᵢ+mⱼ)
/// u_s ← R(u_s) + v_t Δt,      F_s = k_s u_s,  |F_s| ≤ μ max(F_n, 0)
/// ```
///
/// δ is the overlap, v_n and v_t the normal and tangential relative velocity at the
/// contact point, u_s the incremental shear displacement carried across steps and
/// rotated (R) onto the current tangent plane with its length kept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSprings {
    /// Normal stiffness k_n, N/m. No default: the paper uses 5e7.
    pub kn_n_per_m: f64,
    /// Shear stiffness k_s, N/m. No default: the paper uses 5e7.
    pub ks_n_per_m: f64,
    /// Viscous normal damping ratio ζ (dimensionless, 0 ≤ ζ < 1). Default 0: none.
    /// The coefficient of restitution of a binary impact is then
    /// `e = exp(−ζπ/√(1−ζ²))`. The damped normal force is not clipped at zero
    /// (as LAMMPS' hooke), so that relation holds exactly.
    pub normal_damping_ratio: f64,
}

/// Hertz–Mindlin (no-slip) constants, as LIGGGHTS' `hertz` model takes them.
///
/// ```text
/// 1/E* = (1 − νᵢ²)/Eᵢ + (1 − νⱼ²)/Eⱼ,   1/G* = 2(2 − νᵢ)(1 + νᵢ)/Eᵢ + 2(2 − νⱼ)(1 + νⱼ)/Eⱼ
/// S_n = 2 E* √(R* δ),   S_t = 8 G* √(R* δ),   R* = rᵢrⱼ/(rᵢ + rⱼ)
/// F_n = (4/3) E* √R* δ^{3/2} − 2 √(5/6) β √(S_n m*) v_n
/// F_t = S_t u_s − 2 √(5/6) β √(S_t m*) v_t,   |F_t| ≤ μ max(F_n, 0)
/// β = ln e / √(ln² e + π²)
/// ```
///
/// Every particle has the same E and ν. A wall is rigid (E_wall → ∞: R* = r,
/// m* = m, 1/E* = (1 − ν²)/E, 1/G* = 2(2 − ν)(1 + ν)/E); of its [`WallMaterial`]
/// only the friction is used. The damping makes the restitution independent of
/// the impact speed (the δ^{1/4} growth of √S_n matches Hertz's stiffening); it
/// equals e only approximately (`contact_hertz_mindlin.rs` states by how much).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzMindlin {
    /// Young's modulus E of the particles, Pa (> 0).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν of the particles (0 ≤ ν < 0.5).
    pub poisson_ratio: f64,
    /// Coefficient of restitution e of the damping model (0 < e ≤ 1; 1: no damping).
    pub restitution: f64,
}

/// Contact bonds: PFC's linear contact bond, with its strengths given as stresses on
/// a bond area so that the cohesion they give does not depend on the particle size.
///
/// A bonded contact carries tension and is not limited by Coulomb friction. With the
/// bond area A = π·r̄², r̄ = min(rᵢ, rⱼ) (r for a wall contact):
///
/// ```text
/// F_n = k_n δ            (δ < 0 allowed: tension, while the pair is listed)
/// breaks in tension when −F_n > σ_t A,   in shear when k_s|u_s| > τ_b A,
/// in bending when |M| > σ_t π r̄³/4
/// ```
///
/// A bonded contact also resists bending (M up to σ_t π r̄³/4, see
/// `contact_sphere_sphere.rs`). A broken bond is gone for good; the contact is then
/// frictional (and drops when the spheres part). Wall bonds carry shear and bending
/// but no tension: a wall bond holds the particle against sliding up to τ_b A and
/// against rolling, but breaks when the particle lifts off (the wall contact ends at
/// δ = 0). Bonds are made by [`crate::World::set_bonding`]: while it
/// is on, every new touching contact becomes bonded.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BondStrength {
    /// Tensile strength σ_t of a bond, Pa (≥ 0).
    pub tensile_pa: f64,
    /// Shear strength τ_b of a bond, Pa (≥ 0).
    pub shear_pa: f64,
    /// Whether particles bond to walls (shear only, see above).
    pub to_walls: bool,
}

/// Contact cohesion: a touching, unbonded contact is pulled together by a cohesive
/// force and gets the same force as a sliding strength besides its friction, on the
/// bond area A = π·r̄², r̄ = min(rᵢ, rⱼ) (r for a wall contact), and nothing destroys it:
///
/// ```text
/// F_n ← F_n − c_c·A                      (tension up to c_c·A while δ > 0)
/// |F_t| ≤ μ·max(F_n, 0) + c_c·A
/// ```
///
/// It is a Mohr–Coulomb contact with a tensile strength equal to its cohesion (the
/// contact bond's tensile = shear choice), reversible as a capillary bridge or the
/// adhesion of LIGGGHTS' `cohesion sjkr` is: it ends when the spheres part and acts
/// again at every new contact, so a soil keeps its cohesion after it has sheared.
/// The potential ½k_n δ² − c_c A δ (δ > 0, 0 apart) is continuous at δ = 0, so the
/// adhesion does no net work over a contact's life. A [`BondStrength`] is brittle
/// instead: a bond is gone once passed, so its share of the peak depends on how many
/// bonds survive to it. The tension is what gives a packing a macroscopic c′: sheared,
/// a packing dilates, opening contacts, and a sliding strength alone acts only as
/// more friction (soil-calib `strength_envelope.rs` gives the c′ that c_c makes).
/// The strength-reduction factor divides c_c as it divides μ.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactCohesion {
    /// Cohesive stress c_c on the contact's bond area, Pa (≥ 0; 0: none).
    pub stress_pa: f64,
    /// Whether particle–wall contacts have it too.
    pub to_walls: bool,
}

impl BondStrength {
    /// True when bonds can exist (some strength is positive).
    pub fn any(&self) -> bool {
        self.tensile_pa > 0.0 || self.shear_pa > 0.0
    }
}

impl ContactModel {
    /// A linear model with the given stiffnesses (N/m), no viscous damping and PFC's
    /// minimum friction rule.
    pub fn linear(kn_n_per_m: f64, ks_n_per_m: f64) -> Self {
        Self::linear_damped(kn_n_per_m, ks_n_per_m, 0.0)
    }

    /// A linear model with the given stiffnesses (N/m) and viscous normal damping
    /// ratio ζ, PFC's minimum friction rule.
    pub fn linear_damped(kn_n_per_m: f64, ks_n_per_m: f64, normal_damping_ratio: f64) -> Self {
        Self::with_law(ElasticLaw::Linear(LinearSprings {
            kn_n_per_m,
            ks_n_per_m,
            normal_damping_ratio,
        }))
    }

    /// A Hertz–Mindlin model, PFC's minimum friction rule, no rolling resistance.
    pub fn hertz_mindlin(law: HertzMindlin) -> Self {
        Self::with_law(ElasticLaw::HertzMindlin(law))
    }

    fn with_law(law: ElasticLaw) -> Self {
        Self {
            law,
            friction_rule: FrictionRule::Minimum,
            rolling_resistance: 0.0,
            bond: BondStrength::default(),
            cohesion: ContactCohesion::default(),
        }
    }

    /// The linear springs, when the law is linear.
    pub fn linear_springs(&self) -> Option<&LinearSprings> {
        match &self.law {
            ElasticLaw::Linear(s) => Some(s),
            ElasticLaw::HertzMindlin(_) => None,
        }
    }

    /// Checks every field; the error names the field and what would be accepted.
    pub fn validate(&self) -> Result<(), DemError> {
        match &self.law {
            ElasticLaw::Linear(s) => s.validate()?,
            ElasticLaw::HertzMindlin(h) => {
                h.validate()?;
                if self.bond.any() {
                    return Err(DemError::InvalidContactParameter {
                        field: "bond",
                        value: self.bond.tensile_pa.max(self.bond.shear_pa),
                        expected:
                            "no bond strengths with the Hertz–Mindlin law (contact bonds \
                                   are part of the linear law): set both to 0 or use the linear law",
                    });
                }
            }
        }
        let r = self.rolling_resistance;
        if !(r.is_finite() && r >= 0.0) {
            return Err(DemError::InvalidContactParameter {
                field: "rolling_resistance",
                value: r,
                expected: "a finite coefficient >= 0",
            });
        }
        for (field, v) in [
            ("bond.tensile_pa", self.bond.tensile_pa),
            ("bond.shear_pa", self.bond.shear_pa),
            ("cohesion.stress_pa", self.cohesion.stress_pa),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(DemError::InvalidContactParameter {
                    field,
                    value: v,
                    expected: "a finite strength >= 0 (Pa)",
                });
            }
        }
        Ok(())
    }
}

impl LinearSprings {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), DemError> {
        check_positive("kn_n_per_m", self.kn_n_per_m, ContactParam)?;
        check_positive("ks_n_per_m", self.ks_n_per_m, ContactParam)?;
        let z = self.normal_damping_ratio;
        if !(z.is_finite() && (0.0..1.0).contains(&z)) {
            return Err(DemError::InvalidContactParameter {
                field: "normal_damping_ratio",
                value: z,
                expected: "a damping ratio in [0, 1)",
            });
        }
        Ok(())
    }
}

impl HertzMindlin {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), DemError> {
        check_positive("youngs_modulus_pa", self.youngs_modulus_pa, ContactParam)?;
        let nu = self.poisson_ratio;
        if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
            return Err(DemError::InvalidContactParameter {
                field: "poisson_ratio",
                value: nu,
                expected: "a Poisson's ratio in [0, 0.5)",
            });
        }
        let e = self.restitution;
        if !(e.is_finite() && e > 0.0 && e <= 1.0) {
            return Err(DemError::InvalidContactParameter {
                field: "restitution",
                value: e,
                expected: "a coefficient of restitution in (0, 1]",
            });
        }
        Ok(())
    }
}

/// Material of a triangle-mesh wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallMaterial {
    /// Normal stiffness of sphere–wall contacts under the linear law, N/m (a
    /// Hertz–Mindlin wall is rigid and does not use it).
    pub kn_n_per_m: f64,
    /// Shear stiffness of sphere–wall contacts under the linear law, N/m.
    pub ks_n_per_m: f64,
    /// Wall friction coefficient; the contact uses the world's [`FrictionRule`] on it
    /// and the particle's coefficient.
    pub friction: f64,
    /// Viscous normal damping ratio of sphere–wall contacts under the linear law
    /// (m_eff = particle mass); Hertz–Mindlin uses its restitution for walls too.
    pub normal_damping_ratio: f64,
}

impl WallMaterial {
    /// Checks every field.
    pub fn validate(&self, wall: &str) -> Result<(), DemError> {
        let as_wall = |e: DemError| DemError::InvalidWall {
            wall: wall.to_string(),
            reason: e.to_string(),
        };
        check_positive("kn_n_per_m", self.kn_n_per_m, ContactParam).map_err(as_wall)?;
        check_positive("ks_n_per_m", self.ks_n_per_m, ContactParam).map_err(as_wall)?;
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(DemError::InvalidFriction {
                owner: format!("wall `{wall}`"),
                value: self.friction,
            });
        }
        let z = self.normal_damping_ratio;
        if !(z.is_finite() && (0.0..1.0).contains(&z)) {
            return Err(as_wall(DemError::InvalidContactParameter {
                field: "normal_damping_ratio",
                value: z,
                expected: "a damping ratio in [0, 1)",
            }));
        }
        Ok(())
    }
}

/// Which kind of parameter a positivity check is for (selects the error variant).
#[derive(Clone, Copy)]
pub(crate) struct ContactParam;
#[derive(Clone, Copy)]
pub(crate) struct IntegrationParam;

pub(crate) trait ParamKind {
    fn error(field: &'static str, value: f64, expected: &'static str) -> DemError;
}
impl ParamKind for ContactParam {
    fn error(field: &'static str, value: f64, expected: &'static str) -> DemError {
        DemError::InvalidContactParameter {
            field,
            value,
            expected,
        }
    }
}
impl ParamKind for IntegrationParam {
    fn error(field: &'static str, value: f64, expected: &'static str) -> DemError {
        DemError::InvalidIntegrationParameter {
            field,
            value,
            expected,
        }
    }
}

pub(crate) fn check_positive<K: ParamKind>(
    field: &'static str,
    value: f64,
    _kind: K,
) -> Result<(), DemError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(K::error(field, value, "a finite number > 0"))
    }
}

/// Time stepping and quasi-static control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegrationParameters {
    /// Time step Δt, s. Set it through [`crate::World::set_time_step`], which checks
    /// it against the critical estimate. Default 1e-4 s.
    pub dt_s: f64,
    /// Gravity, m/s². Default (0, 0, −9.81).
    pub gravity_m_per_s2: DVec3,
    /// PFC-style local damping α (0 ≤ α < 1): each force and moment component is
    /// reduced by α·|F|·sign(v). Default 0.7 (PFC's default, for quasi-static work);
    /// set 0 for dynamics.
    pub local_damping: f64,
    /// Verlet skin, as a fraction of the smallest radius: pairs closer than
    /// rᵢ + rⱼ + skin enter the neighbour list, rebuilt when anything has moved more
    /// than skin/2. Default 0.4.
    pub skin_fraction_of_min_radius: f64,
    /// Safety factor on the critical step for [`crate::World::recommended_time_step`].
    /// Default 0.2.
    pub time_step_safety: f64,
}

impl Default for IntegrationParameters {
    fn default() -> Self {
        Self {
            dt_s: 1e-4,
            gravity_m_per_s2: DVec3::new(0.0, 0.0, -9.81),
            local_damping: 0.7,
            skin_fraction_of_min_radius: 0.4,
            time_step_safety: 0.2,
        }
    }
}

impl IntegrationParameters {
    /// Checks every field except the step's stability (the world does that).
    pub fn validate(&self) -> Result<(), DemError> {
        check_positive("dt_s", self.dt_s, IntegrationParam)?;
        let g = self.gravity_m_per_s2;
        if !g.is_finite() {
            return Err(DemError::NonFiniteVector {
                owner: "integration parameters".into(),
                what: "gravity_m_per_s2",
                value: g.to_array(),
            });
        }
        let a = self.local_damping;
        if !(a.is_finite() && (0.0..1.0).contains(&a)) {
            return Err(DemError::InvalidIntegrationParameter {
                field: "local_damping",
                value: a,
                expected: "a local damping coefficient in [0, 1)",
            });
        }
        check_positive(
            "skin_fraction_of_min_radius",
            self.skin_fraction_of_min_radius,
            IntegrationParam,
        )?;
        let s = self.time_step_safety;
        if !(s.is_finite() && s > 0.0 && s <= 1.0) {
            return Err(DemError::InvalidIntegrationParameter {
                field: "time_step_safety",
                value: s,
                expected: "a safety factor in (0, 1]",
            });
        }
        Ok(())
    }
}
