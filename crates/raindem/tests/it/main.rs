//! Integration tests of the `raindem` binary: every subcommand run as a process on the
//! example that `raindem init` writes (tiny and fast), including the bad-input cases,
//! with the exit code and the message checked.

mod calibrate;
mod check;
mod help;
mod import;
mod observed;
mod init;
mod run;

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

/// Replaces `old` (which must occur once) by `new` in `path`.
#[track_caller]
pub fn edit(path: &Path, old: &str, new: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    assert_eq!(
        text.matches(old).count(),
        1,
        "`{old}` in {}",
        path.display()
    );
    std::fs::write(path, text.replacen(old, new, 1)).unwrap();
}

/// 1-based line of the first occurrence of `needle` in `path`.
pub fn line_of(path: &Path, needle: &str) -> usize {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .position(|l| l.contains(needle))
        .expect("needle present")
        + 1
}
