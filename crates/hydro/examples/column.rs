//! The column tool: runs a 1-D vertical column described by a RON file and writes
//! `time_s,z_m,theta,h_m` (one row per node per output time) to stdout or `--out FILE`,
//! and the mass balance to stderr.
//!
//! `cargo run --release -p hydro --example column -- FILE.ron [--out FILE.csv]`

use std::io::Write;
use std::path::PathBuf;

use anyhow::{bail, Context};
use hydro::column::{write_csv, ColumnConfig};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let mut input: Option<PathBuf> = None;
    let mut out: Option<PathBuf> = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = Some(args.next().context("--out needs a file name")?.into()),
            "-h" | "--help" => {
                eprintln!("usage: column FILE.ron [--out FILE.csv]");
                return Ok(());
            }
            _ if input.is_none() => input = Some(a.into()),
            _ => bail!("unexpected argument `{a}`; usage: column FILE.ron [--out FILE.csv]"),
        }
    }
    let Some(input) = input else {
        bail!("usage: column FILE.ron [--out FILE.csv]")
    };
    let cfg = ColumnConfig::load(&input)?;
    let started = std::time::Instant::now();
    let result = cfg
        .run()
        .with_context(|| format!("column {} failed", input.display()))?;
    let elapsed = started.elapsed();
    match &out {
        Some(path) => {
            let file = std::fs::File::create(path)
                .with_context(|| format!("cannot create {}", path.display()))?;
            let mut w = std::io::BufWriter::new(file);
            write_csv(&result.rows, &mut w)?;
            w.flush()?;
        }
        None => {
            let stdout = std::io::stdout();
            let mut w = std::io::BufWriter::new(stdout.lock());
            write_csv(&result.rows, &mut w)?;
            w.flush()?;
        }
    }
    let mb = result.mass_balance;
    let t = result.timers;
    eprintln!(
        "stages: {} evaluations; nodes {:.3} s, edges {:.3} s, sums {:.3} s, boundary/rain/limit {:.3} s, apply {:.3} s, linear solves {:.3} s",
        t.evaluations, t.nodes_s, t.edges_s, t.sums_s, t.boundary_rain_limit_s, t.apply_s, t.linear_solve_s
    );
    eprintln!(
        "column {}: {} steps in {:.3} s",
        input.display(),
        result.steps,
        elapsed.as_secs_f64()
    );
    eprintln!("mass balance (m of water per m² of column): {mb}");
    match result.first_runoff_s {
        Some(t) => eprintln!(
            "ponding: the top could not take all the water from t = {t} s on; {:.6e} m became runoff",
            mb.runoff_m3
        ),
        None => eprintln!("no ponding: all water entered the soil"),
    }
    Ok(())
}
