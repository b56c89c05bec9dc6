//! Integration tests of the `raindem` binary, one subcommand at a time: `--help`,
//! `import`, `calibrate` and `run --observed` run as a process on the example that
//! `raindem init` writes (tiny and fast), including their bad-input cases, with the exit
//! code and the message checked. The new user's path `init` → `check` → `run` is in the
//! workspace's end-to-end tests (`tests/tests/it/`), which run the binary cargo builds
//! for these.

mod calibrate;
mod help;
mod import;
mod observed;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `raindem ARGS` and returns its output.
pub fn raindem<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    Command::new(env!("CARGO_BIN_EXE_raindem"))
        .args(args)
        .output()
        .expect("raindem starts")
}

/// Stdout and stderr as text.
pub fn texts(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Asserts the exit code, showing both streams when it differs.
#[track_caller]
pub fn assert_code(o: &Output, code: i32) -> (String, String) {
    let (out, err) = texts(o);
    assert_eq!(
        o.status.code(),
        Some(code),
        "exit status {:?}\n--- stdout\n{out}\n--- stderr\n{err}",
        o.status
    );
    (out, err)
}

/// A fresh, empty folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("raindem-it")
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
