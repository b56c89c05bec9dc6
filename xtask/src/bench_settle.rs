//! `bench-settle`: spheres dropped into an open box, two timed phases.
//!
//! Floor z = 0 and side walls x = 0, y = 0, x = L, y = L (L the lattice extent:
//! max + min of the centres' x, or `--box L`), density 1600 kg/m³,
//! k_n = k_s = 5e7 N/m for sphere–sphere and sphere–wall, μ = 0.5, gravity −9.81 m/s²
//! in z, Δt = 2e-4 s, no output during the run. Phase `fall` is the first N steps
//! from the lattice, phase `dense` the next N while the heap packs.
//!
//! `--law hertz-mindlin` runs dem-core's Hertz–Mindlin law instead (walls rigid,
//! `--youngs-pa` E, default 1e8 Pa, `--poisson` ν, default 0.3, `--restitution` e,
//! default 0.5; `--damping` then selects only local damping or none of it), so
//! the two laws' costs can be compared on one scene.

use crate::Opts;
use anyhow::Context;
use dem_core::{
    ContactModel, DVec3, IntegrationParameters, ParticleSpec, TriMeshWall, WallMaterial, World,
};
use std::time::Instant;

pub(crate) fn read_spheres(path: &str) -> anyhow::Result<Vec<(DVec3, f64)>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read `{path}`"))?;
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim() == "x,y,z,r" => {}
        Some((_, h)) => anyhow::bail!("{path}:1: header is `{h}`, expected `x,y,z,r`"),
        None => anyhow::bail!("{path}: empty file, expected a header `x,y,z,r`"),
    }
    let mut out = Vec::new();
    for (k, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|s| s.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .with_context(|| format!("{path}:{}: `{line}` is not four numbers", k + 1))?;
        if v.len() != 4 {
            anyhow::bail!("{path}:{}: {} fields, expected 4 (x,y,z,r)", k + 1, v.len());
        }
        out.push((DVec3::new(v[0], v[1], v[2]), v[3]));
    }
    Ok(out)
}

pub(crate) fn run(args: &[String]) -> anyhow::Result<()> {
    let o = Opts::new(args)?;
    let path = o.get("spheres").context(
        "--spheres FILE is required (make the standard one with `cargo xtask gen-spheres`)",
    )?;
    let steps: u64 = o.parse("steps", 1000)?;
    let threads: usize = o.parse("threads", 1)?;
    let damping = o.get("damping").unwrap_or("local");
    let alpha: f64 = o.parse("alpha", 0.7)?;
    let zeta: f64 = o.parse("zeta", 0.3)?;
    let law = o.get("law").unwrap_or("linear");
    let hertz = dem_core::HertzMindlin {
        youngs_modulus_pa: o.parse("youngs-pa", 1e8)?,
        poisson_ratio: o.parse("poisson", 0.3)?,
        restitution: o.parse("restitution", 0.5)?,
    };
    let spheres = read_spheres(path)?;
    anyhow::ensure!(!spheres.is_empty(), "{path}: no spheres");
    let (xmin, xmax) = spheres.iter().fold((f64::MAX, f64::MIN), |(a, b), (p, _)| {
        (a.min(p.x), b.max(p.x))
    });
    let extent = ((xmax + xmin) * 100.0).round() / 100.0;
    let l: f64 = o.parse("box", extent)?;
    let zmax = spheres.iter().map(|(p, r)| p.z + r).fold(0.0, f64::max);

    let mut model = ContactModel::linear(5e7, 5e7);
    let mut params = IntegrationParameters {
        dt_s: 2e-4,
        ..IntegrationParameters::default()
    };
    let wall_zeta = match damping {
        "local" => {
            params.local_damping = alpha;
            0.0
        }
        "viscous" => {
            params.local_damping = 0.0;
            model = ContactModel::linear_damped(5e7, 5e7, zeta);
            zeta
        }
        other => anyhow::bail!("--damping `{other}`: use `local` or `viscous`"),
    };
    match law {
        "linear" => {}
        "hertz-mindlin" => {
            model = ContactModel::hertz_mindlin(hertz);
        }
        other => anyhow::bail!("--law `{other}`: use `linear` or `hertz-mindlin`"),
    }
    let mut world = World::new(model, params)?;
    for &(p, r) in &spheres {
        world.add_particle(ParticleSpec {
            position_m: p,
            radius_m: r,
            density_kg_per_m3: 1600.0,
            friction: 0.5,
        })?;
    }
    let mat = WallMaterial {
        kn_n_per_m: 5e7,
        ks_n_per_m: 5e7,
        friction: 0.5,
        normal_damping_ratio: wall_zeta,
    };
    let h = 2.0 * zmax;
    let (x, y, z) = (DVec3::X * l, DVec3::Y * l, DVec3::Z * h);
    world.add_wall(TriMeshWall::quad("floor", DVec3::ZERO, x, y, mat)?)?;
    world.add_wall(TriMeshWall::quad("x0", DVec3::ZERO, y, z, mat)?)?;
    world.add_wall(TriMeshWall::quad("y0", DVec3::ZERO, z, x, mat)?)?;
    world.add_wall(TriMeshWall::quad("x1", x, z, y, mat)?)?;
    world.add_wall(TriMeshWall::quad("y1", y, x, z, mat)?)?;
    world
        .set_time_step(2e-4)
        .context("Δt = 2e-4 s is above this law's critical step: choose a softer law")?;

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    for phase in ["fall", "dense"] {
        world.reset_counters();
        let t = Instant::now();
        pool.install(|| world.run(steps))
            .with_context(|| format!("phase `{phase}` became unstable"))?;
        let seconds = t.elapsed().as_secs_f64();
        let n = world.len();
        let mean_z = world
            .particles()
            .positions()
            .iter()
            .map(|p| p.z)
            .sum::<f64>()
            / n as f64;
        let c = world.counters();
        let line = serde_json::json!({
            "phase": phase,
            "particles": n,
            "steps": steps,
            "threads": threads,
            "seconds": seconds,
            "particle_steps_per_s": (n as f64 * steps as f64) / seconds,
            "mean_z": mean_z,
            "contacts": world.contact_count(),
            "wall_contacts": world.wall_contact_count(),
            "kinetic_energy": world.energy().kinetic_j,
            "damping": damping,
            "law": law,
            "dt": world.time_step(),
            "box": l,
            "rebuilds": c.rebuilds,
            "stage_seconds": {
                "neighbours": c.neighbours.as_secs_f64(),
                "contacts": c.contacts.as_secs_f64(),
                "forces": c.forces.as_secs_f64(),
                "integration": c.integration.as_secs_f64(),
            },
        });
        println!("{line}");
    }
    Ok(())
}
