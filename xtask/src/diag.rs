//! `diag-settle FILE [--quick] [--steps N]`: settles a scenario's body and prints
//! where it moves (a development aid for the slope's equilibrium).

use crate::Opts;

pub(crate) fn run(args: &[String]) -> anyhow::Result<()> {
    let (file, rest) = args
        .split_first()
        .ok_or_else(|| anyhow::anyhow!("usage: cargo xtask diag-settle FILE [--quick]"))?;
    let o = Opts::new_flags(rest, &["quick"])?;
    let mut l = scenario::load(std::path::Path::new(file))?;
    if o.flag("quick") {
        l.scenario.make_quick();
    }
    let steps: u64 = o.parse("steps", 40_000)?;
    let slice: u64 = o.parse("slice", 5_000)?;
    let mut b = scenario::world_build::build(&l)?;
    let w = &mut b.world;
    if l.scenario.mechanics.bond.is_some() {
        w.set_bonding(true)?;
    }
    let bond_steps: u64 = o.parse("bond-steps", steps)?;
    let x0: Vec<_> = w.particles().positions().to_vec();
    let mut done = 0;
    while done < steps {
        if done >= bond_steps && w.bonding() {
            w.set_bonding(false)?;
        }
        w.run(slice)?;
        done += slice;
        let p = w.particles();
        let v = p.velocities();
        let x = p.positions();
        let n = p.len();
        let fast = (0..n).filter(|&i| v[i].length() > 0.05).count();
        let moved = (0..n).filter(|&i| (x[i] - x0[i]).length() > 0.5).count();
        let ub = w.unbalanced_force();
        let mut by_y = [0usize; 7];
        for i in 0..n {
            if v[i].length() > 0.05 {
                by_y[((x[i].y / 10.0).floor().clamp(0.0, 6.0)) as usize] += 1;
            }
        }
        let e = w.energy();
        let road = (0..n).filter(|&i| x[i].y < 0.0).count();
        let fast_idx: Vec<usize> = (0..n).filter(|&i| v[i].length() > 0.05).collect();
        let mean_z = fast_idx.iter().map(|&i| x[i].z).sum::<f64>() / fast_idx.len().max(1) as f64;
        let mean_y = fast_idx.iter().map(|&i| x[i].y).sum::<f64>() / fast_idx.len().max(1) as f64;
        let vmax = fast_idx.iter().map(|&i| v[i].length()).fold(0.0, f64::max);
        let mut nc = vec![0usize; n];
        let mut nb = vec![0usize; n];
        for c in w.contacts() {
            nc[c.i] += 1;
            nc[c.j] += 1;
            if c.bonded {
                nb[c.i] += 1;
                nb[c.j] += 1;
            }
        }
        for c in w.wall_contacts() {
            nc[c.particle] += 1;
            if c.bonded {
                nb[c.particle] += 1;
            }
        }
        let free = fast_idx.iter().filter(|&&i| nc[i] == 0).count();
        let unb = fast_idx.iter().filter(|&&i| nb[i] == 0).count();
        let floaters = (0..n).filter(|&i| nc[i] == 0).count();
        eprintln!("   fast: {free} in free flight, {unb} without bonds; {floaters} particles without any contact");
        eprintln!(
            "   on the road side {road}; fast mean y {mean_y:.2} z {mean_z:.2} vmax {vmax:.2}"
        );
        eprintln!(
            "{done:>7} steps: ratio {:.3e} max {:.2e}  KE {:.3e} J  fast {fast} (by y/10m {by_y:?})  moved>0.5m {moved}  bonds {} + {} wall  contacts {} + {}",
            ub.mean_ratio, ub.max_ratio, e.kinetic_j, w.bond_count(), w.wall_bond_count(), w.contact_count(), w.wall_contact_count()
        );
    }
    Ok(())
}
