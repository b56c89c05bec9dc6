//! Loads the generated Nanping files through the importers, fills the sliding body with
//! spheres and computes the rain surface both ways, printing counts and timings.
//!
//! `cargo run --release -p terrain-import --example fill_nanping -- data/nanping [seed]`
//! (environment `FILL_POROSITY`, `FILL_SWEEPS`, `FILL_LIFT` override the fill's target
//! porosity, sweep limit and top lift in metres).

use std::path::PathBuf;
use std::time::Instant;

use terrain_import::rain_surface::{
    contact_count_surface, rain_catchment, ContactCountParams, RainParams,
};
use terrain_import::sphere_fill::{fill_body, FillParams};

fn main() -> anyhow::Result<()> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "data/nanping".into()),
    );
    let seed: u64 = std::env::args().nth(2).map_or(Ok(1), |s| s.parse())?;
    let (bed, ground) = terrain_import::nanping::load_files(&dir)?;
    let (bed, ground) = (bed.mesh, ground.mesh);
    let t0 = Instant::now();
    let (packing, report) = fill_body(
        &bed,
        &ground,
        &FillParams {
            seed,
            target_porosity: std::env::var("FILL_POROSITY")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(0.50),
            max_sweeps: std::env::var("FILL_SWEEPS")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(600),
            top_lift_m: std::env::var("FILL_LIFT")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(0.0),
            ..Default::default()
        },
    )?;
    println!("fill: {:.2} s, {report:#?}", t0.elapsed().as_secs_f64());
    let t1 = Instant::now();
    let rain = rain_catchment(
        &packing.centers,
        &packing.radii,
        &bed,
        &RainParams::default(),
    )?;
    let wet = rain.surface_particles().len();
    println!(
        "rain: {:.2} s, {} × {} rays of {:.4} m, {wet} particles wet, particle area {:.1} m², bare {:?}, missed {:.1} m²",
        t1.elapsed().as_secs_f64(),
        rain.cells.0,
        rain.cells.1,
        rain.cell_m,
        rain.area_m2.iter().sum::<f64>(),
        rain.bare_area_by_group_m2,
        rain.missed_area_m2
    );
    let t2 = Instant::now();
    let heur = contact_count_surface(
        &packing.centers,
        &packing.radii,
        &ContactCountParams::default(),
    )?;
    let h: Vec<usize> = (0..heur.len()).filter(|&i| heur[i]).collect();
    let both = h.iter().filter(|&&i| rain.area_m2[i] > 0.0).count();
    println!(
        "contact-count heuristic: {:.2} s, {} surface particles, {both} of them wet by the rays, {} wet particles it misses",
        t2.elapsed().as_secs_f64(),
        h.len(),
        wet - both
    );
    Ok(())
}
