//! What a particle's water does to its mechanics, per coupling interval: the three
//! models of the paper's Table 3 behind one trait.
//!
//! Over an interval [t, t + Δt_c] the coupling loop (`coupling.rs`) asks the model for
//! the water content θ at the interval's end, then for what that water does to each
//! particle, before it relaxes the mechanics:
//!
//! - **contact strength**: the friction coefficient μ(θ) of the calibrated law
//!   (Gu et al. 2022 eq. 10, or a scenario's `friction_law`; soil-calib), held as any
//!   [`FrictionLaw`];
//! - **weight**: m = ρ_dry V_s + ρ_w θ V with V = V_s / (1 − n), the water's weight
//!   counted when the scenario's `physics.weight_with_water` asks;
//! - **external force**: the pore-water force of hydro, −γ_w ∇(Se·h) V, or eq. 7's
//!   seepage force γ_w I V (eqs. 7–8), as `physics.seepage_form` says;
//! - **cohesion**: a bond strength per particle from θ, for a model that has one
//!   ([`WaterMechanics::set_cohesion`]; none of the three does);
//! - **suction stress** ([`WithSuctionStress`], `physics.suction_stress`, over any of
//!   the three): Bishop's effective stress, below.
//!
//! **Suction stress** (Lu & Likos 2006; hydro `suction_stress.rs`). The skeleton carries
//! the effective stress σ' = σ − σˢ, σˢ = γ_w·Se·h (≤ 0 in suction, γ_w·h under the water
//! table: Bishop's χ = Se). The DEM's contacts are the skeleton, so the water must load
//! them as σˢ loads σ': inside the soil by the body force −∇σˢ·V = −γ_w ∇(Se·h)·V (the
//! pore-water force of hydro, buoyancy and seepage under the water table), and where the
//! soil meets the air by the traction −σˢ that presses the free surface in
//! (σ'·n = −σˢ n where σ·n = 0). Each particle i of the free surface (the rain's
//! catchment: plan area A_i, ground gradient ∇z there, radius rᵢ, outward normal n̂)
//! takes
//!
//! ```text
//! F_i = −χu_w,s · A_i · (∂z/∂x, ∂z/∂y, −1)      (N: over its surface area, inward)
//! χu_w,s = χu_w(θᵢ) + rᵢ n̂·∇(χu_w)ᵢ             (carried from the centre to the surface)
//! ```
//!
//! with χu_w = γ_w·Se·h and its gradient those of the body force, so the traction and
//! the body force are one discrete field (hydro's `bishop_pressure_field`; the
//! saturated model, whose θ does not move, uses the suction stress of its θ alone).
//!
//! Over the bed and walls nothing is added: their contacts carry σ' by themselves. So
//! drying confines the skeleton and raises every contact's Coulomb limit, wetting takes
//! it back and saturation removes it, and a layer on a plane holds by Lu & Godt's (2008)
//! infinite-slope FS. A uniform suction in a closed box is the same skeleton at σₙ − σˢ
//! (soil-calib's direct shear with `suction_stress_pa`).
//!
//! Why not an adhesion at each contact carrying the same mean stress (a capillary-bridge
//! picture): in the direct shear its pulls follow the contacts into the compression
//! direction as the sample shears, and a sample at σₙ = 50 kPa with 108 kPa of suction
//! peaked at 0.74 of the strength the effective stress predicts (103 against 139 kPa).
//!
//! | model (Table 3)           | θ over the rain               | μ, m from θ | external force |
//! |---------------------------|-------------------------------|-------------|----------------|
//! | [`Proposed`]              | moisture transfer (hydro)     | yes         | seepage        |
//! | [`SaturatedWaterContent`] | linear ramp to θs, no transfer| yes         | none           |
//! | [`SeepageForceOnly`]      | moisture transfer (hydro)     | no (θ₀'s)   | seepage        |
//!
//! Every model settles on the same state: friction and weight from the initial θ
//! ([`WetParticles::set_friction_and_mass`]), so one settle serves all three.

use crate::error::ScenarioError;
use crate::record::MassBalanceRecord;
use crate::schema::{ModelVariant, Scenario, SeepageDirectionSpec, SeepageForm};
use dem_core::{DVec3, World};
use hydro::suction_stress::suction_stresses_pa;
use hydro::{HydroError, HydroModel, MassBalance, Scheme, SeepageDirection, VanGenuchten};
use soil_calib::{ClampRecord, FrictionLaw};

/// Density of water, kg/m³.
pub const WATER_DENSITY_KG_PER_M3: f64 = 1000.0;

/// The particles' material that water acts on: the friction law μ(θ), the dry density
/// and each particle's solid and equivalent volumes.
#[derive(Debug, Clone)]
pub struct WetParticles<L> {
    law: L,
    density_kg_per_m3: f64,
    solid_m3: Vec<f64>,
    volume_m3: Vec<f64>,
    weight_with_water: bool,
}

impl<L: FrictionLaw> WetParticles<L> {
    /// The particles of `world`, packed at `porosity`: solid volumes V_s from the world,
    /// equivalent volumes V = V_s / (1 − n).
    pub fn new(
        law: L,
        world: &World,
        porosity: f64,
        density_kg_per_m3: f64,
        weight_with_water: bool,
    ) -> Self {
        let p = world.particles();
        let n = world.len();
        Self {
            law,
            density_kg_per_m3,
            solid_m3: (0..n).map(|i| p.volume(i)).collect(),
            volume_m3: (0..n).map(|i| p.volume(i) / (1.0 - porosity)).collect(),
            weight_with_water,
        }
    }

    /// The friction law μ(θ).
    pub fn law(&self) -> &L {
        &self.law
    }

    /// Equivalent volumes V = V_s / (1 − n), m³ (the weights of θ means).
    pub fn volumes_m3(&self) -> &[f64] {
        &self.volume_m3
    }

    /// μ at water content `theta`, a clamp outside the law's range counted in `clamp`.
    pub fn friction(&self, theta: f64, clamp: &mut ClampRecord) -> f64 {
        self.law.mu_recorded(theta, clamp)
    }

    /// Mass of particle `i` at water content `theta`, kg: ρ_dry V_s, plus ρ_w θ V when
    /// the water's weight counts.
    pub fn mass_kg(&self, i: usize, theta: f64) -> f64 {
        self.density_kg_per_m3 * self.solid_m3[i]
            + if self.weight_with_water {
                WATER_DENSITY_KG_PER_M3 * theta * self.volume_m3[i]
            } else {
                0.0
            }
    }

    /// Sets every particle's friction coefficient and mass from `theta`.
    pub fn set_friction_and_mass(
        &self,
        world: &mut World,
        theta: &[f64],
        clamp: &mut ClampRecord,
        file: &str,
    ) -> Result<(), ScenarioError> {
        for (i, &th) in theta.iter().enumerate() {
            world
                .set_friction(i, self.friction(th, clamp))
                .map_err(|source| dem_error(file, "friction_law", source))?;
            world
                .set_mass(i, self.mass_kg(i, th))
                .map_err(|source| dem_error(file, "mechanics.density_kg_per_m3", source))?;
        }
        Ok(())
    }
}

/// A dem-core error on a scenario field.
pub(crate) fn dem_error(file: &str, field: &str, source: dem_core::DemError) -> ScenarioError {
    ScenarioError::Dem {
        file: file.into(),
        field: field.into(),
        source,
    }
}

/// One coupling interval, [start_s, start_s + length_s] from the start of the rain.
#[derive(Debug, Clone, Copy)]
pub struct Interval {
    /// Start, s.
    pub start_s: f64,
    /// Length Δt_c, s.
    pub length_s: f64,
    /// The hydro scheme that advances moisture.
    pub scheme: Scheme,
}

impl Interval {
    /// End, s.
    pub fn end_s(&self) -> f64 {
        self.start_s + self.length_s
    }
}

/// The hydro's water balance as of the last recorded state, and the storage at the
/// start of the rain.
#[derive(Debug, Clone, Copy)]
pub struct WaterBalance {
    /// The hydro's counters.
    pub hydro: MassBalance,
    /// Stored water, m³.
    pub storage_m3: f64,
    /// Stored water at the start of the rain, m³.
    pub storage0_m3: f64,
}

impl WaterBalance {
    /// The record: storage change, and the residual rain + in − Δstorage − runoff − out
    /// relative to the larger of the rain and the storage change (absolute when both
    /// are zero).
    pub fn record(&self) -> MassBalanceRecord {
        let b = &self.hydro;
        let storage_change = self.storage_m3 - self.storage0_m3;
        let residual =
            b.rain_in_m3 + b.boundary_in_m3 - storage_change - b.runoff_m3 - b.boundary_out_m3;
        let scale = b.rain_in_m3.abs().max(storage_change.abs());
        MassBalanceRecord {
            rain_in_m3: b.rain_in_m3,
            storage_change_m3: storage_change,
            runoff_m3: b.runoff_m3,
            boundary_out_m3: b.boundary_out_m3,
            closure_relative: if scale > 0.0 {
                residual.abs() / scale
            } else {
                residual.abs()
            },
        }
    }
}

/// The force the pore water exerts on each particle (eqs. 7–8, hydro `seepage.rs`).
#[derive(Debug, Clone, Copy)]
pub struct Seepage {
    /// Pore-pressure force or eq. 7's total-head form.
    pub form: SeepageForm,
    /// Direction of eq. 7's force (not used by the pore-pressure form).
    pub direction: SeepageDirection,
}

impl Seepage {
    /// The scenario's seepage force, `None` when `physics.seepage_force` is off.
    pub fn of(s: &Scenario) -> Option<Self> {
        let p = &s.physics;
        p.seepage_force.then(|| Self {
            form: p.seepage_form,
            direction: match p.seepage_direction {
                SeepageDirectionSpec::AlongGradient => SeepageDirection::AlongGradient,
                SeepageDirectionSpec::Fixed((x, y, z)) => {
                    SeepageDirection::Fixed(DVec3::new(x, y, z))
                }
            },
        })
    }

    /// The force on each particle of the hydro state, N.
    pub fn forces_n(&self, hydro: &HydroModel) -> Vec<DVec3> {
        match self.form {
            SeepageForm::PorePressure => hydro.pore_pressure_forces_n(),
            SeepageForm::TotalHead => hydro.seepage_forces_n(self.direction),
        }
    }
}

/// What a particle's water does to its mechanics, per coupling interval: one model of
/// Table 3. The loop calls, each interval: [`advance_water`](Self::advance_water),
/// [`external_forces_n`](Self::external_forces_n),
/// [`set_strength_and_weight`](Self::set_strength_and_weight),
/// [`set_cohesion`](Self::set_cohesion), then relaxes; at the end
/// [`mass_balance`](Self::mass_balance).
pub trait WaterMechanics<L: FrictionLaw> {
    /// The model of Table 3 this is.
    fn variant(&self) -> ModelVariant;

    /// What the run record's assumptions say about this model; `None` for the model as
    /// the paper states it.
    fn assumption(&self) -> Option<String>;

    /// Whether water moves through the contact network (hydro). When it does, the loop
    /// rebuilds the network from the contacts after each relaxation and the mass
    /// balance is the hydro's. Default true.
    fn transfers_water(&self) -> bool {
        true
    }

    /// Sets `theta` to the water content at the end of `interval`. Default: hydro
    /// advances over the interval and `theta` is its field.
    fn advance_water(
        &self,
        hydro: &mut HydroModel,
        interval: Interval,
        _theta0: &[f64],
        theta: &mut [f64],
    ) -> Result<(), HydroError> {
        hydro.advance(interval.length_s, interval.scheme)?;
        theta.copy_from_slice(hydro.theta());
        Ok(())
    }

    /// The external force on each particle for this interval, N, from the hydro state
    /// and the water content `theta` at the interval's end; `None` keeps the forces as
    /// they were (zero when the model never sets them).
    fn external_forces_n(&self, hydro: &HydroModel, theta: &[f64]) -> Option<Vec<DVec3>>;

    /// Sets each particle's friction coefficient and mass from `theta` (the water at
    /// the interval's end), or leaves them. Default: μ(θ) and the wet weight
    /// ([`WetParticles::set_friction_and_mass`]).
    fn set_strength_and_weight(
        &self,
        wet: &WetParticles<L>,
        world: &mut World,
        theta: &[f64],
        clamp: &mut ClampRecord,
        file: &str,
    ) -> Result<(), ScenarioError> {
        wet.set_friction_and_mass(world, theta, clamp, file)
    }

    /// Sets a cohesion or bond strength per particle from `theta`, for a model whose
    /// water holds the grains together (suction stress). Default: nothing, the bonds
    /// keep the scenario's `mechanics.bond` strengths.
    fn set_cohesion(
        &self,
        _world: &mut World,
        _theta: &[f64],
        _file: &str,
    ) -> Result<(), ScenarioError> {
        Ok(())
    }

    /// The body moved: from now the suction's traction acts on the free surface
    /// `surface` ([`free_surface_m2`] of the rain's new catchment). Default: nothing, for
    /// a model without a traction.
    fn set_free_surface(&mut self, _surface: Vec<SurfaceParticle>) {}

    /// The run's water balance. Default: the hydro's, as of the last recorded state.
    fn mass_balance(
        &self,
        balance: &WaterBalance,
        _wet: &WetParticles<L>,
        _theta0: &[f64],
        _theta: &[f64],
    ) -> MassBalanceRecord {
        balance.record()
    }
}

/// The proposed model: moisture transfer, μ(θ) and wet weight, seepage force.
#[derive(Debug, Clone, Copy)]
pub struct Proposed {
    /// The seepage force, `None` when the scenario switches it off.
    pub seepage: Option<Seepage>,
}

impl<L: FrictionLaw> WaterMechanics<L> for Proposed {
    fn variant(&self) -> ModelVariant {
        ModelVariant::Proposed
    }

    fn assumption(&self) -> Option<String> {
        None
    }

    fn external_forces_n(&self, hydro: &HydroModel, _theta: &[f64]) -> Option<Vec<DVec3>> {
        self.seepage.map(|s| s.forces_n(hydro))
    }
}

/// The saturated-water-content model: θ ramps linearly from its initial value to θs
/// everywhere over the rain; friction and weight follow θ; no transfer, no seepage.
#[derive(Debug, Clone, Copy)]
pub struct SaturatedWaterContent {
    /// Saturated water content θs of the soil.
    pub theta_s: f64,
    /// When θ reaches θs: the end of the rain (at least one coupling interval), s.
    pub rain_end_s: f64,
}

impl SaturatedWaterContent {
    /// θ at `time_s`: θ₀ + (θs − θ₀)·min(t / t_rain_end, 1).
    pub fn ramp(&self, time_s: f64, theta0: &[f64], theta: &mut [f64]) {
        let frac = (time_s / self.rain_end_s).min(1.0);
        for (th, &th0) in theta.iter_mut().zip(theta0) {
            *th = th0 + (self.theta_s - th0) * frac;
        }
    }
}

impl<L: FrictionLaw> WaterMechanics<L> for SaturatedWaterContent {
    fn variant(&self) -> ModelVariant {
        ModelVariant::SaturatedWaterContent
    }

    fn assumption(&self) -> Option<String> {
        Some(format!(
            "model saturated_water_content: θ ramps linearly from its initial value to θs = {} over the \
             rain ({} s); friction and weight follow θ; no transfer, no seepage force",
            self.theta_s, self.rain_end_s
        ))
    }

    fn transfers_water(&self) -> bool {
        false
    }

    fn advance_water(
        &self,
        _hydro: &mut HydroModel,
        interval: Interval,
        theta0: &[f64],
        theta: &mut [f64],
    ) -> Result<(), HydroError> {
        self.ramp(interval.end_s(), theta0, theta);
        Ok(())
    }

    fn external_forces_n(&self, _hydro: &HydroModel, _theta: &[f64]) -> Option<Vec<DVec3>> {
        None
    }

    /// No rain enters and none leaves: the balance is the water added by the ramp,
    /// Σ (θ − θ₀) V, and closes exactly.
    fn mass_balance(
        &self,
        _balance: &WaterBalance,
        wet: &WetParticles<L>,
        theta0: &[f64],
        theta: &[f64],
    ) -> MassBalanceRecord {
        let stored: f64 = theta
            .iter()
            .zip(theta0)
            .zip(wet.volumes_m3())
            .map(|((a, b), v)| (a - b) * v)
            .sum();
        MassBalanceRecord {
            rain_in_m3: 0.0,
            storage_change_m3: stored,
            runoff_m3: 0.0,
            boundary_out_m3: 0.0,
            closure_relative: 0.0,
        }
    }
}

/// The seepage-force model: moisture moves as in the proposed model, but only the
/// seepage force acts; friction and weight keep their initial values.
#[derive(Debug, Clone, Copy)]
pub struct SeepageForceOnly {
    /// The seepage force, `None` when the scenario switches it off.
    pub seepage: Option<Seepage>,
}

impl<L: FrictionLaw> WaterMechanics<L> for SeepageForceOnly {
    fn variant(&self) -> ModelVariant {
        ModelVariant::SeepageForce
    }

    fn assumption(&self) -> Option<String> {
        Some(
            "model seepage_force: moisture moves as in the proposed model, but only the seepage force acts; \
             friction and weight keep their initial values"
                .into(),
        )
    }

    fn external_forces_n(&self, hydro: &HydroModel, _theta: &[f64]) -> Option<Vec<DVec3>> {
        self.seepage.map(|s| s.forces_n(hydro))
    }

    fn set_strength_and_weight(
        &self,
        _wet: &WetParticles<L>,
        _world: &mut World,
        _theta: &[f64],
        _clamp: &mut ClampRecord,
        _file: &str,
    ) -> Result<(), ScenarioError> {
        Ok(())
    }
}

/// One particle of the free surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceParticle {
    /// The particle.
    pub index: usize,
    /// Its free-surface vector A·(∂z/∂x, ∂z/∂y, −1), m²: its plan area A on the ground's
    /// gradient, pointing into the soil; its length is the surface area it stands for.
    pub vector_m2: DVec3,
    /// Its radius, m: the surface lies this far out from its centre.
    pub radius_m: f64,
}

impl SurfaceParticle {
    /// The unit outward normal of the surface there.
    pub fn outward_normal(&self) -> DVec3 {
        -self.vector_m2.normalize_or_zero()
    }
}

/// The free surface of the particles the rain reaches: for each (i, plan area A_i in
/// m²) of `catchment`, its vector on the gradient of the top facet of `ground` over
/// particle i's centre (flat where no facet covers it).
pub fn free_surface_m2(
    catchment: &[(usize, f64)],
    positions: &[DVec3],
    radii: &[f64],
    ground: &terrain_import::TriMesh,
    index_cell_m: f64,
) -> Vec<SurfaceParticle> {
    let index = terrain_import::height_field::PlanIndex::new(ground, index_cell_m);
    catchment
        .iter()
        .map(|&(i, area)| {
            let x = positions[i];
            let grad = index
                .top_surface(x.x, x.y)
                .map(|(_, t)| ground.area_normal(t))
                .filter(|n| n.z.abs() > 1e-12 * n.length())
                .map_or(DVec3::ZERO, |n| DVec3::new(-n.x / n.z, -n.y / n.z, 0.0));
            SurfaceParticle {
                index: i,
                vector_m2: area * (grad - DVec3::Z),
                radius_m: radii[i],
            }
        })
        .collect()
}

/// The traction of the water on the free surface, N per particle (zero elsewhere):
/// −χu_w·S, with χu_w = γ_w·Se·h at the surface taken from `field` (Pa, per particle)
/// and, when given, its gradient `grad` (Pa/m) carried from the centre out to the
/// surface (one radius along the outward normal).
pub fn surface_traction_n(
    surface: &[SurfaceParticle],
    field: &[f64],
    grad: Option<&[DVec3]>,
) -> Vec<DVec3> {
    let mut f = vec![DVec3::ZERO; field.len()];
    for p in surface {
        let i = p.index;
        let out = grad.map_or(0.0, |g| g[i].dot(p.outward_normal()) * p.radius_m);
        f[i] += -(field[i] + out) * p.vector_m2;
    }
    f
}

/// Suction stress over a model of Table 3 (module doc): the model's water, friction,
/// weight and balance; as external force the pore-water force −γ_w ∇(Se·h)·V of its
/// moving water (none when it moves none) plus the suction's traction on the free
/// surface.
#[derive(Debug, Clone)]
pub struct WithSuctionStress<M> {
    /// The model of Table 3 underneath.
    pub inner: M,
    /// The soil whose retention curve gives Se and h of θ.
    pub soil: VanGenuchten,
    /// The free surface ([`free_surface_m2`]).
    pub surface: Vec<SurfaceParticle>,
}

/// The record's note on the suction-stress model.
pub const SUCTION_STRESS_ASSUMPTION: &str =
    "suction stress (physics.suction_stress): Bishop's effective stress with χ = Se \
     (Lu & Likos 2006): the pore-water force −γw∇(Se·h)V inside and the traction −σˢ = \
     −γw·Se·h on the free surface (the rain's catchment particles, on the ground mesh's \
     gradient), set every interval and before the body settles";

impl<L: FrictionLaw, M: WaterMechanics<L>> WaterMechanics<L> for WithSuctionStress<M> {
    fn variant(&self) -> ModelVariant {
        self.inner.variant()
    }

    fn assumption(&self) -> Option<String> {
        Some(match self.inner.assumption() {
            Some(a) => format!("{a}; {SUCTION_STRESS_ASSUMPTION}"),
            None => SUCTION_STRESS_ASSUMPTION.into(),
        })
    }

    fn transfers_water(&self) -> bool {
        self.inner.transfers_water()
    }

    fn set_free_surface(&mut self, surface: Vec<SurfaceParticle>) {
        self.surface = surface;
    }

    fn advance_water(
        &self,
        hydro: &mut HydroModel,
        interval: Interval,
        theta0: &[f64],
        theta: &mut [f64],
    ) -> Result<(), HydroError> {
        self.inner.advance_water(hydro, interval, theta0, theta)
    }

    /// The pore-water force of the moving water and the free surface's traction, of
    /// one field: hydro's χu_w and its gradient when the water moves, else the
    /// suction stress of `theta` (the saturated model's ramp, uniform: no gradient).
    fn external_forces_n(&self, hydro: &HydroModel, theta: &[f64]) -> Option<Vec<DVec3>> {
        if self.inner.transfers_water() {
            let (field, grad) = hydro.bishop_pressure_field();
            let mut f = surface_traction_n(&self.surface, &field, Some(&grad));
            for ((a, g), &v) in f.iter_mut().zip(&grad).zip(hydro.volume_m3()) {
                *a -= *g * v;
            }
            Some(f)
        } else {
            let field = suction_stresses_pa(&self.soil, theta);
            Some(surface_traction_n(&self.surface, &field, None))
        }
    }

    fn set_strength_and_weight(
        &self,
        wet: &WetParticles<L>,
        world: &mut World,
        theta: &[f64],
        clamp: &mut ClampRecord,
        file: &str,
    ) -> Result<(), ScenarioError> {
        self.inner
            .set_strength_and_weight(wet, world, theta, clamp, file)
    }

    fn set_cohesion(
        &self,
        world: &mut World,
        theta: &[f64],
        file: &str,
    ) -> Result<(), ScenarioError> {
        self.inner.set_cohesion(world, theta, file)
    }

    fn mass_balance(
        &self,
        balance: &WaterBalance,
        wet: &WetParticles<L>,
        theta0: &[f64],
        theta: &[f64],
    ) -> MassBalanceRecord {
        self.inner.mass_balance(balance, wet, theta0, theta)
    }
}

/// The model a scenario names (`model`), on `soil` under rain that ends at
/// `rain_end_s`, with suction stress over it on the free `surface` when
/// `physics.suction_stress` asks.
pub fn model_of<L: FrictionLaw>(
    s: &Scenario,
    soil: &VanGenuchten,
    surface: &[SurfaceParticle],
    rain_end_s: f64,
) -> Box<dyn WaterMechanics<L>> {
    let suction = s.physics.suction_stress.then(|| (*soil, surface.to_vec()));
    let seepage = Seepage::of(s);
    match s.model {
        ModelVariant::Proposed => boxed(Proposed { seepage }, suction),
        ModelVariant::SaturatedWaterContent => boxed(
            SaturatedWaterContent {
                theta_s: soil.theta_s(),
                rain_end_s,
            },
            suction,
        ),
        ModelVariant::SeepageForce => boxed(SeepageForceOnly { seepage }, suction),
    }
}

/// `model`, with suction stress over it when `suction` gives the soil and surface.
fn boxed<L: FrictionLaw, M: WaterMechanics<L> + 'static>(
    model: M,
    suction: Option<(VanGenuchten, Vec<SurfaceParticle>)>,
) -> Box<dyn WaterMechanics<L>> {
    match suction {
        Some((soil, surface)) => Box::new(WithSuctionStress {
            inner: model,
            soil,
            surface,
        }),
        None => Box::new(model),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use soil_calib::FrictionLawSpec;

    fn eq10(weight_with_water: bool) -> WetParticles<soil_calib::AnyFrictionLaw> {
        WetParticles {
            law: FrictionLawSpec::Gu2022Eq10.validate().unwrap(),
            density_kg_per_m3: 1600.0,
            solid_m3: vec![2e-3, 1e-3],
            volume_m3: vec![4e-3, 2e-3],
            weight_with_water,
        }
    }

    #[test]
    fn wet_weight_is_the_dry_weight_plus_the_pore_water() {
        // m = ρ V_s + ρ_w θ V: 1600·2e-3 + 1000·0.25·4e-3 = 3.2 + 1.0 kg.
        assert!((eq10(true).mass_kg(0, 0.25) - 4.2).abs() < 1e-12);
        assert!((eq10(false).mass_kg(0, 0.25) - 3.2).abs() < 1e-12);
    }

    #[test]
    fn friction_outside_the_calibrated_range_is_clamped_and_counted() {
        let wet = eq10(true);
        let mut clamp = ClampRecord::default();
        // Eq. 10 at w = 20 %: 0.4056 + 0.36 − 0.16.
        assert!((wet.friction(0.20, &mut clamp) - 0.6056).abs() < 1e-12);
        // w = 1 % is below 5 %: μ(5 %) = 0.4056 + 0.09 − 0.01.
        assert!((wet.friction(0.01, &mut clamp) - 0.4856).abs() < 1e-12);
        assert_eq!((clamp.evaluations, clamp.below_range), (2, 1));
    }

    #[test]
    fn the_saturated_ramp_reaches_theta_s_at_the_end_of_the_rain_and_stays() {
        let m = SaturatedWaterContent {
            theta_s: 0.4,
            rain_end_s: 3600.0,
        };
        let theta0 = [0.1, 0.2];
        let mut theta = [0.0; 2];
        m.ramp(1800.0, &theta0, &mut theta);
        assert!((theta[0] - 0.25).abs() < 1e-12 && (theta[1] - 0.3).abs() < 1e-12);
        m.ramp(7200.0, &theta0, &mut theta);
        assert_eq!(theta, [0.4, 0.4]);
        // The water it adds is Σ (θ − θ₀) V = 0.3·4e-3 + 0.2·2e-3, and the balance closes.
        let balance = WaterBalance {
            hydro: MassBalance::default(),
            storage_m3: 0.0,
            storage0_m3: 0.0,
        };
        let r = WaterMechanics::mass_balance(&m, &balance, &eq10(true), &theta0, &theta);
        assert!((r.storage_change_m3 - 1.6e-3).abs() < 1e-15);
        assert_eq!((r.rain_in_m3, r.closure_relative), (0.0, 0.0));
    }

    #[test]
    fn the_hydro_balance_residual_is_relative_to_the_rain() {
        let hydro = MassBalance {
            rain_in_m3: 2.0,
            runoff_m3: 0.5,
            boundary_out_m3: 0.25,
            ..MassBalance::default()
        };
        let b = WaterBalance {
            hydro,
            storage_m3: 11.0,
            storage0_m3: 10.0,
        };
        // 2 − 1 − 0.5 − 0.25 = 0.25 of water unaccounted for, over 2 m³ of rain.
        let r = b.record();
        assert_eq!(r.storage_change_m3, 1.0);
        assert!((r.closure_relative - 0.125).abs() < 1e-15);
    }

    /// A plane z = 0.5 x (rising toward +x), in two triangles over [0, 4]².
    fn incline() -> terrain_import::TriMesh {
        let z = |x: f64| 0.5 * x;
        terrain_import::TriMesh {
            vertices: vec![
                DVec3::new(0.0, 0.0, z(0.0)),
                DVec3::new(4.0, 0.0, z(4.0)),
                DVec3::new(4.0, 4.0, z(4.0)),
                DVec3::new(0.0, 4.0, z(0.0)),
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            groups: None,
        }
    }

    #[test]
    fn the_free_surface_pushes_in_along_the_ground_normal_over_its_true_area() {
        let positions = [DVec3::new(1.0, 1.0, 0.4), DVec3::new(9.0, 9.0, 0.0)];
        let s = free_surface_m2(
            &[(0, 0.2), (1, 0.3)],
            &positions,
            &[0.1, 0.1],
            &incline(),
            1.0,
        );
        // On the incline: 0.2·(0.5, 0, −1), |S| = plan area / cos β; off the mesh: flat.
        assert!(
            (s[0].vector_m2 - DVec3::new(0.1, 0.0, -0.2)).length() < 1e-12,
            "{s:?}"
        );
        let beta = 0.5f64.atan();
        assert!((s[0].vector_m2.length() - 0.2 / beta.cos()).abs() < 1e-12);
        assert_eq!(s[1].vector_m2, DVec3::new(0.0, 0.0, -0.3));
        // −χu_w = 1 kPa of suction presses each particle in, carried out by its gradient
        // to the surface: the outward normal of the flat one is +z, one radius out.
        let field = [-1000.0, -1000.0];
        let grad = [DVec3::ZERO, DVec3::new(0.0, 0.0, -2000.0)];
        let f = surface_traction_n(&s, &field, Some(&grad));
        assert!((f[0] - s[0].vector_m2 * 1000.0).length() < 1e-9, "{f:?}");
        assert!(
            (f[1] - DVec3::new(0.0, 0.0, -0.3 * 1200.0)).length() < 1e-9,
            "{f:?}"
        );
    }

    #[test]
    fn only_the_saturated_model_stops_the_transfer() {
        type Law = soil_calib::AnyFrictionLaw;
        let models: [Box<dyn WaterMechanics<Law>>; 3] = [
            Box::new(Proposed { seepage: None }),
            Box::new(SaturatedWaterContent {
                theta_s: 0.4,
                rain_end_s: 3600.0,
            }),
            Box::new(SeepageForceOnly { seepage: None }),
        ];
        for m in &models {
            let v = m.variant();
            assert_eq!(
                m.transfers_water(),
                v != ModelVariant::SaturatedWaterContent
            );
            assert_eq!(m.assumption().is_none(), v == ModelVariant::Proposed);
        }
    }
}
