//! `cargo xtask <task>`: everything that is not `cargo build` or `cargo test`.
//!
//! Tasks:
//! - `gen-spheres [--out FILE] [--n 27] [--spacing 0.82] [--seed 1]`: the standard
//!   benchmark scene (a jittered cubic lattice), written as CSV `x,y,z,r`.
//! - `bench-settle --spheres FILE --steps N --threads T [--damping local|viscous]`:
//!   drops the spheres into an open box and times two phases, printing one JSON line
//!   per phase.
//! - `tidy`: checks that the docs name only paths that exist.

mod bench_settle;
mod gen_spheres;
mod rng;
mod tidy;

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
        "tidy" => tidy::run(&args),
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
         bench-settle --spheres FILE --steps N [--threads T] [--damping local|viscous]\n               \
         [--alpha 0.7] [--zeta 0.3] [--box L]\n               \
         drops the spheres into an open box; prints one JSON line per phase\n  \
         tidy         checks that every path docs/ARCHITECTURE.md names exists"
    );
}

/// Options as `--name value` pairs.
pub(crate) struct Opts<'a>(&'a [String]);

impl<'a> Opts<'a> {
    pub fn new(args: &'a [String]) -> anyhow::Result<Self> {
        for (k, a) in args.iter().enumerate() {
            if k % 2 == 0 && !a.starts_with("--") {
                anyhow::bail!("unexpected argument `{a}`: options are `--name value` pairs");
            }
        }
        if args.len() % 2 == 1 {
            anyhow::bail!("option `{}` needs a value", args[args.len() - 1]);
        }
        Ok(Self(args))
    }

    pub fn get(&self, name: &str) -> Option<&'a str> {
        self.0
            .chunks(2)
            .find(|p| p[0] == format!("--{name}"))
            .map(|p| p[1].as_str())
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
