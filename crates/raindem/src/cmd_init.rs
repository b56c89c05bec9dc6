//! `raindem init DIR`: a working case to start from — a commented scenario, a tiny
//! terrain (an 8 m × 8 m basin: the bed as an OBJ whose south rim is the wall gauge's
//! facet group, the ground as an ESRI ASCII grid) and a lab table for `raindem
//! calibrate`. `raindem check DIR/scenario.ron` and `raindem run
//! DIR/scenario.ron` work on it as written; the run takes seconds.
//!
//! The files are compiled into the binary (`src/init/`), so an installed `raindem`
//! needs nothing else. Existing files are not overwritten without `--force`.

use crate::failure::Failure;
use std::path::PathBuf;

/// Examples and exit codes for `raindem init --help`.
pub const AFTER_HELP: &str = concat!(
    "Examples:
  raindem init my-slope
  raindem check my-slope/scenario.ron
  raindem run my-slope/scenario.ron

Writes:
  scenario.ron  a commented scenario (every field explained, defaults shown)
  bed.obj       the bed of an 8 m × 8 m basin (OBJ, metres), its south rim a wall
  ground.asc    its ground surface, 1.2 m above the bed
  lab.csv       a (synthetic) lab direct shear table for `raindem calibrate`

",
    exit_codes!()
);

/// Arguments of `raindem init`.
#[derive(Debug, clap::Args)]
pub struct InitArgs {
    /// The folder to write into (created if missing).
    pub dir: PathBuf,
    /// Overwrite files that exist.
    #[arg(long)]
    pub force: bool,
}

/// The files of the example, by name.
pub const FILES: [(&str, &str); 4] = [
    ("scenario.ron", include_str!("init/scenario.ron")),
    ("bed.obj", include_str!("init/bed.obj")),
    ("ground.asc", include_str!("init/ground.asc")),
    ("lab.csv", include_str!("init/lab.csv")),
];

/// Runs `raindem init`.
pub fn init(a: &InitArgs) -> Result<(), Failure> {
    if !a.force {
        let existing: Vec<String> = FILES
            .iter()
            .map(|(name, _)| a.dir.join(name))
            .filter(|p| p.exists())
            .map(|p| p.display().to_string())
            .collect();
        if !existing.is_empty() {
            return Err(Failure::bad(format!(
                "{} already exist(s); choose another folder, or pass --force to overwrite",
                existing.join(", ")
            )));
        }
    }
    crate::create_out_dir(&a.dir)?;
    for (name, text) in FILES {
        let path = a.dir.join(name);
        crate::outputs::write_atomically(&path, text)?;
        println!("wrote {}", path.display());
    }
    let scenario = a.dir.join("scenario.ron");
    println!(
        "next:\n  raindem check {0}\n  raindem run {0}",
        scenario.display()
    );
    Ok(())
}
