//! No importer panics on malformed input: random bytes, and random mutations of the
//! good fixtures (overwritten, inserted and deleted bytes, truncation), through every
//! reader. An `Err` is the expected answer; a panic fails the test.

use std::path::Path;

use proptest::prelude::*;
use terrain_import::{import_bytes, ImportOptions, MeshFormat};

use crate::fixture;

const FORMATS: [MeshFormat; 4] = [
    MeshFormat::Stl,
    MeshFormat::Obj,
    MeshFormat::Ply,
    MeshFormat::EsriAsciiGrid,
];

fn good_files() -> Vec<(MeshFormat, Vec<u8>)> {
    [
        (MeshFormat::Stl, "good/tetra_ascii.stl"),
        (MeshFormat::Stl, "good/square_solid_header.stl"),
        (MeshFormat::Obj, "good/two_groups_mm_yup.obj"),
        (MeshFormat::Obj, "good/duplicate_and_degenerate.obj"),
        (MeshFormat::Ply, "good/rect_ascii.ply"),
        (MeshFormat::Ply, "good/rect_binary_le.ply"),
        (MeshFormat::EsriAsciiGrid, "good/hill_nodata.asc"),
    ]
    .into_iter()
    .map(|(f, p)| (f, std::fs::read(fixture(p)).unwrap()))
    .collect()
}

fn try_all(bytes: &[u8], format: MeshFormat) {
    for stl_groups in [false, true] {
        let opts = ImportOptions {
            stl_attribute_is_group: stl_groups,
            ..Default::default()
        };
        // Ok or Err both fine; the call must return.
        let _ = import_bytes(bytes, format, Path::new("fuzz"), &opts);
    }
}

#[derive(Clone, Debug)]
enum Edit {
    Set(usize, u8),
    Insert(usize, u8),
    Delete(usize),
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Set(i, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Insert(i, b)),
        any::<usize>().prop_map(Edit::Delete),
        any::<usize>().prop_map(Edit::Truncate),
        // Text-level edits that reach deeper into the parsers.
        (
            any::<usize>(),
            prop::sample::select(vec![b'-', b'9', b'0', b' ', b'\n', b'n', b'e', b'/'])
        )
            .prop_map(|(i, b)| Edit::Set(i, b)),
    ]
}

fn apply(mut bytes: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let n = bytes.len().max(1);
        match *e {
            Edit::Set(i, b) => {
                if !bytes.is_empty() {
                    bytes[i % n] = b;
                }
            }
            Edit::Insert(i, b) => bytes.insert(i % (bytes.len() + 1), b),
            Edit::Delete(i) => {
                if !bytes.is_empty() {
                    bytes.remove(i % n);
                }
            }
            Edit::Truncate(i) => bytes.truncate(i % n),
        }
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        for f in FORMATS {
            try_all(&bytes, f);
        }
    }

    #[test]
    fn random_text_headers_never_panic(
        head in prop::sample::select(vec!["solid x\n", "ply\nformat ascii 1.0\n", "ply\nformat binary_little_endian 1.0\n", "ncols ", "v ", "f "]),
        body in "[a-z0-9 .\\-/\n]{0,300}",
    ) {
        let bytes = format!("{head}{body}").into_bytes();
        for f in FORMATS {
            try_all(&bytes, f);
        }
    }

    #[test]
    fn mutated_good_files_never_panic(which in 0usize..7, edits in prop::collection::vec(edit(), 1..8)) {
        let files = good_files();
        let (format, bytes) = &files[which % files.len()];
        let mutated = apply(bytes.clone(), &edits);
        try_all(&mutated, *format);
    }
}

#[test]
fn huge_announced_counts_are_refused_without_looping() {
    let ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    let e = import_bytes(
        ply,
        MeshFormat::Ply,
        Path::new("big.ply"),
        &ImportOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("the file is truncated"), "{e}");
    let asc = b"ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n";
    let e = import_bytes(
        asc,
        MeshFormat::EsriAsciiGrid,
        Path::new("big.asc"),
        &ImportOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("cannot fit in a file of"), "{e}");
    let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9223372036854775808\n";
    let e = import_bytes(
        obj,
        MeshFormat::Obj,
        Path::new("idx.obj"),
        &ImportOptions::default(),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("face refers to vertex -9223372036854775808"),
        "{e}"
    );
    let line = b"v 0 0 0\nl 1 -9223372036854775808\np -9223372036854775808\n";
    let e = import_bytes(
        line,
        MeshFormat::Obj,
        Path::new("l.obj"),
        &ImportOptions::default(),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("line 2: index \"-9223372036854775808\" is not a usable integer"),
        "{e}"
    );
    let ply0 = b"ply\nformat binary_little_endian 1.0\nelement empty 99999999999\nend_header\n";
    let e = import_bytes(
        ply0,
        MeshFormat::Ply,
        Path::new("e.ply"),
        &ImportOptions::default(),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("has 99999999999 records but no properties"),
        "{e}"
    );
}
