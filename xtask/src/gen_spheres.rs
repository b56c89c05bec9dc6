//! The standard benchmark scene: an n×n×n cubic lattice of spacing a starting at a/2,
//! each centre moved sideways by a uniform offset in [−0.01, 0.01] m in x and y (so
//! the columns topple and friction and rotation act), radii uniform in
//! [0.25, 0.40] m. The default (n = 27, a = 0.82 m) gives 19 683 spheres in a
//! 22.14 m box.

use crate::Opts;
use geometry::SplitMix64;
use std::io::Write;

pub(crate) fn run(args: &[String]) -> anyhow::Result<()> {
    let o = Opts::new(args)?;
    let n: usize = o.parse("n", 27)?;
    let a: f64 = o.parse("spacing", 0.82)?;
    let seed: u64 = o.parse("seed", 1)?;
    let out = o
        .get("out")
        .map(String::from)
        .unwrap_or_else(|| format!("target/bench/spheres-{}.csv", n * n * n));
    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir)?;
    }
    let mut f = std::io::BufWriter::new(std::fs::File::create(&out)?);
    writeln!(f, "x,y,z,r")?;
    let mut rng = SplitMix64::new(seed);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let x = a * (0.5 + i as f64) + rng.uniform(-0.01, 0.01);
                let y = a * (0.5 + j as f64) + rng.uniform(-0.01, 0.01);
                let z = a * (0.5 + k as f64);
                let r = rng.uniform(0.25, 0.40);
                writeln!(f, "{x:.6},{y:.6},{z:.6},{r:.6}")?;
            }
        }
    }
    f.flush()?;
    eprintln!("wrote {} spheres to {out}", n * n * n);
    Ok(())
}
