//! No reader panics, aborts or hangs on malformed input, and what a reader accepts is a
//! sound mesh.
//!
//! Each reader — STL (ASCII and binary), OBJ, PLY (ASCII and binary in both byte
//! orders), ESRI ASCII grid — is fed random bytes; mutations of a valid file (bit flips,
//! overwritten, inserted and deleted bytes, truncation, inserted garbage and hostile
//! tokens: huge numbers, NaN and infinity as text, huge indices and counts); and valid
//! files whose header announces a huge count (`element vertex 4000000000`, a binary STL
//! facet count of 2³² − 1, `ncols`/`nrows` in the billions) or a huge cell size or
//! origin. Every import runs on a thread of its own under a watchdog, and must:
//! - return within [`WATCHDOG`] (a hang fails the case instead of the whole run);
//! - not panic;
//! - allocate no single block larger than [`ALLOWED_FIXED`] + [`ALLOWED_PER_BYTE`] × the
//!   input's length, so no count read from a header sizes an allocation (a
//!   `Vec::with_capacity(count)` of 4·10⁹ would abort the process or take gigabytes);
//! - answer either an error whose message stays short, or a mesh with at least one
//!   triangle, finite vertices within ±`MAX_COORDINATE_M`, indices in range, one group
//!   per triangle and no degenerate triangle.
//!
//! Case counts are fixed: [`CASES`] per property, 13 properties, 6 912 imports in all
//! (the random-bytes property tries each case on all four formats, the random-text one
//! on all six readers, and STL inputs are read with and without `stl_groups`); the
//! suite takes well under a second in the dev profile.

use std::path::Path;
use std::sync::mpsc;
use std::time::Duration;

use proptest::prelude::*;
use terrain_import::mesh::MAX_COORDINATE_M;
use terrain_import::mesh_check::is_flat;
use terrain_import::{import_bytes, ImportError, ImportOptions, Imported, MeshFormat};

use crate::{binary_stl, fixture};

/// Cases per property.
const CASES: u32 = 256;

/// How long one import of a fuzz input (at most a few kilobytes) may take.
const WATCHDOG: Duration = Duration::from_secs(10);

/// The largest single allocation an import may make, in bytes: this much ... (ply-rs
/// reserves up to 65 536 items for a list property whatever count the file gives it,
/// 512 KiB for a list of doubles, and reads on until the file runs out) ...
const ALLOWED_FIXED: usize = 1024 * 1024;
/// ... plus this much per byte of input. Apart from those lists, every case of this suite
/// stays within 16 KiB + 8 bytes per byte (the readers' 8 KiB buffers, the vertex and
/// edge lists); the margin is for growth by doubling, while a block sized by a header
/// count of 4·10⁹ would be gigabytes.
const ALLOWED_PER_BYTE: usize = 64;

/// The longest error message accepted: a message quotes the file in short pieces.
const LONGEST_MESSAGE: usize = 1024;

mod probe {
    //! A global allocator that hands every call to the system allocator and records,
    //! per thread, the largest single block asked for.

    use std::alloc::{GlobalAlloc, Layout, System};
    use std::cell::Cell;

    thread_local! {
        static LARGEST: Cell<usize> = const { Cell::new(0) };
    }

    fn note(size: usize) {
        // `try_with`: allocations during thread teardown find no slot, and pass.
        let _ = LARGEST.try_with(|l| l.set(l.get().max(size)));
    }

    /// The recording allocator.
    pub struct Probe;

    #[allow(
        unsafe_code,
        reason = "GlobalAlloc is an unsafe trait; every method only records a size and \
                  forwards its arguments unchanged to the system allocator"
    )]
    unsafe impl GlobalAlloc for Probe {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            note(layout.size());
            unsafe { System.alloc(layout) }
        }

        unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
            note(layout.size());
            unsafe { System.alloc_zeroed(layout) }
        }

        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
            note(new_size);
            unsafe { System.realloc(ptr, layout, new_size) }
        }

        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            unsafe { System.dealloc(ptr, layout) }
        }
    }

    /// `f()` and the largest single allocation it made on this thread, in bytes.
    pub fn largest_allocation<T>(f: impl FnOnce() -> T) -> (T, usize) {
        LARGEST.with(|l| l.set(0));
        let out = f();
        (out, LARGEST.with(|l| l.get()))
    }
}

#[global_allocator]
static PROBE: probe::Probe = probe::Probe;

/// An n × n grid of unit cells, two triangles each (counter-clockwise from above),
/// rising 0.25 m a cell eastward: the vertices row by row from the south-west, and the
/// triangles.
fn grid(n: u32) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    let mut vertices = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            vertices.push([i as f32, j as f32, 0.25 * i as f32]);
        }
    }
    let v = |i: u32, j: u32| j * (n + 1) + i;
    let mut triangles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            triangles.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
            triangles.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    (vertices, triangles)
}

/// The PLY header of [`grid`]`(n)` with a face property `group`.
fn ply_header(format: &str, n: u32) -> String {
    format!(
        "ply\nformat {format} 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\nelement face {}\nproperty list uchar int vertex_indices\n\
         property int group\nend_header\n",
        (n + 1) * (n + 1),
        2 * n * n
    )
}

/// [`grid`]`(n)` as binary PLY, triangle t in facet group t % 5.
fn binary_ply(big_endian: bool, n: u32) -> Vec<u8> {
    let order = if big_endian { "big" } else { "little" };
    let mut b = ply_header(&format!("binary_{order}_endian"), n).into_bytes();
    let word = |x: [u8; 4]| {
        if big_endian {
            [x[3], x[2], x[1], x[0]]
        } else {
            x
        }
    };
    let (vertices, triangles) = grid(n);
    for c in vertices.iter().flatten() {
        b.extend_from_slice(&word(c.to_le_bytes()));
    }
    for (t, tri) in triangles.iter().enumerate() {
        b.push(3);
        for &v in tri {
            b.extend_from_slice(&word((v as i32).to_le_bytes()));
        }
        b.extend_from_slice(&word((t as i32 % 5).to_le_bytes()));
    }
    b
}

/// [`grid`]`(n)` as ASCII PLY, triangle t in facet group t % 5.
fn ascii_ply(n: u32) -> Vec<u8> {
    let (vertices, triangles) = grid(n);
    let mut s = ply_header("ascii", n);
    for [x, y, z] in vertices {
        s.push_str(&format!("{x} {y} {z}\n"));
    }
    for (t, [a, b, c]) in triangles.into_iter().enumerate() {
        s.push_str(&format!("3 {a} {b} {c} {}\n", t % 5));
    }
    s.into_bytes()
}

/// [`grid`]`(n)` as binary STL.
fn grid_stl(n: u32) -> Vec<u8> {
    let (vertices, triangles) = grid(n);
    let facets: Vec<[[f32; 3]; 3]> = triangles
        .iter()
        .map(|t| t.map(|v| vertices[v as usize]))
        .collect();
    binary_stl(&facets)
}

/// [`grid`]`(n)` as OBJ.
fn grid_obj(n: u32) -> Vec<u8> {
    let (vertices, triangles) = grid(n);
    let mut s = String::new();
    for [x, y, z] in vertices {
        s.push_str(&format!("v {x} {y} {z}\n"));
    }
    for [a, b, c] in triangles {
        s.push_str(&format!("f {} {} {}\n", a + 1, b + 1, c + 1));
    }
    s.into_bytes()
}

/// The heights of [`grid`]`(n)`'s vertices as an ESRI grid of (n + 1)² cell centres.
fn grid_asc(n: u32) -> Vec<u8> {
    let mut s = format!(
        "ncols {0}\nnrows {0}\nxllcenter 0\nyllcenter 0\ncellsize 1\nNODATA_value -9999\n",
        n + 1
    );
    for _ in 0..=n {
        let row: Vec<String> = (0..=n).map(|i| format!("{}", 0.25 * i as f64)).collect();
        s.push_str(&row.join(" "));
        s.push('\n');
    }
    s.into_bytes()
}

/// The readers, each with the valid files its mutations start from.
#[derive(Clone, Copy, Debug)]
enum Reader {
    StlAscii,
    StlBinary,
    Obj,
    PlyAscii,
    PlyBinary,
    EsriGrid,
}

impl Reader {
    fn format(self) -> MeshFormat {
        match self {
            Reader::StlAscii | Reader::StlBinary => MeshFormat::Stl,
            Reader::Obj => MeshFormat::Obj,
            Reader::PlyAscii | Reader::PlyBinary => MeshFormat::Ply,
            Reader::EsriGrid => MeshFormat::EsriAsciiGrid,
        }
    }

    fn seeds(self) -> Vec<Vec<u8>> {
        let read = |rel: &str| std::fs::read(fixture(rel)).unwrap();
        match self {
            Reader::StlAscii => vec![read("good/tetra_ascii.stl")],
            Reader::StlBinary => vec![read("good/square_solid_header.stl"), grid_stl(4)],
            Reader::Obj => vec![
                read("good/two_groups_mm_yup.obj"),
                read("good/duplicate_and_degenerate.obj"),
                grid_obj(4),
            ],
            Reader::PlyAscii => vec![read("good/rect_ascii.ply"), ascii_ply(4)],
            Reader::PlyBinary => vec![
                read("good/rect_binary_le.ply"),
                binary_ply(false, 4),
                binary_ply(true, 4),
            ],
            Reader::EsriGrid => vec![read("good/hill_nodata.asc"), grid_asc(6)],
        }
    }
}

const READERS: [Reader; 6] = [
    Reader::StlAscii,
    Reader::StlBinary,
    Reader::Obj,
    Reader::PlyAscii,
    Reader::PlyBinary,
    Reader::EsriGrid,
];

/// Imports `bytes` on a thread of its own: the answer and the largest allocation, or
/// why there is none.
fn import_watched(
    bytes: &[u8],
    format: MeshFormat,
    options: ImportOptions,
) -> Result<(Result<Imported, ImportError>, usize), &'static str> {
    let (tx, rx) = mpsc::channel();
    let owned = bytes.to_vec();
    std::thread::spawn(move || {
        let answer =
            probe::largest_allocation(|| import_bytes(&owned, format, Path::new("fuzz"), &options));
        let _ = tx.send(answer);
    });
    rx.recv_timeout(WATCHDOG).map_err(|e| match e {
        mpsc::RecvTimeoutError::Timeout => "did not return within the watchdog's time",
        mpsc::RecvTimeoutError::Disconnected => "panicked",
    })
}

/// Imports `bytes` as `format` (STL with and without `stl_groups`) and checks the
/// answer against the module doc's list.
fn check(bytes: &[u8], format: MeshFormat) -> Result<(), TestCaseError> {
    let groups: &[bool] = if format == MeshFormat::Stl {
        &[false, true]
    } else {
        &[false]
    };
    for &stl_attribute_is_group in groups {
        let options = ImportOptions {
            stl_attribute_is_group,
            ..Default::default()
        };
        let (answer, largest) = import_watched(bytes, format, options)
            .map_err(|why| TestCaseError::fail(format!("the {format:?} import {why}")))?;
        let allowed = ALLOWED_FIXED + ALLOWED_PER_BYTE * bytes.len();
        prop_assert!(
            largest <= allowed,
            "{format:?}: one allocation of {largest} bytes for a {}-byte input (allowed {allowed})",
            bytes.len()
        );
        match answer {
            Ok(imported) => sound(&imported)?,
            Err(e) => {
                let message = e.to_string();
                prop_assert!(
                    !message.is_empty() && message.len() <= LONGEST_MESSAGE,
                    "{format:?}: a message of {} bytes: {message:.300}",
                    message.len()
                );
            }
        }
    }
    Ok(())
}

/// The mesh an import returned is what the checks promise.
fn sound(imported: &Imported) -> Result<(), TestCaseError> {
    let mesh = &imported.mesh;
    prop_assert!(!mesh.triangles.is_empty());
    if let Err(e) = mesh.validate("fuzz") {
        return Err(TestCaseError::fail(e.to_string()));
    }
    for v in &mesh.vertices {
        prop_assert!(
            v.to_array().iter().all(|c| c.abs() <= MAX_COORDINATE_M),
            "vertex {v}"
        );
    }
    for t in 0..mesh.triangles.len() {
        prop_assert!(!is_flat(mesh.corners(t)), "triangle {t} is degenerate");
    }
    Ok(())
}

/// Text a mutation may insert: numbers too large or too small for f32 or f64, NaN and
/// infinity as readers spell them, counts and indices past u32 and i32, line structure.
const HOSTILE: &[&str] = &[
    " nan",
    " NaN",
    " -nan",
    " inf",
    " -inf",
    " infinity",
    " 1.#INF",
    " 1e39",
    " -1e39",
    " 3.5e38",
    " 1e308",
    " 1e309",
    " -1e400",
    " 1e-320",
    " 99999999999999999999",
    " 4294967295",
    " 4294967296",
    " 4000000000",
    " -2147483649",
    " -1",
    " 0",
    " 0x10",
    "\n",
    "\r\n",
    " ",
    "\t",
    "/",
    "//",
    "#",
    "\0",
    "endsolid\n",
    "facet normal 0 0 1\n",
    "vertex 1e38 1e38 1e38\n",
    "element vertex 4000000000\n",
    "element face 4294967295\n",
    "end_header\n",
    "f 1 2 4000000000\n",
    "f -1 -2 -3\n",
    "v 1e300 -1e300 1e300\n",
    "g many\n",
    "ncols 4000000000\n",
    "cellsize 1e308\n",
    "NODATA_value nan\n",
];

#[derive(Clone, Debug)]
enum Edit {
    FlipBit(usize, u8),
    Set(usize, u8),
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
    Truncate(usize),
}

/// One edit; those that keep the length (and so a binary file's layout) come most often,
/// so that many mutated files get past the header into the records.
fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => (any::<usize>(), 0u8..8).prop_map(|(i, bit)| Edit::FlipBit(i, bit)),
        2 => (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Set(i, b)),
        // A character numbers are made of: text files stay text and parse further.
        3 => (any::<usize>(), prop::sample::select(&b"0123456789.-+eE \n"[..]))
            .prop_map(|(i, b)| Edit::Set(i, b)),
        2 => (any::<usize>(), prop::sample::select(HOSTILE))
            .prop_map(|(i, t)| Edit::Insert(i, t.as_bytes().to_vec())),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(i, garbage)| Edit::Insert(i, garbage)),
        1 => (any::<usize>(), 1usize..32).prop_map(|(i, n)| Edit::Delete(i, n)),
        1 => any::<usize>().prop_map(Edit::Truncate),
    ]
}

fn apply(mut bytes: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let n = bytes.len();
        match e {
            Edit::FlipBit(i, bit) if n > 0 => bytes[i % n] ^= 1 << bit,
            Edit::Set(i, b) if n > 0 => bytes[i % n] = *b,
            Edit::Insert(i, text) => {
                let at = i % (n + 1);
                bytes.splice(at..at, text.iter().copied());
            }
            Edit::Delete(i, len) if n > 0 => {
                let at = i % n;
                bytes.drain(at..(at + len).min(n));
            }
            Edit::Truncate(i) => bytes.truncate(i % (n + 1)),
            _ => {}
        }
    }
    bytes
}

/// Checks one reader on one of its seed files after `edits`.
fn check_mutated(reader: Reader, which: usize, edits: &[Edit]) -> Result<(), TestCaseError> {
    let seeds = reader.seeds();
    let seed = seeds[which % seeds.len()].clone();
    check(&apply(seed, edits), reader.format())
}

/// A count a header may announce: small, at the edges of u32, i32 and u64, or anything.
fn count() -> impl Strategy<Value = u64> {
    prop_oneof![
        0u64..64,
        Just(4_000_000_000),
        Just(u32::MAX as u64),
        Just(u32::MAX as u64 + 1),
        Just(i32::MAX as u64 + 1),
        Just(i64::MAX as u64),
        Just(u64::MAX),
        any::<u64>(),
    ]
}

/// `text` with the first `key value` pair's value replaced by `value`.
fn replace_value(text: &[u8], key: &str, value: &str) -> Vec<u8> {
    let s = String::from_utf8_lossy(text);
    let Some(at) = s.find(key) else {
        return text.to_vec();
    };
    let start = at + key.len();
    let end = start + s[start..].find(['\n', '\r']).unwrap_or(s.len() - start);
    let mut out = text[..start].to_vec();
    out.extend_from_slice(value.as_bytes());
    out.extend_from_slice(&text[end..]);
    out
}

/// One property per reader: [`CASES`] mutations of its seed files.
macro_rules! mutated_files {
    ($($name:ident: $reader:expr;)*) => {
        proptest! {
            #![proptest_config(ProptestConfig::with_cases(CASES))]
            $(
                #[test]
                fn $name(which in any::<usize>(), edits in prop::collection::vec(edit(), 1..5)) {
                    check_mutated($reader, which, &edits)?;
                }
            )*
        }
    };
}

mutated_files! {
    mutated_ascii_stl: Reader::StlAscii;
    mutated_binary_stl: Reader::StlBinary;
    mutated_obj: Reader::Obj;
    mutated_ascii_ply: Reader::PlyAscii;
    mutated_binary_ply: Reader::PlyBinary;
    mutated_esri_grid: Reader::EsriGrid;
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    #[test]
    fn random_bytes_to_every_reader(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        for format in [MeshFormat::Stl, MeshFormat::Obj, MeshFormat::Ply, MeshFormat::EsriAsciiGrid] {
            check(&bytes, format)?;
        }
    }

    #[test]
    fn random_text_after_a_valid_start(
        head in prop::sample::select(vec![
            "solid x\n", "solid x\n facet normal 0 0 1\n  outer loop\n", "ply\nformat ascii 1.0\n",
            "ply\nformat binary_little_endian 1.0\n", "ply\nformat binary_big_endian 1.0\n",
            "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\n", "v 0 0 0\nv 1 0 0\nv 0 1 0\n",
        ]),
        body in "[a-z0-9 .\\-/+e\n]{0,300}",
    ) {
        let bytes = format!("{head}{body}").into_bytes();
        for reader in READERS {
            check(&bytes, reader.format())?;
        }
    }

    #[test]
    fn a_binary_stl_announcing_any_facet_count(
        which in any::<usize>(),
        announced in prop_oneof![Just(u32::MAX), any::<u32>(), 0u32..40],
        length in any::<usize>(),
    ) {
        let seeds = Reader::StlBinary.seeds();
        let mut bytes = seeds[which % seeds.len()].clone();
        bytes[80..84].copy_from_slice(&announced.to_le_bytes());
        // Sometimes the length fits the count it announces (a file cut short, or extended
        // with zeros).
        if length % 3 == 0 {
            let fits = 84 + 50 * (announced as usize % 64);
            bytes.resize(fits, 0);
        }
        check(&bytes, MeshFormat::Stl)?;
    }

    #[test]
    fn a_ply_announcing_any_element_count(
        which in any::<usize>(),
        ascii in any::<bool>(),
        key in prop::sample::select(vec!["element vertex ", "element face "]),
        n in count(),
    ) {
        let seeds = if ascii { Reader::PlyAscii.seeds() } else { Reader::PlyBinary.seeds() };
        let seed = &seeds[which % seeds.len()];
        check(&replace_value(seed, key, &n.to_string()), MeshFormat::Ply)?;
    }

    #[test]
    fn a_ply_face_with_any_vertex_count(
        which in any::<usize>(),
        n in any::<u8>(),
        tail in prop::collection::vec(any::<u8>(), 0..64),
    ) {
        // Binary: the first face's list count (the uchar after the vertices) set to n.
        let mut bytes = binary_ply(which % 2 == 0, 1);
        let header_end = bytes.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        let first_face = header_end + 4 * 12;
        bytes[first_face] = n;
        bytes.extend_from_slice(&tail);
        check(&bytes, MeshFormat::Ply)?;
    }

    #[test]
    fn an_esri_grid_announcing_any_size_origin_or_cell(
        key in prop::sample::select(vec!["ncols", "nrows", "cellsize", "xllcorner", "yllcorner", "NODATA_value"]),
        value in prop_oneof![
            count().prop_map(|n| n.to_string()),
            prop::sample::select(vec!["1e308", "-1e308", "1e-308", "nan", "inf", "-0", "4e9"]).prop_map(str::to_string),
            any::<f64>().prop_map(|v| v.to_string()),
        ],
    ) {
        let seed = &Reader::EsriGrid.seeds()[0];
        check(&replace_value(seed, &format!("{key} "), &value), MeshFormat::EsriAsciiGrid)?;
    }

    #[test]
    fn an_obj_with_hostile_lines(
        which in any::<usize>(),
        lines in prop::collection::vec(
            prop_oneof![
                (count(), count(), count()).prop_map(|(a, b, c)| format!("f {a} {b} {c}")),
                (any::<i64>(), any::<i64>(), any::<i64>()).prop_map(|(a, b, c)| format!("f {a}/{b}/{c} 1 2")),
                (any::<f64>(), any::<f64>(), any::<f64>()).prop_map(|(x, y, z)| format!("v {x} {y} {z}")),
                prop::sample::select(HOSTILE).prop_map(|t| format!("v{t}{t}{t}")),
            ],
            1..6,
        ),
    ) {
        let seeds = Reader::Obj.seeds();
        let mut text = String::from_utf8(seeds[which % seeds.len()].clone()).unwrap();
        for l in lines {
            text.push_str(&l);
            text.push('\n');
        }
        check(text.as_bytes(), MeshFormat::Obj)?;
    }
}

#[test]
fn the_probe_sees_the_largest_allocation() {
    let (v, largest) = probe::largest_allocation(|| Vec::<u8>::with_capacity(1 << 20));
    assert!(v.capacity() >= 1 << 20);
    assert!(largest >= 1 << 20, "{largest}");
    let ((), none) = probe::largest_allocation(|| ());
    assert_eq!(none, 0);
}

#[test]
fn every_seed_imports_clean_before_it_is_mutated() {
    for reader in READERS {
        for (k, seed) in reader.seeds().iter().enumerate() {
            let imported = import_bytes(
                seed,
                reader.format(),
                Path::new("seed"),
                &ImportOptions::default(),
            )
            .unwrap_or_else(|e| panic!("{reader:?} seed {k}: {e}"));
            assert!(!imported.mesh.triangles.is_empty(), "{reader:?} seed {k}");
        }
    }
    // The generated files read as the grid they hold: 2 n² triangles over n² m² of
    // plan, the same in every format and byte order.
    let n = 4;
    let files = [
        (MeshFormat::Ply, binary_ply(false, n)),
        (MeshFormat::Ply, binary_ply(true, n)),
        (MeshFormat::Ply, ascii_ply(n)),
        (MeshFormat::Stl, grid_stl(n)),
        (MeshFormat::Obj, grid_obj(n)),
        (MeshFormat::EsriAsciiGrid, grid_asc(n)),
    ];
    let (vertices, triangles) = grid(n);
    for (k, (format, bytes)) in files.iter().enumerate() {
        let m = import_bytes(bytes, *format, Path::new("grid"), &ImportOptions::default())
            .unwrap()
            .mesh;
        assert_eq!(m.triangles.len(), triangles.len(), "file {k}");
        assert_eq!(m.vertices.len(), vertices.len(), "file {k}");
        let plan: f64 = (0..m.triangles.len())
            .map(|t| 0.5 * m.area_normal(t).z)
            .sum();
        assert!((plan - (n * n) as f64).abs() < 1e-9, "file {k}: {plan}");
        for v in &m.vertices {
            assert!((v.z - 0.25 * v.x).abs() < 1e-6, "file {k}: {v}");
        }
        if k < 3 {
            let want: Vec<u32> = (0..triangles.len() as u32).map(|t| t % 5).collect();
            assert_eq!(m.groups.as_ref(), Some(&want), "file {k}");
        }
    }
}

#[test]
fn huge_announced_counts_are_refused_naming_the_count() {
    let cases: [(&[u8], MeshFormat, &str); 4] = [
        (
            b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n\
              property float y\nproperty float z\nend_header\n",
            MeshFormat::Ply,
            "big.ply: header: header announces records needing at least 48000000000 bytes but \
             only 0 bytes follow it: the file is truncated; export it again",
        ),
        (
            b"ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\n\
              property float y\nproperty float z\nend_header\n0 0 0\n",
            MeshFormat::Ply,
            "big.ply: header: header announces records needing at least 4000000000 bytes but \
             only 6 bytes follow it: the file is truncated; export it again",
        ),
        (
            b"ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n",
            MeshFormat::EsriAsciiGrid,
            "big.asc: header: ncols × nrows = 100000 × 100000 values cannot fit in a file of 67 \
             bytes: truncated or wrong header",
        ),
        (
            b"ply\nformat binary_little_endian 1.0\nelement empty 99999999999\nend_header\n",
            MeshFormat::Ply,
            "big.ply: header: element \"empty\" has 99999999999 records but no properties",
        ),
    ];
    for (bytes, format, want) in cases {
        let name = if format == MeshFormat::Ply {
            "big.ply"
        } else {
            "big.asc"
        };
        assert_eq!(crate::import_error(bytes, format, name), want);
    }
    // A binary STL announcing 2^32 - 1 facets in a file of two.
    let mut stl = grid_stl(1);
    stl.truncate(84 + 2 * 50);
    stl[80..84].copy_from_slice(&u32::MAX.to_le_bytes());
    assert_eq!(
        crate::import_error(&stl, MeshFormat::Stl, "big.stl"),
        "big.stl: header (byte 80, facet count): binary STL header announces 4294967295 facets \
         (214748364834 bytes) but the file has 184 bytes: truncated after 2 complete facets; \
         export the mesh again"
    );
}

#[test]
fn huge_indices_in_obj_are_refused_naming_the_line() {
    let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9223372036854775808\n";
    assert_eq!(
        crate::import_error(obj, MeshFormat::Obj, "idx.obj"),
        "idx.obj: line 4: face refers to vertex -9223372036854775808, but only 3 vertices are \
         defined above this line (indices are 1-based; negative ones count back from the last \
         vertex)"
    );
    let line = b"v 0 0 0\nl 1 -9223372036854775808\np -9223372036854775808\n";
    assert_eq!(
        crate::import_error(line, MeshFormat::Obj, "l.obj"),
        "l.obj: line 2: index \"-9223372036854775808\" is not a usable integer"
    );
}
