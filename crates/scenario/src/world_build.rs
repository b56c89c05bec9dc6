//! Assembling a world: terrain → bed wall and gauge → sphere fill → dem-core world.
//!
//! Only this crate turns files into a world (the architecture's rule). The slope comes
//! from any [`TerrainSource`] (the scenario's files or the Nanping generator, chosen by
//! [`crate::load::terrain_source`]); its bed keeps its facet groups as one dem-core
//! wall with groups, so the gauge is a group force. Particle masses start dry
//! (ρ_dry·V_s); the coupling adds water weight.

use crate::error::ScenarioError;
use crate::load::LoadedScenario;
use crate::schema::ContactLawSpec;
use dem_core::{
    ContactModel, DVec3, IntegrationParameters, ParticleSpec, TriMeshWall, WallId, WallMaterial,
    World,
};
use std::time::Instant;
use terrain_import::sphere_fill::{fill_planned, FillReport};
use terrain_import::{FacetGroup, TerrainSource, TriMesh};

/// The terrain meshes (metres, Z up).
#[derive(Debug, Clone)]
pub struct TerrainMeshes {
    /// The bed with its facet groups (0 = bed; Nanping: 1 = wall soil side, …).
    pub bed: TriMesh,
    /// The ground surface, top of the body.
    pub ground: TriMesh,
    /// What was assumed or repaired, in words.
    pub notes: Vec<String>,
}

/// The gauge: a facet group of the bed wall.
#[derive(Debug, Clone, Copy)]
pub struct Gauge {
    /// The wall.
    pub wall: WallId,
    /// The facet group.
    pub group: u32,
    /// Its area, m².
    pub area_m2: f64,
    /// Its area-weighted unit normal (into the soil for the Nanping wall).
    pub normal: DVec3,
}

/// A world ready for the coupling loop.
#[derive(Debug, Clone)]
pub struct Built {
    /// The dem-core world (particles at rest where the fill put them).
    pub world: World,
    /// The bed wall.
    pub bed_wall: WallId,
    /// The terrain meshes.
    pub terrain: TerrainMeshes,
    /// The gauge, if asked for.
    pub gauge: Option<Gauge>,
    /// The fill's report (count, porosity).
    pub fill: FillReport,
    /// What the scenario was costed at before the fill ([`crate::cost`]).
    pub cost: crate::cost::Cost,
    /// Wall-clock time to build, s.
    pub build_s: f64,
}

/// Builds the world of a scenario on the slope its `terrain` section names
/// ([`crate::load::terrain_source`]): terrain, fill, particles and walls.
pub fn build(l: &LoadedScenario) -> Result<Built, ScenarioError> {
    let t0 = Instant::now();
    let source = crate::load::terrain_source(l)?;
    let mut built = build_on(l, source)?;
    built.build_s = t0.elapsed().as_secs_f64();
    Ok(built)
}

/// Builds the world of a scenario on the slope `source` (the scenario's `terrain`
/// section is not read): fill, particles, the bed wall and the gauge. The fill is
/// costed first ([`crate::cost`]) and refused beyond the scenario's limits before
/// anything is allocated. The source's
/// meshes end up in [`Built::terrain`].
///
/// The source is a boxed trait object because the scenario picks it at run time, and
/// it is taken by value so its meshes move into the result. It is asked for its bed
/// and ground a handful of times per build, so the dynamic dispatch is nothing next
/// to the fill.
pub fn build_on(
    l: &LoadedScenario,
    source: Box<dyn TerrainSource>,
) -> Result<Built, ScenarioError> {
    let t0 = Instant::now();
    let s = &l.scenario;
    let f = &l.file;
    let p = &s.particles;
    let cost = crate::cost::plan(l, &*source)?;
    crate::cost::enforce(l, &cost, crate::cost::available_memory_bytes())?;
    let params = crate::cost::fill_params(l);
    let fill = fill_planned(source.bed(), source.ground(), &params, &cost.fill);
    let (packing, fill) = fill.map_err(|source| ScenarioError::Terrain {
        file: f.clone(),
        source: Box::new(source),
    })?;
    if packing.is_empty() {
        return Err(ScenarioError::invalid(
            f,
            "particles",
            format!("{}..{} m", p.radius_min_m, p.radius_max_m),
            "the fill placed no particle: the body is thinner than the smallest sphere; use smaller radii",
        ));
    }
    let m = &s.mechanics;
    let dem = |field: &str| {
        let field = field.to_string();
        let file = f.clone();
        move |source| ScenarioError::Dem {
            file,
            field,
            source,
        }
    };
    let mut model = match m.contact_law {
        ContactLawSpec::Linear => ContactModel::linear(m.kn_n_per_m, m.ks_n_per_m),
        ContactLawSpec::HertzMindlin {
            youngs_modulus_pa,
            poisson_ratio,
            restitution,
        } => ContactModel::hertz_mindlin(dem_core::HertzMindlin {
            youngs_modulus_pa,
            poisson_ratio,
            restitution,
        }),
    };
    model.rolling_resistance = m.rolling_resistance;
    if let Some(b) = &m.bond {
        model.bond = dem_core::BondStrength {
            tensile_pa: b.tensile_strength_pa,
            shear_pa: b.shear_strength_pa,
            to_walls: b.to_bed,
        };
    }
    if let Some((c, _)) = crate::cohesion_calibration::contact_cohesion(l)? {
        model.cohesion = c;
    }
    let ip = IntegrationParameters {
        gravity_m_per_s2: DVec3::new(0.0, 0.0, -9.81),
        local_damping: m.local_damping,
        time_step_safety: m.time_step_safety,
        ..IntegrationParameters::default()
    };
    let mut world = World::new(model, ip).map_err(dem("mechanics"))?;
    for (c, r) in packing.centers.iter().zip(&packing.radii) {
        world
            .add_particle(ParticleSpec {
                position_m: *c,
                radius_m: *r,
                density_kg_per_m3: m.density_kg_per_m3,
                friction: 0.5,
            })
            .map_err(dem("particles"))?;
    }
    let material = WallMaterial {
        kn_n_per_m: m.kn_n_per_m,
        ks_n_per_m: m.ks_n_per_m,
        friction: m.wall_friction,
        normal_damping_ratio: 0.0,
    };
    // The wall welds its own copy of the bed; the bed itself stays in `Built::terrain`
    // for the rain surface, the gauge and the stability columns.
    let bed = source.bed();
    let wall = TriMeshWall::new(
        "bed",
        bed.vertices.clone(),
        bed.triangles.clone(),
        bed.groups.clone(),
        material,
    )
    .map_err(dem("terrain.bed"))?;
    let bed_wall = world.add_wall(wall).map_err(dem("terrain.bed"))?;
    let dt = world.recommended_time_step();
    world
        .set_time_step(dt)
        .map_err(dem("mechanics.time_step_safety"))?;
    let gauge = match &s.wall_gauge {
        None => None,
        Some(g) => Some(gauge(f, bed, &source.facet_groups(), g.group, bed_wall)?),
    };
    let notes = source.notes();
    let (bed, ground) = source.into_meshes();
    let terrain = TerrainMeshes { bed, ground, notes };
    Ok(Built {
        world,
        bed_wall,
        terrain,
        gauge,
        fill,
        cost,
        build_s: t0.elapsed().as_secs_f64(),
    })
}

/// The gauge on facet group `group` of the bed: its area and area-weighted normal.
fn gauge(
    f: &str,
    bed: &TriMesh,
    groups: &[FacetGroup],
    group: u32,
    wall: WallId,
) -> Result<Gauge, ScenarioError> {
    let tris = bed.triangles_in_group(group);
    if tris.is_empty() {
        let have: Vec<String> = groups.iter().map(FacetGroup::to_string).collect();
        return Err(ScenarioError::invalid(
            f,
            "wall_gauge.group",
            group,
            format!(
                "no facet of the bed mesh is in this group; the bed's groups are {}",
                have.join(", ")
            ),
        ));
    }
    let mut n = DVec3::ZERO;
    let mut area = 0.0;
    for &t in &tris {
        n += bed.area_normal(t);
        area += bed.triangle_area_m2(t);
    }
    Ok(Gauge {
        wall,
        group,
        area_m2: area,
        normal: n.normalize_or_zero(),
    })
}
