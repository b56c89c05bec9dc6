//! `tidy`: house-keeping checks that keep the docs, the layering and the comments true.
//! `cargo xtask tidy` runs all three; xtask's unit tests run each on the repository, so
//! `cargo test --workspace` fails on any finding.
//!
//! 1. **Paths.** Every path `docs/ARCHITECTURE.md` names in backticks exists. A path
//!    under a "### `crates/NAME`" heading that starts with `src/`, `tests/`, `benches/`
//!    or `examples/` is read relative to that crate ([`missing_architecture_paths`]).
//! 2. **Dependency direction.** `cargo metadata --format-version 1 --no-deps` lists each
//!    workspace package's dependencies. Every path dependency on another workspace
//!    package, normal, build and dev alike, must be an edge of [`ALLOWED_DEPS`], the
//!    table form of ARCHITECTURE.md's diagram; any package may depend on the bottom
//!    layer ([`BOTTOM_LAYER`]), which itself depends on no workspace package. A
//!    workspace package in neither table fails until it is placed
//!    ([`dependency_violations`]).
//! 3. **Comments describe the code as it is** (STYLE.md 17). Read: the comments (`//`,
//!    `///`, `//!`, `/* */`, with string and character literals skipped) of every `*.rs`
//!    file under `crates/`, `xtask/` and `tests/` (not under a `target/` folder, and not
//!    this file, which spells the patterns out), and the whole text of
//!    `docs/ARCHITECTURE.md`. Consecutive comment lines are read as one text, so a
//!    phrase broken across lines is still found, in ASCII lower case; words are split
//!    at white space and compared with their leading and trailing punctuation removed
//!    (a word of punctuation only is dropped).
//!    A hit ([`history_hits`]) is
//!    - an issue reference: the word "issue" or "issues" followed by a word that starts
//!      with a digit (a leading `#` or `(` ignored); the possessive of "issue"; or a `#`
//!      and 1 to 5 digits standing alone (not after a letter, digit, `&` or `#`, not
//!      followed by a letter or digit, so an HTML entity or a hex colour passes);
//!    - session history: "session" or "sessions" followed by a number, or preceded by
//!      one of "this", "last", "previous", "earlier", "next", "later";
//!    - a date of the project's own time: an ISO date (four digits, two, two, joined by
//!      hyphens) or a month name (in full or its first three letters) followed by a
//!      year, when the year is 2023 or later. Earlier dates are data (the Nanping rain
//!      events of 27 April and 12 May 2022) and pass, as does a bare year (a citation);
//!    - a promise or a gap: the word pairs "not" + "yet" and "yet" + "to", "not" + any
//!      one word + "yet", and "will" + "be" + "added". A hyphenated compound is one word,
//!      so an adjective that describes a run-time state passes.
//!
//! History lives in `git log`; a measurement that justifies a constant is described
//! without its date. The hits of [`AWAITING_OWNERS`] are listed, not failed.

use anyhow::Context;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The repository root (xtask's parent).
pub(crate) fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the repository")
        .to_path_buf()
}

// ---------------------------------------------------------------------------------------
// 1. Paths named in docs/ARCHITECTURE.md.

/// Paths named in the architecture doc that do not exist, with their line numbers.
pub(crate) fn missing_architecture_paths(root: &Path) -> anyhow::Result<Vec<(usize, String)>> {
    let doc = std::fs::read_to_string(root.join("docs/ARCHITECTURE.md"))?;
    let mut section_crate: Option<String> = None;
    let mut missing = Vec::new();
    for (n, line) in doc.lines().enumerate() {
        if line.starts_with("### ") {
            section_crate = line
                .split('`')
                .nth(1)
                .filter(|s| s.starts_with("crates/") || *s == "xtask" || *s == "tests")
                .map(String::from);
        }
        for (k, token) in line.split('`').enumerate() {
            if k % 2 == 0 || !looks_like_path(token) {
                continue;
            }
            let direct = root.join(token);
            let in_crate = section_crate.as_ref().map(|c| root.join(c).join(token));
            let found = direct.exists() || in_crate.as_ref().is_some_and(|p| p.exists());
            if !found {
                missing.push((n + 1, token.to_string()));
            }
        }
    }
    Ok(missing)
}

/// Paths outside the repository (`../shared/…`) are not the doc's to keep.
fn looks_like_path(t: &str) -> bool {
    !t.starts_with("../")
        && !t.contains(' ')
        && !t.contains("::")
        && (t.contains('/') || t.ends_with(".rs") || t.ends_with(".md") || t.ends_with(".toml"))
}

// ---------------------------------------------------------------------------------------
// 2. The direction of the dependencies between workspace packages.

/// Packages any workspace package may depend on; they depend on no workspace package.
pub(crate) const BOTTOM_LAYER: &[&str] = &["geometry"];

/// The library crates, which the binaries and the end-to-end tests may all use.
const LIBRARIES: &[&str] = &[
    "dem-core",
    "hydro",
    "soil-calib",
    "terrain-import",
    "scenario",
    "report",
];

/// Each workspace package and the workspace packages it may depend on (besides
/// [`BOTTOM_LAYER`]): docs/ARCHITECTURE.md's diagram as a table.
///
/// ```text
/// terrain-import      dem-core      hydro (no dem-core: it sees a network trait)
///        \              |   \         /
///         \         soil-calib  \    /
///          \            |        \  /
///           +-------- scenario --+        report (reads results, draws, writes)
///                         \                 /
///                          xtask, the `raindem` command line, the end-to-end tests
/// ```
pub(crate) const ALLOWED_DEPS: &[(&str, &[&str])] = &[
    ("dem-core", &[]),
    ("hydro", &[]),
    ("terrain-import", &[]),
    ("soil-calib", &["dem-core"]),
    (
        "scenario",
        &["dem-core", "hydro", "soil-calib", "terrain-import"],
    ),
    ("report", &["scenario"]),
    ("raindem", LIBRARIES),
    ("xtask", LIBRARIES),
    ("raindem-tests", LIBRARIES),
];

/// Whether `from` may depend on `to` (both workspace packages).
fn edge_allowed(from: &str, to: &str) -> bool {
    if BOTTOM_LAYER.contains(&from) {
        return false;
    }
    BOTTOM_LAYER.contains(&to)
        || ALLOWED_DEPS
            .iter()
            .any(|(f, allowed)| *f == from && allowed.contains(&to))
}

/// The dependencies between workspace packages that [`ALLOWED_DEPS`] does not allow,
/// and the workspace packages it does not place, one message each, read from the JSON
/// of `cargo metadata --format-version 1 --no-deps`.
pub(crate) fn dependency_violations(metadata: &serde_json::Value) -> anyhow::Result<Vec<String>> {
    let packages = metadata["packages"]
        .as_array()
        .context("cargo metadata: no `packages` array")?;
    let name_of = |p: &serde_json::Value| -> anyhow::Result<String> {
        p["name"]
            .as_str()
            .map(String::from)
            .context("cargo metadata: a package without a name")
    };
    let workspace: BTreeSet<String> = packages.iter().map(name_of).collect::<Result<_, _>>()?;
    let mut out = Vec::new();
    for p in packages {
        let from = name_of(p)?;
        let placed =
            BOTTOM_LAYER.contains(&from.as_str()) || ALLOWED_DEPS.iter().any(|(f, _)| *f == from);
        if !placed {
            out.push(format!(
                "package `{from}` is not placed in the layers: add it to ALLOWED_DEPS or \
                 BOTTOM_LAYER in xtask/src/tidy.rs and to docs/ARCHITECTURE.md's diagram"
            ));
            continue;
        }
        for d in p["dependencies"].as_array().into_iter().flatten() {
            let Some(to) = d["name"].as_str() else {
                continue;
            };
            if d["path"].is_null() || !workspace.contains(to) || edge_allowed(&from, to) {
                continue;
            }
            let kind = d["kind"].as_str().unwrap_or("normal");
            out.push(format!(
                "`{from}` → `{to}` ({kind} dependency): not an edge of docs/ARCHITECTURE.md's \
                 diagram; see ALLOWED_DEPS in xtask/src/tidy.rs"
            ));
        }
    }
    Ok(out)
}

/// `cargo metadata --format-version 1 --no-deps` of the workspace at `root`.
fn cargo_metadata(root: &Path) -> anyhow::Result<serde_json::Value> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = std::process::Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(root)
        .output()
        .context("running `cargo metadata`")?;
    anyhow::ensure!(
        out.status.success(),
        "`cargo metadata` failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).context("parsing `cargo metadata`'s JSON")
}

// ---------------------------------------------------------------------------------------
// 3. Comments that describe the code as it is.

/// The comment text of Rust source, one entry per line: the 1-based line and the text
/// after the `//` (or inside `/* */`). String, raw string and character literals are
/// skipped, so a `//` inside a literal is not a comment.
pub(crate) fn rust_comments(src: &str) -> Vec<(usize, &str)> {
    let b = src.as_bytes();
    let is_ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut out = Vec::new();
    let mut line = 1;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'\n' => {
                line += 1;
                i += 1;
            }
            b'/' if b.get(i + 1) == Some(&b'/') => {
                let end = src[i..].find('\n').map_or(b.len(), |k| i + k);
                out.push((line, &src[i + 2..end]));
                i = end;
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                let mut depth = 1;
                i += 2;
                let mut start = i;
                while i < b.len() && depth > 0 {
                    if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
                        depth += 1;
                        i += 2;
                    } else if b[i] == b'*' && b.get(i + 1) == Some(&b'/') {
                        depth -= 1;
                        if depth == 0 {
                            out.push((line, &src[start..i]));
                        }
                        i += 2;
                    } else if b[i] == b'\n' {
                        out.push((line, &src[start..i]));
                        line += 1;
                        i += 1;
                        start = i;
                    } else {
                        i += 1;
                    }
                }
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    if b[i] == b'\\' {
                        i += 1;
                    }
                    if b.get(i) == Some(&b'\n') {
                        line += 1;
                    }
                    i += 1;
                }
                i += 1;
            }
            b'r' if (i == 0
                || !is_ident(b[i - 1])
                || (b[i - 1] == b'b' && (i == 1 || !is_ident(b[i - 2]))))
                && matches!(b.get(i + 1), Some(b'"' | b'#')) =>
            {
                let hashes = b[i + 1..].iter().take_while(|&&c| c == b'#').count();
                if b.get(i + 1 + hashes) != Some(&b'"') {
                    // A raw identifier (`r#type`), not a string.
                    i += 1;
                    continue;
                }
                let close: String = std::iter::once('"')
                    .chain(std::iter::repeat_n('#', hashes))
                    .collect();
                let body = i + 2 + hashes;
                let end = src[body..].find(&close).map_or(b.len(), |k| body + k);
                line += src[i..end].matches('\n').count();
                i = (end + close.len()).min(b.len());
            }
            b'\'' => {
                if b.get(i + 1) == Some(&b'\\') {
                    // An escaped character: skip the escape, then to the closing quote.
                    i += 3;
                    while i < b.len() && b[i] != b'\'' {
                        i += 1;
                    }
                    i += 1;
                } else if let Some(c) = src[i + 1..].chars().next() {
                    let after = i + 1 + c.len_utf8();
                    if c != '\'' && b.get(after) == Some(&b'\'') {
                        i = after + 1;
                    } else {
                        // A lifetime or a label.
                        i += 1;
                    }
                } else {
                    i += 1;
                }
            }
            _ => i += 1,
        }
    }
    out
}

/// Months in full and by their first three letters (and "sept").
const MONTHS: &[&str] = &[
    "january",
    "february",
    "march",
    "april",
    "may",
    "june",
    "july",
    "august",
    "september",
    "october",
    "november",
    "december",
    "jan",
    "feb",
    "mar",
    "apr",
    "jun",
    "jul",
    "aug",
    "sep",
    "sept",
    "oct",
    "nov",
    "dec",
];

/// The first year whose dates are the project's own history rather than data.
const FIRST_HISTORY_YEAR: u32 = 2023;

/// Words that place a session in the project's history.
const SESSION_ORDINALS: &[&str] = &["this", "last", "previous", "earlier", "next", "later"];

/// Hits of the comment rule (see the module doc) in `text`: the byte offset where each
/// starts and what it is. `text` is compared in ASCII lower case.
pub(crate) fn history_hits(text: &str) -> Vec<(usize, &'static str)> {
    let lower = text.to_ascii_lowercase();
    let mut hits = Vec::new();
    hash_number_hits(&lower, &mut hits);
    iso_date_hits(&lower, &mut hits);
    word_hits(&lower, &mut hits);
    hits.sort_unstable();
    hits.dedup_by_key(|h| h.0);
    hits
}

/// `#` and 1 to 5 digits standing alone, as in `(#12)`.
fn hash_number_hits(s: &str, hits: &mut Vec<(usize, &'static str)>) {
    let b = s.as_bytes();
    for (i, _) in s.match_indices('#') {
        if i > 0 && (b[i - 1].is_ascii_alphanumeric() || matches!(b[i - 1], b'&' | b'#')) {
            continue;
        }
        // `issue #4` is one hit, the word rule's.
        let before = s[..i].trim_end();
        if before.ends_with("issue") || before.ends_with("issues") {
            continue;
        }
        let digits = b[i + 1..].iter().take_while(|c| c.is_ascii_digit()).count();
        let next = b.get(i + 1 + digits);
        if (1..=5).contains(&digits) && !next.is_some_and(|c| c.is_ascii_alphanumeric()) {
            hits.push((i, "an issue number"));
        }
    }
}

/// ISO dates `YYYY-MM-DD` of [`FIRST_HISTORY_YEAR`] or later.
fn iso_date_hits(s: &str, hits: &mut Vec<(usize, &'static str)>) {
    let b = s.as_bytes();
    let digits = |r: std::ops::Range<usize>| b[r].iter().all(u8::is_ascii_digit);
    for i in 0..b.len().saturating_sub(9) {
        let shape = digits(i..i + 4)
            && b[i + 4] == b'-'
            && digits(i + 5..i + 7)
            && b[i + 7] == b'-'
            && digits(i + 8..i + 10);
        let bounded = (i == 0 || !b[i - 1].is_ascii_digit())
            && !b.get(i + 10).is_some_and(u8::is_ascii_digit);
        if !(shape && bounded) {
            continue;
        }
        let num = |r: std::ops::Range<usize>| s[r].parse::<u32>().unwrap_or(0);
        let (year, month, day) = (num(i..i + 4), num(i + 5..i + 7), num(i + 8..i + 10));
        if year >= FIRST_HISTORY_YEAR && (1..=12).contains(&month) && (1..=31).contains(&day) {
            hits.push((i, "a date"));
        }
    }
}

/// The rules on words: issue and session references, month-and-year dates, promises.
fn word_hits(s: &str, hits: &mut Vec<(usize, &'static str)>) {
    let words: Vec<(usize, &str)> = s
        .split_ascii_whitespace()
        .map(|w| {
            let offset = w.as_ptr() as usize - s.as_ptr() as usize;
            let start = w.len() - w.trim_start_matches(|c: char| !c.is_alphanumeric()).len();
            (
                offset + start,
                w.trim_matches(|c: char| !c.is_alphanumeric()),
            )
        })
        .filter(|w| !w.1.is_empty())
        .collect();
    let word = |k: usize| words.get(k).map_or("", |w| w.1);
    let starts_with_digit = |w: &str| w.starts_with(|c: char| c.is_ascii_digit());
    for (k, &(at, w)) in words.iter().enumerate() {
        let hit = match w {
            "issue" | "issues" if starts_with_digit(word(k + 1)) => Some((at, "an issue number")),
            "issue's" | "issue’s" => Some((at, "an issue reference")),
            "session" | "sessions" if starts_with_digit(word(k + 1)) => {
                Some((at, "session history"))
            }
            "session" | "sessions" if k > 0 && SESSION_ORDINALS.contains(&words[k - 1].1) => {
                Some((words[k - 1].0, "session history"))
            }
            m if MONTHS.contains(&m)
                && word(k + 1).len() == 4
                && word(k + 1)
                    .parse::<u32>()
                    .is_ok_and(|y| y >= FIRST_HISTORY_YEAR) =>
            {
                Some((at, "a date"))
            }
            "not" if word(k + 1) == "yet" || word(k + 2) == "yet" => {
                Some((at, "a promise (not yet)"))
            }
            "yet" if word(k + 1) == "to" => Some((at, "a promise (yet to)")),
            "will" if word(k + 1) == "be" && word(k + 2) == "added" => {
                Some((at, "a promise (will be added)"))
            }
            _ => None,
        };
        hits.extend(hit);
    }
}

/// Hits in files whose owners are rewording them, each a file and a piece of its comment
/// line: `cargo xtask tidy` lists them as waiting rather than failing on them, and lists
/// an entry that matches nothing as one to delete.
const AWAITING_OWNERS: &[(&str, &str)] = &[];

/// Whether a finding is one of [`AWAITING_OWNERS`].
fn awaiting_owner(f: &Finding) -> bool {
    AWAITING_OWNERS
        .iter()
        .any(|(path, piece)| f.path == *path && f.text.contains(piece))
}

/// One comment that describes history or a promise.
#[derive(Debug, PartialEq)]
pub(crate) struct Finding {
    /// The file, relative to the repository root.
    pub path: String,
    /// 1-based line where the hit starts.
    pub line: usize,
    /// What the hit is.
    pub rule: &'static str,
    /// The comment line, without its `//`, `///` or `//!`.
    pub text: String,
}

/// The hits of the comment rule in `lines` (1-based line, text): consecutive lines are
/// read as one text.
pub(crate) fn findings_in(path: &str, lines: &[(usize, &str)]) -> Vec<Finding> {
    let mut out = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        // One block of consecutive lines; `starts[j]` is the byte offset of its j-th line.
        let mut end = k + 1;
        while end < lines.len() && lines[end].0 == lines[end - 1].0 + 1 {
            end += 1;
        }
        let mut text = String::new();
        let mut starts = Vec::new();
        for &(_, l) in &lines[k..end] {
            starts.push(text.len());
            text.push_str(l);
            text.push('\n');
        }
        for (at, rule) in history_hits(&text) {
            let j = starts.partition_point(|&s| s <= at) - 1;
            out.push(Finding {
                path: path.to_string(),
                line: lines[k + j].0,
                rule,
                text: lines[k + j]
                    .1
                    .trim_start_matches(['/', '!'])
                    .trim()
                    .to_string(),
            });
        }
        k = end;
    }
    out
}

/// Every hit of the comment rule in the repository at `root` (see the module doc for
/// what is read).
pub(crate) fn history_findings(root: &Path) -> anyhow::Result<Vec<Finding>> {
    let mut files = Vec::new();
    for dir in ["crates", "xtask", "tests"] {
        rust_files(&root.join(dir), &mut files)?;
    }
    files.sort();
    let mut out = Vec::new();
    for f in files {
        let rel = f
            .strip_prefix(root)
            .unwrap_or(&f)
            .to_string_lossy()
            .replace('\\', "/");
        if rel == "xtask/src/tidy.rs" {
            continue;
        }
        let src = std::fs::read_to_string(&f).with_context(|| format!("reading {rel}"))?;
        out.extend(findings_in(&rel, &rust_comments(&src)));
    }
    let doc = "docs/ARCHITECTURE.md";
    let text = std::fs::read_to_string(root.join(doc)).with_context(|| format!("reading {doc}"))?;
    let lines: Vec<(usize, &str)> = text.lines().enumerate().map(|(n, l)| (n + 1, l)).collect();
    out.extend(findings_in(doc, &lines));
    Ok(out)
}

/// The `*.rs` files under `dir` (none if it does not exist), `target` folders skipped.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    if !dir.is_dir() {
        return Ok(());
    }
    for entry in std::fs::read_dir(dir).with_context(|| format!("listing {}", dir.display()))? {
        let p = entry?.path();
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n != "target") {
                rust_files(&p, out)?;
            }
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------

pub(crate) fn run(_args: &[String]) -> anyhow::Result<()> {
    let root = root();
    let mut failures = 0;

    let missing = missing_architecture_paths(&root)?;
    for (line, p) in &missing {
        eprintln!("docs/ARCHITECTURE.md:{line}: `{p}` does not exist; fix the doc or the path");
    }
    failures += missing.len();
    if missing.is_empty() {
        println!("tidy: every path in docs/ARCHITECTURE.md exists");
    }

    let edges = dependency_violations(&cargo_metadata(&root)?)?;
    for e in &edges {
        eprintln!("{e}");
    }
    failures += edges.len();
    if edges.is_empty() {
        println!("tidy: every dependency between workspace packages points the way docs/ARCHITECTURE.md draws");
    }

    let (waiting, history): (Vec<Finding>, Vec<Finding>) = history_findings(&root)?
        .into_iter()
        .partition(awaiting_owner);
    for f in &waiting {
        println!(
            "{}:{}: {} (waiting for its owner): `{}`",
            f.path, f.line, f.rule, f.text
        );
    }
    for (path, piece) in AWAITING_OWNERS {
        if !waiting
            .iter()
            .any(|f| f.path == *path && f.text.contains(piece))
        {
            println!("tidy: `{piece}` in {path} is fixed: delete its AWAITING_OWNERS entry");
        }
    }
    for f in &history {
        eprintln!(
            "{}:{}: {}: `{}`: describe the code as it is (history lives in git log)",
            f.path, f.line, f.rule, f.text
        );
    }
    failures += history.len();
    if history.is_empty() {
        println!("tidy: no comment names an issue, a session, a recent date or a promise");
    }

    anyhow::ensure!(failures == 0, "tidy: {failures} finding(s)");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn architecture_doc_names_only_paths_that_exist() {
        let missing = missing_architecture_paths(&root()).unwrap();
        assert!(
            missing.is_empty(),
            "docs/ARCHITECTURE.md names missing paths: {missing:?}"
        );
    }

    #[test]
    fn a_wrong_path_is_caught() {
        let dir = std::env::temp_dir().join(format!("raindem-tidy-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("docs")).unwrap();
        std::fs::create_dir_all(dir.join("crates/a/src")).unwrap();
        std::fs::write(dir.join("crates/a/src/x.rs"), "").unwrap();
        std::fs::write(
            dir.join("docs/ARCHITECTURE.md"),
            "### `crates/a`\n`src/x.rs` and `src/y.rs`, `World::step`\n",
        )
        .unwrap();
        let missing = missing_architecture_paths(&dir).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(missing, vec![(2, "src/y.rs".to_string())]);
    }

    #[test]
    fn the_workspace_dependencies_point_one_way() {
        let v = dependency_violations(&cargo_metadata(&root()).unwrap()).unwrap();
        assert!(v.is_empty(), "{v:#?}");
    }

    /// A package's path dependencies: (name, kind).
    type Deps<'a> = &'a [(&'a str, Option<&'a str>)];

    /// `cargo metadata`'s shape: packages with their path dependencies.
    fn metadata(packages: &[(&str, Deps)]) -> serde_json::Value {
        let packages: Vec<serde_json::Value> = packages
            .iter()
            .map(|(name, deps)| {
                let deps: Vec<serde_json::Value> = deps
                    .iter()
                    .map(|(d, kind)| {
                        serde_json::json!({"name": d, "kind": kind, "path": format!("/w/{d}")})
                    })
                    .collect();
                serde_json::json!({"name": name, "dependencies": deps})
            })
            .collect();
        serde_json::json!({ "packages": packages })
    }

    #[test]
    fn a_forbidden_edge_is_named_with_its_kind() {
        let m = metadata(&[
            ("dem-core", &[("geometry", None)]),
            ("geometry", &[]),
            ("hydro", &[("dem-core", Some("dev"))]),
            ("terrain-import", &[("geometry", None)]),
            ("report", &[("scenario", None)]),
            ("scenario", &[("hydro", None), ("report", None)]),
        ]);
        let v = dependency_violations(&m).unwrap();
        assert_eq!(v.len(), 2, "{v:#?}");
        assert!(
            v[0].starts_with("`hydro` → `dem-core` (dev dependency)"),
            "{v:?}"
        );
        assert!(
            v[1].starts_with("`scenario` → `report` (normal dependency)"),
            "{v:?}"
        );
    }

    #[test]
    fn the_bottom_layer_depends_on_nothing_internal_and_an_unplaced_package_fails() {
        let m = metadata(&[
            ("geometry", &[("dem-core", None)]),
            ("dem-core", &[]),
            ("newcomer", &[]),
            // A registry dependency that shares a name is not an internal edge.
            ("hydro", &[]),
        ]);
        let v = dependency_violations(&m).unwrap();
        assert_eq!(v.len(), 2, "{v:#?}");
        assert!(v[0].starts_with("`geometry` → `dem-core`"), "{v:?}");
        assert!(v[1].contains("package `newcomer` is not placed"), "{v:?}");
        let registry = serde_json::json!({"packages": [
            {"name": "hydro", "dependencies": [{"name": "dem-core", "kind": null, "path": null}]},
            {"name": "dem-core", "dependencies": []},
        ]});
        assert!(dependency_violations(&registry).unwrap().is_empty());
    }

    #[test]
    fn comments_describe_the_code_as_it_is() {
        let f = history_findings(&root()).unwrap();
        let listed: Vec<String> = f
            .iter()
            .filter(|f| !awaiting_owner(f))
            .map(|f| format!("{}:{}: {}: {}", f.path, f.line, f.rule, f.text))
            .collect();
        assert!(listed.is_empty(), "{listed:#?}");
    }

    fn rules(text: &str) -> Vec<&'static str> {
        history_hits(text).into_iter().map(|h| h.1).collect()
    }

    #[test]
    fn issue_references_are_hits() {
        assert_eq!(
            rules("The factor of safety (issue 6)."),
            ["an issue number"]
        );
        assert_eq!(rules("as Issue #4 asks"), ["an issue number"]);
        assert_eq!(rules("fixed in (#12)"), ["an issue number"]);
        assert_eq!(rules("the issue's figure"), ["an issue reference"]);
        assert_eq!(rules("issues 2 and 3"), ["an issue number"]);
    }

    #[test]
    fn words_like_issues_are_not_hits() {
        assert!(rules("tissue 3; the issue of scale; &#160; colour #1f77b4").is_empty());
        assert!(rules("an issue: the bed is open; `#[test]`; ##2").is_empty());
        assert!(rules("sensor 3 of 7, 2 000 particles").is_empty());
    }

    #[test]
    fn session_history_is_a_hit_and_a_team_session_is_not() {
        assert_eq!(rules("measured in session 3"), ["session history"]);
        assert_eq!(rules("as in the previous session"), ["session history"]);
        assert_eq!(rules("as the last\nsession found"), ["session history"]);
        assert!(rules("one team session; the session ends when run returns").is_empty());
    }

    #[test]
    fn recent_dates_are_hits_and_the_rain_events_are_not() {
        assert_eq!(rules("Measured 2026-12-14 on 2 cores"), ["a date"]);
        assert_eq!(rules("(December 2026)"), ["a date"]);
        assert_eq!(rules("on 15 Dec 2025,"), ["a date"]);
        assert!(rules("nanping 2022-04-27; 12 May 2022; rain_2022-05-12.csv").is_empty());
        assert!(rules("Lu & Godt 2008; a 2024 citation; 12026-12-14; 2026-13-01").is_empty());
        assert!(rules("Gu2022Eq10; may 20 particles").is_empty());
    }

    #[test]
    fn promises_are_hits_and_a_run_time_state_is_not() {
        assert_eq!(rules("Not yet validated"), ["a promise (not yet)"]);
        assert_eq!(
            rules("`report` does not exist yet;"),
            ["a promise (not yet)"]
        );
        assert_eq!(
            rules("the seam is yet to be written"),
            ["a promise (yet to)"]
        );
        assert_eq!(rules("tests will be added"), ["a promise (will be added)"]);
        assert_eq!(rules("does not\nexist yet"), ["a promise (not yet)"]);
        assert!(rules("a not-yet-started helper; the run will use it; not the yield").is_empty());
    }

    #[test]
    fn comments_are_found_and_literals_skipped() {
        let src = concat!(
            "//! Module doc.\n",
            "let a = \"// not a comment\"; // a comment\n",
            "let r = r#\"raw \"// still a string\"#; /* block\n",
            "   two */ let c = '\"'; let l: &'static str = \"x\";\n",
            "let e = '\\''; // after an escaped quote\n",
            "fn f<'a>(x: &'a str) {} // after lifetimes\n",
            "let u = 'é'; let id = r#type; // after a raw identifier\n",
        );
        let c = rust_comments(src);
        assert_eq!(
            c,
            [
                (1, "! Module doc."),
                (2, " a comment"),
                (3, " block"),
                (4, "   two "),
                (5, " after an escaped quote"),
                (6, " after lifetimes"),
                (7, " after a raw identifier"),
            ]
        );
    }

    #[test]
    fn a_hit_reports_the_line_it_starts_on() {
        let src =
            "fn x() {}\n/// First line,\n/// not\n/// yet: the promise.\nfn y() {}\n// issue 4\n";
        let f = findings_in("a.rs", &rust_comments(src));
        let lines: Vec<(usize, &str)> = f.iter().map(|f| (f.line, f.rule)).collect();
        assert_eq!(lines, [(3, "a promise (not yet)"), (6, "an issue number")]);
        assert_eq!(f[0].text, "not");
    }
}
