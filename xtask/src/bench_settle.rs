//! `bench-settle`: spheres dropped into an open box, two timed phases.
//!
//! Floor z = 0 and side walls x = 0, y = 0, x = L, y = L (L the lattice extent:
//! max + min of the centres' x, or `--box L`), density 1600 kg/m³,
//! k_n = k_s = 5e7 N/m for sphere–sphere and sphere–wall, μ = 0.5, gravity −9.81 m/s²
//! in z, Δt = 2e-4 s, no output during the run. Phase `fall` is the first N steps
//! from the lattice, phase `dense` the next N while the heap packs.
//!
//! Damping, by default the physics LAMMPS and LIGGGHTS use for this scene
//! (`../shared/bench/`): viscous normal damping of each contact at the damping ratio
//! ζ = −ln e / √(π² + ln² e) of a restitution e (`--restitution`, default 0.5:
//! ζ = 0.2155; `--zeta` sets ζ itself), no local damping. `--damping local` runs
//! raindem's quasi-static default instead (local damping `--alpha`, default 0.7),
//! which slows the fall and so leaves fewer contacts: a lighter load, not one to set
//! beside the peers. The JSON says which (`damping`, `restitution`, `zeta`,
//! `local_damping`).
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
    let damping = o.get("damping").unwrap_or("viscous");
    let alpha: f64 = o.parse("alpha", 0.7)?;
    let restitution: f64 = o.parse("restitution", 0.5)?;
    anyhow::ensure!(
        restitution > 0.0 && restitution <= 1.0,
        "--restitution {restitution}: give a coefficient of restitution in (0, 1]"
    );
    let zeta: f64 = o.parse("zeta", damping_ratio_of_restitution(restitution))?;
    let law = o.get("law").unwrap_or("linear");
    let hertz = dem_core::HertzMindlin {
        youngs_modulus_pa: o.parse("youngs-pa", 1e8)?,
        poisson_ratio: o.parse("poisson", 0.3)?,
        restitution,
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
            "restitution": (damping == "viscous").then_some(restitution),
            "zeta": (damping == "viscous").then_some(zeta),
            "local_damping": world.params().local_damping,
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

/// The damping ratio ζ of a linear spring–dashpot contact whose coefficient of
/// restitution is `e`: e = exp(−πζ/√(1 − ζ²)) inverted, ζ = −ln e / √(π² + ln² e).
fn damping_ratio_of_restitution(e: f64) -> f64 {
    let l = e.ln();
    -l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

#[cfg(test)]
mod tests {
    use super::damping_ratio_of_restitution;

    #[test]
    fn the_damping_ratio_gives_back_its_restitution() {
        for e in [0.1, 0.5, 0.9, 1.0] {
            let z = damping_ratio_of_restitution(e);
            let back = (-std::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp();
            assert!((back - e).abs() < 1e-12, "e {e}: ζ {z} gives {back}");
        }
        // The peers' inputs: restitution 0.5 is the damping ratio 0.216.
        assert!((damping_ratio_of_restitution(0.5) - 0.2155).abs() < 1e-4);
    }
}
