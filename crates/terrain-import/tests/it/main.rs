//! The terrain-import integration tests: one binary, one module per subject.

mod file_paths;
mod fill;
mod fixtures;
mod fuzz;
mod mesh_checks;
mod nanping_data;
mod rain;
mod stl_f32;

use std::path::{Path, PathBuf};

/// A path under `tests/fixtures/`.
pub fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(rel)
}

/// A path relative to the workspace root.
pub fn workspace(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

/// A fresh, empty folder for one test.
pub fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("terrain-import-it")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The message of the error importing `bytes` as `format` from a source named `name`
/// with the default options; panics if the import succeeds.
pub fn import_error(bytes: &[u8], format: terrain_import::MeshFormat, name: &str) -> String {
    match terrain_import::import_bytes(bytes, format, Path::new(name), &Default::default()) {
        Ok(_) => panic!("{name} imported, an error was expected"),
        Err(e) => e.to_string(),
    }
}

/// Binary STL bytes laid out by hand: an 80-byte header, the `u32` facet count, then
/// per facet a zero normal, the three corners as nine little-endian `f32` and a zero
/// attribute word.
pub fn binary_stl(facets: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![b' '; 80];
    b.extend_from_slice(&(facets.len() as u32).to_le_bytes());
    for corners in facets {
        b.extend_from_slice(&[0; 12]);
        for c in corners.iter().flatten() {
            b.extend_from_slice(&c.to_le_bytes());
        }
        b.extend_from_slice(&[0; 2]);
    }
    b
}
