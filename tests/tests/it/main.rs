//! The end-to-end tests' one integration-test binary (see the crate's doc for what is
//! here and how the `raindem` binary is found).
//!
//! - `nanping_quick`: the quick Nanping validation, scenario to summary.json;
//! - `cli_init`, `cli_check`, `cli_run`: the new user's path through the built binary,
//!   with the exit code and the message of each bad input;
//! - `strength_reduction_eq10`: dem-core's factor of safety under soil-calib's eq. 10.

mod cli_check;
mod cli_init;
mod cli_run;
mod nanping_quick;
mod strength_reduction_eq10;

use std::path::{Path, PathBuf};

pub use raindem_tests::{assert_code, edit, line_of, raindem, raindem_exe, repo_root};

/// A fresh, empty folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("raindem-e2e")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A fresh folder holding the `raindem init` example.
pub fn example(name: &str) -> PathBuf {
    let dir = scratch(name);
    assert_code(&raindem([Path::new("init"), &dir, Path::new("--force")]), 0);
    dir
}
