//! The infinite-slope factor of safety per column: a cross-check of the DEM's strength
//! reduction on the same terrain and water field.
//!
//! For a column of soil of vertical depth Z over a planar slip surface (the bed) of
//! angle β, with effective friction tan φ', effective cohesion c', bulk unit weight γ,
//! and at the slip surface the effective saturation Se and pressure head ψ (negative in
//! suction), the form TRIGRS uses (Baum et al. 2008; with Lu & Godt's 2008 suction
//! stress −Se·ψ·γ_w in the unsaturated zone):
//!
//! ```text
//! FS = tan φ' / tan β + (c' − Se·ψ·γ_w·tan φ') / (γ·Z·sin β·cos β)
//! ```
//!
//! γ_w = 9 800 N/m³ (hydro's `GAMMA_W_N_PER_M3`, as the paper's eqs. 7–8). Suction
//! (ψ < 0) adds strength; positive pore pressure (ψ > 0, Se = 1) removes it. A flat
//! column (β = 0) has no driving stress: its FS is not defined (`None`), nor is that of
//! a column without soil (Z = 0).
//!
//! **On the scene.** [`ColumnGrid`] cuts the plan into square cells. Each cell's
//! column is taken at its centre: Z is the ground's height minus the bed's (the top
//! surfaces of the two meshes), β the gradient of the bed facet there. The water field
//! is the particles': Se and ψ are those of the volume-weighted mean θ of the
//! particles whose centres lie in the cell within a base layer above the bed
//! (`base_layer_m`, one particle diameter in the coupling), γ is
//! g·(ρ_particle·(1 − n) + ρ_w·θ̄) over all the column's particles (the DEM's own
//! weights: the solid fraction of the equivalent volume, plus the water when the
//! scenario weighs it), and tan φ' is either fixed or the friction law's μ at the base
//! θ (eq. 10 was fitted to direct shear tests, so it is the soil's tan φ'(w)).

use geometry::GridShape;
use glam::{DVec2, DVec3};
use terrain_import::height_field::PlanIndex;
use terrain_import::mesh::GROUP_BED;
use terrain_import::TriMesh;
use thiserror::Error;

/// Unit weight of water γ_w, N/m³.
pub const GAMMA_W_N_PER_M3: f64 = hydro::GAMMA_W_N_PER_M3;

/// Gravity used for the bulk unit weight, m/s² (dem-core's default).
pub const GRAVITY_M_PER_S2: f64 = 9.81;

/// A value the infinite-slope formula cannot use.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("infinite slope: `{field}` = {value} is invalid: {expected}")]
pub struct InfiniteSlopeError {
    /// The input's name.
    pub field: &'static str,
    /// The rejected value.
    pub value: f64,
    /// What would be accepted.
    pub expected: &'static str,
}

/// One column's inputs, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    /// Slope of the slip surface β, rad, in [0, π/2).
    pub beta_rad: f64,
    /// Vertical depth from the ground to the slip surface Z, m (≥ 0).
    pub depth_m: f64,
    /// Bulk unit weight γ, N/m³ (> 0).
    pub unit_weight_n_per_m3: f64,
    /// Effective friction tan φ' (≥ 0).
    pub tan_phi: f64,
    /// Effective cohesion c', Pa (≥ 0).
    pub cohesion_pa: f64,
    /// Effective saturation Se at the slip surface, in [0, 1].
    pub se: f64,
    /// Pressure head ψ at the slip surface, m (negative in suction).
    pub pressure_head_m: f64,
}

/// The infinite-slope FS of one column (`None` for a flat column or one without soil).
pub fn infinite_slope_fs(c: &Column) -> Result<Option<f64>, InfiniteSlopeError> {
    let bad = |field, value, expected| {
        Err(InfiniteSlopeError {
            field,
            value,
            expected,
        })
    };
    let half_pi = std::f64::consts::FRAC_PI_2;
    if !(c.beta_rad.is_finite() && (0.0..half_pi).contains(&c.beta_rad)) {
        return bad("beta_rad", c.beta_rad, "a slope angle in [0, π/2) rad");
    }
    if !(c.depth_m.is_finite() && c.depth_m >= 0.0) {
        return bad("depth_m", c.depth_m, "a finite depth >= 0 m");
    }
    if !(c.unit_weight_n_per_m3.is_finite() && c.unit_weight_n_per_m3 > 0.0) {
        return bad(
            "unit_weight_n_per_m3",
            c.unit_weight_n_per_m3,
            "a finite unit weight > 0 N/m³",
        );
    }
    if !(c.tan_phi.is_finite() && c.tan_phi >= 0.0) {
        return bad("tan_phi", c.tan_phi, "a finite tan φ' >= 0");
    }
    if !(c.cohesion_pa.is_finite() && c.cohesion_pa >= 0.0) {
        return bad("cohesion_pa", c.cohesion_pa, "a finite cohesion >= 0 Pa");
    }
    if !(c.se.is_finite() && (0.0..=1.0).contains(&c.se)) {
        return bad("se", c.se, "an effective saturation in [0, 1]");
    }
    if !c.pressure_head_m.is_finite() {
        return bad("pressure_head_m", c.pressure_head_m, "a finite head (m)");
    }
    if c.beta_rad == 0.0 || c.depth_m == 0.0 {
        return Ok(None);
    }
    let (s, co) = c.beta_rad.sin_cos();
    let friction = c.tan_phi / c.beta_rad.tan();
    let cohesion = c.cohesion_pa - c.se * c.pressure_head_m * GAMMA_W_N_PER_M3 * c.tan_phi;
    Ok(Some(
        friction + cohesion / (c.unit_weight_n_per_m3 * c.depth_m * s * co),
    ))
}

/// Where tan φ' comes from.
#[derive(Clone, Copy)]
pub enum TanPhi<'a> {
    /// One value everywhere.
    Fixed(f64),
    /// The friction law's μ at the column's base θ.
    Law(&'a dyn soil_calib::FrictionLaw),
}

impl std::fmt::Debug for TanPhi<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TanPhi::Fixed(t) => f.debug_tuple("Fixed").field(t).finish(),
            TanPhi::Law(l) => f.debug_tuple("Law").field(&l.calibrated_range()).finish(),
        }
    }
}

/// The water and weight of the particles, for [`ColumnGrid::evaluate`].
#[derive(Debug, Clone, Copy)]
pub struct ParticleWater<'a> {
    /// Centres, m.
    pub positions_m: &'a [DVec3],
    /// Equivalent volumes V = V_solid/(1 − n), m³ (the weights of the θ means).
    pub volumes_m3: &'a [f64],
    /// Water content θ.
    pub theta: &'a [f64],
}

/// The soil parameters of an evaluation.
#[derive(Debug, Clone, Copy)]
pub struct ColumnSoil<'a> {
    /// The retention curve (Se and ψ from θ).
    pub retention: &'a hydro::VanGenuchten,
    /// tan φ'.
    pub tan_phi: TanPhi<'a>,
    /// c', Pa.
    pub cohesion_pa: f64,
    /// Particle density ρ, kg/m³.
    pub particle_density_kg_per_m3: f64,
    /// Porosity n of the packing.
    pub porosity: f64,
    /// Whether the water's weight counts in γ.
    pub weight_with_water: bool,
    /// Thickness of the base layer whose θ gives Se and ψ, m.
    pub base_layer_m: f64,
}

/// The columns of a scene on a plan grid.
#[derive(Debug, Clone)]
pub struct ColumnGrid {
    /// Plan position of the south-west corner of cell (0, 0), m.
    pub origin_m: DVec2,
    /// Cell side, m.
    pub cell_m: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Per cell (row-major from the south, `[j * nx + i]`): bed height, depth Z and bed
    /// slope β (rad) at its centre; `None` where the ground or the bed is missing or
    /// the ground is not above the bed.
    pub columns: Vec<Option<(f64, f64, f64)>>,
}

/// The FS map of one state.
#[derive(Debug, Clone, PartialEq)]
pub struct FsMap {
    /// Plan position of the south-west corner of cell (0, 0), m.
    pub origin_m: [f64; 2],
    /// Cell side, m.
    pub cell_m: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// FS per cell (`[j * nx + i]`), `None` where there is no column, no particle in
    /// its base layer, or a flat bed.
    pub fs: Vec<Option<f64>>,
}

impl FsMap {
    /// The smallest FS and the plan centre of its cell, m.
    pub fn minimum(&self) -> Option<(f64, [f64; 2])> {
        let mut best: Option<(f64, usize)> = None;
        for (k, v) in self.fs.iter().enumerate() {
            if let Some(v) = *v {
                if best.is_none_or(|(b, _)| v < b) {
                    best = Some((v, k));
                }
            }
        }
        best.map(|(v, k)| {
            let (i, j) = (k % self.nx, k / self.nx);
            (
                v,
                [
                    self.origin_m[0] + (i as f64 + 0.5) * self.cell_m,
                    self.origin_m[1] + (j as f64 + 0.5) * self.cell_m,
                ],
            )
        })
    }
}

impl ColumnGrid {
    /// Cuts the ground's plan extent into cells of `cell_m` and measures each column.
    pub fn new(bed: &TriMesh, ground: &TriMesh, cell_m: f64) -> Result<Self, InfiniteSlopeError> {
        if !(cell_m.is_finite() && cell_m > 0.0) {
            return Err(InfiniteSlopeError {
                field: "cell_m",
                value: cell_m,
                expected: "a finite cell side > 0 m",
            });
        }
        let Some((lo, hi)) = ground.bounds() else {
            return Err(InfiniteSlopeError {
                field: "ground",
                value: 0.0,
                expected: "a ground mesh with at least one triangle",
            });
        };
        let bed_only = bed.group_only(GROUP_BED);
        let index_cell = 2.0 * cell_m;
        let bed_index = PlanIndex::new(&bed_only, index_cell);
        let ground_index = PlanIndex::new(ground, index_cell);
        let nx = (((hi.x - lo.x) / cell_m).ceil() as usize).max(1);
        let ny = (((hi.y - lo.y) / cell_m).ceil() as usize).max(1);
        let mut columns = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let x = lo.x + (i as f64 + 0.5) * cell_m;
                let y = lo.y + (j as f64 + 0.5) * cell_m;
                let col = match (bed_index.top_surface(x, y), ground_index.top_surface(x, y)) {
                    (Some((zb, t)), Some((zg, _))) if zg > zb => {
                        Some((zb, zg - zb, bed_only.gradient_deg(t).to_radians()))
                    }
                    _ => None,
                };
                columns.push(col);
            }
        }
        Ok(Self {
            origin_m: lo.truncate(),
            cell_m,
            nx,
            ny,
            columns,
        })
    }

    /// The cell of a plan point, if inside the grid.
    fn cell_of(&self, p: DVec3) -> Option<usize> {
        let shape = GridShape::new(self.origin_m.to_array(), self.cell_m, [self.nx, self.ny]);
        shape.cell_within([p.x, p.y]).map(|c| shape.index(c))
    }

    /// The FS map of one water field.
    pub fn evaluate(
        &self,
        water: &ParticleWater<'_>,
        soil: &ColumnSoil<'_>,
    ) -> Result<FsMap, InfiniteSlopeError> {
        let cells = self.nx * self.ny;
        // Per cell: (Σ V θ, Σ V) over the column, and over its base layer.
        let mut all = vec![(0.0, 0.0); cells];
        let mut base = vec![(0.0, 0.0); cells];
        for (k, p) in water.positions_m.iter().enumerate() {
            let Some(c) = self.cell_of(*p) else { continue };
            let Some((zb, _, _)) = self.columns[c] else {
                continue;
            };
            let (v, th) = (water.volumes_m3[k], water.theta[k]);
            all[c].0 += v * th;
            all[c].1 += v;
            if p.z - zb <= soil.base_layer_m {
                base[c].0 += v * th;
                base[c].1 += v;
            }
        }
        let mut clamp = soil_calib::ClampRecord::default();
        let mut fs = Vec::with_capacity(cells);
        for c in 0..cells {
            let value = match self.columns[c] {
                Some((_, depth, beta)) if base[c].1 > 0.0 => {
                    let theta_base = base[c].0 / base[c].1;
                    let theta_mean = all[c].0 / all[c].1;
                    let rho = soil.particle_density_kg_per_m3 * (1.0 - soil.porosity)
                        + if soil.weight_with_water {
                            crate::coupling::WATER_DENSITY_KG_PER_M3 * theta_mean
                        } else {
                            0.0
                        };
                    let tan_phi = match soil.tan_phi {
                        TanPhi::Fixed(t) => t,
                        TanPhi::Law(l) => l.mu_recorded(theta_base, &mut clamp),
                    };
                    infinite_slope_fs(&Column {
                        beta_rad: beta,
                        depth_m: depth,
                        unit_weight_n_per_m3: rho * GRAVITY_M_PER_S2,
                        tan_phi,
                        cohesion_pa: soil.cohesion_pa,
                        se: soil.retention.effective_saturation(theta_base),
                        pressure_head_m: soil.retention.head_m(theta_base),
                    })?
                }
                _ => None,
            };
            fs.push(value);
        }
        Ok(FsMap {
            origin_m: self.origin_m.to_array(),
            cell_m: self.cell_m,
            nx: self.nx,
            ny: self.ny,
            fs,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column() -> Column {
        Column {
            beta_rad: 30f64.to_radians(),
            depth_m: 2.0,
            unit_weight_n_per_m3: 18_000.0,
            tan_phi: 20f64.to_radians().tan(),
            cohesion_pa: 1000.0,
            se: 0.5,
            pressure_head_m: -1.0,
        }
    }

    fn fs(c: Column) -> f64 {
        infinite_slope_fs(&c).unwrap().unwrap()
    }

    #[test]
    fn dry_cohesionless_is_tan_phi_over_tan_beta() {
        // φ' = β = 30°: FS = 1 exactly; φ' = 35°, β = 25°: 0.700208/0.466308 = 1.501600.
        let c = Column {
            tan_phi: 30f64.to_radians().tan(),
            cohesion_pa: 0.0,
            se: 0.0,
            ..column()
        };
        assert!((fs(c) - 1.0).abs() < 1e-12);
        let c = Column {
            beta_rad: 25f64.to_radians(),
            tan_phi: 35f64.to_radians().tan(),
            ..c
        };
        assert!((fs(c) - 1.501600).abs() < 1e-6, "{}", fs(c));
    }

    #[test]
    fn hand_computed_columns_with_cohesion_and_water() {
        // β = 30°, φ' = 20°, c' = 1 kPa, γ = 18 kN/m³, Z = 2 m:
        //   tan φ'/tan β = 0.363970/0.577350 = 0.630414,
        //   γ Z sin β cos β = 18000·2·0.5·0.866025 = 15588.46 Pa.
        // In suction (Se = 0.5, ψ = −1 m): c' − Se ψ γw tan φ' = 1000 + 0.5·9800·0.363970
        //   = 2783.45 Pa → FS = 0.630414 + 2783.45/15588.46 = 0.808974.
        assert!((fs(column()) - 0.808974).abs() < 1e-6, "{}", fs(column()));
        // Saturated with a positive head (Se = 1, ψ = +0.5 m): 1000 − 0.5·9800·0.363970
        //   = −783.45 Pa → FS = 0.630414 − 0.050259 = 0.580156.
        let wet = Column {
            se: 1.0,
            pressure_head_m: 0.5,
            ..column()
        };
        assert!((fs(wet) - 0.580156).abs() < 1e-6, "{}", fs(wet));
        // At ψ = 0 only the cohesion is left: 0.630414 + 1000/15588.46 = 0.694564.
        let zero = Column {
            pressure_head_m: 0.0,
            ..column()
        };
        assert!((fs(zero) - 0.694564).abs() < 1e-6, "{}", fs(zero));
    }

    #[test]
    fn flat_or_empty_columns_have_no_fs_and_bad_inputs_are_named() {
        let flat = Column {
            beta_rad: 0.0,
            ..column()
        };
        assert_eq!(infinite_slope_fs(&flat), Ok(None));
        let empty = Column {
            depth_m: 0.0,
            ..column()
        };
        assert_eq!(infinite_slope_fs(&empty), Ok(None));
        let cases = [
            (
                Column {
                    beta_rad: 2.0,
                    ..column()
                },
                "beta_rad",
            ),
            (
                Column {
                    depth_m: -1.0,
                    ..column()
                },
                "depth_m",
            ),
            (
                Column {
                    unit_weight_n_per_m3: 0.0,
                    ..column()
                },
                "unit_weight_n_per_m3",
            ),
            (
                Column {
                    se: 1.5,
                    ..column()
                },
                "se",
            ),
            (
                Column {
                    cohesion_pa: f64::NAN,
                    ..column()
                },
                "cohesion_pa",
            ),
        ];
        for (c, field) in cases {
            let e = infinite_slope_fs(&c).unwrap_err();
            assert_eq!(e.field, field);
            assert!(
                e.to_string()
                    .starts_with(&format!("infinite slope: `{field}` = ")),
                "{e}"
            );
        }
    }

    /// A planar bed of slope β along x under a ground `depth` above it (vertically).
    fn plane(beta: f64, dz: f64) -> TriMesh {
        let t = beta.tan();
        let v = vec![
            DVec3::new(0.0, 0.0, dz),
            DVec3::new(10.0, 0.0, dz - 10.0 * t),
            DVec3::new(10.0, 10.0, dz - 10.0 * t),
            DVec3::new(0.0, 10.0, dz),
        ];
        TriMesh {
            vertices: v,
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            groups: None,
        }
    }

    #[test]
    fn a_planar_scene_gives_the_formula_in_every_covered_cell() {
        let beta = 30f64.to_radians();
        let grid = ColumnGrid::new(&plane(beta, 0.0), &plane(beta, 2.0), 2.5).unwrap();
        assert_eq!((grid.nx, grid.ny), (4, 4));
        // One particle per cell, in its base layer, at θ = 0.2.
        let soil = hydro::VanGenuchtenParams::table1(hydro::Table1Reading::A)
            .build()
            .unwrap();
        let mut pos = Vec::new();
        for j in 0..4 {
            for i in 0..4 {
                let (x, y) = (1.25 + 2.5 * i as f64, 1.25 + 2.5 * j as f64);
                pos.push(DVec3::new(x, y, -x * beta.tan() + 0.3));
            }
        }
        let vol = vec![1.0; 16];
        let theta = vec![0.2; 16];
        let map = grid
            .evaluate(
                &ParticleWater {
                    positions_m: &pos,
                    volumes_m3: &vol,
                    theta: &theta,
                },
                &ColumnSoil {
                    retention: &soil,
                    tan_phi: TanPhi::Fixed(0.4),
                    cohesion_pa: 1000.0,
                    particle_density_kg_per_m3: 1600.0,
                    porosity: 0.5,
                    weight_with_water: true,
                    base_layer_m: 0.6,
                },
            )
            .unwrap();
        let expect = fs(Column {
            beta_rad: beta,
            depth_m: 2.0,
            unit_weight_n_per_m3: (800.0 + 200.0) * GRAVITY_M_PER_S2,
            tan_phi: 0.4,
            cohesion_pa: 1000.0,
            se: soil.effective_saturation(0.2),
            pressure_head_m: soil.head_m(0.2),
        });
        for v in &map.fs {
            let v = v.expect("every cell is covered");
            assert!((v - expect).abs() < 1e-9 * expect, "{v} vs {expect}");
        }
        let (min, at) = map.minimum().unwrap();
        assert!((min - expect).abs() < 1e-9 * expect);
        assert!(at[0] > 0.0 && at[1] > 0.0);
    }
}
