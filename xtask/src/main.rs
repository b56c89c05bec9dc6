//! `cargo xtask <task>`: everything that is not `cargo build` or `cargo test`.
//!
//! Tasks:
//! - `gen-spheres [--out FILE] [--n 27] [--spacing 0.82] [--seed 1]`: the standard
//!   benchmark scene (a jittered cubic lattice), written as CSV `x,y,z,r`.
//! - `bench-settle --spheres FILE --steps N --threads T [--damping viscous|local]`:
//!   drops the spheres into an open box and times two phases, printing one JSON line
//!   per phase.
//! - `tidy`: checks that docs/ARCHITECTURE.md names only paths that exist, that the
//!   dependencies between workspace packages point the way it draws them, and that
//!   comments describe the code as it is (`tidy.rs`).
//! - `validate-nanping`, `run-scenario`, `speed-accuracy`, `calibrate`, `fos`: see their
//!   files.

mod bench_settle;
mod calibrate;
mod diag;
mod fos;
mod gen_spheres;
mod settle;
mod speed_accuracy;
mod strength;
mod tidy;
mod validate;

fn main() -> anyhow::Result<()> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() {
        print_help();
        return Ok(());
    }
    let task = args.remove(0);
    match task.as_str() {
        "help" | "--help" | "-h" => {
            print_help();
            Ok(())
        }
        "gen-spheres" => gen_spheres::run(&args),
        "bench-settle" => bench_settle::run(&args),
        "calibrate" => calibrate::run(&args),
        "tidy" => tidy::run(&args),
        "validate-nanping" => validate::run(&args),
        "run-scenario" => validate::run_scenario(&args),
        "speed-accuracy" => speed_accuracy::run(&args),
        "diag-settle" => diag::run(&args),
        "settle" => settle::run(&args),
        "fos" => fos::run(&args),
        "strength" => strength::run(&args),
        other => anyhow::bail!("unknown task `{other}`; run `cargo xtask help`"),
    }
}

fn print_help() {
    println!(
        "usage: cargo xtask <task> [options]\n\n\
         tasks:\n  \
         gen-spheres  [--out FILE] [--n 27] [--spacing 0.82] [--seed 1]\n               \
         writes the standard benchmark lattice as CSV x,y,z,r\n               \
         (default target/bench/spheres-19683.csv)\n  \
         bench-settle --spheres FILE --steps N [--threads T] [--damping viscous|local] [--restitution E]\n               \
         [--alpha 0.7] [--zeta Z] [--box L]\n               \
         drops the spheres into an open box; prints one JSON line per phase\n  \
         tidy         checks that every path docs/ARCHITECTURE.md names exists, that the\n               \
         dependencies between workspace packages point the way it draws, and that\n               \
         no comment names an issue, a session, a recent date or a promise\n  \
         calibrate    --lab FILE.csv [--out target/calibrate] [--particles 2000] [--grid μ,…]\n               \
         fits μ(w) on the DEM direct shear test; writes the law (RON) and a chart (SVG)\n  \
         strength     [--particles 400] [--radii 0.25,0.40] [--stresses 50,100,200] [--seeds 1,2,3]\n               \
         [--mu M --bond-kpa B | --target-c-kpa C --target-phi-deg P] [--out FILE.json]\n               \
         c′ (kPa) and φ′ of μ and a contact bond strength, or the μ and bond of a c′ and φ′\n  \
         validate-nanping [--quick] [--fos | --fos-every] [--fresh] [--out target/nanping]\n               \
         both events, three models; summary.json, report.md, charts, recordings;\n               \
         the FS at the start and end (--fos, the full run's default) or every interval;\n               \
         the settled state is kept in target/settle-cache (--fresh: settle again)\n  \
         run-scenario FILE.ron [--quick] [--out FILE.json]\n               \
         runs one scenario and writes its record\n  \
         speed-accuracy [--scenario FILE.ron] [--quick] [--out target/speed-accuracy]\n               \
         wall time against error over particle size, interval, ratio, hydro scheme\n  \
         settle FILE.ron [--quick]\n               \
         packs and settles a scenario's body; one JSON line (count, porosity, steps, s)\n  \
         diag-settle FILE.ron [--quick] [--steps N] [--slice N] [--bond-steps N]\n               \
         settles and prints where the body moves (a development aid)\n  \
         fos          [--quick] [--cold] [--scenario FILE.ron] [--out FILE.json]\n               \
         the factor of safety of the settled scene, its trials and wall time (JSON)"
    );
}

/// Options as `--name value` pairs, and flags without a value.
pub(crate) struct Opts(Vec<String>);

impl Opts {
    /// Every option takes a value.
    pub fn new(args: &[String]) -> anyhow::Result<Self> {
        Self::new_flags(args, &[])
    }

    /// Like [`Opts::new`], with `flags` taking no value (`--quick`).
    pub fn new_flags(args: &[String], flags: &[&str]) -> anyhow::Result<Self> {
        let mut pairs = Vec::new();
        let mut k = 0;
        while k < args.len() {
            let a = &args[k];
            let Some(name) = a.strip_prefix("--") else {
                anyhow::bail!("unexpected argument `{a}`: options are `--name value` pairs");
            };
            if flags.contains(&name) {
                pairs.push(a.clone());
                pairs.push("true".to_string());
                k += 1;
            } else {
                let v = args
                    .get(k + 1)
                    .ok_or_else(|| anyhow::anyhow!("option `{a}` needs a value"))?;
                pairs.push(a.clone());
                pairs.push(v.clone());
                k += 2;
            }
        }
        Ok(Self(pairs))
    }

    /// True when the flag was given.
    pub fn flag(&self, name: &str) -> bool {
        self.get(name) == Some("true")
    }

    pub fn get(&self, name: &str) -> Option<&str> {
        self.0
            .chunks(2)
            .find(|p| p[0] == format!("--{name}"))
            .map(|p| p[1].as_str())
    }

    /// A comma-separated list `--name a,b,c`, or `None` when the option is absent.
    pub fn list<T: std::str::FromStr>(&self, name: &str) -> anyhow::Result<Option<Vec<T>>>
    where
        T::Err: std::fmt::Display,
    {
        self.get(name)
            .map(|s| {
                s.split(',')
                    .map(|t| {
                        t.trim()
                            .parse::<T>()
                            .map_err(|e| anyhow::anyhow!("--{name} `{t}`: {e}"))
                    })
                    .collect()
            })
            .transpose()
    }

    pub fn parse<T: std::str::FromStr>(&self, name: &str, default: T) -> anyhow::Result<T>
    where
        T::Err: std::fmt::Display,
    {
        match self.get(name) {
            None => Ok(default),
            Some(s) => s
                .parse()
                .map_err(|e| anyhow::anyhow!("--{name} `{s}`: {e}")),
        }
    }
}
