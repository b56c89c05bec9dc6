//! raindem's end-to-end tests, the ones that cross crates: the quick Nanping
//! validation (terrain, DEM, moisture, coupling and report on the committed data), the
//! new user's path `raindem init` → `check` → `run` through the built binary with its
//! exit codes (0 success, 1 the run failed, 2 bad input, 3 the slope failed, 130 Ctrl-C), and the factor of
//! safety of dem-core's strength reduction under soil-calib's eq. 10. The tests are in
//! `tests/it/`; this library holds what they share for running the binary.
//!
//! Tests of one crate's own behaviour stay beside that crate; `raindem`'s own
//! integration tests check one subcommand each (help, import, calibrate).
//!
//! # Which `raindem` binary the tests run
//!
//! Cargo gives a test the path of a binary (`CARGO_BIN_EXE_<name>`) only in the
//! binary's own package, and a dependency on a binary (artifact dependencies) is
//! unstable. So [`raindem_exe`] takes the binary cargo builds for `raindem`'s
//! integration tests, `target/<profile>/raindem`, the folder above this test
//! executable's `deps/`. `cargo test --workspace` builds every target before it runs any
//! test, so the binary is the tree's. Run alone (`cargo test -p raindem-tests`), cargo
//! does not rebuild `raindem`; the binary's dep-info (`target/<profile>/raindem.d`, every
//! source file it was built from) is compared with the binary, and a binary older than
//! one of its sources, or a missing one, fails the test with the command that builds
//! it, rather than testing stale code.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the tests crate sits in the repository")
        .to_path_buf()
}

/// The `raindem` binary built from this tree (see the module doc).
///
/// # Panics
/// When the binary is missing or older than one of its sources.
pub fn raindem_exe() -> &'static Path {
    static EXE: OnceLock<PathBuf> = OnceLock::new();
    EXE.get_or_init(|| {
        let me = std::env::current_exe().expect("the test executable's path");
        let profile_dir = me
            .parent()
            .and_then(Path::parent)
            .expect("the test executable sits in target/<profile>/deps");
        let exe = profile_dir.join(format!("raindem{}", std::env::consts::EXE_SUFFIX));
        let build = "build it with `cargo build -p raindem` (the same profile), or run \
                     `cargo test --workspace`";
        assert!(
            exe.is_file(),
            "no raindem binary at {}: {build}",
            exe.display()
        );
        if let Ok(dep_info) = std::fs::read_to_string(profile_dir.join("raindem.d")) {
            let stale = newer_sources(&exe, &dep_info);
            assert!(
                stale.is_empty(),
                "{} is older than its sources {stale:?}: {build}",
                exe.display()
            );
        }
        exe
    })
}

/// The sources in `dep_info` (a makefile rule `target: source source …`, as cargo
/// writes next to a binary) modified after `exe`.
pub fn newer_sources(exe: &Path, dep_info: &str) -> Vec<PathBuf> {
    let built = std::fs::metadata(exe).and_then(|m| m.modified()).ok();
    sources_of(dep_info)
        .into_iter()
        .filter(|s| {
            let modified = std::fs::metadata(s).and_then(|m| m.modified()).ok();
            match (built, modified) {
                (Some(b), Some(m)) => m > b,
                _ => false,
            }
        })
        .collect()
}

/// The prerequisites of the first rule of a makefile dep-info: the words after the
/// first `: `, with `\ ` an escaped space and a `\` at a line's end a continuation.
fn sources_of(dep_info: &str) -> Vec<PathBuf> {
    let joined = dep_info.replace("\\\n", " ");
    let Some(first) = joined.lines().next() else {
        return Vec::new();
    };
    let Some((_, rest)) = first.split_once(": ") else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut word = String::new();
    let mut chars = rest.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&' ') => {
                word.push(' ');
                chars.next();
            }
            ' ' | '\t' => {
                if !word.is_empty() {
                    out.push(PathBuf::from(std::mem::take(&mut word)));
                }
            }
            _ => word.push(c),
        }
    }
    if !word.is_empty() {
        out.push(PathBuf::from(word));
    }
    out
}

/// Runs `raindem ARGS` and returns its output.
pub fn raindem<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    Command::new(raindem_exe())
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, SystemTime};

    #[test]
    fn dep_info_sources_are_read_with_escaped_spaces_and_continuations() {
        let d = "/t/raindem: /a/main.rs /b/my\\ file.rs \\\n /c/lib.rs\n\n/a/main.rs:\n";
        assert_eq!(
            sources_of(d),
            [
                PathBuf::from("/a/main.rs"),
                PathBuf::from("/b/my file.rs"),
                PathBuf::from("/c/lib.rs"),
            ]
        );
        assert!(sources_of("").is_empty());
    }

    #[test]
    fn a_source_newer_than_the_binary_is_named() {
        let dir = std::env::temp_dir().join(format!("raindem-tests-dep-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (exe, old, new) = (dir.join("bin"), dir.join("old.rs"), dir.join("new.rs"));
        let t0 = SystemTime::now() - Duration::from_secs(3600);
        for (p, t) in [
            (&old, t0),
            (&exe, t0 + Duration::from_secs(60)),
            (&new, t0 + Duration::from_secs(120)),
        ] {
            std::fs::write(p, "").unwrap();
            std::fs::File::options()
                .write(true)
                .open(p)
                .unwrap()
                .set_modified(t)
                .unwrap();
        }
        let d = format!("{}: {} {}\n", exe.display(), old.display(), new.display());
        let stale = newer_sources(&exe, &d);
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(stale, [new]);
    }
}
