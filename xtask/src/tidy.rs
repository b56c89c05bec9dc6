//! `tidy`: house-keeping checks that keep the docs true. Today: every path that
//! `docs/ARCHITECTURE.md` names in backticks exists. A path under a
//! "### `crates/NAME`" heading that starts with `src/`, `tests/`, `benches/` or
//! `examples/` is read relative to that crate.

use std::path::{Path, PathBuf};

/// The repository root (xtask's parent).
pub(crate) fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the repository")
        .to_path_buf()
}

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
                .filter(|s| s.starts_with("crates/") || *s == "xtask")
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

pub(crate) fn run(_args: &[String]) -> anyhow::Result<()> {
    let missing = missing_architecture_paths(&root())?;
    if missing.is_empty() {
        println!("tidy: every path in docs/ARCHITECTURE.md exists");
        return Ok(());
    }
    for (line, p) in &missing {
        eprintln!("docs/ARCHITECTURE.md:{line}: `{p}` does not exist; fix the doc or the path");
    }
    anyhow::bail!("{} missing path(s) in docs/ARCHITECTURE.md", missing.len())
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
}
