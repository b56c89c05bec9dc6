//! `raindem`: the command line for an engineer's own slope, from files to answers.
//!
//! Subcommands (each has `--help` with examples):
//! - [`run`](cmd_run): run a scenario, write the record, the sensor and wall CSV and the
//!   recordings, with a progress bar; Ctrl-C stops cleanly; with `--observed FILE.csv`,
//!   also the run beside the site's readings (checked before the run starts);
//! - [`check`](cmd_check): validate a scenario without running it and say what it would
//!   build;
//! - [`import`](cmd_import): read and check a terrain file, write it as binary STL;
//! - [`calibrate`](cmd_calibrate): fit μ(w) to a lab direct shear table on the DEM;
//! - [`init`](cmd_init): write a small working example to start from.
//!
//! Exit codes are in [`failure`]: 0 success, 1 the run failed, 2 bad input, 130 Ctrl-C.
//! Errors go to stderr as `error: …`, naming the file and what to change; results go
//! to stdout.

/// The exit-code table every subcommand's `--help` ends with (a literal, for `concat!`).
macro_rules! exit_codes {
    () => {
        "Exit codes:
  0    success
  1    the run failed (e.g. the slope did not reach equilibrium)
  2    bad input (a file that does not parse or is missing, a value out of range)
  3    the slope failed under the rain (a result: the outputs say when and how much moved)
  130  stopped by Ctrl-C"
    };
}

mod charts;
mod cmd_calibrate;
mod cmd_check;
mod cmd_import;
mod cmd_init;
mod cmd_run;
mod failure;
mod outputs;
mod progress;
mod recordings;

use clap::{Parser, Subcommand};
use failure::Failure;
use std::path::PathBuf;
use std::process::ExitCode;

/// Rainfall infiltration in soil slopes by the discrete element method.
#[derive(Debug, Parser)]
#[command(
    name = "raindem",
    version,
    after_help = "\
Start from a working case:
  raindem init my-slope
  raindem check my-slope/scenario.ron
  raindem run my-slope/scenario.ron --out my-slope/out
  raindem run my-slope/scenario.ron --observed my-slope/readings.csv

Bring your own terrain:
  raindem import survey.ply --unit-scale 0.001 --out bed.stl

Exit codes: 0 success, 1 the run failed, 2 bad input, 130 stopped by Ctrl-C."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario and write its results.
    #[command(after_help = cmd_run::AFTER_HELP)]
    Run(cmd_run::RunArgs),
    /// Validate a scenario without running it and print what it would build.
    #[command(after_help = cmd_check::AFTER_HELP)]
    Check(cmd_check::CheckArgs),
    /// Import and check a terrain (STL, OBJ, PLY or ESRI ASCII grid), write binary STL.
    #[command(after_help = cmd_import::AFTER_HELP)]
    Import(cmd_import::ImportArgs),
    /// Calibrate the friction law μ(w) to a lab direct shear table on the DEM.
    #[command(after_help = cmd_calibrate::AFTER_HELP)]
    Calibrate(cmd_calibrate::CalibrateArgs),
    /// Write a commented example scenario and a tiny terrain to start from.
    #[command(after_help = cmd_init::AFTER_HELP)]
    Init(cmd_init::InitArgs),
}

fn main() -> ExitCode {
    // A panic is a bug in raindem, not the user's fault: say so in one line, without
    // a backtrace dump, and exit 101 (Rust's code for a panic).
    std::panic::set_hook(Box::new(|info| {
        let payload = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        // `raindem check x.ron | head`: the reader left; end quietly, as a process
        // killed by SIGPIPE would (128 + 13).
        if payload.contains("failed printing to std") && payload.contains("Broken pipe") {
            std::process::exit(141);
        }
        let place = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!(
            "error: internal error in raindem{place}: {payload}\n\
             This is a bug, not a problem with your files; please report it with the command and \
             the files used."
        );
    }));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // --help and --version are successes; usage errors are bad input (2, as clap).
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    let result: Result<(), Failure> = match cli.command {
        Command::Run(a) => cmd_run::run(&a),
        Command::Check(a) => cmd_check::check(&a),
        Command::Import(a) => cmd_import::import(&a),
        Command::Calibrate(a) => cmd_calibrate::calibrate(&a),
        Command::Init(a) => cmd_init::init(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            match &f {
                Failure::SlopeFailed(m) => eprintln!("result: {m}"),
                _ => eprintln!("error: {f}"),
            }
            ExitCode::from(f.exit_code())
        }
    }
}

/// Loads a scenario, with `--max-particles` (when given) in place of its
/// `numerics.max_particles`.
pub(crate) fn load_with_limit(
    path: &std::path::Path,
    max_particles: Option<u64>,
) -> Result<scenario::LoadedScenario, Failure> {
    let mut l = scenario::load(path)?;
    if let Some(n) = max_particles {
        if n == 0 {
            return Err(Failure::bad(
                "--max-particles 0: give a limit of at least 1",
            ));
        }
        l.scenario.numerics.max_particles = n;
    }
    Ok(l)
}

/// Prints the scenario's plausibility warnings to stderr.
pub(crate) fn print_warnings(l: &scenario::LoadedScenario) -> Result<(), Failure> {
    let rain = scenario::load::hyetograph(l)?;
    for w in scenario::plausibility::warnings(l, &rain) {
        eprintln!("warning: {}: {w}", l.file);
    }
    Ok(())
}

/// The path as the user typed it, for messages.
pub(crate) fn shown(p: &std::path::Path) -> String {
    p.display().to_string()
}

/// Creates the output folder, or says which one could not be made.
pub(crate) fn create_out_dir(dir: &PathBuf) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| {
        Failure::bad(format!(
            "{}: cannot create the output folder: {e}; choose another with --out",
            dir.display()
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }
}
